#include "optimise/scored_evaluator.h"

#include <cmath>
#include <string>

namespace tcopt::coordinator {

ScoredEvaluator::ScoredEvaluator(const OptimisationProblem& problem, BatchEvaluator& evaluator,
                                 EvaluationLog& log, int limit)
    : problem_(problem), evaluator_(evaluator), log_(log), limit_(limit) {
  if (limit < 0) throw std::invalid_argument("ScoredEvaluator: negative evaluation limit");
}

LogEntry ScoredEvaluator::score(const Evaluation& evaluation, const PointTag& tag) const {
  LogEntry entry;
  entry.tag = tag;
  entry.coefficients = evaluation.coefficients;
  entry.status = evaluation.status;
  entry.message = evaluation.message;
  entry.from_store = evaluation.from_store;
  entry.values = evaluation.values;
  for (const CoefficientValue& v : problem_.coefficient_values) {
    entry.values[v.name] = v.function(evaluation.coefficients);
  }
  // A bounded run's values are lower bounds: its objectives are their weighted sums (lower
  // bounds too, for positive weights), and the entry counts as failed (not a result).
  entry.bounded = evaluation.status == sim::RunStatus::kBounded;
  Evaluation as_finished = evaluation;
  if (entry.bounded) {
    entry.failed = true;
    as_finished.status = sim::RunStatus::kOk;
  }
  for (const Objective& objective : problem_.objectives) {
    const ObjectiveValue value = objective.evaluate(as_finished);
    entry.objectives.push_back(value.value);
    if (value.failed && !entry.failed) {
      entry.failed = true;
      if (evaluation.status == sim::RunStatus::kOk) entry.message = value.reason;
    }
  }
  // A constrained value missing from a finished run makes the run unusable, as a missing
  // objective value does: the constraint could not be checked.
  if (!entry.failed && evaluation.status == sim::RunStatus::kOk) {
    for (const ValueLimit& limit : problem_.value_limits) {
      const auto it = evaluation.values.find(limit.value_name);
      if (it != evaluation.values.end() && std::isfinite(it->second)) continue;
      entry.failed = true;
      entry.message = "no finite value " + limit.value_name + " for its limit";
      for (std::size_t k = 0; k < problem_.objectives.size(); ++k) {
        entry.objectives[k] = problem_.objectives[k].failure_value;
      }
      break;
    }
  }
  const Violation violation = measure_violation(problem_, evaluation.coefficients, evaluation);
  entry.max_violation = violation.largest;
  entry.violation_sum_of_squares = violation.sum_of_squares;
  entry.penalised = entry.objectives.front() + tag.penalty_weight * violation.sum_of_squares;
  return entry;
}

std::vector<std::size_t> ScoredEvaluator::new_points(const std::vector<std::vector<double>>& batch,
                                                     const std::vector<PointTag>& tags) const {
  if (tags.size() != batch.size()) {
    throw std::invalid_argument("ScoredEvaluator: " + std::to_string(tags.size()) + " tags for " +
                                std::to_string(batch.size()) + " points");
  }
  // New points, each once, in the order first asked for.
  std::vector<std::size_t> fresh;
  std::map<std::vector<double>, std::size_t> fresh_index;
  for (std::size_t i = 0; i < batch.size(); ++i) {
    if (batch[i].size() != problem_.dimension()) {
      throw std::invalid_argument("ScoredEvaluator: point of dimension " +
                                  std::to_string(batch[i].size()) + ", problem " +
                                  std::to_string(problem_.dimension()));
    }
    for (double a : batch[i]) {
      if (!std::isfinite(a)) throw std::invalid_argument("ScoredEvaluator: non-finite coefficient");
    }
    if (seen_.count(batch[i]) || fresh_index.count(batch[i]) || in_evaluation_.count(batch[i]))
      continue;
    fresh_index.emplace(batch[i], fresh.size());
    fresh.push_back(i);
  }
  if (static_cast<int>(fresh.size()) > remaining()) throw EvaluationLimitReached();
  return fresh;
}

void ScoredEvaluator::log_results(const std::vector<std::vector<double>>& request,
                                  const std::vector<Evaluation>& results,
                                  const std::vector<PointTag>& tags) {
  // The seam's contract, checked as results come in (pagmo's bfe checks its output too).
  if (results.size() != request.size()) {
    throw std::runtime_error("BatchEvaluator returned " + std::to_string(results.size()) +
                             " results for " + std::to_string(request.size()) + " points");
  }
  for (std::size_t k = 0; k < request.size(); ++k) {
    if (results[k].coefficients != request[k]) {
      throw std::runtime_error("BatchEvaluator result " + std::to_string(k) +
                               " is for other coefficients than were submitted");
    }
    const LogEntry& logged = log_.append(score(results[k], tags[k]));
    seen_.emplace(request[k], logged.evaluation - 1);
  }
}

std::vector<LogEntry> ScoredEvaluator::entries_of(const std::vector<std::vector<double>>& batch,
                                                  const std::vector<PointTag>& tags) const {
  std::vector<LogEntry> out;
  out.reserve(batch.size());
  for (std::size_t i = 0; i < batch.size(); ++i) {
    LogEntry entry = log_.entries()[seen_.at(batch[i])];
    // A repeat asked for under another penalty weight is re-scored with that weight.
    entry.penalised =
        entry.objectives.front() + tags[i].penalty_weight * entry.violation_sum_of_squares;
    out.push_back(std::move(entry));
  }
  return out;
}

std::vector<LogEntry> ScoredEvaluator::evaluate(const std::vector<std::vector<double>>& batch,
                                                const std::vector<PointTag>& tags,
                                                std::vector<bool>* fresh_out,
                                                const ValueBound* bound) {
  const std::vector<std::size_t> fresh = new_points(batch, tags);
  if (!fresh.empty()) {
    std::vector<std::vector<double>> request;
    std::vector<PointTag> request_tags;
    request.reserve(fresh.size());
    for (std::size_t i : fresh) {
      request.push_back(batch[i]);
      request_tags.push_back(tags[i]);
    }
    std::vector<Evaluation> results =
        bound ? evaluator_.evaluate_bounded(request, *bound) : evaluator_.evaluate(request);
    used_ += static_cast<int>(request.size());
    log_results(request, results, request_tags);
  }
  if (fresh_out) {
    fresh_out->assign(batch.size(), false);
    for (std::size_t i : fresh) (*fresh_out)[i] = true;
  }
  return entries_of(batch, tags);
}

std::int64_t ScoredEvaluator::start(const std::vector<std::vector<double>>& batch,
                                    const std::vector<PointTag>& tags, const ValueBound* bound) {
  Started s{batch, tags,  new_points(batch, tags),
            0,     false, bound ? std::optional<ValueBound>(*bound) : std::nullopt};
  std::vector<std::vector<double>> request;
  for (std::size_t i : s.fresh) request.push_back(batch[i]);
  if (!request.empty()) {
    if (holding_) {
      s.held = true;
      any_held_ = true;
    } else if (bound) {
      s.evaluator_ticket = evaluator_.start_many_bounded({request}, {s.bound}).front();
    } else {
      s.evaluator_ticket = evaluator_.start(request);
    }
  }
  used_ += static_cast<int>(request.size());
  for (const auto& x : request) ++in_evaluation_[x];
  const std::int64_t ticket = next_ticket_++;
  started_.emplace(ticket, std::move(s));
  return ticket;
}

std::vector<LogEntry> ScoredEvaluator::finish(std::int64_t ticket, std::vector<bool>* fresh_out) {
  if (started_.empty() || started_.begin()->first != ticket) {
    throw std::invalid_argument("ScoredEvaluator: tickets must be finished in the order started");
  }
  if (started_.begin()->second.held) flush();
  Started s = std::move(started_.begin()->second);
  started_.erase(started_.begin());
  std::vector<std::vector<double>> request;
  std::vector<PointTag> request_tags;
  for (std::size_t i : s.fresh) {
    request.push_back(s.batch[i]);
    request_tags.push_back(s.tags[i]);
  }
  for (const auto& x : request) {
    if (--in_evaluation_[x] == 0) in_evaluation_.erase(x);
  }
  if (!request.empty()) log_results(request, evaluator_.finish(s.evaluator_ticket), request_tags);
  if (fresh_out) {
    fresh_out->assign(s.batch.size(), false);
    for (std::size_t i : s.fresh) (*fresh_out)[i] = true;
  }
  return entries_of(s.batch, s.tags);
}

void ScoredEvaluator::hold_submissions(bool on) {
  holding_ = on;
  if (!on) flush();
}

void ScoredEvaluator::flush() {
  if (!any_held_) return;
  std::vector<Started*> held;
  std::vector<std::vector<std::vector<double>>> batches;
  std::vector<std::optional<ValueBound>> bounds;
  bool any_bound = false;
  for (auto& [ticket, s] : started_) {
    if (!s.held) continue;
    std::vector<std::vector<double>> request;
    for (std::size_t i : s.fresh) request.push_back(s.batch[i]);
    held.push_back(&s);
    batches.push_back(std::move(request));
    bounds.push_back(s.bound);
    any_bound = any_bound || s.bound.has_value();
  }
  const std::vector<std::int64_t> tickets =
      any_bound ? evaluator_.start_many_bounded(batches, bounds) : evaluator_.start_many(batches);
  if (tickets.size() != held.size()) {
    throw std::runtime_error("BatchEvaluator returned " + std::to_string(tickets.size()) +
                             " tickets for " + std::to_string(held.size()) + " batches");
  }
  for (std::size_t k = 0; k < held.size(); ++k) {
    held[k]->evaluator_ticket = tickets[k];
    held[k]->held = false;
  }
  any_held_ = false;
}

bool ScoredEvaluator::ready(std::int64_t ticket) {
  const auto it = started_.find(ticket);
  if (it == started_.end()) throw std::invalid_argument("ScoredEvaluator: unknown ticket");
  if (it->second.held) return false;
  if (it->second.fresh.empty()) return true;  // answered from memory
  return evaluator_.ready(it->second.evaluator_ticket);
}

}  // namespace tcopt::coordinator
