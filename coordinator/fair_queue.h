#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "coordinator/campaign_store.h"

namespace tcopt::coordinator {

/// The scheduler's queue of jobs waiting for a worker. Jobs of a higher priority
/// (QueuedJob::priority) go before any of a lower one; jobs of equal priority are shared
/// fairly between submitters: each submitter (a client connection, or the campaign of a job
/// restored from the store) has its own first-in first-out lane per priority, and the lanes of
/// the highest priority that holds jobs are served in turn, one job each. A sweep submitted
/// while another client's long campaign of the same priority is queued starts at the next
/// free slot, not after that campaign.
class FairQueue {
 public:
  /// Queues `job` at the end of `submitter`'s lane of its priority.
  void push_back(const std::string& submitter, QueuedJob job);
  /// Queues `job` (one taken back from a worker) first in `submitter`'s lane of its priority;
  /// a lane that was empty is served next among the lanes of that priority.
  void push_front(const std::string& submitter, QueuedJob job);

  /// The next job in turn for which `live(id)` holds; jobs that fail it (completed or
  /// cancelled meanwhile) are dropped on the way. nullopt when none is left.
  std::optional<QueuedJob> pop(const std::function<bool(std::int64_t)>& live);

  /// The job with `id`, taken out of its lane; nullopt when it is not queued here.
  std::optional<QueuedJob> take(std::int64_t id);

  bool empty() const { return turns_.empty(); }

 private:
  using LaneKey = std::pair<int, std::string>;  // priority, submitter
  std::map<LaneKey, std::deque<QueuedJob>> lanes_;
  /// Per priority, highest first: the submitters with a non-empty lane, next to serve first.
  std::map<int, std::deque<std::string>, std::greater<>> turns_;
};

}  // namespace tcopt::coordinator
