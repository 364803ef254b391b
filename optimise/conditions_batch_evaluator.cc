#include "optimise/conditions_batch_evaluator.h"

#include <cmath>
#include <stdexcept>

#include "optimise/aggregate_bound.h"

namespace tcopt::coordinator {

ConditionsBatchEvaluator::ConditionsBatchEvaluator(std::vector<ConditionWeight> conditions,
                                                   AggregateRule aggregate,
                                                   std::vector<BatchEvaluator*> evaluators,
                                                   std::vector<double> initial)
    : conditions_(std::move(conditions)),
      aggregate_(aggregate),
      evaluators_(std::move(evaluators)),
      initial_(std::move(initial)) {
  if (conditions_.empty() || evaluators_.size() != conditions_.size()) {
    throw std::invalid_argument("ConditionsBatchEvaluator: " + std::to_string(evaluators_.size()) +
                                " evaluators for " + std::to_string(conditions_.size()) +
                                " conditions");
  }
  for (BatchEvaluator* e : evaluators_) {
    if (e == nullptr) throw std::invalid_argument("ConditionsBatchEvaluator: null evaluator");
  }
}

const std::vector<std::map<std::string, double>>& ConditionsBatchEvaluator::references() {
  if (have_references_) return references_;
  // Every condition's run of the initial curve at once, as any batch.
  std::vector<std::int64_t> tickets;
  for (BatchEvaluator* e : evaluators_) tickets.push_back(e->start({initial_}));
  std::vector<std::map<std::string, double>> references;
  for (std::size_t c = 0; c < evaluators_.size(); ++c) {
    const std::vector<Evaluation> runs = evaluators_[c]->finish(tickets[c]);
    if (runs.size() != 1) {
      throw std::runtime_error("condition " + conditions_[c].name + ": " +
                               std::to_string(runs.size()) + " results for the initial curve");
    }
    if (runs.front().status != sim::RunStatus::kOk) {
      throw std::runtime_error(
          "condition " + conditions_[c].name + ": the initial curve's run is " +
          std::string(sim::to_string(runs.front().status)) +
          (runs.front().message.empty() ? "" : " (" + runs.front().message + ")") +
          "; its QFs are what the condition's QFs are normalised by, so the initial curve "
          "must run in every condition");
    }
    references.push_back(runs.front().values);
  }
  references_ = std::move(references);
  have_references_ = true;
  return references_;
}

std::optional<ValueBound> ConditionsBatchEvaluator::condition_bound(const ValueBound& bound,
                                                                    std::size_t c) {
  const std::map<std::string, double>& reference = references().at(c);
  const auto it = reference.find(bound.value);
  if (it == reference.end() || !std::isfinite(it->second) || !(it->second > 0.0))
    return std::nullopt;
  const std::optional<double> scale = condition_bound_scale(conditions_, aggregate_, c);
  if (!scale) return std::nullopt;
  const double above = bound.above * it->second * *scale;
  if (!std::isfinite(above)) return std::nullopt;
  return ValueBound{bound.value, above};
}

std::vector<Evaluation> ConditionsBatchEvaluator::evaluate(
    const std::vector<std::vector<double>>& batch) {
  return finish(start(batch));
}

std::vector<Evaluation> ConditionsBatchEvaluator::evaluate_bounded(
    const std::vector<std::vector<double>>& batch, const ValueBound& bound) {
  return finish(start_many_bounded({batch}, {bound}).front());
}

std::int64_t ConditionsBatchEvaluator::start(const std::vector<std::vector<double>>& batch) {
  return start_many({batch}).front();
}

std::vector<std::int64_t> ConditionsBatchEvaluator::start_many(
    const std::vector<std::vector<std::vector<double>>>& batches) {
  return start_many_bounded(batches, std::vector<std::optional<ValueBound>>(batches.size()));
}

std::vector<std::int64_t> ConditionsBatchEvaluator::start_many_bounded(
    const std::vector<std::vector<std::vector<double>>>& batches,
    const std::vector<std::optional<ValueBound>>& bounds) {
  if (bounds.size() != batches.size()) {
    throw std::invalid_argument("ConditionsBatchEvaluator: " + std::to_string(bounds.size()) +
                                " bounds for " + std::to_string(batches.size()) + " batches");
  }
  references();
  // The non-empty batches go out, each condition's in one submission.
  std::vector<std::vector<std::vector<double>>> sent;
  for (const auto& batch : batches) {
    if (!batch.empty()) sent.push_back(batch);
  }
  std::vector<std::vector<std::int64_t>> per_condition;  // [condition][sent batch]
  if (!sent.empty()) {
    for (std::size_t c = 0; c < evaluators_.size(); ++c) {
      std::vector<std::optional<ValueBound>> condition_bounds;
      for (std::size_t i = 0; i < batches.size(); ++i) {
        if (batches[i].empty()) continue;
        condition_bounds.push_back(bounds[i] ? condition_bound(*bounds[i], c) : std::nullopt);
      }
      per_condition.push_back(evaluators_[c]->start_many_bounded(sent, condition_bounds));
    }
  }
  std::vector<std::int64_t> tickets;
  std::size_t k = 0;
  for (const auto& batch : batches) {
    Started s;
    s.size = batch.size();
    if (!batch.empty()) {
      for (const auto& condition_tickets : per_condition) s.tickets.push_back(condition_tickets[k]);
      ++k;
    }
    tickets.push_back(next_ticket_);
    started_.emplace(next_ticket_++, std::move(s));
  }
  return tickets;
}

bool ConditionsBatchEvaluator::ready(std::int64_t ticket) {
  const auto it = started_.find(ticket);
  if (it == started_.end()) return false;
  for (std::size_t c = 0; c < it->second.tickets.size(); ++c) {
    if (!evaluators_[c]->ready(it->second.tickets[c])) return false;
  }
  return true;
}

std::vector<Evaluation> ConditionsBatchEvaluator::finish(std::int64_t ticket) {
  const auto it = started_.find(ticket);
  if (it == started_.end()) throw std::invalid_argument("ConditionsBatchEvaluator: unknown ticket");
  const Started s = std::move(it->second);
  started_.erase(it);
  if (s.size == 0) return {};
  std::vector<std::vector<Evaluation>> per_condition;
  for (std::size_t c = 0; c < evaluators_.size(); ++c) {
    per_condition.push_back(evaluators_[c]->finish(s.tickets[c]));
    if (per_condition.back().size() != s.size) {
      throw std::runtime_error("condition " + conditions_[c].name + ": " +
                               std::to_string(per_condition.back().size()) + " results for " +
                               std::to_string(s.size) + " points");
    }
  }
  std::vector<Evaluation> out;
  out.reserve(s.size);
  for (std::size_t i = 0; i < s.size; ++i) {
    std::vector<Evaluation> runs;
    for (const auto& results : per_condition) runs.push_back(results[i]);
    out.push_back(combine_conditions(conditions_, aggregate_, references_, runs));
  }
  return out;
}

int ConditionsBatchEvaluator::parallelism() { return evaluators_.front()->parallelism(); }

}  // namespace tcopt::coordinator
