#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "optimise/batch_evaluator.h"
#include "optimise/condition_aggregate.h"

namespace tcopt::coordinator {

/// The BatchEvaluator of a case with operating conditions: each batch is started on every
/// condition's own evaluator at once (one job per point and condition, each a self-contained
/// case of that condition, so they run on different workers side by side and the store keys
/// each by its own content), and each point's runs are combined by combine_conditions().
/// The QFs are normalised by the initial curve's, evaluated once before the first batch.
/// A bound on an aggregated QF (docs/optimiser.md, "Bounded evaluations") goes to each
/// condition's jobs as the bound that condition's QF alone must pass for the aggregate to pass
/// it (condition_bound()), so a run that can no longer win stops in whichever condition shows
/// it first.
class ConditionsBatchEvaluator : public BatchEvaluator {
 public:
  /// One evaluator per condition, in `conditions`' order; they must outlive this object.
  /// `initial` is the optimiser's starting point (the initial curve).
  ConditionsBatchEvaluator(std::vector<ConditionWeight> conditions, AggregateRule aggregate,
                           std::vector<BatchEvaluator*> evaluators, std::vector<double> initial);

  std::vector<Evaluation> evaluate(const std::vector<std::vector<double>>& batch) override;
  std::vector<Evaluation> evaluate_bounded(const std::vector<std::vector<double>>& batch,
                                           const ValueBound& bound) override;
  std::int64_t start(const std::vector<std::vector<double>>& batch) override;
  std::vector<std::int64_t> start_many(
      const std::vector<std::vector<std::vector<double>>>& batches) override;
  /// One submission per condition for all the batches, each condition's jobs bounded by
  /// condition_bound() of their batch's bound.
  std::vector<std::int64_t> start_many_bounded(
      const std::vector<std::vector<std::vector<double>>>& batches,
      const std::vector<std::optional<ValueBound>>& bounds) override;
  std::vector<Evaluation> finish(std::int64_t ticket) override;
  bool ready(std::int64_t ticket) override;
  /// The first condition's evaluator's (they share the service).
  int parallelism() override;

  /// Every condition's values for the initial curve, evaluating it on first use. Throws
  /// std::runtime_error naming the condition when the initial curve's run there is not ok
  /// (there is nothing to normalise by).
  const std::vector<std::map<std::string, double>>& references();

  /// The bound condition `c`'s run of a candidate gets for the aggregate bound `bound`: its
  /// QF above `above` puts the aggregate above bound.above whatever the other conditions
  /// give, since every QF is non-negative (the integral of a non-negative integrand) and so
  /// is each normalised q: above = bound.above * condition_bound_scale() * reference_c.
  /// nullopt when the reference is not finite and positive (the aggregate is then not formed),
  /// when the condition alone cannot pass the aggregate's bound (a quantile's), or when the
  /// result is not finite. Evaluates the references on first use.
  std::optional<ValueBound> condition_bound(const ValueBound& bound, std::size_t c);

 private:
  std::vector<ConditionWeight> conditions_;
  AggregateRule aggregate_;
  std::vector<BatchEvaluator*> evaluators_;
  std::vector<double> initial_;
  std::vector<std::map<std::string, double>> references_;
  bool have_references_ = false;
  /// Per ticket, the inner tickets (one per condition) and the batch's size.
  struct Started {
    std::vector<std::int64_t> tickets;
    std::size_t size = 0;
  };
  std::map<std::int64_t, Started> started_;
  std::int64_t next_ticket_ = 1;
};

}  // namespace tcopt::coordinator
