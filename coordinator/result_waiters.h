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

  /// Takes out the requests of the `changed` campaigns and those whose time is up at `now`.
  std::vector<Waiter> take_due(const std::set<std::int64_t>& changed, Clock::time_point now);

  /// The earliest time a held request is up; nullopt when none is held.
  std::optional<Clock::time_point> next_deadline() const;

  std::size_t size() const { return by_campaign_.size(); }

 private:
  std::size_t capacity_;
  std::multimap<std::int64_t, Waiter> by_campaign_;
};

}  // namespace tcopt::coordinator
