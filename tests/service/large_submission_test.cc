// Submissions larger than one message (docs/protocol.md, "Large submissions"): split by the
// client into parts under the limit, one campaign in the submission's order, a repeated part
// adding nothing, a campaign with parts missing visibly incomplete; through a real
// coordinator and worker with synthetic jobs.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>

#include "client/submission_parts.h"
#include "common/util/input_error.h"
#include "proto/codec.h"
#include "tests/service/service_fixture.h"

namespace tcopt {
namespace {

using test_support::ServiceUnderTest;
using Parts = std::vector<std::variant<proto::SubmitRequest, proto::SubmitPart>>;

/// The synthetic quadratic: QF7 = sum of the squared coefficients, at no cost.
nlohmann::json free_case() {
  nlohmann::json c = read_json_file(test_support::source_path("cases/paper-route.json"));
  c["synthetic"] = {{"problem", "quadratic"}, {"cost_s", 0.0}};
  return c;
}

/// `n` distinct sets of 4 coefficients with full-length digits (about 80 bytes each).
std::vector<std::vector<double>> distinct_sets(int n, double salt = 0.0) {
  std::vector<std::vector<double>> sets;
  sets.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double x = (i + 1) / 3.0 + salt;
    sets.push_back({-0.27777777777777779 + 1e-7 * x, 1.25 + x / 7.0, -2.0 - x / 11.0, x / 13.0});
  }
  return sets;
}

double quadratic(const std::vector<double>& a) {
  double f = 0.0;
  for (double v : a) f += v * v;
  return f;
}

std::vector<std::vector<double>> sets_of(const Parts& parts) {
  std::vector<std::vector<double>> all;
  for (const auto& m : parts) {
    const auto& sets = std::holds_alternative<proto::SubmitRequest>(m)
                           ? std::get<proto::SubmitRequest>(m).coefficient_sets
                           : std::get<proto::SubmitPart>(m).coefficient_sets;
    all.insert(all.end(), sets.begin(), sets.end());
  }
  return all;
}

/// Every result once, result i for set i bit for bit, with the quadratic's value.
void expect_every_set_once_in_order(const std::vector<proto::CampaignResult>& results,
                                    const std::vector<std::vector<double>>& sets) {
  ASSERT_EQ(results.size(), sets.size());
  std::vector<bool> seen(sets.size(), false);
  int wrong = 0;
  for (const auto& r : results) {
    ASSERT_GE(r.index, 0);
    ASSERT_LT(r.index, static_cast<std::int64_t>(sets.size()));
    const auto i = static_cast<std::size_t>(r.index);
    EXPECT_FALSE(seen[i]) << "index " << i << " twice";
    seen[i] = true;
    if (r.coefficients != sets[i] || r.outcome.qf.at("QF7") != quadratic(sets[i])) ++wrong;
  }
  EXPECT_EQ(wrong, 0) << "results whose coefficients or QF7 are not their set's";
}

TEST(LargeSubmission, SplitKeepsEverySetInOrderUnderTheLimit) {
  proto::SubmitRequest r;
  r.case_content = free_case();
  r.idempotency_key = "s-split";
  r.priority = 5;
  r.coefficient_sets = distinct_sets(500);
  for (int i = 0; i < 500; ++i) {
    r.bounds.push_back(i % 3 ? std::optional<proto::Bound>{} : proto::Bound{"QF7", i / 7.0});
  }
  const std::size_t case_bytes = r.case_content.dump().size();
  const std::size_t limit = case_bytes + 4000;
  const Parts parts = coordinator::split_submission(r, limit);
  ASSERT_GT(parts.size(), 5u);
  EXPECT_EQ(std::get<proto::SubmitRequest>(parts.front()).parts,
            static_cast<std::int64_t>(parts.size()));
  std::vector<std::optional<proto::Bound>> bounds;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    auto message = parts[k];
    // As sent: a later part names the campaign the first reply gave (at most 2^53).
    if (auto* p = std::get_if<proto::SubmitPart>(&message)) p->campaign = std::int64_t{1} << 53;
    const std::string text = std::visit([](const auto& m) { return proto::encode(m); }, message);
    EXPECT_LE(text.size(), limit) << "part " << k;
    EXPECT_NO_THROW(proto::decode(text)) << "part " << k;
    if (k + 1 < parts.size()) EXPECT_GT(text.size(), limit - 600) << "part " << k << " not full";
    if (k == 0) {
      const auto& first = std::get<proto::SubmitRequest>(parts[k]);
      bounds.insert(bounds.end(), first.bounds.begin(), first.bounds.end());
      continue;
    }
    const auto& p = std::get<proto::SubmitPart>(parts[k]);
    EXPECT_EQ(p.part, static_cast<std::int64_t>(k));
    EXPECT_EQ(p.idempotency_key, "s-split");
    EXPECT_EQ(p.priority, 5);
    // Parts after the first carry no case: they hold more sets.
    EXPECT_GT(p.coefficient_sets.size(),
              std::get<proto::SubmitRequest>(parts[0]).coefficient_sets.size())
        << "part " << k;
    bounds.insert(bounds.end(), p.bounds.begin(), p.bounds.end());
  }
  EXPECT_EQ(sets_of(parts), r.coefficient_sets);
  EXPECT_EQ(bounds, r.bounds);
  // Small enough: the request itself, unchanged; a set that cannot fit: refused.
  r.coefficient_sets.resize(3);
  r.bounds.resize(3);
  EXPECT_EQ(coordinator::split_submission(r).size(), 1u);
  EXPECT_THROW(coordinator::split_submission(r, case_bytes), InputError);
  // More sets than a campaign takes: refused before anything is sent.
  r.coefficient_sets.assign(proto::kMaxJobsPerCampaign + 1, {0.1, 0.2, 0.3, 0.4});
  r.bounds.clear();
  EXPECT_THROW(coordinator::split_submission(r), InputError);
}

// 100,000 zero-cost sets (7.8 MB of JSON) through `submit`, a coordinator and a worker: one
// campaign of 100,000 jobs, each result once and for its own set.
TEST(LargeSubmission, HundredThousandSetsAreOneCampaign) {
  ServiceUnderTest service("large_submission_100k");
  service.start_coordinator({"--log-level", "warn"});
  service.start_worker({"--threads", "8", "--log-level", "warn"});
  ASSERT_TRUE(service.wait_for_workers(1, 30.0));
  auto client = service.client(60.0);
  proto::SubmitRequest request;
  request.case_content = free_case();
  request.coefficient_sets = distinct_sets(static_cast<int>(proto::kMaxJobsPerCampaign));
  ASSERT_GT(proto::encode(request).size(), 7 * proto::kMaxMessageBytes);
  const auto start = std::chrono::steady_clock::now();
  const auto submitted = client->submit(request);
  const auto in = std::chrono::steady_clock::now();
  EXPECT_EQ(submitted.jobs, 100000);
  const auto results = client->wait_for_results(submitted.campaign, 850.0);
  const auto done = std::chrono::steady_clock::now();
  expect_every_set_once_in_order(results, request.coefficient_sets);
  const auto status = client->status(submitted.campaign);
  EXPECT_EQ(status.total, 100000);
  EXPECT_EQ(status.done, 100000);
  EXPECT_GE(status.parts, 8);
  EXPECT_EQ(status.parts_received, status.parts);
  std::printf("100000 sets in %lld parts: submitted in %.2f s, all results in %.2f s\n",
              static_cast<long long>(status.parts),
              std::chrono::duration<double>(in - start).count(),
              std::chrono::duration<double>(done - start).count());
}

// The parts as a client sends them, one by one: missing parts leave the campaign incomplete
// even with every arrived job done; a repeated part adds nothing; a hostile part (out of
// order, other sets, another key, beyond the parts) is refused naming the field.
TEST(LargeSubmission, PartsAreIdempotentAndACampaignWaitsForItsLastPart) {
  ServiceUnderTest service("large_submission_parts");
  service.start_coordinator();
  service.start_worker();
  ASSERT_TRUE(service.wait_for_workers(1, 30.0));
  auto client = service.client(10.0);
  proto::SubmitRequest request;
  request.case_content = free_case();
  request.idempotency_key = "s-parts-test";
  request.coefficient_sets = distinct_sets(300);
  Parts parts = coordinator::split_submission(request, request.case_content.dump().size() + 6000);
  ASSERT_GE(parts.size(), 4u);
  auto send = [&](std::size_t k) {
    if (k == 0) return client->submit(std::get<proto::SubmitRequest>(parts[0]));
    return std::get<proto::SubmitReply>(client->request(std::get<proto::SubmitPart>(parts[k])));
  };
  const auto first = send(0);
  for (std::size_t k = 1; k < parts.size(); ++k) {
    std::get<proto::SubmitPart>(parts[k]).campaign = first.campaign;
  }
  // Part 2 before part 1: refused, nothing added.
  auto refusal = [&](const proto::SubmitPart& p) {
    try {
      client->request(p);
    } catch (const coordinator::ServiceError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal(std::get<proto::SubmitPart>(parts[2])).find("comes before part 1"),
            std::string::npos);
  const auto one = send(1);
  const auto repeated = send(1);  // a retry whose reply was lost
  EXPECT_EQ(repeated.jobs, one.jobs);
  auto status = client->status(first.campaign);
  const std::int64_t arrived = first.jobs + one.jobs;
  EXPECT_EQ(status.total, arrived);
  EXPECT_EQ(status.parts, static_cast<std::int64_t>(parts.size()));
  EXPECT_EQ(status.parts_received, 2);
  // Every arrived job done, and still not complete: parts are missing.
  ASSERT_TRUE(test_support::wait_until(
      [&] { return client->status(first.campaign).done == arrived; }, 60.0));
  EXPECT_FALSE(client->results(first.campaign, 0).complete);
  proto::SubmitPart other = std::get<proto::SubmitPart>(parts[1]);
  other.coefficient_sets.front().front() += 1.0;
  EXPECT_NE(refusal(other).find("part: part 1 of campaign"), std::string::npos);
  proto::SubmitPart thief = std::get<proto::SubmitPart>(parts[2]);
  thief.idempotency_key = "s-not-the-key";
  EXPECT_NE(refusal(thief).find("idempotency_key: 's-not-the-key' is not the key"),
            std::string::npos);
  proto::SubmitPart beyond = std::get<proto::SubmitPart>(parts[1]);
  beyond.part = static_cast<std::int64_t>(parts.size());
  EXPECT_NE(refusal(beyond).find("is not a part of campaign"), std::string::npos);
  proto::SubmitPart wider = std::get<proto::SubmitPart>(parts[2]);
  for (auto& s : wider.coefficient_sets) s.push_back(1.0);
  EXPECT_NE(refusal(wider).find("coefficients, the first part's sets have 4"), std::string::npos);
  // The rest, the whole submission again (a client retrying from the start), and then the
  // campaign completes with every set once, in order.
  for (std::size_t k = 2; k < parts.size(); ++k) send(k);
  for (std::size_t k = 0; k < parts.size(); ++k) send(k);
  const auto results = client->wait_for_results(first.campaign, 60.0);
  expect_every_set_once_in_order(results, request.coefficient_sets);
  status = client->status(first.campaign);
  EXPECT_EQ(status.total, 300);
  EXPECT_EQ(status.parts_received, status.parts);
}

// The commands the issue met it with: `tcopt submit --sets` and `tcopt sweep --sets --to` with
// 30,000 sets (2.5 MB, refused before as one message) make one campaign of 30,000 jobs.
TEST(LargeSubmission, SubmitAndSweepCommandsTakeThirtyThousandSets) {
  ServiceUnderTest service("large_submission_commands");
  service.start_coordinator({"--log-level", "warn"});
  service.start_worker({"--threads", "8", "--log-level", "warn"});
  ASSERT_TRUE(service.wait_for_workers(1, 30.0));
  const auto sets = distinct_sets(30000, 0.75);
  const auto sets_file = service.dir() / "sets.json";
  std::ofstream(sets_file) << nlohmann::json(sets).dump();
  const auto case_file = service.dir() / "case.json";
  std::ofstream(case_file) << free_case().dump();
  const auto submit =
      test_support::run_tcopt("submit " + case_file.string() + " --sets " + sets_file.string() +
                              " --to " + service.api_endpoint());
  ASSERT_EQ(submit.exit_code, 0) << submit.output;
  // The reply's JSON line (stderr's log lines, if any, around it).
  const std::size_t begin = submit.output.find("{\"campaign\"");
  ASSERT_NE(begin, std::string::npos) << submit.output;
  const std::size_t end = submit.output.find('}', begin);
  const auto reply =
      std::get<proto::SubmitReply>(proto::decode(submit.output.substr(begin, end - begin + 1)));
  EXPECT_EQ(reply.jobs, 30000);
  auto client = service.client(30.0);
  const auto status = client->status(reply.campaign);
  EXPECT_EQ(status.total, 30000);
  EXPECT_GT(status.parts, 1);
  expect_every_set_once_in_order(client->wait_for_results(reply.campaign, 600.0), sets);
  const auto out = service.dir() / "sweep";
  const auto sweep =
      test_support::run_tcopt("sweep " + case_file.string() + " --sets " + sets_file.string() +
                              " --to " + service.api_endpoint() + " --out " + out.string());
  ASSERT_EQ(sweep.exit_code, 0) << sweep.output;
  std::ifstream csv(out / "results.csv");
  std::string line;
  int rows = -1;  // the header
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 30000);
}

}  // namespace
}  // namespace tcopt
