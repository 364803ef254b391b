#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace tcopt::coordinator {

/// Results requests the coordinator holds open (long poll, proto::ResultsRequest::wait_s):
/// each waits until its campaign has a result newer than the one it asked after, or until
/// its time is up. Without them a client would ask every few milliseconds: each empty
/// answer costs the coordinator's one thread a request, and a result waits for the next ask.
class ResultWaiters {
 public:
  using Clock = std::chrono::steady_clock;

  struct Waiter {
    std::vector<std::string> envelope;  ///< the request's routing frames, for the reply
    std::int64_t campaign = 0;
    std::int64_t after_seq = 0;
    Clock::time_point until;
  };

  /// At most `capacity` requests are held at once.
  explicit ResultWaiters(std::size_t capacity) : capacity_(capacity) {}

  /// Holds `w`; false (and `w` not held) when `capacity` requests are held already: answer
  /// it at once.
  bool park(Waiter w);

  /// Takes out the requests of the `changed` campaigns and those whose time is up at `now`,
  /// in the order they were parked. Costs O((taken + changed) log held): the coordinator asks
  /// every loop turn, with up to `capacity` requests held.
  std::vector<Waiter> take_due(const std::set<std::int64_t>& changed, Clock::time_point now);

  /// The earliest time a held request is up; nullopt when none is held.
  std::optional<Clock::time_point> next_deadline() const;

  std::size_t size() const { return held_.size(); }

 private:
  struct Held {
    Waiter waiter;
    std::multimap<std::int64_t, std::uint64_t>::iterator campaign_entry;
    std::multimap<Clock::time_point, std::uint64_t>::iterator deadline_entry;
  };

  std::size_t capacity_;
  std::uint64_t next_id_ = 0;
  std::map<std::uint64_t, Held> held_;  ///< by parking order
  std::multimap<std::int64_t, std::uint64_t> by_campaign_;
  std::multimap<Clock::time_point, std::uint64_t> by_deadline_;
};

}  // namespace tcopt::coordinator
