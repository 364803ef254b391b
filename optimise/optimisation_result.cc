#include "optimise/optimisation_result.h"

#include <algorithm>
#include <stdexcept>

namespace tcopt::coordinator {

std::string_view to_string(Termination termination) {
  switch (termination) {
    case Termination::kConverged:
      return "converged";
    case Termination::kEvaluationLimit:
      return "evaluation_limit";
    case Termination::kGenerationLimit:
      return "generation_limit";
    case Termination::kPenaltyLimit:
      return "penalty_limit";
    case Termination::kFailure:
      return "failure";
    case Termination::kRestartLimit:
      return "restart_limit";
  }
  return "unknown";
}

const LogEntry& select_best(const std::vector<LogEntry>& entries, double feasibility_tolerance) {
  if (entries.empty()) throw std::invalid_argument("select_best: no entries");
  const LogEntry* best = nullptr;
  auto rank = [&](const LogEntry& e) {
    // 0: feasible and usable, 1: usable, 2: failed.
    return e.failed ? 2 : (e.max_violation <= feasibility_tolerance ? 0 : 1);
  };
  for (const LogEntry& e : entries) {
    if (!best) {
      best = &e;
      continue;
    }
    const int r = rank(e), rb = rank(*best);
    if (r != rb) {
      if (r < rb) best = &e;
      continue;
    }
    const bool better = r == 0   ? e.objectives.front() < best->objectives.front()
                        : r == 1 ? e.max_violation < best->max_violation
                                 : false;
    if (better) best = &e;
  }
  return *best;
}

std::vector<ParetoPoint> pareto_front(const std::vector<LogEntry>& entries,
                                      double feasibility_tolerance) {
  std::vector<const LogEntry*> usable;
  for (const LogEntry& e : entries) {
    if (!e.failed && e.max_violation <= feasibility_tolerance && e.objectives.size() == 2) {
      usable.push_back(&e);
    }
  }
  std::vector<ParetoPoint> front;
  for (const LogEntry* a : usable) {
    bool dominated = false;
    for (const LogEntry* b : usable) {
      const bool no_worse =
          b->objectives[0] <= a->objectives[0] && b->objectives[1] <= a->objectives[1];
      const bool better =
          b->objectives[0] < a->objectives[0] || b->objectives[1] < a->objectives[1];
      if (no_worse && better) {
        dominated = true;
        break;
      }
    }
    if (!dominated) front.push_back({a->coefficients, a->objectives, a->evaluation});
  }
  std::stable_sort(front.begin(), front.end(), [](const ParetoPoint& x, const ParetoPoint& y) {
    return x.objectives[0] < y.objectives[0];
  });
  return front;
}

}  // namespace tcopt::coordinator
