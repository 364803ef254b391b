#include "evaluation/simulation_evaluator.h"

#include <cmath>

#include "common/case/case.h"
#include "common/sim/evaluate.h"
#include "common/sim/model_version.h"
#include "common/track/route.h"
#include "common/util/input_error.h"

namespace tcopt::evaluation {
namespace {

// The wire carries finite numbers only (proto::NamedValues): a value the run could not
// compute is left out and named in the message, so the result still reaches the store.
void put(proto::NamedValues& values, const std::string& name, double value,
         proto::Outcome& outcome) {
  if (std::isfinite(value)) {
    values[name] = value;
    return;
  }
  outcome.message += (outcome.message.empty() ? "" : "; ") + name + " is not finite";
}

}  // namespace

std::string SimulationEvaluator::model_version() const { return sim::kModelVersion; }

void SimulationEvaluator::check(const nlohmann::json& case_content,
                                const std::vector<double>& coefficients) const {
  const cases::Case c = cases::parse_case(case_content);
  // Building the route validates the coefficients (normalisation, tangency, bounds).
  const track::Route route(sim::route_with_coefficients(c, coefficients));
}

proto::Outcome SimulationEvaluator::evaluate(const nlohmann::json& case_content,
                                             const std::vector<double>& coefficients) const {
  return run(case_content, coefficients, nullptr);
}

proto::Outcome SimulationEvaluator::evaluate_bounded(const PreparedCase& prepared,
                                                     const std::vector<double>& coefficients,
                                                     const proto::Bound& bound) const {
  return run(prepared.content(), coefficients, &bound);
}

proto::Outcome SimulationEvaluator::run(const nlohmann::json& case_content,
                                        const std::vector<double>& coefficients,
                                        const proto::Bound* bound) const {
  proto::Outcome outcome;
  try {
    const cases::Case c = cases::parse_case(case_content);
    std::optional<sim::QfBound> qf_bound;
    if (bound) {
      // The codec has checked the name (QF1..QF9) and the value.
      qf_bound = sim::QfBound{bound->value.back() - '1', bound->above};
    }
    const sim::Evaluation e = sim::evaluate(c, coefficients, {}, qf_bound);
    outcome.status = e.run.status;
    outcome.message = e.run.message;
    for (int i = 0; i < sim::kQualityFunctionCount; ++i) {
      put(outcome.qf, sim::quality_function_name(i), e.run.qf[static_cast<std::size_t>(i)],
          outcome);
    }
    for (const auto& [name, value] : e.criteria) put(outcome.criteria, name, value, outcome);
    const auto& s = e.run.statistics;
    outcome.solver = {{"steps", static_cast<double>(s.steps)},
                      {"rhs_evaluations", static_cast<double>(s.rhs_evaluations)},
                      {"jacobian_evaluations", static_cast<double>(s.jacobian_evaluations)},
                      {"error_test_failures", static_cast<double>(s.error_test_failures)},
                      {"convergence_failures", static_cast<double>(s.convergence_failures)},
                      {"samples", static_cast<double>(e.run.samples)}};
    put(outcome.solver, "reached_m", e.run.reached_m, outcome);
  } catch (const InputError& e) {
    outcome = {};
    outcome.status = sim::RunStatus::kInvalidInput;
    outcome.message = e.what();
  }
  return outcome;
}

}  // namespace tcopt::evaluation
