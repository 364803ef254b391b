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

/// What two clients got back: A submitted 30 jobs, then B 3 at `b_priority`, while no
/// worker was connected; then one worker with one thread and no prefetch ran them one at a
/// time, so completion order (seq) is dispatch order.
struct TwoClientRun {
  std::vector<proto::CampaignResult> a, b;
};

TwoClientRun run_two_clients(const std::string& name, int b_priority) {
  ServiceUnderTest s(name);
  s.start_coordinator({"--prefetch", "0"});
  auto a = s.client(10.0);
  auto b = s.client(10.0);
  proto::SubmitRequest long_one;
  long_one.case_content = synthetic_case();
  for (int i = 0; i < 30; ++i) long_one.coefficient_sets.push_back(paper_coefficients(1e-3 * i));
  proto::SubmitRequest short_one;
  short_one.case_content = synthetic_case();
  short_one.priority = b_priority;
  for (int i = 0; i < 3; ++i)
    short_one.coefficient_sets.push_back(paper_coefficients(-1e-3 * (i + 1)));
  const auto campaign_a = a->submit(long_one).campaign;
  const auto campaign_b = b->submit(short_one).campaign;
  s.start_worker({"--threads", "1"});
  TwoClientRun run{a->wait_for_results(campaign_a, 120.0), b->wait_for_results(campaign_b, 120.0)};
  EXPECT_EQ(run.a.size(), 30u);
  EXPECT_EQ(run.b.size(), 3u);
  return run;
}

// B's jobs, at the same priority, must be among the first 6 dispatched (first-come
// first-served would put them at 31-33).
TEST(FairShare, SecondClientsSubmissionStartsWithinAFewJobs) {
  const TwoClientRun run = run_two_clients("fair_share", 0);
  ASSERT_EQ(run.b.size(), 3u);
  std::vector<std::int64_t> seqs;  // completion order over both campaigns
  for (const auto& r : run.a) seqs.push_back(r.seq);
  for (const auto& r : run.b) seqs.push_back(r.seq);
  std::sort(seqs.begin(), seqs.end());
  for (const auto& r : run.b) {
    const auto rank = std::find(seqs.begin(), seqs.end(), r.seq) - seqs.begin();
    EXPECT_LT(rank, 6) << "job " << r.index << " of the second client ran " << rank + 1 << "th";
  }
}

// B's jobs at priority 1 must all run before any of A's at the default priority.
TEST(FairShare, HigherPrioritySubmissionRunsFirst) {
  const TwoClientRun run = run_two_clients("priority_share", 1);
  ASSERT_EQ(run.a.size(), 30u);
  ASSERT_EQ(run.b.size(), 3u);
  std::int64_t last_b = 0, first_a = std::numeric_limits<std::int64_t>::max();
  for (const auto& r : run.b) last_b = std::max(last_b, r.seq);
  for (const auto& r : run.a) first_a = std::min(first_a, r.seq);
  EXPECT_LT(last_b, first_a) << "a job of the default-priority campaign ran before the urgent ones";
}

}  // namespace
}  // namespace tcopt
