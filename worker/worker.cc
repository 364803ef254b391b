#include "worker/worker.h"

#include <pthread.h>
#include <sched.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "common/util/input_error.h"
#include "proto/codec.h"
#include "proto/protocol.h"
#include "transport/zmq_setup.h"

namespace tcopt::worker {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

int milliseconds(double seconds) { return static_cast<int>(std::lround(seconds * 1000.0)); }

std::string default_worker_id() {
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  std::string id = std::string("w-") + host + "-" + std::to_string(getpid());
  for (char& c : id) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
    if (!ok) c = '_';
  }
  return id.substr(0, proto::kMaxIdLength);
}

}  // namespace

void WorkerOptions::validate() const {
  if (connect.empty()) throw InputError("connect", "must name the coordinator's endpoint");
  if (threads < 1 || threads > proto::kMaxSlots) {
    throw InputError("threads", std::to_string(threads) + " is outside [1, 256]");
  }
  require_in_range("heartbeat_interval_s", heartbeat_interval_s, 0.01, 60.0);
  if (liveness < 2 || liveness > 100) {
    throw InputError("liveness", std::to_string(liveness) + " is outside [2, 100]");
  }
  require_in_range("reconnect_initial_s", reconnect_initial_s, 0.01, 60.0);
  require_in_range("reconnect_max_s", reconnect_max_s, reconnect_initial_s, 600.0);
  if (worker_id.size() > proto::kMaxIdLength) {
    throw InputError("worker_id", "is longer than 64 characters");
  }
  if (!transport::is_local_endpoint(connect) && !keys.enabled) {
    spdlog::warn("worker: connecting to {} without CURVE keys: traffic is not encrypted", connect);
  }
}

struct Worker::Impl {
  WorkerOptions options;
  std::unique_ptr<evaluation::JobEvaluator> evaluator;
  std::string id;
  zmq::context_t context{1};
  std::string results_endpoint;

  // Jobs waiting for a compute thread.
  std::mutex mutex;
  std::condition_variable wake;
  std::deque<proto::Job> pending;
  bool stopping = false;
  std::vector<std::thread> threads;

  // Socket thread only. Every job received and whose result has not yet been handed to the
  // socket: what heartbeats report, so the coordinator can adopt them after its restart and
  // re-queue the ones missing. A job leaves only when its result is on the socket, so a
  // heartbeat never omits a job whose result is still to come.
  std::map<std::string, std::string> held;  // job id -> its dispatch token
  std::string last_job;                     // id of the last job received
  // Results (job id, message) the socket could not take yet, oldest first.
  std::deque<std::pair<std::string, std::string>> outbox;
  Clock::time_point last_announce{};

  // Cases this worker has been sent, by content hash (valid across reconnections), each
  // prepared once for all its jobs (JobEvaluator::prepare).
  using Prepared = std::shared_ptr<const evaluation::PreparedCase>;
  std::map<std::string, Prepared> cases;
  std::map<std::string, Prepared> job_cases;  // by job id

  void compute_loop() {
    // Computation must not delay the socket thread's heartbeats on a crowded machine.
    sched_param batch{};
    pthread_setschedparam(pthread_self(), SCHED_BATCH, &batch);
    zmq::socket_t out(context, zmq::socket_type::push);
    out.set(zmq::sockopt::linger, 0);
    out.connect(results_endpoint);
    for (;;) {
      proto::Job job;
      Prepared case_content;
      {
        std::unique_lock lock(mutex);
        wake.wait(lock, [&] { return stopping || !pending.empty(); });
        if (stopping) return;
        job = std::move(pending.front());
        pending.pop_front();
        case_content = job_cases[job.job_id];
        job_cases.erase(job.job_id);
      }
      const auto start = Clock::now();
      proto::Result result;
      result.job_id = job.job_id;
      result.token = job.token;
      result.worker_id = id;
      try {
        result.outcome =
            job.bound ? evaluator->evaluate_bounded(*case_content, job.coefficients, *job.bound)
                      : evaluator->evaluate(*case_content, job.coefficients);
      } catch (const std::exception& e) {
        // A programmer error in the model must not take the worker down with it.
        result.outcome.status = sim::RunStatus::kInvalidInput;
        result.outcome.message = std::string("evaluation failed: ") + e.what();
        spdlog::error("worker {}: job {}: {}", id, job.job_id, e.what());
      }
      result.evaluate_s = seconds_since(start);
      spdlog::debug("worker {}: job {} evaluated in {:.6f} s", id, job.job_id, result.evaluate_s);
      const std::string text = proto::encode(result);
      // [job id, result]. Never block here: after run() has returned nobody reads, and the
      // destructor joins.
      while (!out.send(zmq::buffer(job.job_id),
                       zmq::send_flags::sndmore | zmq::send_flags::dontwait)) {
        std::unique_lock lock(mutex);
        if (wake.wait_for(lock, std::chrono::milliseconds(10), [&] { return stopping; })) return;
      }
      while (!out.send(zmq::buffer(text), zmq::send_flags::dontwait)) {
        std::unique_lock lock(mutex);
        if (wake.wait_for(lock, std::chrono::milliseconds(10), [&] { return stopping; })) return;
      }
    }
  }

  proto::Heartbeat heartbeat() const {
    proto::Heartbeat beat{id, {}, last_job};
    for (const auto& [job, token] : held) {
      if (beat.running.size() == proto::kMaxHeartbeatJobs) break;
      beat.running.push_back({job, token});
    }
    return beat;
  }

  /// Hands results to the socket, oldest first; keeps what it cannot take yet.
  void flush_outbox(zmq::socket_t& socket) {
    while (!outbox.empty()) {
      if (!socket.send(zmq::buffer(outbox.front().second), zmq::send_flags::dontwait)) return;
      held.erase(outbox.front().first);
      outbox.pop_front();
    }
  }

  void send(zmq::socket_t& socket, const proto::Message& m) {
    const std::string text = proto::encode(m);
    // A DEALER queues up to its high-water mark; beyond that the coordinator is gone and
    // the heartbeat deadline will make us reconnect.
    if (!socket.send(zmq::buffer(text), zmq::send_flags::dontwait)) {
      spdlog::warn("worker {}: send queue full, {} not sent", id, proto::type_name(m));
    }
  }

  /// Handles one message from the coordinator. Returns false when the worker must stop.
  bool handle(zmq::socket_t& socket, std::string_view text) {
    proto::Message m;
    try {
      m = proto::decode(text);
    } catch (const proto::ProtocolError& e) {
      spdlog::warn("worker {}: refused a message from the coordinator: {}", id, e.what());
      send(socket, proto::Error{e.code(), e.what()});
      return true;
    }
    if (auto* job = std::get_if<proto::Job>(&m)) {
      Prepared content;
      if (job->case_content) {
        content = evaluator->prepare(std::move(*job->case_content));
        cases[job->case_hash] = content;
        job->case_content.reset();
      } else if (auto it = cases.find(job->case_hash); it != cases.end()) {
        content = it->second;
      }
      if (!content) {
        proto::Result r;
        r.job_id = job->job_id;
        r.token = job->token;
        r.worker_id = id;
        r.outcome.status = sim::RunStatus::kInvalidInput;
        r.outcome.message = "case " + job->case_hash + " was never sent to this worker";
        send(socket, r);
        return true;
      }
      spdlog::debug("worker {}: job {}", id, job->job_id);
      held[job->job_id] = job->token;
      last_job = job->job_id;
      std::lock_guard lock(mutex);
      job_cases[job->job_id] = content;
      pending.push_back(std::move(*job));
      wake.notify_one();
      return true;
    }
    if (auto* error = std::get_if<proto::Error>(&m)) {
      if (error->code == proto::error_code::kUnknownWorker) {
        // Several messages sent before the coordinator knew us are answered this way; one
        // announcement per heartbeat interval is enough.
        if (seconds_since(last_announce) >= options.heartbeat_interval_s) {
          spdlog::info("worker {}: coordinator does not know us; announcing again", id);
          announce(socket);
        }
        return true;
      }
      spdlog::error("worker {}: coordinator says {}: {}", id, error->code, error->message);
      return error->code != proto::error_code::kRefused;
    }
    if (std::holds_alternative<proto::Heartbeat>(m)) return true;
    spdlog::warn("worker {}: unexpected '{}' from the coordinator", id, proto::type_name(m));
    send(socket,
         proto::Error{std::string(proto::error_code::kUnexpected),
                      "a worker does not accept '" + std::string(proto::type_name(m)) + "'"});
    return true;
  }

  /// Ready, then at once the jobs held, so that a coordinator that restarted adopts them
  /// before it dispatches anything to this worker.
  void announce(zmq::socket_t& socket) {
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    send(socket, proto::Ready{id, options.threads, evaluator->model_version(), host, getpid()});
    send(socket, heartbeat());
    last_announce = Clock::now();
  }
};

Worker::Worker(WorkerOptions options, std::unique_ptr<evaluation::JobEvaluator> evaluator)
    : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->options = std::move(options);
  impl_->evaluator = std::move(evaluator);
  impl_->id = impl_->options.worker_id.empty() ? default_worker_id() : impl_->options.worker_id;
}

Worker::~Worker() {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stopping = true;
  }
  impl_->wake.notify_all();
  for (auto& t : impl_->threads) t.join();
}

int Worker::run(const std::atomic<bool>& stop) {
  Impl& w = *impl_;
  const auto& o = w.options;
  w.results_endpoint = "inproc://results-" + w.id;
  zmq::socket_t results(w.context, zmq::socket_type::pull);
  results.set(zmq::sockopt::linger, 0);
  results.bind(w.results_endpoint);
  for (int i = 0; i < o.threads; ++i) w.threads.emplace_back([&w] { w.compute_loop(); });

  const auto interval = std::chrono::duration<double>(o.heartbeat_interval_s);
  spdlog::info("worker {}: {} thread(s), model {}, coordinator {}", w.id, o.threads,
               w.evaluator->model_version(), o.connect);
  // One socket for the worker's life: libzmq reconnects it by itself after a coordinator
  // restart or a network failure (back-off from reconnect_initial_s doubling to
  // reconnect_max_s) and keeps what was queued meanwhile, so results finished while the
  // coordinator was away are delivered when it is back. ZMTP pings from libzmq's I/O thread
  // end a connection whose peer vanished without closing it, which starts a reconnection.
  zmq::socket_t socket(w.context, zmq::socket_type::dealer);
  transport::apply_common_options(socket);
  // No routing id of its own: the coordinator's ROUTER names each connection, so no peer can
  // claim another's. The worker's id travels in its messages instead.
  socket.set(zmq::sockopt::reconnect_ivl, milliseconds(o.reconnect_initial_s));
  socket.set(zmq::sockopt::reconnect_ivl_max, milliseconds(o.reconnect_max_s));
  socket.set(zmq::sockopt::heartbeat_ivl, milliseconds(o.heartbeat_interval_s));
  // At least 10 s, so that a coordinator slowed down on a crowded machine is not cut off.
  socket.set(zmq::sockopt::heartbeat_timeout,
             milliseconds(std::max(10.0, 2.0 * o.liveness * o.heartbeat_interval_s)));
  transport::apply_client_keys(socket, o.keys);
  socket.connect(o.connect);
  w.announce(socket);
  auto last_heard = Clock::now();
  auto next_beat = Clock::now() + std::chrono::duration_cast<Clock::duration>(interval);
  bool silent = false;
  while (!stop) {
    const auto wait = std::max(Clock::duration::zero(), next_beat - Clock::now());
    zmq::pollitem_t items[] = {{socket.handle(), 0, ZMQ_POLLIN, 0},
                               {results.handle(), 0, ZMQ_POLLIN, 0}};
    try {
      zmq::poll(items, 2, std::chrono::duration_cast<std::chrono::milliseconds>(wait));
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR) throw;
      continue;
    }
    if (items[0].revents & ZMQ_POLLIN) {
      for (auto& frame : transport::receive_multipart(socket)) {
        last_heard = Clock::now();
        if (silent) {
          spdlog::info("worker {}: coordinator heard again", w.id);
          silent = false;
        }
        if (!w.handle(socket, frame.to_string_view())) return 1;
      }
    }
    if (items[1].revents & ZMQ_POLLIN) {
      for (auto frames = transport::receive_multipart(results); frames.size() == 2;
           frames = transport::receive_multipart(results)) {
        w.outbox.emplace_back(frames[0].to_string(), frames[1].to_string());
      }
    }
    w.flush_outbox(socket);
    if (Clock::now() >= next_beat) {
      w.send(socket, w.heartbeat());
      next_beat += std::chrono::duration_cast<Clock::duration>(interval);
      if (Clock::now() > next_beat) {
        next_beat = Clock::now() + std::chrono::duration_cast<Clock::duration>(interval);
      }
    }
    // A silent coordinator may have restarted and not know us: announce again, once per
    // liveness period, until it answers (its reply is the sign that it is back).
    if (seconds_since(last_heard) > o.liveness * o.heartbeat_interval_s) {
      if (!silent) {
        spdlog::warn(
            "worker {}: coordinator silent for {:.1f} s; announcing again until it answers", w.id,
            seconds_since(last_heard));
      }
      silent = true;
      w.announce(socket);
      last_heard = Clock::now();
    }
  }
  spdlog::info("worker {}: stopping", w.id);
  return 0;
}

}  // namespace tcopt::worker
