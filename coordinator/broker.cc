#include "coordinator/broker.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <map>
#include <set>

#include "common/util/input_error.h"
#include "coordinator/campaign_store.h"
#include "proto/codec.h"
#include "proto/protocol.h"
#include "worker/zmq_setup.h"

namespace tcopt::coordinator {
namespace {

using Clock = std::chrono::steady_clock;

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
  if (worker::is_local_endpoint(endpoint) || o.keys.enabled) return;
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
}

struct Broker::Impl {
  struct WorkerState {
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
  };

  BrokerOptions options;
  std::unique_ptr<worker::JobEvaluator> evaluator;
  CampaignStore store;
  zmq::context_t context{1};
  zmq::socket_t workers_socket{context, zmq::socket_type::router};
  zmq::socket_t api_socket{context, zmq::socket_type::router};

  std::map<std::string, WorkerState> workers;
  std::deque<QueuedJob> queue;        // may hold ids no longer queued: see queued_ids
  std::set<std::int64_t> queued_ids;  // jobs waiting for a worker
  std::map<std::int64_t, std::pair<QueuedJob, std::string>> running;  // id -> job, worker
  std::map<std::string, nlohmann::json> cases;

  Impl(BrokerOptions o, std::unique_ptr<worker::JobEvaluator> e)
      : options(std::move(o)),
        evaluator(std::move(e)),
        store(options.store_directory, evaluator->model_version()) {}

  Clock::duration liveness_limit() const {
    return std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(options.liveness * options.heartbeat_interval_s));
  }

  // ---- sending ----------------------------------------------------------------------

  /// Sends to a worker. False when it is unreachable (gone) or its queue is full.
  bool send_to_worker(const std::string& id, const proto::Message& m) {
    const std::string text = proto::encode(m);
    try {
      if (!workers_socket.send(zmq::buffer(id),
                               zmq::send_flags::sndmore | zmq::send_flags::dontwait)) {
        spdlog::warn("coordinator: queue to worker {} is full; {} not sent", id,
                     proto::type_name(m));
        return false;
      }
      workers_socket.send(zmq::buffer(text), zmq::send_flags::dontwait);
      return true;
    } catch (const zmq::error_t& e) {
      if (e.num() != EHOSTUNREACH) throw;
      spdlog::warn("coordinator: worker {} is unreachable; {} not sent", id, proto::type_name(m));
      return false;
    }
  }

  void reply(const std::vector<zmq::message_t>& envelope, const proto::Message& m) {
    const std::string text = proto::encode(m);
    try {
      for (const auto& frame : envelope) {
        api_socket.send(zmq::buffer(frame.data(), frame.size()), zmq::send_flags::sndmore);
      }
      api_socket.send(zmq::buffer(text), zmq::send_flags::dontwait);
    } catch (const zmq::error_t& e) {
      if (e.num() != EHOSTUNREACH) throw;
      spdlog::warn("coordinator: client left before its {} could be sent", proto::type_name(m));
    }
  }

  // ---- job bookkeeping --------------------------------------------------------------

  /// Forgets the jobs the store just completed, wherever they were.
  void forget(const std::vector<std::int64_t>& ids) {
    for (const auto id : ids) {
      queued_ids.erase(id);
      if (auto it = running.find(id); it != running.end()) {
        if (auto w = workers.find(it->second.second); w != workers.end())
          w->second.in_flight.erase(id);
        running.erase(it);
      }
    }
  }

  void enqueue(QueuedJob job, bool front) {
    queued_ids.insert(job.id);
    if (front) {
      queue.push_front(std::move(job));
    } else {
      queue.push_back(std::move(job));
    }
  }

  void lose_worker(const std::string& id, const char* why) {
    auto it = workers.find(id);
    if (it == workers.end()) return;
    spdlog::warn("coordinator: worker {} lost ({}); {} job(s) to re-dispatch", id, why,
                 it->second.in_flight.size());
    const auto in_flight = it->second.in_flight;
    workers.erase(it);
    for (const auto job_id : in_flight) {
      auto r = running.find(job_id);
      if (r == running.end()) continue;
      QueuedJob job = r->second.first;
      running.erase(r);
      job.losses = store.record_loss(job_id);
      if (job.losses >= options.max_losses) {
        proto::Outcome failed;
        failed.status = sim::RunStatus::kWorkerFailed;
        failed.message = "lost " + std::to_string(job.losses) + " worker(s) while running this job";
        forget(store.complete_job(job_id, failed, id, 0.0));
        spdlog::error("coordinator: job {} marked worker_failed after {} lost workers", job_id,
                      job.losses);
      } else if (job.losses > 0) {
        spdlog::info("coordinator: job {} re-queued (loss {} of {})", job_id, job.losses,
                     options.max_losses);
        enqueue(std::move(job), true);
      }
    }
  }

  /// Brings the coordinator's view of what `id` holds in line with its heartbeat. A job it
  /// holds that is still queued here (a coordinator restarted on the store queues every
  /// unfinished job, or this worker was declared lost too early) is adopted, not run again.
  /// A job sent to it no later than the last job it confirms receiving, which it no longer
  /// holds and whose result never came, was lost on the way: it is queued again. Messages
  /// from one worker arrive in order, so a result always precedes the heartbeat that no
  /// longer lists its job.
  void reconcile(const std::string& id, WorkerState& w, const proto::Heartbeat& beat) {
    std::set<std::int64_t> held;
    for (const auto& wire : beat.running) {
      const std::int64_t job_id = job_store_id(wire);
      if (job_id == 0) continue;
      held.insert(job_id);
      if (w.in_flight.contains(job_id) || !queued_ids.contains(job_id)) continue;
      auto queued = std::find_if(queue.begin(), queue.end(),
                                 [&](const QueuedJob& q) { return q.id == job_id; });
      if (queued == queue.end()) continue;
      spdlog::info("coordinator: job {} adopted from worker {}, which holds it", job_id, id);
      queued_ids.erase(job_id);
      w.in_flight.insert(job_id);
      w.sent_order[job_id] = 0;  // held, so received
      running.emplace(job_id, std::make_pair(*queued, id));
      queue.erase(queued);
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
                   job_id, id);
      QueuedJob job = std::move(r->second.first);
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

  /// Sends queued jobs to the workers with the most free slots until either runs out.
  void dispatch() {
    while (!queue.empty()) {
      if (!queued_ids.contains(queue.front().id)) {
        queue.pop_front();
        continue;
      }
      WorkerState* best = nullptr;
      const std::string* best_id = nullptr;
      int best_free = 0;
      for (auto& [id, w] : workers) {
        const int free = w.slots + options.prefetch - static_cast<int>(w.in_flight.size());
        if (free > best_free) {
          best = &w;
          best_id = &id;
          best_free = free;
        }
      }
      if (!best) return;
      QueuedJob job = std::move(queue.front());
      queue.pop_front();
      proto::Job message{job_wire_id(job.id), job.case_hash, std::nullopt, job.coefficients};
      const bool first_of_case = !best->known_cases.contains(job.case_hash);
      if (first_of_case) message.case_content = case_of(job.case_hash);
      const std::string worker_id = *best_id;
      if (!send_to_worker(worker_id, message)) {
        queue.push_front(std::move(job));
        lose_worker(worker_id, "cannot take messages");
        continue;
      }
      if (first_of_case) best->known_cases.insert(job.case_hash);
      queued_ids.erase(job.id);
      best->in_flight.insert(job.id);
      best->sent_order[job.id] = ++best->sent;
      spdlog::debug("coordinator: job {} -> {}", job.id, worker_id);
      running.emplace(job.id, std::make_pair(std::move(job), worker_id));
    }
  }

  // ---- worker messages --------------------------------------------------------------

  void on_worker_message(const std::string& id, std::string_view text) {
    proto::Message m;
    try {
      m = proto::decode(text);
    } catch (const proto::ProtocolError& e) {
      spdlog::warn("coordinator: refused a message from worker {}: {}", id, e.what());
      send_to_worker(id, proto::Error{e.code(), e.what()});
      return;
    }
    auto known = workers.find(id);
    if (known != workers.end()) known->second.last_seen = Clock::now();

    if (auto* ready = std::get_if<proto::Ready>(&m)) {
      if (ready->model_version != store.model_version()) {
        spdlog::error("coordinator: refused worker {}: model '{}', this coordinator stores '{}'",
                      id, ready->model_version, store.model_version());
        send_to_worker(id, proto::Error{std::string(proto::error_code::kRefused),
                                        "model version '" + ready->model_version +
                                            "' differs from the coordinator's '" +
                                            store.model_version() + "'"});
        return;
      }
      if (known == workers.end()) {
        known = workers.emplace(id, WorkerState{}).first;
        spdlog::info("coordinator: worker {} joined from {} with {} slot(s)", id, ready->host,
                     ready->slots);
      } else {
        spdlog::info("coordinator: worker {} announced itself again", id);
      }
      known->second.slots = ready->slots;
      known->second.host = ready->host;
      known->second.last_seen = Clock::now();
      return;
    }
    if (auto* result = std::get_if<proto::Result>(&m)) {
      const std::int64_t job_id = job_store_id(result->job_id);
      const auto completed =
          job_id ? store.complete_job(job_id, result->outcome, id, result->evaluate_s)
                 : std::vector<std::int64_t>{};
      if (completed.empty()) {
        spdlog::info(
            "coordinator: result for job {} from {} ignored (already done, cancelled "
            "or unknown)",
            result->job_id, id);
        if (known != workers.end()) known->second.in_flight.erase(job_id);
        if (auto r = running.find(job_id); r != running.end() && r->second.second == id) {
          running.erase(r);
        }
      } else {
        spdlog::debug("coordinator: job {} {} from {}", job_id,
                      sim::to_string(result->outcome.status), id);
        forget(completed);
      }
      if (known == workers.end()) {
        send_to_worker(
            id, proto::Error{std::string(proto::error_code::kUnknownWorker), "send ready first"});
      }
      return;
    }
    if (auto* beat = std::get_if<proto::Heartbeat>(&m)) {
      if (known == workers.end()) {
        send_to_worker(
            id, proto::Error{std::string(proto::error_code::kUnknownWorker), "send ready first"});
        return;
      }
      reconcile(id, known->second, *beat);
      return;
    }
    if (auto* error = std::get_if<proto::Error>(&m)) {
      spdlog::warn("coordinator: worker {} reports {}: {}", id, error->code, error->message);
      return;
    }
    spdlog::warn("coordinator: unexpected '{}' from worker {}", proto::type_name(m), id);
    send_to_worker(id, proto::Error{std::string(proto::error_code::kUnexpected),
                                    "the worker socket does not accept '" +
                                        std::string(proto::type_name(m)) + "'"});
  }

  /// Handles every message waiting on the worker socket.
  void read_worker_messages() {
    for (;;) {
      auto frames = worker::receive_multipart(workers_socket);
      if (frames.empty()) return;
      const std::string id = frames[0].to_string();
      if (frames.size() != 2) {
        spdlog::warn("coordinator: message of {} frame(s) from worker {} refused", frames.size(),
                     id);
        send_to_worker(
            id, proto::Error{std::string(proto::error_code::kInvalid), "a message is one frame"});
        continue;
      }
      on_worker_message(id, frames[1].to_string_view());
    }
  }

  /// Workers not heard from for longer than the liveness limit.
  std::vector<std::string> silent_workers() const {
    const auto now = Clock::now();
    std::vector<std::string> silent;
    for (const auto& [id, w] : workers) {
      if (now - w.last_seen > liveness_limit()) silent.push_back(id);
    }
    return silent;
  }

  // ---- client API -------------------------------------------------------------------

  proto::Message on_api_request(std::string_view text) {
    proto::Message m;
    try {
      m = proto::decode(text);
    } catch (const proto::ProtocolError& e) {
      spdlog::warn("coordinator: refused a client request: {}", e.what());
      return proto::Error{e.code(), e.what()};
    }
    auto not_found = [](std::int64_t campaign) {
      return proto::Error{std::string(proto::error_code::kNotFound),
                          "campaign: " + std::to_string(campaign) + " does not exist"};
    };
    if (auto* submit = std::get_if<proto::SubmitRequest>(&m)) {
      const auto sets =
          submit->sweep.empty() ? submit->coefficient_sets : proto::expand_sweep(submit->sweep);
      try {
        // The case is checked with the first set; a later set the model cannot take
        // becomes an invalid_input result of its own, so a batch never loses an entry.
        evaluator->check(submit->case_content, sets.front());
      } catch (const InputError& e) {
        spdlog::warn("coordinator: refused a submission: {}", e.what());
        return proto::Error{std::string(proto::error_code::kInvalid), e.what()};
      }
      auto created = store.create_campaign(submit->case_content, sets);
      spdlog::info("coordinator: campaign {} submitted: {} job(s), {} from the store, case {}",
                   created.campaign, created.jobs, created.from_store,
                   created.case_hash.substr(0, 12));
      for (auto& job : created.queued) enqueue(std::move(job), false);
      return proto::SubmitReply{created.campaign, created.jobs, created.from_store,
                                created.case_hash};
    }
    if (auto* status = std::get_if<proto::StatusRequest>(&m); status && status->campaign == 0) {
      proto::StatusReply s;
      s.running = static_cast<std::int64_t>(running.size());
      s.queued = static_cast<std::int64_t>(queued_ids.size());
      s.total = s.running + s.queued;
      s.workers = static_cast<std::int64_t>(workers.size());
      return s;
    }
    if (auto* status = std::get_if<proto::StatusRequest>(&m)) {
      auto s = store.status(status->campaign);
      if (!s) return not_found(status->campaign);
      for (const auto& [id, entry] : running) {
        if (entry.first.campaign == status->campaign) ++s->running;
      }
      s->queued -= s->running;
      s->workers = static_cast<std::int64_t>(workers.size());
      return *s;
    }
    if (auto* results = std::get_if<proto::ResultsRequest>(&m)) {
      auto r = store.results(results->campaign, results->after_seq);
      if (!r) return not_found(results->campaign);
      return *r;
    }
    if (auto* cancel = std::get_if<proto::CancelRequest>(&m)) {
      const auto ids = store.cancel_campaign(cancel->campaign);
      if (!ids) return not_found(cancel->campaign);
      for (const auto id : *ids) queued_ids.erase(id);
      spdlog::info("coordinator: campaign {} cancelled: {} job(s) will not run", cancel->campaign,
                   ids->size());
      return proto::CancelReply{cancel->campaign, static_cast<std::int64_t>(ids->size())};
    }
    spdlog::warn("coordinator: unexpected '{}' on the client API", proto::type_name(m));
    return proto::Error{
        std::string(proto::error_code::kUnexpected),
        "the client API does not accept '" + std::string(proto::type_name(m)) + "'"};
  }

  void on_api_frames(std::vector<zmq::message_t> frames) {
    // A REQ client's request arrives as [identity, empty, body].
    if (frames.size() != 3 || frames[1].size() != 0) {
      spdlog::warn(
          "coordinator: client message with {} frame(s) refused (expected a REQ "
          "envelope)",
          frames.size());
      if (frames.empty()) return;
      std::vector<zmq::message_t> envelope;
      envelope.emplace_back(frames[0].data(), frames[0].size());
      reply(envelope, proto::Error{std::string(proto::error_code::kInvalid),
                                   "a request is one frame sent by a REQ socket"});
      return;
    }
    std::vector<zmq::message_t> envelope;
    envelope.emplace_back(frames[0].data(), frames[0].size());
    envelope.emplace_back();
    proto::Message answer;
    try {
      answer = on_api_request(frames[2].to_string_view());
    } catch (const std::exception& e) {
      spdlog::error("coordinator: request failed: {}", e.what());
      answer = proto::Error{std::string(proto::error_code::kInternal), e.what()};
    }
    reply(envelope, answer);
  }

  // ---- ZAP: which CURVE clients may connect --------------------------------------------

  void on_zap(zmq::socket_t& zap) {
    auto frames = worker::receive_multipart(zap);
    if (frames.size() < 6) return;
    const std::string request_id = frames[1].to_string();
    const std::string mechanism = frames[5].to_string();
    bool allowed = false;
    std::string key_text = "(none)";
    if (mechanism == "CURVE" && frames.size() >= 7 && frames[6].size() == 32) {
      char z85[41] = {};
      zmq_z85_encode(z85, static_cast<const uint8_t*>(frames[6].data()), 32);
      key_text = z85;
      allowed = options.keys.allowed_clients.contains(key_text);
    }
    if (!allowed) {
      spdlog::warn("coordinator: refused a {} connection from {} with key {}", mechanism,
                   frames[3].to_string(), key_text);
    }
    const std::string status = allowed ? "200" : "400";
    const std::string text = allowed ? "OK" : "key not allowed";
    zap.send(zmq::buffer(std::string("1.0")), zmq::send_flags::sndmore);
    zap.send(zmq::buffer(request_id), zmq::send_flags::sndmore);
    zap.send(zmq::buffer(status), zmq::send_flags::sndmore);
    zap.send(zmq::buffer(text), zmq::send_flags::sndmore);
    zap.send(zmq::buffer(allowed ? key_text : std::string()), zmq::send_flags::sndmore);
    zap.send(zmq::buffer(std::string()), zmq::send_flags::none);
  }
};

Broker::Broker(BrokerOptions options, std::unique_ptr<worker::JobEvaluator> evaluator) {
  options.validate();
  impl_ = std::make_unique<Impl>(std::move(options), std::move(evaluator));
}

Broker::~Broker() = default;

void Broker::run(const std::atomic<bool>& stop) {
  Impl& b = *impl_;
  const auto& o = b.options;
  std::optional<zmq::socket_t> zap;
  if (o.keys.enabled) {
    // The ZAP handler must be bound before any CURVE socket accepts a connection.
    zap.emplace(b.context, zmq::socket_type::rep);
    zap->set(zmq::sockopt::linger, 0);
    zap->bind("inproc://zeromq.zap.01");
  }
  for (auto* socket : {&b.workers_socket, &b.api_socket}) {
    worker::apply_common_options(*socket);
    socket->set(zmq::sockopt::router_mandatory, true);
    worker::apply_server_keys(*socket, o.keys);
  }
  // A worker reconnecting under its old identity takes over the old connection.
  b.workers_socket.set(zmq::sockopt::router_handover, true);
  b.workers_socket.bind(o.worker_endpoint);
  b.api_socket.bind(o.api_endpoint);

  for (auto& job : b.store.queued_jobs()) b.enqueue(std::move(job), false);
  spdlog::info(
      "coordinator: workers on {}, clients on {}, store {} (model {}), {} job(s) "
      "queued, CURVE {}",
      o.worker_endpoint, o.api_endpoint, o.store_directory.string(), b.store.model_version(),
      b.queued_ids.size(), o.keys.enabled ? "on" : "off");

  const auto interval = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(o.heartbeat_interval_s));
  auto next_beat = Clock::now() + interval;
  // After a restart with unfinished jobs, the workers that were computing them reconnect and
  // report what they hold within about a liveness period: dispatch waits that long, so that
  // their jobs are adopted rather than sent to another worker as well.
  const auto dispatch_from =
      Clock::now() + (b.queued_ids.empty() ? Clock::duration::zero() : b.liveness_limit());
  while (!stop) {
    const auto wait = std::max(Clock::duration::zero(), next_beat - Clock::now());
    zmq::pollitem_t items[] = {{b.workers_socket.handle(), 0, ZMQ_POLLIN, 0},
                               {b.api_socket.handle(), 0, ZMQ_POLLIN, 0},
                               {zap ? zap->handle() : nullptr, 0, ZMQ_POLLIN, 0}};
    try {
      zmq::poll(items, zap ? 3 : 2, std::chrono::duration_cast<std::chrono::milliseconds>(wait));
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR) throw;
      continue;
    }
    if (zap && (items[2].revents & ZMQ_POLLIN)) b.on_zap(*zap);
    if (items[0].revents & ZMQ_POLLIN) b.read_worker_messages();
    if (items[1].revents & ZMQ_POLLIN) {
      for (;;) {
        auto frames = worker::receive_multipart(b.api_socket);
        if (frames.empty()) break;
        b.on_api_frames(std::move(frames));
      }
    }
    auto silent = b.silent_workers();
    if (!silent.empty()) {
      // This process may itself have been held up (a slow store commit, a crowded machine):
      // read what the workers sent meanwhile before judging any of them silent.
      b.read_worker_messages();
      silent = b.silent_workers();
    }
    for (const auto& id : silent) b.lose_worker(id, "no heartbeat");
    const auto now = Clock::now();
    if (now >= dispatch_from) b.dispatch();
    if (now >= next_beat) {
      std::vector<std::string> unreachable;
      for (const auto& [id, w] : b.workers) {
        if (!b.send_to_worker(id, proto::Heartbeat{"coordinator", {}, ""}))
          unreachable.push_back(id);
      }
      for (const auto& id : unreachable) b.lose_worker(id, "unreachable");
      next_beat = now + interval;
    }
  }
  spdlog::info("coordinator: stopping with {} job(s) queued and {} running", b.queued_ids.size(),
               b.running.size());
}

}  // namespace tcopt::coordinator
