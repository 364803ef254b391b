// Fair sharing (docs/service.md, "Scheduling"): the coordinator's queue serves its
// submitters in turn, so a small submission queued behind a large one starts at once.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "coordinator/fair_queue.h"
#include "tests/service/service_fixture.h"

namespace tcopt {
namespace {

using coordinator::FairQueue;
using coordinator::QueuedJob;
using test_support::paper_coefficients;
using test_support::ServiceUnderTest;

QueuedJob job(std::int64_t id, int priority = 0) {
  QueuedJob j;
  j.id = id;
  j.priority = priority;
  return j;
}

std::vector<std::int64_t> drain(FairQueue& q, const std::function<bool(std::int64_t)>& live) {
  std::vector<std::int64_t> order;
  while (auto j = q.pop(live)) order.push_back(j->id);
  return order;
}

const auto kAll = [](std::int64_t) { return true; };

TEST(FairQueue, ServesLanesInTurnEachInOrder) {
  FairQueue q;
  for (int i = 1; i <= 5; ++i) q.push_back("a", job(i));
  q.push_back("b", job(11));
  q.push_back("b", job(12));
  q.push_back("c", job(21));
  EXPECT_EQ(drain(q, kAll), (std::vector<std::int64_t>{1, 11, 21, 2, 12, 3, 4, 5}));
  EXPECT_TRUE(q.empty());
}

TEST(FairQueue, TakenBackJobsGoFirstAndDeadOnesAreSkipped) {
  FairQueue q;
  q.push_back("a", job(1));
  q.push_back("a", job(2));
  q.push_back("b", job(11));
  q.push_front("c", job(99));  // a job taken back from a lost worker: served next
  q.push_front("a", job(7));   // first in its lane
  ASSERT_TRUE(q.take(11).has_value());
  EXPECT_FALSE(q.take(11).has_value());
  EXPECT_EQ(drain(q, [](std::int64_t id) { return id != 2; }),
            (std::vector<std::int64_t>{99, 7, 1}));
  EXPECT_TRUE(q.empty());
}

TEST(FairQueue, HigherPriorityFirstEqualPrioritiesShareInTurn) {
  FairQueue q;
  for (int i = 1; i <= 3; ++i) q.push_back("a", job(i));  // priority 0
  q.push_back("b", job(11, -1));
  q.push_back("b", job(12, -1));
  q.push_back("c", job(21, 5));
  q.push_back("d", job(31, 5));
  q.push_back("c", job(22, 5));
  q.push_back("a", job(41, 5));  // the same submitter at another priority: a lane of its own
  q.push_front("b", job(13, -1));
  EXPECT_EQ(drain(q, kAll), (std::vector<std::int64_t>{21, 31, 41, 22, 1, 2, 3, 13, 11, 12}));
  EXPECT_TRUE(q.empty());
}

TEST(FairQueue, TakingTheLastJobOfAPriorityLeavesTheOthersServed) {
  FairQueue q;
  q.push_back("a", job(1, 2));
  q.push_back("b", job(2, 2));
  q.push_back("a", job(3));
  ASSERT_TRUE(q.take(1).has_value());
  ASSERT_TRUE(q.take(2).has_value());
  EXPECT_FALSE(q.empty());
  EXPECT_EQ(drain(q, kAll), (std::vector<std::int64_t>{3}));
  EXPECT_TRUE(q.empty());
}

nlohmann::json synthetic_case() {
  nlohmann::json c = read_json_file(test_support::source_path("cases/paper-route.json"));
  c["synthetic"] = {{"problem", "quadratic"}, {"cost_s", 0.0}};
  return c;
}

// Client A queues 30 jobs, then client B 3, while no worker is connected; then one worker
// with one thread and no prefetch runs them one at a time, so completion order is dispatch
// order. B's jobs must be among the first 6 dispatched (first-come first-served would put
// them at 31-33).
TEST(FairShare, SecondClientsSubmissionStartsWithinAFewJobs) {
  ServiceUnderTest s("fair_share");
  s.start_coordinator({"--prefetch", "0"});
  auto a = s.client(10.0);
  auto b = s.client(10.0);
  proto::SubmitRequest long_one;
  long_one.case_content = synthetic_case();
  for (int i = 0; i < 30; ++i) long_one.coefficient_sets.push_back(paper_coefficients(1e-3 * i));
  proto::SubmitRequest short_one;
  short_one.case_content = synthetic_case();
  for (int i = 0; i < 3; ++i)
    short_one.coefficient_sets.push_back(paper_coefficients(-1e-3 * (i + 1)));
  const auto campaign_a = a->submit(long_one).campaign;
  const auto campaign_b = b->submit(short_one).campaign;
  s.start_worker({"--threads", "1"});
  const auto results_a = a->wait_for_results(campaign_a, 120.0);
  const auto results_b = b->wait_for_results(campaign_b, 120.0);
  ASSERT_EQ(results_a.size(), 30u);
  ASSERT_EQ(results_b.size(), 3u);
  std::vector<std::int64_t> seqs;  // completion order over both campaigns
  for (const auto& r : results_a) seqs.push_back(r.seq);
  for (const auto& r : results_b) seqs.push_back(r.seq);
  std::sort(seqs.begin(), seqs.end());
  for (const auto& r : results_b) {
    const auto rank = std::find(seqs.begin(), seqs.end(), r.seq) - seqs.begin();
    EXPECT_LT(rank, 6) << "job " << r.index << " of the second client ran " << rank + 1 << "th";
  }
}

// Client A queues 30 jobs at the default priority, then client B 3 at priority 1, while no
// worker is connected; one worker running one job at a time must run B's three first.
TEST(FairShare, HigherPrioritySubmissionRunsFirst) {
  ServiceUnderTest s("priority_share");
  s.start_coordinator({"--prefetch", "0"});
  auto a = s.client(10.0);
  auto b = s.client(10.0);
  proto::SubmitRequest long_one;
  long_one.case_content = synthetic_case();
  for (int i = 0; i < 30; ++i) long_one.coefficient_sets.push_back(paper_coefficients(1e-3 * i));
  proto::SubmitRequest urgent;
  urgent.case_content = synthetic_case();
  urgent.priority = 1;
  for (int i = 0; i < 3; ++i)
    urgent.coefficient_sets.push_back(paper_coefficients(-1e-3 * (i + 1)));
  const auto campaign_a = a->submit(long_one).campaign;
  const auto campaign_b = b->submit(urgent).campaign;
  s.start_worker({"--threads", "1"});
  const auto results_a = a->wait_for_results(campaign_a, 120.0);
  const auto results_b = b->wait_for_results(campaign_b, 120.0);
  ASSERT_EQ(results_a.size(), 30u);
  ASSERT_EQ(results_b.size(), 3u);
  std::int64_t last_b = 0, first_a = std::numeric_limits<std::int64_t>::max();
  for (const auto& r : results_b) last_b = std::max(last_b, r.seq);
  for (const auto& r : results_a) first_a = std::min(first_a, r.seq);
  EXPECT_LT(last_b, first_a) << "a job of the default-priority campaign ran before the urgent ones";
}

}  // namespace
}  // namespace tcopt
