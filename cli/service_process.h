#pragma once
// Shared plumbing of the long-running service commands (coordinator, worker, and a hosted
// `tcopt optimise`).

#include <atomic>
#include <string>

namespace tcopt::cli {

/// Installs SIGINT/SIGTERM handlers and returns the flag they set. A signal handler can only
/// reach static storage, hence the one process-wide flag.
const std::atomic<bool>& install_stop_signals();

/// Sets the stop flag of install_stop_signals() once the process `parent_pid` is no longer
/// this process's parent (it exited, even by SIGKILL, and this process was re-parented), or
/// at once if it already is not: an embedded service's coordinator and workers must not
/// outlive the command that started them. Checks every 0.2 s on a thread of its own; 0 does
/// nothing.
void stop_when_parent_exits(long parent_pid);

/// The same watch for a command without a stop flag (`tcopt optimise` hosted by a
/// coordinator): once `parent_pid` is no longer this process's parent, the process exits at
/// once with code 1, so that a SIGKILLed coordinator leaves no orphan search behind (its
/// restart runs the optimisation again from the store). 0 does nothing.
void exit_when_parent_exits(long parent_pid);

/// Logs to stderr with spdlog at `level` (trace, debug, info, warn, error, off); throws
/// InputError naming `--log-level` for anything else.
void setup_logging(const std::string& level);

}  // namespace tcopt::cli
