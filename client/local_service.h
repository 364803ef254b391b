#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "common/util/child_process.h"

namespace tcopt::coordinator {

/// Settings of an embedded service: a coordinator and workers on this machine.
struct LocalServiceOptions {
  /// Worker processes, in [1, 64].
  int workers = 2;
  /// Compute threads per worker, in [1, 256].
  int threads_per_worker = 1;
  /// The tcopt executable to start; empty: the running executable.
  std::string tcopt_binary;
  /// Campaign store directory; empty: a fresh one in the run directory (removed afterwards).
  std::filesystem::path store_directory;
  /// Seconds to wait for the coordinator and every worker to be up, in (0, 600].
  double start_timeout_s = 20.0;
  /// Log level of the child processes.
  std::string log_level = "warn";
  /// The coordinator's dashboard HOST:PORT (empty: none); loopback only (no token here).
  std::string http;
  /// Jobs the coordinator sends a worker beyond its slots (BrokerOptions::prefetch), in
  /// [0, 64]. 0 for many sequential clients ranked by priority: a job held by a worker runs
  /// there whatever is queued meanwhile, so prefetching would undo the priority order.
  int prefetch = 1;

  /// Throws InputError naming the first invalid field.
  void validate() const;
};

/// An embedded default service: starts `tcopt coordinator` and `workers` × `tcopt worker` as
/// real processes talking over ipc:// sockets in a private temporary directory (the same
/// code path as a cluster, without an in-process shortcut), waits until every worker has
/// joined, and stops them all when destroyed.
class LocalService {
 public:
  explicit LocalService(LocalServiceOptions options);
  ~LocalService();
  LocalService(const LocalService&) = delete;
  LocalService& operator=(const LocalService&) = delete;

  /// Endpoint of the coordinator's client API.
  const std::string& api_endpoint() const { return api_endpoint_; }

 private:
  std::filesystem::path run_directory_;
  bool remove_store_ = false;
  std::string api_endpoint_;
  std::unique_ptr<ChildProcess> coordinator_;
  std::vector<ChildProcess> workers_;
};

}  // namespace tcopt::coordinator
