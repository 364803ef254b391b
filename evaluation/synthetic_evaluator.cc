#include "evaluation/synthetic_evaluator.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <optional>
#include <thread>

#include "common/case/case.h"
#include "common/sim/evaluate.h"
#include "common/sim/model_version.h"
#include "common/sim/simulation.h"
#include "common/util/input_error.h"

namespace tcopt::evaluation {
namespace {

std::vector<double> problem_coefficients(const cases::Case& c,
                                         const std::vector<double>& coefficients) {
  // Building the route validates the set exactly as a simulation would.
  const track::RouteSpec spec = sim::route_with_coefficients(c, coefficients);
  const track::Route route(spec);
  if (!coefficients.empty()) return coefficients;
  for (const track::SectionSpec& s : spec.sections) {
    if (s.kind == track::SectionKind::kTransition &&
        s.shape.family == track::ShapeFamily::kPolynomial) {
      return s.shape.polynomial.coefficients;
    }
  }
  throw InputError("route",
                   "a synthetic case needs a polynomial transition to take the "
                   "coefficients");
}

double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void spend(const synthetic::SyntheticSpec& spec) {
  if (spec.cost_s <= 0.0) return;
  if (spec.cost_mode == synthetic::CostMode::kSleep) {
    std::this_thread::sleep_for(std::chrono::duration<double>(spec.cost_s));
    return;
  }
  const double end = thread_cpu_s() + spec.cost_s;
  volatile double sink = 0.0;  // keeps the spinning loop from being optimised away
  while (thread_cpu_s() < end) {
    for (int i = 0; i < 1000; ++i) sink = sink + 1e-9;
  }
}

}  // namespace

bool is_synthetic_case(const nlohmann::json& case_content) {
  return case_content.is_object() && case_content.contains("synthetic");
}

// The formulas are fixed per problem name (a new formula is a new name), so the synthetic
// results share the simulation's version key: their case hash already tells them apart.
std::string SyntheticEvaluator::model_version() const { return sim::kModelVersion; }

void SyntheticEvaluator::check(const nlohmann::json& case_content,
                               const std::vector<double>& coefficients) const {
  const cases::Case c = cases::parse_case(case_content);
  if (!c.synthetic) throw InputError("synthetic", "the case names no synthetic problem");
  (void)synthetic::synthetic_value(*c.synthetic, problem_coefficients(c, coefficients));
}

namespace {

/// A synthetic case parsed once, or why it cannot be.
class PreparedSynthetic final : public PreparedCase {
 public:
  explicit PreparedSynthetic(nlohmann::json content) : PreparedCase(std::move(content)) {
    try {
      parsed_ = cases::parse_case(this->content());
    } catch (const InputError& e) {
      error_ = e.what();
    } catch (const std::exception&) {
      unparsed_ = true;  // evaluate() meets it again, as it would without preparing
    }
  }
  const std::optional<cases::Case>& parsed() const { return parsed_; }
  const std::string& error() const { return error_; }
  bool unparsed() const { return unparsed_; }

 private:
  std::optional<cases::Case> parsed_;
  std::string error_;
  bool unparsed_ = false;
};

proto::Outcome invalid_input(const std::string& message) {
  proto::Outcome outcome;
  outcome.status = sim::RunStatus::kInvalidInput;
  outcome.message = message;
  return outcome;
}

}  // namespace

std::shared_ptr<const PreparedCase> SyntheticEvaluator::prepare(nlohmann::json case_content) const {
  return std::make_shared<const PreparedSynthetic>(std::move(case_content));
}

proto::Outcome SyntheticEvaluator::evaluate(const PreparedCase& prepared,
                                            const std::vector<double>& coefficients) const {
  const auto* synthetic = dynamic_cast<const PreparedSynthetic*>(&prepared);
  if (!synthetic || synthetic->unparsed()) return evaluate(prepared.content(), coefficients);
  if (!synthetic->parsed()) return invalid_input(synthetic->error());
  return evaluate_parsed(*synthetic->parsed(), coefficients);
}

proto::Outcome SyntheticEvaluator::evaluate(const nlohmann::json& case_content,
                                            const std::vector<double>& coefficients) const {
  try {
    return evaluate_parsed(cases::parse_case(case_content), coefficients);
  } catch (const InputError& e) {
    return invalid_input(e.what());
  }
}

proto::Outcome SyntheticEvaluator::evaluate_parsed(const cases::Case& c,
                                                   const std::vector<double>& coefficients) {
  proto::Outcome outcome;
  try {
    if (!c.synthetic) throw InputError("synthetic", "the case names no synthetic problem");
    const double f =
        synthetic::synthetic_value(*c.synthetic, problem_coefficients(c, coefficients));
    spend(*c.synthetic);
    if (!std::isfinite(f)) {
      outcome.status = sim::RunStatus::kSolverFailed;
      outcome.message = "the synthetic problem's value is not finite";
      return outcome;
    }
    for (int i = 0; i < sim::kQualityFunctionCount; ++i) {
      outcome.qf[sim::quality_function_name(i)] = f;
    }
  } catch (const InputError& e) {
    outcome = {};
    outcome.status = sim::RunStatus::kInvalidInput;
    outcome.message = e.what();
  }
  return outcome;
}

}  // namespace tcopt::evaluation
