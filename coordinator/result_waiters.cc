#include "coordinator/result_waiters.h"

#include <algorithm>

namespace tcopt::coordinator {

bool ResultWaiters::park(Waiter w) {
  if (by_campaign_.size() >= capacity_) return false;
  const std::int64_t campaign = w.campaign;
  by_campaign_.emplace(campaign, std::move(w));
  return true;
}

std::vector<ResultWaiters::Waiter> ResultWaiters::take_due(const std::set<std::int64_t>& changed,
                                                           Clock::time_point now) {
  std::vector<Waiter> due;
  if (by_campaign_.empty()) return due;
  for (auto it = by_campaign_.begin(); it != by_campaign_.end();) {
    if (changed.contains(it->first) || it->second.until <= now) {
      due.push_back(std::move(it->second));
      it = by_campaign_.erase(it);
    } else {
      ++it;
    }
  }
  return due;
}

std::optional<ResultWaiters::Clock::time_point> ResultWaiters::next_deadline() const {
  std::optional<Clock::time_point> earliest;
  for (const auto& [campaign, w] : by_campaign_) {
    if (!earliest || w.until < *earliest) earliest = w.until;
  }
  return earliest;
}

}  // namespace tcopt::coordinator
