#pragma once
// Starts real coordinator and worker processes on ipc:// sockets in a per-test directory,
// so the service tests run in parallel; every wait is bounded.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "client/service_client.h"
#include "common/util/child_process.h"
#include "common/util/json_reader.h"
#include "tests/support/run_command.h"

namespace tcopt::test_support {

/// The seed's route (cases/paper-route.json) simulated over `length_m` of car-body travel
/// from 50 m, where the transition begins: a real simulation that takes well under a second
/// for a few metres (4 m: about 20 integrator steps, 0.1 s).
inline nlohmann::json route_case(double length_m = 4.0) {
  nlohmann::json c = read_json_file(source_path("cases/paper-route.json"));
  c["simulation"] = {{"start_m", 50.0}, {"end_m", 50.0 + length_m}};
  return c;
}

/// A job of known duration whatever this machine's speed or load: the synthetic quadratic of
/// the route's coefficients, sleeping `seconds` in the worker (docs/case-format.md,
/// "synthetic"), through the same protocol, broker, store and worker as a simulation.
inline nlohmann::json slow_case(double seconds) {
  nlohmann::json c = read_json_file(source_path("cases/paper-route.json"));
  c["synthetic"] = {{"problem", "quadratic"}, {"cost_s", seconds}, {"cost_mode", "sleep"}};
  return c;
}

/// The paper route's coefficients (seed Eq. 11) with the highest one shifted by `delta`.
inline std::vector<double> paper_coefficients(double delta = 0.0) {
  return {-0.27777777777777779 + delta, 1.25, -2.0, 1.1666666666666667};
}

inline bool wait_until(const std::function<bool()>& condition, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<int>(timeout_s * 1000));
  while (std::chrono::steady_clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return condition();
}

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A coordinator and workers for one test.
class ServiceUnderTest {
 public:
  explicit ServiceUnderTest(const std::string& name) : dir_(fresh_dir(name)) {
    worker_endpoint_ = "ipc://" + (dir_ / "w.sock").string();
    api_endpoint_ = "ipc://" + (dir_ / "a.sock").string();
  }

  const std::filesystem::path& dir() const { return dir_; }
  const std::string& api_endpoint() const { return api_endpoint_; }
  const std::string& worker_endpoint() const { return worker_endpoint_; }
  std::filesystem::path coordinator_log() const { return dir_ / "coordinator.log"; }

  /// Starts (or restarts) the coordinator on the test's store; `extra` may replace the
  /// fixture's --heartbeat-s and --liveness.
  void start_coordinator(std::vector<std::string> extra = {}) {
    std::vector<std::string> argv = {
        TCOPT_BINARY, "coordinator", "--bind",  worker_endpoint_,
        "--api",      api_endpoint_, "--store", (dir_ / "store").string()};
    for (const char* option : {"--heartbeat-s", "--liveness"}) {
      if (std::find(extra.begin(), extra.end(), option) == extra.end())
        argv.insert(argv.end(), {option, option == std::string("--liveness") ? "20" : "0.1"});
    }
    argv.insert(argv.end(), extra.begin(), extra.end());
    coordinator_ = std::make_unique<ChildProcess>(argv, coordinator_log().string());
  }

  /// Starts one more worker; returns its index.
  int start_worker(std::vector<std::string> extra = {}) {
    std::vector<std::string> argv = {TCOPT_BINARY,    "worker", "--connect",  worker_endpoint_,
                                     "--heartbeat-s", "0.1",    "--liveness", "20"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    const auto log = dir_ / ("worker" + std::to_string(workers_.size()) + ".log");
    workers_.push_back(std::make_unique<ChildProcess>(argv, log.string()));
    return static_cast<int>(workers_.size()) - 1;
  }

  ChildProcess& coordinator() { return *coordinator_; }
  ChildProcess& worker(int i) { return *workers_.at(i); }

  std::unique_ptr<coordinator::ServiceClient> client(double timeout_s = 5.0) {
    return std::make_unique<coordinator::ServiceClient>(api_endpoint_, transport::ClientKeys{},
                                                        timeout_s);
  }

  /// Waits until `n` workers have joined; false on timeout.
  bool wait_for_workers(int n, double timeout_s = 10.0) {
    auto c = client(0.5);
    return wait_until(
        [&] {
          try {
            return c->status(0).workers == n;
          } catch (const std::exception&) {
            return false;
          }
        },
        timeout_s);
  }

 private:
  std::filesystem::path dir_;
  std::string worker_endpoint_;
  std::string api_endpoint_;
  std::unique_ptr<ChildProcess> coordinator_;
  std::vector<std::unique_ptr<ChildProcess>> workers_;
};

}  // namespace tcopt::test_support
