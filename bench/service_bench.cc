// Evaluation service overhead: a real coordinator and real worker processes on ipc://
// sockets, timed from submission to the last stored result.
//   service_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
// The seed-route sweep takes about 20 x 4.5 s with one worker plus half that with two.
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "client/service_client.h"
#include "common/util/child_process.h"
#include "common/util/json_reader.h"

namespace {

using tcopt::ChildProcess;
using tcopt::coordinator::ServiceClient;

/// A coordinator with `workers` workers in a fresh directory, stopped when destroyed.
struct Service {
  std::filesystem::path dir;
  std::string api;
  std::unique_ptr<ChildProcess> coordinator;
  std::vector<std::unique_ptr<ChildProcess>> workers;

  explicit Service(int n) {
    dir = std::filesystem::temp_directory_path() / ("tcopt_bench_" + std::to_string(getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string w = "ipc://" + (dir / "w.sock").string();
    api = "ipc://" + (dir / "a.sock").string();
    coordinator = std::make_unique<ChildProcess>(
        std::vector<std::string>{TCOPT_BINARY, "coordinator", "--bind", w, "--api", api, "--store",
                                 (dir / "store").string(), "--log-level", "warn"});
    for (int i = 0; i < n; ++i) {
      workers.push_back(std::make_unique<ChildProcess>(
          std::vector<std::string>{TCOPT_BINARY, "worker", "--connect", w, "--log-level", "warn"}));
    }
    ServiceClient client(api, {}, 1.0);
    for (int tries = 0; tries < 500; ++tries) {
      try {
        if (client.status(0).workers == n) return;
      } catch (const std::exception&) {
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    throw std::runtime_error("service did not start");
  }
  ~Service() {
    workers.clear();
    coordinator.reset();
    std::filesystem::remove_all(dir);
  }
};

nlohmann::json seed_case() {
  return tcopt::read_json_file(std::string(TCOPT_SOURCE_DIR) + "/cases/paper-route.json");
}

/// The seed's route simulated over its first 2 m of transition (car body from 50 m to 52 m):
/// the shortest real job, a whole simulation (static equilibrium, integration, QFs) that
/// takes a few tens of milliseconds.
nlohmann::json tiny_case() {
  nlohmann::json c = seed_case();
  c["simulation"] = {{"start_m", 50.0}, {"end_m", 52.0}};
  return c;
}

/// Wall time from submission to the last result of one campaign, and the workers' summed
/// evaluation time.
struct CampaignTiming {
  double wall_s = 0.0;
  double evaluate_s = 0.0;
};

/// Runs one campaign of `jobs` distinct coefficient sets (never seen before: `offset` moves
/// on, so none comes from the store).
CampaignTiming run_campaign(benchmark::State& state, ServiceClient& client, const nlohmann::json& c,
                            int jobs, double& offset) {
  tcopt::proto::SubmitRequest r;
  r.case_content = c;
  for (int i = 0; i < jobs; ++i) {
    offset += 1e-6;
    r.coefficient_sets.push_back({-0.27777777777777779 + offset, 1.25, -2.0, 1.1666666666666667});
  }
  const auto start = std::chrono::steady_clock::now();
  const auto submitted = client.submit(r);
  const auto results = client.wait_for_results(submitted.campaign, 3600.0, 0.002);
  CampaignTiming t;
  t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  int ok = 0;
  for (const auto& result : results) {
    t.evaluate_s += result.evaluate_s;
    ok += result.outcome.status == tcopt::sim::RunStatus::kOk;
  }
  if (ok != jobs) state.SkipWithError("a result is missing or not ok");
  return t;
}

// Coordinator overhead: campaigns of 100 simulations of 2 m each on two workers. jobs_per_s
// is the whole service's rate; busy is the workers' evaluation time over 2 x wall time, so
// 1 - busy is what dispatch, messaging and the durable store commit cost the workers.
void BM_CoordinatorThroughputShortestJobs(benchmark::State& state) {
  constexpr int kJobs = 100;
  Service service(2);
  ServiceClient client(service.api, {}, 30.0);
  double offset = 0.0, evaluate_s = 0.0, wall_s = 0.0;
  for (auto _ : state) {
    const auto t = run_campaign(state, client, tiny_case(), kJobs, offset);
    state.SetIterationTime(t.wall_s);
    evaluate_s += t.evaluate_s;
    wall_s += t.wall_s;
  }
  state.counters["jobs_per_s"] = kJobs * state.iterations() / wall_s;
  state.counters["evaluate_ms_per_job"] = 1e3 * evaluate_s / (kJobs * state.iterations());
  state.counters["busy"] = evaluate_s / (2.0 * wall_s);
}
BENCHMARK(BM_CoordinatorThroughputShortestJobs)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

// A 20-simulation sweep of the seed's whole route (252.5 m) with one worker, then with two,
// in the same iteration so that the speed-up compares runs under the same machine load.
void BM_SeedRouteSweep20OneThenTwoWorkers(benchmark::State& state) {
  constexpr int kJobs = 20;
  double offset = 0.0;
  for (auto _ : state) {
    CampaignTiming t[2];
    for (int workers = 1; workers <= 2; ++workers) {
      Service service(workers);
      ServiceClient client(service.api, {}, 30.0);
      t[workers - 1] = run_campaign(state, client, seed_case(), kJobs, offset);
    }
    state.SetIterationTime(t[0].wall_s + t[1].wall_s);
    state.counters["wall_1_worker_s"] = t[0].wall_s;
    state.counters["wall_2_workers_s"] = t[1].wall_s;
    state.counters["speed_up"] = t[0].wall_s / t[1].wall_s;
    state.counters["evaluate_s_per_job"] = (t[0].evaluate_s + t[1].evaluate_s) / (2 * kJobs);
  }
}
BENCHMARK(BM_SeedRouteSweep20OneThenTwoWorkers)
    ->UseManualTime()
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace
