// Paths no other test took (issue 33): a job naming a case its worker was never sent, and the
// client commands with no coordinator to answer them.

#include <gtest/gtest.h>

#include <zmq.hpp>

#include <chrono>
#include <fstream>
#include <optional>

#include "common/util/child_process.h"
#include "proto/case_hash.h"
#include "proto/codec.h"
#include "proto/protocol.h"
#include "tests/service/service_fixture.h"

namespace tcopt {
namespace {

using test_support::run_tcopt;

/// The next message a worker sends to the test's ROUTER, with its routing id; nullopt after
/// `timeout_s`.
std::optional<std::pair<std::string, proto::Message>> next_message(zmq::socket_t& router,
                                                                   double timeout_s) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(int(timeout_s * 1000));
  while (std::chrono::steady_clock::now() < deadline) {
    zmq::pollitem_t item{router.handle(), 0, ZMQ_POLLIN, 0};
    zmq::poll(&item, 1, std::chrono::milliseconds(100));
    if (!(item.revents & ZMQ_POLLIN)) continue;
    zmq::message_t routing, body;
    (void)router.recv(routing);
    (void)router.recv(body);
    return std::make_pair(routing.to_string(), proto::decode(body.to_string_view()));
  }
  return std::nullopt;
}

/// The worker's next Result (its heartbeats and announcements passed over).
std::optional<proto::Result> next_result(zmq::socket_t& router, double timeout_s) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(int(timeout_s * 1000));
  while (std::chrono::steady_clock::now() < deadline) {
    auto m = next_message(router, 1.0);
    if (m && std::holds_alternative<proto::Result>(m->second)) {
      return std::get<proto::Result>(m->second);
    }
  }
  return std::nullopt;
}

void send_job(zmq::socket_t& router, const std::string& routing, const proto::Job& job) {
  router.send(zmq::buffer(routing), zmq::send_flags::sndmore);
  router.send(zmq::buffer(proto::encode(job)));
}

// A coordinator (here the test's ROUTER) that sends a job with only the hash of a case it
// never sent: the worker answers invalid_input saying so, with the job's id and token, and
// goes on to evaluate the next job, whose case comes with it.
TEST(UntestedPaths, JobForACaseTheWorkerDoesNotKnowIsAnsweredInvalid) {
  const auto dir = test_support::fresh_dir("untested_unknown_case");
  const std::string endpoint = "ipc://" + (dir / "w.sock").string();
  zmq::context_t context;
  zmq::socket_t router(context, zmq::socket_type::router);
  router.bind(endpoint);
  ChildProcess worker(
      {TCOPT_BINARY, "worker", "--connect", endpoint, "--heartbeat-s", "0.1", "--liveness", "20"},
      (dir / "worker.log").string());
  std::string routing;
  for (int i = 0; i < 200 && routing.empty(); ++i) {
    auto m = next_message(router, 1.0);
    if (m && std::holds_alternative<proto::Ready>(m->second)) routing = m->first;
  }
  ASSERT_FALSE(routing.empty()) << test_support::read_text(dir / "worker.log");
  const std::string token_a(proto::kTokenLength, 'a'), token_b(proto::kTokenLength, 'b');
  nlohmann::json c = test_support::slow_case(0.0);
  const std::string unknown(64, 'e');
  ASSERT_NE(proto::case_hash(c), unknown);
  send_job(router, routing, proto::Job{"j-unknown", unknown, std::nullopt, {1.0, 2.0}, token_a});
  const auto refused = next_result(router, 20.0);
  ASSERT_TRUE(refused.has_value()) << test_support::read_text(dir / "worker.log");
  EXPECT_EQ(refused->job_id, "j-unknown");
  EXPECT_EQ(refused->token, token_a);
  EXPECT_EQ(refused->outcome.status, sim::RunStatus::kInvalidInput);
  EXPECT_EQ(refused->outcome.message, "case " + unknown + " was never sent to this worker");
  EXPECT_TRUE(refused->outcome.qf.empty());
  // Still serving: a job with its case is evaluated (the quadratic: the sum of the squares).
  const auto a = test_support::paper_coefficients();
  send_job(router, routing, proto::Job{"j-known", proto::case_hash(c), c, a, token_b});
  const auto done = next_result(router, 20.0);
  ASSERT_TRUE(done.has_value()) << test_support::read_text(dir / "worker.log");
  EXPECT_EQ(done->job_id, "j-known");
  ASSERT_EQ(done->outcome.status, sim::RunStatus::kOk) << done->outcome.message;
  EXPECT_EQ(done->outcome.qf.at("QF7"), a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3]);
  EXPECT_TRUE(worker.running());
}

// submit, status and results with nothing listening at --to: each gives up after its
// --timeout-s with exit code 1 and a message naming the endpoint, never hangs or crashes.
TEST(UntestedPaths, ClientCommandsWithoutACoordinatorFailNamingTheEndpoint) {
  const auto dir = test_support::fresh_dir("untested_no_coordinator");
  const std::string endpoint = "ipc://" + (dir / "nobody.sock").string();
  const auto case_file = dir / "case.json";
  std::ofstream(case_file) << test_support::slow_case(0.0).dump();
  const std::string to = " --to " + endpoint + " --timeout-s 1";
  for (const std::string& command :
       {"submit " + case_file.string() + " --grid -0.3,1.25,-2,1.1" + to, "status 1" + to,
        "status 0" + to, "results 1" + to}) {
    const auto run = run_tcopt(command);
    EXPECT_EQ(run.exit_code, 1) << command << ": " << run.output;
    EXPECT_NE(
        run.output.find("tcopt: error: no reply from the coordinator at " + endpoint + " within 1"),
        std::string::npos)
        << command << ": " << run.output;
  }
}

}  // namespace
}  // namespace tcopt
