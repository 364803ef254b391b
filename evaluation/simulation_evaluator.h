#pragma once

#include "evaluation/job_evaluator.h"

namespace tcopt::evaluation {

/// The vehicle-track simulation of a case (sim::evaluate, the same call as `tcopt simulate`):
/// the coefficients (every A'_i of the case's polynomial, highest order first; empty keeps
/// the case's own) replace those of every polynomial transition. The outcome holds
///   qf:       QF1..QF9 over the case's QF window (each the case's qf_penalty when the run
///             did not reach its end);
///   criteria: the traditional criteria of the route (a_mps2, psi_mps3, d2a_mps4, i, f_mps)
///             and the run's extremes (max_y_over_q, max_relative_lateral_m,
///             max_body_accelerometer_mps2), as sim::Evaluation::criteria;
///   solver:   steps, rhs_evaluations, jacobian_evaluations, error_test_failures,
///             convergence_failures, reached_m (car-body arc length reached);
/// and the run's status (ok, derailed, solver_failed, timeout) or invalid_input for a case
/// or coefficients the model rejects. evaluate_bounded() stops the run once the bound's QF
/// can no longer end at or below it (status bounded, sim::QfBound).
class SimulationEvaluator final : public JobEvaluator {
 public:
  std::string model_version() const override;
  void check(const nlohmann::json& case_content,
             const std::vector<double>& coefficients) const override;
  proto::Outcome evaluate(const nlohmann::json& case_content,
                          const std::vector<double>& coefficients) const override;
  proto::Outcome evaluate_bounded(const PreparedCase& prepared,
                                  const std::vector<double>& coefficients,
                                  const proto::Bound& bound) const override;

 private:
  proto::Outcome run(const nlohmann::json& case_content, const std::vector<double>& coefficients,
                     const proto::Bound* bound) const;
};

}  // namespace tcopt::evaluation
