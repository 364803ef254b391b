#include "common/sim/integrator.h"

#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "common/sim/dense_lu.h"
#include "common/sim/sundials_kernels.h"

namespace tcopt::sim {
namespace {

using Clock = std::chrono::steady_clock;

bool all_finite(const double* values, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
}

}  // namespace

struct Integrator::Impl {
  OdeSystem& system;
  IntegratorOptions options;
  std::size_t n = 0;
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  void* cvode = nullptr;
  double t = 0.0;
  bool failed = false;
  AdvanceResult failure;
  // Wall clock: the deadline is checked inside every right-hand-side call, so one long
  // internal step cannot overrun the budget by more than one evaluation.
  Clock::time_point deadline{};
  bool timed_out = false;
  double wall_s = 0.0;
  std::string last_solver_message;
  std::size_t checked = 0;    // states in the error and convergence tests, the first ones
  double weight_scale = 1.0;  // sqrt(n / checked), see error_weights
  N_Vector dky = nullptr;
  std::vector<double> taylor;  // the last step's polynomial (StepPolynomial)
  std::optional<double> t_stop;
  double last_step_end = 0.0;  // where the next step's polynomial begins, exactly

  Clock::time_point advance_started{};  // when the current advance_to() began

  explicit Impl(OdeSystem& s) : system(s) {}

  // What both advance_to() forms do first: the wall-clock deadline of this call, and the
  // refusals (an earlier failure, a time not after the current one).
  std::optional<AdvanceResult> begin_advance(double t_out_s) {
    if (failed) return failure;
    advance_started = Clock::now();
    const auto remaining_wall = std::chrono::duration<double>(options.wall_clock_limit_s - wall_s);
    deadline = advance_started + std::chrono::duration_cast<Clock::duration>(remaining_wall);
    if (!(t_out_s > t)) {
      return fail(RunStatus::kSolverFailed, "advance_to(" + std::to_string(t_out_s) +
                                                ") is not after t = " + std::to_string(t));
    }
    return std::nullopt;
  }
  void end_advance() {
    wall_s += std::chrono::duration<double>(Clock::now() - advance_started).count();
  }
  // A failure ends the integration: every later advance_to() returns it.
  AdvanceResult fail(RunStatus status, std::string message) {
    failed = true;
    failure = AdvanceResult{status, std::move(message)};
    end_advance();
    return failure;
  }

  ~Impl() {
    if (cvode != nullptr) CVodeFree(&cvode);
    if (linear_solver != nullptr) SUNLinSolFree(linear_solver);
    if (matrix != nullptr) SUNMatDestroy(matrix);
    if (y != nullptr) N_VDestroy(y);
    if (dky != nullptr) N_VDestroy(dky);
    if (context != nullptr) SUNContext_Free(&context);
  }

  static int rhs(sunrealtype t_s, N_Vector y_vec, N_Vector ydot_vec, void* user_data) {
    auto& self = *static_cast<Impl*>(user_data);
    if (Clock::now() > self.deadline) {
      self.timed_out = true;
      return -1;  // unrecoverable: CVODE returns at once
    }
    const double* yv = N_VGetArrayPointer(y_vec);
    double* ydot = N_VGetArrayPointer(ydot_vec);
    if (!all_finite(yv, self.n)) return 1;  // recoverable: CVODE shrinks the step
    if (!self.system.derivatives(t_s, yv, ydot)) return 1;
    if (!all_finite(ydot, self.n)) return 1;
    return 0;
  }

  // CVODE's weights 1 / (rtol |y| + atol) for the checked states, and about 1e-30 (CVODE
  // needs them positive) for the unchecked ones, which so add nothing to a weighted norm.
  // A weighted rms norm divides by the number of all states, so the checked weights are
  // multiplied by sqrt(n / checked): every norm CVODE forms (local error test, Newton's
  // convergence test, the difference-quotient increments) is the one the checked states
  // alone would give, and the quadratures change the steps only through rounding.
  static int error_weights(N_Vector y_vec, N_Vector ewt_vec, void* user_data) {
    auto& self = *static_cast<Impl*>(user_data);
    const double* yv = N_VGetArrayPointer(y_vec);
    double* ewt = N_VGetArrayPointer(ewt_vec);
    for (std::size_t i = 0; i < self.checked; ++i) {
      const double tolerance =
          self.options.relative_tolerance * std::abs(yv[i]) + self.options.absolute_tolerance;
      if (!(tolerance > 0.0)) return -1;
      ewt[i] = self.weight_scale / tolerance;
    }
    for (std::size_t i = self.checked; i < self.n; ++i) ewt[i] = 1e-30;
    return 0;
  }

  static void error_handler(int /*error_code*/, const char* module, const char* function,
                            char* message, void* user_data) {
    auto& self = *static_cast<Impl*>(user_data);
    self.last_solver_message = std::string(module ? module : "") +
                               "::" + (function ? function : "") + ": " + (message ? message : "");
  }

  void check(int flag, const char* what) {
    if (flag < 0) {
      throw std::runtime_error(std::string("SUNDIALS set-up failed in ") + what + " (flag " +
                               std::to_string(flag) + ")");
    }
  }

  long long steps_taken() const {
    long int steps = 0;
    CVodeGetNumSteps(cvode, &steps);
    return steps;
  }
};

Integrator::Integrator(OdeSystem& system, std::span<const double> y0, double t0_s,
                       const IntegratorOptions& options, std::size_t unchecked_states)
    : impl_(std::make_unique<Impl>(system)) {
  options.validate();
  Impl& d = *impl_;
  d.options = options;
  d.n = system.size();
  if (y0.size() != d.n) {
    throw std::invalid_argument("Integrator: initial state has " + std::to_string(y0.size()) +
                                " entries, the system has " + std::to_string(d.n));
  }
  if (!all_finite(y0.data(), d.n) || !std::isfinite(t0_s)) {
    throw std::invalid_argument("Integrator: initial state or time is not finite");
  }
  d.t = t0_s;
  d.last_step_end = t0_s;
  const auto length = static_cast<sunindextype>(d.n);
  d.check(SUNContext_Create(nullptr, &d.context), "SUNContext_Create");
  d.y = N_VNew_Serial(length, d.context);
  if (d.y == nullptr) throw std::runtime_error("SUNDIALS: N_VNew_Serial failed");
  use_optimised_vector_kernels(d.y);  // before CVODE clones its vectors from it
  double* yv = N_VGetArrayPointer(d.y);
  for (std::size_t i = 0; i < d.n; ++i) yv[i] = y0[i];
  d.cvode = CVodeCreate(CV_BDF, d.context);
  if (d.cvode == nullptr) throw std::runtime_error("SUNDIALS: CVodeCreate failed");
  d.check(CVodeSetErrHandlerFn(d.cvode, &Impl::error_handler, &d), "CVodeSetErrHandlerFn");
  d.check(CVodeInit(d.cvode, &Impl::rhs, t0_s, d.y), "CVodeInit");
  d.check(CVodeSetUserData(d.cvode, &d), "CVodeSetUserData");
  if (unchecked_states >= d.n) {
    throw std::invalid_argument("Integrator: every state unchecked");
  }
  d.checked = d.n - unchecked_states;
  if (unchecked_states == 0) {
    d.check(CVodeSStolerances(d.cvode, options.relative_tolerance, options.absolute_tolerance),
            "CVodeSStolerances");
  } else {
    d.weight_scale = std::sqrt(static_cast<double>(d.n) / static_cast<double>(d.checked));
    d.check(CVodeWFtolerances(d.cvode, &Impl::error_weights), "CVodeWFtolerances");
  }
  d.dky = N_VClone(d.y);
  if (d.dky == nullptr) throw std::runtime_error("SUNDIALS: N_VClone failed");
  d.matrix = SUNDenseMatrix(length, length, d.context);
  if (d.matrix == nullptr) throw std::runtime_error("SUNDIALS: SUNDenseMatrix failed");
  use_optimised_matrix_kernels(d.matrix);
  d.linear_solver = SUNLinSol_Dense(d.y, d.matrix, d.context);
  if (d.linear_solver == nullptr) throw std::runtime_error("SUNDIALS: SUNLinSol_Dense failed");
  use_fast_dense_lu(d.linear_solver);
  // Newton iteration is CVODE's default nonlinear solver once a linear solver is attached;
  // with no Jacobian function given, the dense Jacobian comes from difference quotients.
  d.check(CVodeSetLinearSolver(d.cvode, d.linear_solver, d.matrix), "CVodeSetLinearSolver");
  if (options.max_step_s > 0.0) d.check(CVodeSetMaxStep(d.cvode, options.max_step_s), "MaxStep");
  if (options.min_step_s > 0.0) d.check(CVodeSetMinStep(d.cvode, options.min_step_s), "MinStep");
  // Without this CVODE stops after 10 failures of the RHS to evaluate in one step.
  d.check(CVodeSetMaxConvFails(d.cvode, 20), "CVodeSetMaxConvFails");
  d.check(CVodeSetMaxOrd(d.cvode, options.max_order), "CVodeSetMaxOrd");
  d.check(CVodeSetJacEvalFrequency(d.cvode, static_cast<long int>(options.jacobian_max_age_steps)),
          "CVodeSetJacEvalFrequency");
  d.check(
      CVodeSetLSetupFrequency(d.cvode, static_cast<long int>(options.linear_setup_max_age_steps)),
      "CVodeSetLSetupFrequency");
  d.check(CVodeSetStabLimDet(d.cvode, options.stability_limit_detection ? SUNTRUE : SUNFALSE),
          "CVodeSetStabLimDet");
}

Integrator::~Integrator() = default;

AdvanceResult Integrator::advance_to(double t_out_s) {
  Impl& d = *impl_;
  if (const auto refused = d.begin_advance(t_out_s)) return *refused;
  const auto fail = [&](RunStatus status, std::string message) {
    return d.fail(status, std::move(message));
  };
  const long long remaining_steps = d.options.max_steps - d.steps_taken();
  if (remaining_steps < 1) {
    return fail(RunStatus::kSolverFailed,
                "step limit of " + std::to_string(d.options.max_steps) + " reached");
  }
  CVodeSetMaxNumSteps(d.cvode, static_cast<long int>(remaining_steps));
  sunrealtype t_reached = d.t;
  const int flag = CVode(d.cvode, t_out_s, d.y, &t_reached, CV_NORMAL);
  if (d.timed_out) {
    return fail(RunStatus::kTimeout, "wall-clock limit of " +
                                         std::to_string(d.options.wall_clock_limit_s) +
                                         " s reached at t = " + std::to_string(d.t) + " s");
  }
  if (flag == CV_TOO_MUCH_WORK) {
    return fail(RunStatus::kSolverFailed, "step limit of " + std::to_string(d.options.max_steps) +
                                              " reached at t = " + std::to_string(t_reached) +
                                              " s");
  }
  if (flag < 0) {
    return fail(RunStatus::kSolverFailed,
                "CVODE flag " + std::to_string(flag) + " (" + CVodeGetReturnFlagName(flag) +
                    ") at t = " + std::to_string(t_reached) + " s: " + d.last_solver_message);
  }
  d.t = t_reached;
  CVodeGetCurrentTime(d.cvode, &d.last_step_end);
  if (!all_finite(N_VGetArrayPointer(d.y), d.n)) {
    return fail(RunStatus::kSolverFailed, "non-finite state at t = " + std::to_string(d.t));
  }
  d.end_advance();
  return {};
}

AdvanceResult Integrator::advance_to(double t_out_s, const StepObserver& on_step) {
  Impl& d = *impl_;
  if (const auto refused = d.begin_advance(t_out_s)) return *refused;
  const auto fail = [&](RunStatus status, std::string message) {
    return d.fail(status, std::move(message));
  };
  // The integrator's own time: its last step may have ended beyond the last output time.
  sunrealtype t_current = d.t;
  CVodeGetCurrentTime(d.cvode, &t_current);
  while (t_current < t_out_s) {
    if (d.steps_taken() >= d.options.max_steps) {
      return fail(RunStatus::kSolverFailed, "step limit of " + std::to_string(d.options.max_steps) +
                                                " reached at t = " + std::to_string(t_current) +
                                                " s");
    }
    sunrealtype t_reached = t_current;
    // In one-step mode the requested time only bounds the first step's size (CVODE's initial
    // step estimate): with the stop time there, the steps do not depend on when the caller
    // asks for output, so the QFs do not depend on the sample grid.
    const int flag = CVode(d.cvode, d.t_stop.value_or(t_out_s), d.y, &t_reached, CV_ONE_STEP);
    if (d.timed_out) {
      return fail(RunStatus::kTimeout, "wall-clock limit of " +
                                           std::to_string(d.options.wall_clock_limit_s) +
                                           " s reached at t = " + std::to_string(t_current) + " s");
    }
    if (flag < 0) {
      return fail(RunStatus::kSolverFailed,
                  "CVODE flag " + std::to_string(flag) + " (" + CVodeGetReturnFlagName(flag) +
                      ") at t = " + std::to_string(t_reached) + " s: " + d.last_solver_message);
    }
    if (!all_finite(N_VGetArrayPointer(d.y), d.n)) {
      return fail(RunStatus::kSolverFailed, "non-finite state at t = " + std::to_string(t_reached));
    }
    int order = 0;
    CVodeGetLastOrder(d.cvode, &order);
    d.taylor.resize(static_cast<std::size_t>(order + 1) * d.n);
    double factorial = 1.0;
    for (int k = 0; k <= order; ++k) {
      if (k > 0) factorial *= k;
      if (CVodeGetDky(d.cvode, t_reached, k, d.dky) != CV_SUCCESS) {
        return fail(RunStatus::kSolverFailed,
                    "CVodeGetDky failed at t = " + std::to_string(t_reached) + " s");
      }
      const double* v = N_VGetArrayPointer(d.dky);
      for (std::size_t i = 0; i < d.n; ++i) d.taylor[k * d.n + i] = v[i] / factorial;
    }
    // The step began where the previous one ended (t_reached minus the step size is that up
    // to rounding), so consecutive steps cover the time without gap or overlap.
    on_step(StepPolynomial{d.last_step_end, t_reached, order, d.n, d.taylor});
    d.last_step_end = t_reached;
    t_current = t_reached;
  }
  // The state at t_out_s from the last step's polynomial, as CV_NORMAL interpolates it.
  if (CVodeGetDky(d.cvode, t_out_s, 0, d.y) != CV_SUCCESS) {
    return fail(RunStatus::kSolverFailed,
                "CVodeGetDky failed at t = " + std::to_string(t_out_s) + " s");
  }
  d.t = t_out_s;
  d.end_advance();
  return {};
}

void Integrator::set_stop_time(double t_stop_s) {
  impl_->check(CVodeSetStopTime(impl_->cvode, t_stop_s), "CVodeSetStopTime");
  impl_->t_stop = t_stop_s;
}

double Integrator::time() const { return impl_->t; }

std::span<const double> Integrator::state() const {
  return {N_VGetArrayPointer(impl_->y), impl_->n};
}

IntegratorStatistics Integrator::statistics() const {
  const Impl& d = *impl_;
  IntegratorStatistics s;
  long int value = 0;
  if (CVodeGetNumSteps(d.cvode, &value) == CV_SUCCESS) s.steps = value;
  if (CVodeGetNumRhsEvals(d.cvode, &value) == CV_SUCCESS) s.rhs_evaluations = value;
  if (CVodeGetNumLinRhsEvals(d.cvode, &value) == CV_SUCCESS) s.jacobian_rhs_evaluations = value;
  if (CVodeGetNumJacEvals(d.cvode, &value) == CV_SUCCESS) s.jacobian_evaluations = value;
  if (CVodeGetNumErrTestFails(d.cvode, &value) == CV_SUCCESS) s.error_test_failures = value;
  if (CVodeGetNumNonlinSolvConvFails(d.cvode, &value) == CV_SUCCESS) {
    s.convergence_failures = value;
  }
  if (CVodeGetNumNonlinSolvIters(d.cvode, &value) == CV_SUCCESS) s.nonlinear_iterations = value;
  if (CVodeGetNumLinSolvSetups(d.cvode, &value) == CV_SUCCESS) s.linear_setups = value;
  sunrealtype h = 0.0;
  if (CVodeGetLastStep(d.cvode, &h) == CV_SUCCESS) s.last_step_s = h;
  return s;
}

double Integrator::last_step_s() const {
  sunrealtype h = 0.0;
  if (impl_->cvode == nullptr || CVodeGetLastStep(impl_->cvode, &h) != CV_SUCCESS) return 0.0;
  return h;
}

double Integrator::wall_time_s() const { return impl_->wall_s; }

}  // namespace tcopt::sim
