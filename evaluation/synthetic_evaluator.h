#pragma once

#include "evaluation/job_evaluator.h"

namespace tcopt::cases {
struct Case;
}

namespace tcopt::evaluation {

/// A case's "synthetic" analytic problem (common/synthetic/synthetic_problem.h) in place of
/// the vehicle model, at a set cost per job (asleep or spinning for cost_s): for tests,
/// benchmarks and measuring a service's overhead. The problem's value is reported as every
/// QF (QF1..QF9), so any objective the optimisers take can name it; there are no criteria.
/// The coefficients are the job's as sent (the first polynomial transition's own for an
/// empty set), validated as a simulation's are (the route must build with them).
class SyntheticEvaluator final : public JobEvaluator {
 public:
  std::string model_version() const override;
  void check(const nlohmann::json& case_content,
             const std::vector<double>& coefficients) const override;
  proto::Outcome evaluate(const nlohmann::json& case_content,
                          const std::vector<double>& coefficients) const override;
  /// Parses the case (and loads its vehicle) once: a zero-cost job then costs its worker
  /// only its route, built with the job's coefficients to validate them.
  std::shared_ptr<const PreparedCase> prepare(nlohmann::json case_content) const override;
  proto::Outcome evaluate(const PreparedCase& prepared,
                          const std::vector<double>& coefficients) const override;

 private:
  static proto::Outcome evaluate_parsed(const cases::Case& c,
                                        const std::vector<double>& coefficients);
};

/// True when the case names a synthetic problem (its "synthetic" key), so that the service
/// evaluates it with SyntheticEvaluator.
bool is_synthetic_case(const nlohmann::json& case_content);

}  // namespace tcopt::evaluation
