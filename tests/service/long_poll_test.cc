// Results requests the coordinator holds open (long poll, ResultsRequest::wait_s): answered
// as soon as the campaign has something new, at the end of their wait otherwise.
#include <gtest/gtest.h>

#include <chrono>
#include <future>

#include "proto/protocol.h"
#include "tests/service/service_fixture.h"

namespace tcopt {
namespace {

using test_support::ServiceUnderTest;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

proto::SubmitRequest one_job(const nlohmann::json& case_content) {
  proto::SubmitRequest r;
  r.case_content = case_content;
  r.coefficient_sets = {test_support::paper_coefficients()};
  return r;
}

TEST(LongPoll, HeldRequestIsAnsweredWhenTheResultCommits) {
  ServiceUnderTest service("long_poll_result");
  service.start_coordinator();
  auto client = service.client();
  const auto campaign = client->submit(one_job(test_support::slow_case(0.0))).campaign;

  // No worker: nothing can come, so the request is held for its whole wait and comes back
  // empty, not complete.
  const auto asked = Clock::now();
  const auto empty = client->results(campaign, 0, 0.3);
  EXPECT_GE(seconds_since(asked), 0.3);
  EXPECT_TRUE(empty.results.empty());
  EXPECT_FALSE(empty.complete);

  // Held with the longest wait while a worker joins: answered with the result, long before
  // the wait is up.
  auto held = std::async(std::launch::async, [&] {
    auto other = service.client();
    const auto t = Clock::now();
    auto reply = other->results(campaign, 0, proto::kMaxResultsWaitS);
    return std::pair{seconds_since(t), reply};
  });
  service.start_worker();
  const auto [took_s, reply] = held.get();
  EXPECT_EQ(client->status(0).held_requests, 0);
  ASSERT_EQ(reply.results.size(), 1u);
  EXPECT_TRUE(reply.complete);
  EXPECT_EQ(reply.results.front().outcome.status, sim::RunStatus::kOk);
  EXPECT_LT(took_s, 0.9 * proto::kMaxResultsWaitS);

  // A campaign with nothing to come is answered at once, whatever the wait.
  const auto again = Clock::now();
  const auto done = client->results(campaign, reply.next_seq, proto::kMaxResultsWaitS);
  EXPECT_TRUE(done.complete);
  EXPECT_TRUE(done.results.empty());
  EXPECT_LT(seconds_since(again), 0.9 * proto::kMaxResultsWaitS);
}

TEST(LongPoll, HeldRequestIsAnsweredWhenTheCampaignIsCancelled) {
  ServiceUnderTest service("long_poll_cancel");
  service.start_coordinator();
  auto client = service.client();
  const auto campaign = client->submit(one_job(test_support::slow_case(0.0))).campaign;
  auto held = std::async(std::launch::async, [&] {
    auto other = service.client();
    const auto t = Clock::now();
    auto reply = other->results(campaign, 0, proto::kMaxResultsWaitS);
    return std::pair{seconds_since(t), reply};
  });
  // Cancelled once the coordinator holds the request.
  ASSERT_TRUE(test_support::wait_until([&] { return client->status(0).held_requests == 1; }, 5.0));
  EXPECT_EQ(client->cancel(campaign).cancelled, 1);
  const auto [took_s, reply] = held.get();
  EXPECT_TRUE(reply.complete);
  EXPECT_TRUE(reply.results.empty());
  EXPECT_LT(took_s, 0.9 * proto::kMaxResultsWaitS);
}

TEST(LongPoll, UnknownCampaignIsRefusedAtOnce) {
  ServiceUnderTest service("long_poll_unknown");
  service.start_coordinator();
  auto client = service.client();
  const auto t = Clock::now();
  try {
    client->results(999, 0, proto::kMaxResultsWaitS);
    FAIL() << "an unknown campaign was answered";
  } catch (const coordinator::ServiceError& e) {
    EXPECT_EQ(e.code(), proto::error_code::kNotFound);
  }
  EXPECT_LT(seconds_since(t), 0.9 * proto::kMaxResultsWaitS);
}

}  // namespace
}  // namespace tcopt
