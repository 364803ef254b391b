#include "evaluation/job_evaluator.h"

#include "common/util/input_error.h"
#include "evaluation/simulation_evaluator.h"
#include "evaluation/synthetic_evaluator.h"

namespace tcopt::evaluation {
namespace {

// A case that names a synthetic problem is evaluated by SyntheticEvaluator, every other by
// the vehicle-track simulation. Both share one model version (see SyntheticEvaluator).
class CaseEvaluator final : public JobEvaluator {
 public:
  std::string model_version() const override { return simulation_.model_version(); }
  void check(const nlohmann::json& case_content,
             const std::vector<double>& coefficients) const override {
    refuse_conditions(case_content);
    choose(case_content).check(case_content, coefficients);
  }
  proto::Outcome evaluate(const nlohmann::json& case_content,
                          const std::vector<double>& coefficients) const override {
    try {
      refuse_conditions(case_content);
    } catch (const InputError& e) {
      proto::Outcome outcome;
      outcome.status = sim::RunStatus::kInvalidInput;
      outcome.message = e.what();
      return outcome;
    }
    return choose(case_content).evaluate(case_content, coefficients);
  }
  std::shared_ptr<const PreparedCase> prepare(nlohmann::json case_content) const override {
    if (has_conditions(case_content)) return JobEvaluator::prepare(std::move(case_content));
    const JobEvaluator& chosen = choose(case_content);
    return chosen.prepare(std::move(case_content));
  }
  proto::Outcome evaluate(const PreparedCase& prepared,
                          const std::vector<double>& coefficients) const override {
    if (has_conditions(prepared.content())) return evaluate(prepared.content(), coefficients);
    return choose(prepared.content()).evaluate(prepared, coefficients);
  }
  proto::Outcome evaluate_bounded(const PreparedCase& prepared,
                                  const std::vector<double>& coefficients,
                                  const proto::Bound& bound) const override {
    if (has_conditions(prepared.content())) return evaluate(prepared.content(), coefficients);
    return choose(prepared.content()).evaluate_bounded(prepared, coefficients, bound);
  }

 private:
  // A job is one simulation: a case with conditions is split into one job per condition by
  // its sender (cases::condition_case); evaluated whole it would silently run only the
  // case's own speed and vehicle.
  static bool has_conditions(const nlohmann::json& case_content) {
    return case_content.is_object() && case_content.contains("conditions");
  }
  static void refuse_conditions(const nlohmann::json& case_content) {
    if (has_conditions(case_content)) {
      throw InputError("conditions",
                       "a job is one condition; send one job per condition "
                       "(tcopt optimise and tcopt simulate split a case with conditions)");
    }
  }
  const JobEvaluator& choose(const nlohmann::json& case_content) const {
    if (is_synthetic_case(case_content)) return synthetic_;
    return simulation_;
  }
  SimulationEvaluator simulation_;
  SyntheticEvaluator synthetic_;
};

}  // namespace

std::unique_ptr<JobEvaluator> make_job_evaluator() { return std::make_unique<CaseEvaluator>(); }

}  // namespace tcopt::evaluation
