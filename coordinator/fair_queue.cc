#include "coordinator/fair_queue.h"

#include <algorithm>

namespace tcopt::coordinator {

void FairQueue::push_back(const std::string& submitter, QueuedJob job) {
  auto& lane = lanes_[{job.priority, submitter}];
  if (lane.empty()) turns_[job.priority].push_back(submitter);
  lane.push_back(std::move(job));
}

void FairQueue::push_front(const std::string& submitter, QueuedJob job) {
  auto& lane = lanes_[{job.priority, submitter}];
  if (lane.empty()) turns_[job.priority].push_front(submitter);
  lane.push_front(std::move(job));
}

std::optional<QueuedJob> FairQueue::pop(const std::function<bool(std::int64_t)>& live) {
  while (!turns_.empty()) {
    const auto level = turns_.begin();
    const int priority = level->first;
    std::deque<std::string>& turns = level->second;
    const std::string submitter = std::move(turns.front());
    turns.pop_front();
    auto lane = lanes_.find({priority, submitter});
    std::optional<QueuedJob> job;
    while (!lane->second.empty() && !job) {
      if (live(lane->second.front().id)) job = std::move(lane->second.front());
      lane->second.pop_front();
    }
    if (lane->second.empty()) {
      lanes_.erase(lane);
    } else {
      turns.push_back(submitter);
    }
    if (turns.empty()) turns_.erase(level);
    if (job) return job;
  }
  return std::nullopt;
}

std::optional<QueuedJob> FairQueue::take(std::int64_t id) {
  for (auto lane = lanes_.begin(); lane != lanes_.end(); ++lane) {
    auto& jobs = lane->second;
    auto it =
        std::find_if(jobs.begin(), jobs.end(), [&](const QueuedJob& j) { return j.id == id; });
    if (it == jobs.end()) continue;
    QueuedJob job = std::move(*it);
    jobs.erase(it);
    if (jobs.empty()) {
      const auto level = turns_.find(lane->first.first);
      level->second.erase(
          std::find(level->second.begin(), level->second.end(), lane->first.second));
      if (level->second.empty()) turns_.erase(level);
      lanes_.erase(lane);
    }
    return job;
  }
  return std::nullopt;
}

}  // namespace tcopt::coordinator
