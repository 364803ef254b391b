#include "coordinator/result_waiters.h"

namespace tcopt::coordinator {

bool ResultWaiters::park(Waiter w) {
  if (held_.size() >= capacity_) return false;
  const std::uint64_t id = next_id_++;
  const auto campaign_entry = by_campaign_.emplace(w.campaign, id);
  const auto deadline_entry = by_deadline_.emplace(w.until, id);
  held_.emplace(id, Held{std::move(w), campaign_entry, deadline_entry});
  return true;
}

std::vector<ResultWaiters::Waiter> ResultWaiters::take_due(const std::set<std::int64_t>& changed,
                                                           Clock::time_point now) {
  std::set<std::uint64_t> ids;
  for (const std::int64_t campaign : changed) {
    const auto [first, last] = by_campaign_.equal_range(campaign);
    for (auto it = first; it != last; ++it) ids.insert(it->second);
  }
  for (auto it = by_deadline_.begin(); it != by_deadline_.end() && it->first <= now; ++it) {
    ids.insert(it->second);
  }
  std::vector<Waiter> due;
  due.reserve(ids.size());
  for (const std::uint64_t id : ids) {
    auto node = held_.extract(id);
    by_campaign_.erase(node.mapped().campaign_entry);
    by_deadline_.erase(node.mapped().deadline_entry);
    due.push_back(std::move(node.mapped().waiter));
  }
  return due;
}

std::optional<ResultWaiters::Clock::time_point> ResultWaiters::next_deadline() const {
  if (by_deadline_.empty()) return std::nullopt;
  return by_deadline_.begin()->first;
}

}  // namespace tcopt::coordinator
