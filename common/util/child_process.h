#pragma once
// Child processes without a shell: the embedded service's coordinator and workers (client/),
// the coordinator's hosted optimisations (coordinator/), the tests' service processes. In
// common/ so that both the coordinator and the client may use it (neither includes the other).

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace tcopt {

/// A child process started with posix_spawn (no shell). The destructor stops it (SIGTERM,
/// then SIGKILL after a grace period) so no child outlives its owner.
class ChildProcess {
 public:
  /// Starts `argv[0]` with the arguments `argv`; its stdout and stderr are appended to
  /// `output_path` when given (else inherited). It inherits no other file descriptor (a
  /// coordinator's sockets and store stay its own). Throws std::runtime_error if it cannot
  /// start.
  explicit ChildProcess(const std::vector<std::string>& argv, const std::string& output_path = "");
  ~ChildProcess();
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&&) = delete;
  ChildProcess(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  /// True while the child has not exited (reaps it if it has).
  bool running();
  /// Never waits: the exit code (as stop()'s) once the child has exited, reaping it;
  /// nullopt while it runs.
  std::optional<int> poll_exit();
  /// SIGTERM, wait up to `grace_s`, then SIGKILL; returns the exit code (128+signal if killed,
  /// -1 if it was already reaped).
  int stop(double grace_s = 5.0);
  /// SIGTERM without waiting: several children stopped at once then shut down side by side.
  void terminate();
  /// SIGKILL and reap.
  void kill_now();
  /// Waits up to `timeout_s` for the child to exit by itself; its exit code, or nullopt.
  std::optional<int> wait_for_exit(double timeout_s);

 private:
  pid_t pid_ = -1;
  int exit_code_ = -1;
};

/// Path of the running executable (/proc/self/exe).
std::string current_executable();

}  // namespace tcopt
