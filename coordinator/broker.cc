#include "coordinator/broker.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <deque>
#include <functional>
#include <map>
#include <set>

#include "common/util/input_error.h"
#include "coordinator/admission.h"
#include "coordinator/campaign_store.h"
#include "coordinator/dashboard/service_snapshot.h"
#include "coordinator/dispatch_tokens.h"
#include "coordinator/fair_queue.h"
#include "coordinator/handshake_monitor.h"
#include "coordinator/job_deadline.h"
#include "coordinator/latency_record.h"
#include "coordinator/refusal_log.h"
#include "coordinator/result_waiters.h"
#include "coordinator/zap_handler.h"
#include "proto/codec.h"
#include "proto/printable.h"
#include "proto/protocol.h"
#include "transport/zmq_setup.h"

namespace tcopt::coordinator {
namespace {

using Clock = std::chrono::steady_clock;

/// Messages read from one socket before the loop turns to the others.
constexpr int kMessagesPerTurn = 256;
/// Replies queued for one client before further ones are dropped (ZMQ_SNDHWM of the API).
constexpr int kClientQueue = 1000;
/// Workers served at once; more are refused (docs/protocol.md, limits).
constexpr std::size_t kMaxWorkers = 10000;
/// Revoked dispatch tokens remembered.
constexpr std::size_t kMaxRevoked = 100000;
/// Group commits start at most this often while results stream in: a result after a quiet
/// spell is committed in the turn it arrives, but under a stream the results of several
/// turns share one commit (one WAL write and one fsync) instead of a commit per turn.
constexpr auto kCommitSpacing = std::chrono::milliseconds(5);
/// ... unless this many are waiting.
constexpr std::size_t kMaxCommitGroup = 2000;
/// Results requests held open at most (long poll); beyond, a request is answered at once.
constexpr std::size_t kMaxWaitingRequests = 4096;

std::string job_wire_id(std::int64_t id) { return "j" + std::to_string(id); }

/// The store id of a wire job id "j<digits>"; 0 when it has another form.
std::int64_t job_store_id(const std::string& wire) {
  if (wire.size() < 2 || wire.size() > 19 || wire[0] != 'j') return 0;
  std::int64_t id = 0;
  for (std::size_t i = 1; i < wire.size(); ++i) {
    if (wire[i] < '0' || wire[i] > '9') return 0;
    id = 10 * id + (wire[i] - '0');
  }
  return id;
}

void check_endpoint(const std::string& field, const std::string& endpoint, const BrokerOptions& o) {
  if (endpoint.empty())
    throw InputError(field, "must name an endpoint (tcp://HOST:PORT, ipc://PATH)");
  if (transport::is_local_endpoint(endpoint) || o.keys.enabled) return;
  if (!o.insecure) {
    throw InputError(field, "'" + endpoint +
                                "' is reachable from other machines: give CURVE keys (tcopt keys) "
                                "or --insecure");
  }
  spdlog::warn(
      "coordinator: {} is bound without CURVE keys (--insecure): anyone who can reach "
      "it can submit work and read results",
      endpoint);
}

/// The reply to a request naming a campaign the store does not hold.
proto::Error campaign_not_found(std::int64_t campaign) {
  return proto::Error{std::string(proto::error_code::kNotFound),
                      "campaign: " + std::to_string(campaign) + " does not exist"};
}

}  // namespace

void BrokerOptions::validate() const {
  check_endpoint("bind", worker_endpoint, *this);
  check_endpoint("api", api_endpoint, *this);
  if (store_directory.empty()) throw InputError("store", "must name the campaign store directory");
  require_in_range("heartbeat_interval_s", heartbeat_interval_s, 0.01, 60.0);
  if (liveness < 2 || liveness > 100) {
    throw InputError("liveness", std::to_string(liveness) + " is outside [2, 100]");
  }
  if (prefetch < 0 || prefetch > 64) {
    throw InputError("prefetch", std::to_string(prefetch) + " is outside [0, 64]");
  }
  if (max_losses < 1 || max_losses > 100) {
    throw InputError("max_losses", std::to_string(max_losses) + " is outside [1, 100]");
  }
  if (fault_kill_before_commit < 0) {
    throw InputError("fault_kill_before_commit",
                     std::to_string(fault_kill_before_commit) + " is negative (0: off)");
  }
  if (fault_kill_in_submission < 0) {
    throw InputError("fault_kill_in_submission",
                     std::to_string(fault_kill_in_submission) + " is negative (0: off)");
  }
}

struct Broker::Impl {
  struct WorkerState {
    std::string label;  ///< the worker_id it announced (validated text)
    int slots = 1;
    std::string host;
    Clock::time_point last_seen;
    std::set<std::int64_t> in_flight;
    std::set<std::string> known_cases;
    /// Send number of every job in flight or not yet known received (job id -> number; 0:
    /// adopted), to tell from a heartbeat's last_job which jobs the worker has received.
    std::map<std::int64_t, std::int64_t> sent_order;
    std::int64_t sent = 0;       ///< jobs sent to this worker
    std::int64_t confirmed = 0;  ///< every job up to this send number has reached the worker
    /// A job of its ran past its deadline: no new jobs until it answers one.
    bool stalled = false;
    /// Since when it has had a free slot (for the dispatch latency).
    Clock::time_point free_since{};
    std::int64_t jobs_done = 0;  ///< results accepted from it (for the dashboard)
  };

  /// A dispatched job: where it went, with which token, and until when it may take.
  struct Running {
    QueuedJob job;
    std::string routing;
    std::string token;
    Clock::time_point deadline;
  };

  BrokerOptions options;
  std::unique_ptr<evaluation::JobEvaluator> evaluator;
  CampaignStore store;
  DispatchTokens tokens;
  zmq::context_t context{1};
  zmq::socket_t workers_socket{context, zmq::socket_type::router};
  zmq::socket_t api_socket{context, zmq::socket_type::router};
  RefusalLog refusals;
  proto::StatusReply counters;    ///< the service-wide counters only
  std::optional<ZapHandler> zap;  ///< with CURVE keys only
  std::optional<HandshakeMonitor> worker_monitor;
  std::optional<HandshakeMonitor> api_monitor;

  // Workers by routing id: ZeroMQ's bytes for the connection, never printed or stored raw.
  std::map<std::string, WorkerState> workers;
  FairQueue queue;                    // may hold ids no longer queued: see queued_ids
  std::set<std::int64_t> queued_ids;  // jobs waiting for a worker
  std::map<std::int64_t, Running> running;
  std::map<std::string, nlohmann::json> cases;
  std::map<std::string, double> case_limits_s;  // evaluation_limit_s by case hash
  /// Tokens of dispatches taken back at their deadline: a claim with one is not adopted.
  std::set<std::string> revoked;
  /// Dashboard snapshots (with options.snapshots only) and what they count.
  std::optional<dashboard::SnapshotPublisher> publisher;
  std::int64_t results_done = 0;

  /// A result accepted and not yet committed (group commit). Its job is out of `running`,
  /// `queued_ids` and its worker's in_flight, so until commit_results() has made it durable
  /// nothing serves it, counts it done, dispatches it again or adopts it.
  struct Accepted {
    QueuedJob job;
    CampaignStore::Completion completion;
  };
  std::vector<Accepted> accepted;
  ResultWaiters waiting_requests{kMaxWaitingRequests};
  LatencyRecord dispatch_latency;   ///< from sendable (queued, a slot free) to sent
  LatencyRecord queue_wait;         ///< from queued to sent
  int commit_groups = 0;            ///< groups committed (or about to be), for fault injection
  Clock::time_point last_commit{};  ///< when the last group commit started
  int submissions = 0;              ///< submissions written (or about to be), for fault injection

  Impl(BrokerOptions o, std::unique_ptr<evaluation::JobEvaluator> e)
      : options(std::move(o)),
        evaluator(std::move(e)),
        store(options.store_directory, evaluator->model_version()),
        tokens(store.dispatch_secret()) {
    if (options.snapshots) publisher.emplace(options.snapshots);
  }

  dashboard::WorkerView view_of(const WorkerState& w, Clock::time_point now) const {
    return {w.label,     w.host,
            w.slots,     static_cast<int>(w.in_flight.size()),
            w.jobs_done, std::chrono::duration<double>(now - w.last_seen).count(),
            w.stalled};
  }

  /// What the dashboard shows: a copy, so the HTTP threads never touch the loop's state.
  void publish_snapshot() {
    if (!publisher) return;
    const auto now = Clock::now();
    dashboard::ServiceState s;
    for (const auto& [routing, w] : workers) s.workers.push_back(view_of(w, now));
    s.queued = static_cast<std::int64_t>(queued_ids.size());
    s.running = static_cast<std::int64_t>(running.size());
    s.results = results_done;
    s.counters = counters;
    if (zap)
      s.counters.refused += zap->refused() + worker_monitor->refused() + api_monitor->refused();
    s.model_version = store.model_version();
    publisher->publish(std::move(s));
  }

  Clock::duration liveness_limit() const {
    return seconds(options.liveness * options.heartbeat_interval_s);
  }

  static Clock::duration seconds(double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  }

  /// How a connection is named in logs: its announced id, or its routing id in hex.
  std::string name_of(const std::string& routing) const {
    if (auto it = workers.find(routing); it != workers.end()) return it->second.label;
    return "unannounced peer " + proto::hex(routing);
  }

  // ---- sending: never blocks the loop -------------------------------------------------

  /// Sends to a worker. False when it is unreachable (gone) or its queue is full.
  bool send_to_worker(const std::string& routing, const proto::Message& m) {
    const std::string text = proto::encode(m);
    try {
      if (!workers_socket.send(zmq::buffer(routing),
                               zmq::send_flags::sndmore | zmq::send_flags::dontwait)) {
        ++counters.dropped_sends;
        refusals.note("queue to " + name_of(routing) + " is full; " +
                      std::string(proto::type_name(m)) + " not sent");
        return false;
      }
      workers_socket.send(zmq::buffer(text), zmq::send_flags::dontwait);
      return true;
    } catch (const zmq::error_t& e) {
      if (e.num() != EHOSTUNREACH) throw;
      spdlog::debug("coordinator: {} is unreachable; {} not sent", name_of(routing),
                    proto::type_name(m));
      return false;
    }
  }

  /// Answers a client. A client that does not read its replies fills its queue (at most
  /// kClientQueue replies): the reply is dropped and counted, the loop goes on.
  void reply(const std::vector<zmq::message_t>& envelope, const proto::Message& m) {
    const std::string text = proto::encode(m);
    try {
      for (std::size_t i = 0; i < envelope.size(); ++i) {
        const auto sent = api_socket.send(zmq::buffer(envelope[i].data(), envelope[i].size()),
                                          zmq::send_flags::sndmore | zmq::send_flags::dontwait);
        if (!sent) {
          // Only the first frame can meet a full queue: a started message always completes.
          ++counters.dropped_sends;
          refusals.note("client " + proto::hex(envelope[0].to_string()) +
                        " does not read its replies (queue full); " +
                        std::string(proto::type_name(m)) + " dropped");
          return;
        }
      }
      api_socket.send(zmq::buffer(text), zmq::send_flags::dontwait);
    } catch (const zmq::error_t& e) {
      if (e.num() != EHOSTUNREACH) throw;
      spdlog::debug("coordinator: client left before its {} could be sent", proto::type_name(m));
    }
  }

  void refuse_from_worker(const std::string& routing, const std::string& code,
                          const std::string& why) {
    ++counters.refused;
    refusals.note("refused a message from " + name_of(routing) + ": " + code + ": " + why);
    send_to_worker(routing, proto::Error{code, why});
  }

  // ---- job bookkeeping --------------------------------------------------------------

  int capacity(const WorkerState& w) const { return w.slots + options.prefetch; }

  /// Takes job `id` off worker `w`, noting when it last went from full to having a slot.
  void release_slot(WorkerState& w, std::int64_t id) {
    const bool was_full = static_cast<int>(w.in_flight.size()) >= capacity(w);
    if (w.in_flight.erase(id) > 0 && was_full) w.free_since = Clock::now();
  }

  /// Forgets the jobs the store just completed, wherever they were.
  void forget(const std::vector<std::int64_t>& ids) {
    for (const auto id : ids) {
      queued_ids.erase(id);
      if (auto it = running.find(id); it != running.end()) {
        if (auto w = workers.find(it->second.routing); w != workers.end())
          release_slot(w->second, id);
        running.erase(it);
      }
    }
  }

  /// Takes an accepted job out of the scheduler (running or, dispatched before a restart,
  /// queued) until its result is committed; returns it, to queue again should the commit fail.
  QueuedJob take_out(std::int64_t id) {
    if (auto it = running.find(id); it != running.end()) {
      if (auto w = workers.find(it->second.routing); w != workers.end())
        release_slot(w->second, id);
      QueuedJob job = std::move(it->second.job);
      running.erase(it);
      return job;
    }
    queued_ids.erase(id);
    if (auto q = queue.take(id)) return std::move(*q);
    QueuedJob unknown;
    unknown.id = id;
    return unknown;
  }

  /// Group commit: every result accepted since the last call, in one transaction (one
  /// fsync), committed before any client can see them or the jobs count as done. Called
  /// after a turn over the worker socket once kCommitSpacing has passed since the last
  /// commit (commit_when_due), and when the loop ends.
  void commit_results() {
    if (accepted.empty()) return;
    last_commit = Clock::now();
    if (options.fault_kill_before_commit > 0 &&
        ++commit_groups == options.fault_kill_before_commit) {
      spdlog::warn("coordinator: fault injection: killed with {} result(s) received, uncommitted",
                   accepted.size());
      spdlog::default_logger()->flush();
      std::raise(SIGKILL);
    }
    std::vector<CampaignStore::Completion> group;
    group.reserve(accepted.size());
    for (auto& a : accepted) group.push_back(std::move(a.completion));
    try {
      for (const auto& completed : store.complete_jobs(group)) {
        if (!completed.empty()) ++counters.committed;
        results_done += static_cast<std::int64_t>(completed.size());
        forget(completed);
      }
      ++counters.commits;
    } catch (const std::exception& e) {
      // Nothing of the group is stored: its jobs run again.
      spdlog::error("coordinator: committing {} result(s) failed ({}); their jobs are queued again",
                    accepted.size(), proto::printable(e.what()));
      for (auto& a : accepted) {
        if (a.job.case_hash.empty()) continue;  // not found in the scheduler: left to the store
        enqueue(std::move(a.job), true);
      }
    }
    accepted.clear();
  }

  /// The fair queue's lane of a job: its submitter's, or (restored from the store) its
  /// campaign's.
  static std::string lane_of(const QueuedJob& job) {
    return job.submitter.empty() ? "campaign " + std::to_string(job.campaign) : job.submitter;
  }

  void enqueue(QueuedJob job, bool front) {
    queued_ids.insert(job.id);
    job.queued_at = Clock::now();
    const std::string lane = lane_of(job);
    if (front) {
      queue.push_front(lane, std::move(job));
    } else {
      queue.push_back(lane, std::move(job));
    }
  }

  /// Counts a loss against a job taken back from its worker; queues it again, or records it
  /// worker_failed when it has cost too many.
  void take_back(QueuedJob job, const std::string& label, const std::string& why) {
    job.losses = store.record_loss(job.id);
    if (job.losses >= options.max_losses) {
      proto::Outcome failed;
      failed.status = sim::RunStatus::kWorkerFailed;
      failed.message = "lost " + std::to_string(job.losses) + " worker(s) while running this job";
      forget(store.complete_job(job.id, failed, label, 0.0));
      spdlog::error("coordinator: job {} marked worker_failed after {} lost workers", job.id,
                    job.losses);
    } else if (job.losses > 0) {
      spdlog::info("coordinator: job {} re-queued ({}; loss {} of {})", job.id, why, job.losses,
                   options.max_losses);
      enqueue(std::move(job), true);
    }
  }

  void lose_worker(const std::string& routing, const char* why) {
    auto it = workers.find(routing);
    if (it == workers.end()) return;
    const std::string label = it->second.label;
    if (publisher) publisher->worker_lost(view_of(it->second, Clock::now()), why);
    spdlog::warn("coordinator: worker {} lost ({}); {} job(s) to re-dispatch", label, why,
                 it->second.in_flight.size());
    const auto in_flight = it->second.in_flight;
    workers.erase(it);
    for (const auto job_id : in_flight) {
      auto r = running.find(job_id);
      if (r == running.end()) continue;
      QueuedJob job = r->second.job;
      running.erase(r);
      take_back(std::move(job), label, "worker lost");
    }
  }

  /// Jobs past their deadline are taken back from workers that still heartbeat but never
  /// answer them; such a worker gets no new job until it answers one.
  void expire_jobs() {
    const auto now = Clock::now();
    std::vector<std::int64_t> expired;
    for (const auto& [id, r] : running) {
      if (now > r.deadline) expired.push_back(id);
    }
    for (const auto id : expired) {
      auto r = running.find(id);
      Running gone = std::move(r->second);
      running.erase(r);
      ++counters.expired_jobs;
      if (revoked.size() >= kMaxRevoked) revoked.clear();
      revoked.insert(gone.token);
      std::string label = "?";
      if (auto w = workers.find(gone.routing); w != workers.end()) {
        w->second.in_flight.erase(id);
        w->second.sent_order.erase(id);
        w->second.stalled = true;
        label = w->second.label;
      }
      spdlog::warn("coordinator: job {} on worker {} is past its deadline; taken back", id, label);
      take_back(std::move(gone.job), label, "past its deadline");
    }
  }

  double case_limit_s(const std::string& hash) {
    auto it = case_limits_s.find(hash);
    if (it == case_limits_s.end()) {
      it = case_limits_s.emplace(hash, evaluation_limit_s(case_of(hash))).first;
    }
    return it->second;
  }

  /// A dispatch may wait behind the jobs already on its worker (prefetch) and then run for
  /// at most the case's evaluation limit; with a liveness period of slack.
  Clock::time_point deadline_for(const std::string& hash, const WorkerState& w) {
    const double waits = 1.0 + std::ceil(static_cast<double>(w.in_flight.size()) / w.slots);
    return Clock::now() + seconds((waits + 1.0) * case_limit_s(hash)) + liveness_limit();
  }

  JobStanding standing_of(std::int64_t job_id) const {
    JobStanding s;
    s.queued = queued_ids.contains(job_id);
    if (auto r = running.find(job_id); r != running.end()) {
      s.running = true;
      s.routing = r->second.routing;
      s.token = r->second.token;
    }
    return s;
  }

  /// Brings the coordinator's view of what `routing` holds in line with its heartbeat. A job
  /// it holds that is still queued here (a coordinator restarted on its store queues every
  /// unfinished job, or this worker was declared lost too early) is adopted, not run again,
  /// when the claim carries a token this coordinator issued for it. A job sent to it no later
  /// than the last job it confirms receiving, which it no longer holds and whose result never
  /// came, was lost on the way: it is queued again. Messages from one worker arrive in order,
  /// so a result always precedes the heartbeat that no longer lists its job.
  void reconcile(const std::string& routing, WorkerState& w, const proto::Heartbeat& beat) {
    std::set<std::int64_t> held;
    for (const auto& claim : beat.running) {
      const std::int64_t job_id = job_store_id(claim.job_id);
      const Verdict verdict =
          revoked.contains(claim.token)
              ? Verdict::kIgnore
              : admit_claim(standing_of(job_id), routing, claim.job_id, claim.token, tokens);
      if (is_dropped(verdict)) {
        ++counters.dropped_claims;
        refusals.note("claim of job " + claim.job_id + " by " + w.label +
                      " dropped: " + describe(verdict));
        continue;
      }
      if (verdict == Verdict::kAccept) held.insert(job_id);
      if (verdict != Verdict::kAdopt) continue;
      auto queued = queue.take(job_id);
      if (!queued) continue;
      spdlog::info("coordinator: job {} adopted from worker {}, which holds it", job_id, w.label);
      held.insert(job_id);
      queued_ids.erase(job_id);
      w.in_flight.insert(job_id);
      w.sent_order[job_id] = 0;  // held, so received
      const auto deadline = deadline_for(queued->case_hash, w);
      running.emplace(job_id, Running{std::move(*queued), routing, claim.token, deadline});
    }
    if (auto last = w.sent_order.find(job_store_id(beat.last_job)); last != w.sent_order.end())
      w.confirmed = std::max(w.confirmed, last->second);
    std::vector<std::int64_t> missing;
    for (const auto job_id : w.in_flight) {
      const auto order = w.sent_order.find(job_id);
      if (!held.contains(job_id) && order != w.sent_order.end() && order->second <= w.confirmed)
        missing.push_back(job_id);
    }
    // Send numbers are needed only for jobs in flight and for those not yet confirmed.
    std::erase_if(w.sent_order, [&](const auto& entry) {
      return entry.second <= w.confirmed && !w.in_flight.contains(entry.first);
    });
    for (const auto job_id : missing) {
      auto r = running.find(job_id);
      w.in_flight.erase(job_id);
      w.sent_order.erase(job_id);
      if (r == running.end()) continue;
      spdlog::warn("coordinator: job {} was sent to worker {}, which no longer holds it; re-queued",
                   job_id, w.label);
      QueuedJob job = std::move(r->second.job);
      running.erase(r);
      enqueue(std::move(job), true);
    }
  }

  const nlohmann::json& case_of(const std::string& hash) {
    auto it = cases.find(hash);
    if (it == cases.end()) {
      auto content = store.case_content(hash);
      if (!content) throw std::logic_error("campaign store lost case " + hash);
      it = cases.emplace(hash, std::move(*content)).first;
    }
    return it->second;
  }

  /// Sends queued jobs, in the fair queue's turn, to the workers with the most free slots
  /// until either runs out.
  void dispatch() {
    const auto live = [this](std::int64_t id) { return queued_ids.contains(id); };
    while (!queue.empty()) {
      WorkerState* best = nullptr;
      const std::string* best_routing = nullptr;
      int best_free = 0;
      for (auto& [routing, w] : workers) {
        if (w.stalled) continue;
        const int free = capacity(w) - static_cast<int>(w.in_flight.size());
        if (free > best_free) {
          best = &w;
          best_routing = &routing;
          best_free = free;
        }
      }
      if (!best) return;
      auto next = queue.pop(live);
      if (!next) return;
      QueuedJob job = std::move(*next);
      const std::string wire_id = job_wire_id(job.id);
      proto::Job message{wire_id,          job.case_hash,         std::nullopt,
                         job.coefficients, tokens.issue(wire_id), job.bound};
      const bool first_of_case = !best->known_cases.contains(job.case_hash);
      if (first_of_case) message.case_content = case_of(job.case_hash);
      const std::string routing = *best_routing;
      if (!send_to_worker(routing, message)) {
        const std::string lane = lane_of(job);
        queue.push_front(lane, std::move(job));
        lose_worker(routing, "cannot take messages");
        continue;
      }
      if (first_of_case) best->known_cases.insert(job.case_hash);
      queued_ids.erase(job.id);
      const auto deadline = deadline_for(job.case_hash, *best);
      best->in_flight.insert(job.id);
      best->sent_order[job.id] = ++best->sent;
      const auto now = Clock::now();
      dispatch_latency.add(now - std::max(job.queued_at, best->free_since));
      queue_wait.add(now - job.queued_at);
      ++counters.dispatched;
      spdlog::debug("coordinator: job {} -> {}", job.id, best->label);
      running.emplace(job.id, Running{std::move(job), routing, message.token, deadline});
    }
  }

  // ---- worker messages --------------------------------------------------------------

  void on_ready(const std::string& routing, const proto::Ready& ready) {
    if (ready.model_version != store.model_version()) {
      spdlog::error("coordinator: refused worker {}: model '{}', this coordinator stores '{}'",
                    ready.worker_id, proto::printable(ready.model_version), store.model_version());
      ++counters.refused;
      send_to_worker(routing, proto::Error{std::string(proto::error_code::kRefused),
                                           "model version '" + ready.model_version +
                                               "' differs from the coordinator's '" +
                                               store.model_version() + "'"});
      return;
    }
    auto known = workers.find(routing);
    if (known == workers.end()) {
      if (workers.size() >= kMaxWorkers) {
        refuse_from_worker(
            routing, std::string(proto::error_code::kRefused),
            "this coordinator serves at most " + std::to_string(kMaxWorkers) + " workers");
        return;
      }
      for (const auto& [other, w] : workers) {
        if (w.label == ready.worker_id) {
          // Its connection is its identity: the newcomer gets none of the other's jobs.
          spdlog::warn("coordinator: worker id {} announced by a second connection; kept apart",
                       ready.worker_id);
        }
      }
      known = workers.emplace(routing, WorkerState{}).first;
      known->second.free_since = Clock::now();
      spdlog::info("coordinator: worker {} joined from {} with {} slot(s)", ready.worker_id,
                   proto::printable(ready.host), ready.slots);
    } else {
      spdlog::info("coordinator: worker {} announced itself again", ready.worker_id);
    }
    known->second.label = ready.worker_id;
    known->second.slots = ready.slots;
    known->second.host = ready.host;
    known->second.last_seen = Clock::now();
  }

  void on_result(const std::string& routing, const proto::Result& result) {
    const std::int64_t job_id = job_store_id(result.job_id);
    auto known = workers.find(routing);
    const Verdict verdict =
        admit_result(standing_of(job_id), routing, result.job_id, result.token, tokens);
    if (verdict == Verdict::kAccept) {
      // The store names the worker by the id its connection announced (else the result's).
      const std::string label = known != workers.end() ? known->second.label : result.worker_id;
      spdlog::debug("coordinator: job {} {} from {}", job_id, sim::to_string(result.outcome.status),
                    label);
      accepted.push_back({take_out(job_id), {job_id, result.outcome, label, result.evaluate_s}});
      if (known != workers.end()) {
        known->second.stalled = false;
        ++known->second.jobs_done;
      }
    } else {
      ++counters.dropped_results;
      const std::string line = "result for job " + result.job_id + " from " + name_of(routing) +
                               " not stored: " + describe(verdict);
      if (is_dropped(verdict)) {
        refusals.note(line);
      } else {
        spdlog::info("coordinator: {}", line);
      }
    }
    if (known == workers.end()) {
      send_to_worker(routing, proto::Error{std::string(proto::error_code::kUnknownWorker),
                                           "send ready first"});
    }
  }

  void on_worker_message(const std::string& routing, std::string_view text) {
    proto::Message m;
    try {
      m = proto::decode(text);
    } catch (const proto::ProtocolError& e) {
      refuse_from_worker(routing, e.code(), e.what());
      return;
    }
    auto known = workers.find(routing);
    if (known != workers.end()) known->second.last_seen = Clock::now();

    if (auto* ready = std::get_if<proto::Ready>(&m)) return on_ready(routing, *ready);
    if (auto* result = std::get_if<proto::Result>(&m)) return on_result(routing, *result);
    if (auto* beat = std::get_if<proto::Heartbeat>(&m)) {
      if (known == workers.end()) {
        send_to_worker(routing, proto::Error{std::string(proto::error_code::kUnknownWorker),
                                             "send ready first"});
        return;
      }
      reconcile(routing, known->second, *beat);
      return;
    }
    if (auto* error = std::get_if<proto::Error>(&m)) {
      refusals.note(name_of(routing) + " reports " + error->code + ": " +
                    proto::printable(error->message));
      return;
    }
    refuse_from_worker(
        routing, std::string(proto::error_code::kUnexpected),
        "the worker socket does not accept '" + std::string(proto::type_name(m)) + "'");
  }

  /// Handles the messages waiting on the worker socket, at most kMessagesPerTurn: a flood on
  /// one socket must not starve the other, heartbeats or dispatch.
  void read_worker_messages() {
    read_worker_turn();
    commit_when_due();
  }

  /// When the waiting results are to be committed (kCommitSpacing after the last commit).
  Clock::time_point commit_due() const { return last_commit + kCommitSpacing; }

  void commit_when_due() {
    if (accepted.empty()) return;
    if (accepted.size() >= kMaxCommitGroup || Clock::now() >= commit_due()) commit_results();
  }

  void read_worker_turn() {
    for (int n = 0; n < kMessagesPerTurn; ++n) {
      auto frames = transport::receive_multipart(workers_socket);
      if (frames.empty()) return;
      const std::string routing = frames[0].to_string();
      try {
        if (frames.size() != 2) {
          refuse_from_worker(routing, std::string(proto::error_code::kInvalid),
                             "a message is one frame, got " + std::to_string(frames.size() - 1));
          continue;
        }
        on_worker_message(routing, frames[1].to_string_view());
      } catch (const std::exception& e) {
        // Whatever a message did, the loop serves on: the store's transactions are atomic.
        spdlog::error("coordinator: handling a message from {} failed: {}", name_of(routing),
                      proto::printable(e.what()));
      }
    }
  }

  /// Workers not heard from for longer than the liveness limit.
  std::vector<std::string> silent_workers() const {
    const auto now = Clock::now();
    std::vector<std::string> silent;
    for (const auto& [routing, w] : workers) {
      if (now - w.last_seen > liveness_limit()) silent.push_back(routing);
    }
    return silent;
  }

  // ---- client API -------------------------------------------------------------------

  /// `client`: the routing id of the connection the request came on. nullopt: a results
  /// request to hold open (long poll), described in `*park`, answered by answer_waiting().
  std::optional<proto::Message> on_api_request(const std::string& client, std::string_view text,
                                               ResultWaiters::Waiter* park) {
    proto::Message m;
    try {
      m = proto::decode(text);
    } catch (const proto::ProtocolError& e) {
      ++counters.refused;
      refusals.note(std::string("refused a client request: ") + e.code() + ": " + e.what());
      return proto::Error{e.code(), e.what()};
    }
    if (auto* submit = std::get_if<proto::SubmitRequest>(&m)) {
      const auto sets =
          submit->sweep.empty() ? submit->coefficient_sets : proto::expand_sweep(submit->sweep);
      CampaignCreated created;
      try {
        // The case is checked with the first set; a later set the model cannot take
        // becomes an invalid_input result of its own, so a batch never loses an entry.
        evaluator->check(submit->case_content, sets.front());
        std::function<void()> fault;
        if (options.fault_kill_in_submission > 0 &&
            ++submissions == options.fault_kill_in_submission) {
          fault = [n = sets.size()] {
            spdlog::warn(
                "coordinator: fault injection: killed inside a submission of {} set(s), "
                "written and not committed",
                n);
            spdlog::default_logger()->flush();
            std::raise(SIGKILL);
          };
        }
        // The codec allows `bounds` only with coefficient_sets, one per set.
        std::vector<std::optional<proto::Bound>> bounds = submit->bounds;
        if (submit->bound) bounds.assign(sets.size(), submit->bound);
        created = store.create_campaign(submit->case_content, sets, submit->idempotency_key, fault,
                                        bounds);
      } catch (const InputError& e) {
        ++counters.refused;
        refusals.note(std::string("refused a submission: ") + proto::printable(e.what()));
        return proto::Error{std::string(proto::error_code::kInvalid), e.what()};
      }
      if (created.repeated) {
        spdlog::info(
            "coordinator: campaign {} submitted again (same idempotency key); nothing added",
            created.campaign);
      } else {
        spdlog::info("coordinator: campaign {} submitted: {} job(s), {} from the store, case {}",
                     created.campaign, created.jobs, created.from_store,
                     created.case_hash.substr(0, 12));
      }
      for (auto& job : created.queued) {
        job.submitter = "client " + client;
        job.priority = submit->priority;
        enqueue(std::move(job), false);
      }
      return proto::SubmitReply{created.campaign, created.jobs, created.from_store,
                                created.case_hash};
    }
    if (auto* status = std::get_if<proto::StatusRequest>(&m); status && status->campaign == 0) {
      proto::StatusReply s = counters;
      if (zap) s.refused += zap->refused() + worker_monitor->refused() + api_monitor->refused();
      s.running = static_cast<std::int64_t>(running.size());
      s.queued = static_cast<std::int64_t>(queued_ids.size());
      s.total = s.running + s.queued;
      s.workers = static_cast<std::int64_t>(workers.size());
      s.dispatch_p50_us = dispatch_latency.quantile_us(0.5);
      s.dispatch_p99_us = dispatch_latency.quantile_us(0.99);
      s.queue_wait_p50_us = queue_wait.quantile_us(0.5);
      s.queue_wait_p99_us = queue_wait.quantile_us(0.99);
      s.held_requests = static_cast<std::int64_t>(waiting_requests.size());
      return s;
    }
    if (auto* status = std::get_if<proto::StatusRequest>(&m)) {
      auto s = store.status(status->campaign);
      if (!s) return campaign_not_found(status->campaign);
      for (const auto& [id, entry] : running) {
        if (entry.job.campaign == status->campaign) ++s->running;
      }
      s->queued -= s->running;
      s->workers = static_cast<std::int64_t>(workers.size());
      return *s;
    }
    if (auto* results = std::get_if<proto::ResultsRequest>(&m)) {
      auto r = store.results(results->campaign, results->after_seq, false);
      if (!r) return campaign_not_found(results->campaign);
      if (r->results.empty() && !r->complete && results->wait_s > 0.0 && park) {
        *park = {
            {}, results->campaign, results->after_seq, Clock::now() + seconds(results->wait_s)};
        return std::nullopt;
      }
      return *r;
    }
    if (auto* progress = std::get_if<proto::ProgressReport>(&m)) {
      try {
        if (publisher) publisher->record(*progress);
      } catch (const InputError& e) {
        ++counters.refused;
        return proto::Error{std::string(proto::error_code::kInvalid), e.what()};
      }
      return proto::ProgressReply{progress->study};
    }
    if (auto* cancel = std::get_if<proto::CancelRequest>(&m)) {
      std::set<std::int64_t> running_ids;
      for (const auto& [id, entry] : running) {
        if (entry.job.campaign == cancel->campaign) running_ids.insert(id);
      }
      const auto ids = store.cancel_campaign(cancel->campaign, running_ids);
      if (!ids) return campaign_not_found(cancel->campaign);
      for (const auto id : *ids) queued_ids.erase(id);
      spdlog::info("coordinator: campaign {} cancelled: {} job(s) will not run", cancel->campaign,
                   ids->size());
      return proto::CancelReply{cancel->campaign, static_cast<std::int64_t>(ids->size())};
    }
    ++counters.refused;
    refusals.note("unexpected '" + std::string(proto::type_name(m)) + "' on the client API");
    return proto::Error{
        std::string(proto::error_code::kUnexpected),
        "the client API does not accept '" + std::string(proto::type_name(m)) + "'"};
  }

  void on_api_frames(std::vector<zmq::message_t> frames) {
    if (frames.empty()) return;
    // A REQ client's request arrives as [routing id, empty, body]; the reply must carry the
    // same envelope, or the REQ socket never sees it.
    std::vector<zmq::message_t> envelope;
    envelope.emplace_back(frames[0].data(), frames[0].size());
    const bool delimited = frames.size() >= 2 && frames[1].size() == 0;
    if (delimited) envelope.emplace_back();
    if (!delimited || frames.size() != 3) {
      ++counters.refused;
      refusals.note("client message of " + std::to_string(frames.size() - 1) +
                    " frame(s) refused (expected one request frame from a REQ socket)");
      reply(envelope, proto::Error{std::string(proto::error_code::kInvalid),
                                   "a request is one frame sent by a REQ socket"});
      return;
    }
    std::optional<proto::Message> answer;
    ResultWaiters::Waiter park;
    try {
      answer = on_api_request(frames[0].to_string(), frames[2].to_string_view(), &park);
    } catch (const std::exception& e) {
      spdlog::error("coordinator: request failed: {}", proto::printable(e.what()));
      answer = proto::Error{std::string(proto::error_code::kInternal), proto::printable(e.what())};
    }
    if (!answer) {
      for (const auto& frame : envelope) park.envelope.push_back(frame.to_string());
      const std::int64_t campaign = park.campaign, after_seq = park.after_seq;
      if (waiting_requests.park(std::move(park))) return;
      // Too many held already: this one is answered now (empty, not complete).
      answer = store.results(campaign, after_seq, false).value();
    }
    reply(envelope, *answer);
  }

  /// Answers the held results requests whose campaign has changed (results committed, or
  /// cancelled) or whose time is up.
  void answer_waiting() {
    const std::set<std::int64_t> changed = store.take_changed_campaigns();
    if (waiting_requests.size() == 0) return;
    for (auto& w : waiting_requests.take_due(changed, Clock::now())) {
      std::vector<zmq::message_t> envelope;
      for (const auto& frame : w.envelope) envelope.emplace_back(frame.data(), frame.size());
      try {
        auto r = store.results(w.campaign, w.after_seq, false);
        if (r) {
          reply(envelope, *r);
        } else {
          reply(envelope, campaign_not_found(w.campaign));
        }
      } catch (const std::exception& e) {
        spdlog::error("coordinator: answering a held results request failed: {}",
                      proto::printable(e.what()));
        reply(envelope,
              proto::Error{std::string(proto::error_code::kInternal), proto::printable(e.what())});
      }
    }
  }

  void read_api_messages() {
    for (int n = 0; n < kMessagesPerTurn; ++n) {
      auto frames = transport::receive_multipart(api_socket);
      if (frames.empty()) return;
      on_api_frames(std::move(frames));
    }
  }
};

Broker::Broker(BrokerOptions options, std::unique_ptr<evaluation::JobEvaluator> evaluator) {
  options.validate();
  impl_ = std::make_unique<Impl>(std::move(options), std::move(evaluator));
}

Broker::~Broker() = default;

void Broker::run(const std::atomic<bool>& stop) {
  Impl& b = *impl_;
  const auto& o = b.options;
  // The ZAP handler must be bound before any CURVE socket accepts a connection.
  auto& zap = b.zap;
  if (o.keys.enabled) zap.emplace(b.context, o.keys, b.refusals);
  for (auto* socket : {&b.workers_socket, &b.api_socket}) {
    transport::apply_common_options(*socket);
    // Unroutable sends fail at once (EHOSTUNREACH) instead of vanishing; a full peer queue
    // makes a non-blocking send fail (EAGAIN), and the loop goes on.
    socket->set(zmq::sockopt::router_mandatory, true);
  }
  b.api_socket.set(zmq::sockopt::sndhwm, kClientQueue);
  // No ZMQ_ROUTER_HANDOVER: a peer announcing a routing id already in use is refused by
  // ZeroMQ instead of taking over the connection (and the jobs) of the worker it names.
  transport::apply_server_keys(b.workers_socket, o.keys, kWorkerDomain);
  transport::apply_server_keys(b.api_socket, o.keys, kClientDomain);
  auto& worker_monitor = b.worker_monitor;
  auto& api_monitor = b.api_monitor;
  if (o.keys.enabled) {
    worker_monitor.emplace(b.context, b.workers_socket, "worker", b.refusals);
    api_monitor.emplace(b.context, b.api_socket, "client", b.refusals);
  }
  b.workers_socket.bind(o.worker_endpoint);
  b.api_socket.bind(o.api_endpoint);

  for (auto& job : b.store.queued_jobs()) b.enqueue(std::move(job), false);
  spdlog::info(
      "coordinator: workers on {}, clients on {}, store {} (model {}), {} job(s) "
      "queued, CURVE {}",
      o.worker_endpoint, o.api_endpoint, o.store_directory.string(), b.store.model_version(),
      b.queued_ids.size(), o.keys.enabled ? "on" : "off");

  const auto interval = Impl::seconds(o.heartbeat_interval_s);
  auto next_beat = Clock::now() + interval;
  // Dashboard snapshots: twice a second at most, whatever the heartbeat.
  const auto snapshot_period = std::min(interval, Impl::seconds(0.5));
  auto next_snapshot = Clock::now();
  // After a restart with unfinished jobs, the workers that were computing them reconnect and
  // report what they hold within about a liveness period: dispatch waits that long, so that
  // their jobs are adopted rather than sent to another worker as well.
  const auto dispatch_from =
      Clock::now() + (b.queued_ids.empty() ? Clock::duration::zero() : b.liveness_limit());
  while (!stop) {
    auto wake_at = b.publisher ? std::min(next_beat, next_snapshot) : next_beat;
    if (!b.accepted.empty()) wake_at = std::min(wake_at, b.commit_due());
    if (const auto held_until = b.waiting_requests.next_deadline())
      wake_at = std::min(wake_at, *held_until);
    // Rounded up: a poll that returns before the commit is due would only spin.
    const auto wait = std::chrono::ceil<std::chrono::milliseconds>(
        std::max(Clock::duration::zero(), wake_at - Clock::now()));
    std::vector<zmq::pollitem_t> items = {{b.workers_socket.handle(), 0, ZMQ_POLLIN, 0},
                                          {b.api_socket.handle(), 0, ZMQ_POLLIN, 0}};
    if (zap) {
      items.push_back({zap->socket().handle(), 0, ZMQ_POLLIN, 0});
      items.push_back({worker_monitor->socket().handle(), 0, ZMQ_POLLIN, 0});
      items.push_back({api_monitor->socket().handle(), 0, ZMQ_POLLIN, 0});
    }
    try {
      zmq::poll(items, wait);
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR) throw;
      continue;
    }
    if (zap) {
      if (items[2].revents & ZMQ_POLLIN) zap->handle();
      if (items[3].revents & ZMQ_POLLIN) worker_monitor->handle();
      if (items[4].revents & ZMQ_POLLIN) api_monitor->handle();
    }
    if (items[0].revents & ZMQ_POLLIN) b.read_worker_messages();
    if (items[1].revents & ZMQ_POLLIN) b.read_api_messages();
    auto silent = b.silent_workers();
    if (!silent.empty()) {
      // This process may itself have been held up (a slow store commit, a crowded machine,
      // a flood on the socket): read what the workers sent meanwhile before judging any of
      // them silent.
      for (int turn = 0; turn < 16; ++turn) b.read_worker_messages();
      silent = b.silent_workers();
    }
    for (const auto& routing : silent) b.lose_worker(routing, "no heartbeat");
    b.commit_when_due();
    b.expire_jobs();
    b.answer_waiting();
    const auto now = Clock::now();
    if (now >= dispatch_from) b.dispatch();
    if (b.publisher && now >= next_snapshot) {
      b.publish_snapshot();
      next_snapshot = now + snapshot_period;
    }
    if (now >= next_beat) {
      std::vector<std::string> unreachable;
      for (const auto& [routing, w] : b.workers) {
        if (!b.send_to_worker(routing, proto::Heartbeat{"coordinator", {}, ""}))
          unreachable.push_back(routing);
      }
      for (const auto& routing : unreachable) b.lose_worker(routing, "unreachable or not reading");
      b.refusals.flush();
      next_beat = now + interval;
    }
  }
  b.commit_results();  // what was accepted is stored before the process ends
  spdlog::info("coordinator: stopping with {} job(s) queued and {} running", b.queued_ids.size(),
               b.running.size());
}

}  // namespace tcopt::coordinator
