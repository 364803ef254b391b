#include "cli/service_process.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "common/util/input_error.h"

namespace tcopt::cli {
namespace {
std::atomic<bool> stop_requested{false};
extern "C" void on_stop_signal(int) { stop_requested = true; }
}  // namespace

const std::atomic<bool>& install_stop_signals() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  return stop_requested;
}

namespace {
/// Calls `then` on a thread of its own once `parent_pid` is no longer the parent.
void when_parent_exits(long parent_pid, void (*then)()) {
  if (parent_pid == 0) return;
  std::thread([parent_pid, then] {
    while (static_cast<long>(getppid()) == parent_pid) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    spdlog::warn("the process that started this one ({}) is gone: stopping", parent_pid);
    then();
  }).detach();
}
}  // namespace

void stop_when_parent_exits(long parent_pid) {
  when_parent_exits(parent_pid, [] { stop_requested = true; });
}

void exit_when_parent_exits(long parent_pid) {
  when_parent_exits(parent_pid, [] {
    // No destructors: the search's threads are mid-request, and nothing of it is worth
    // keeping (the store has every finished evaluation).
    spdlog::default_logger()->flush();
    std::fflush(nullptr);
    std::_Exit(1);
  });
}

void setup_logging(const std::string& level) {
  const auto parsed = spdlog::level::from_str(level);
  if (parsed == spdlog::level::off && level != "off") {
    throw InputError("--log-level",
                     "'" + level + "' is not one of trace, debug, info, warn, error, off");
  }
  auto logger = spdlog::stderr_color_mt("tcopt");
  spdlog::set_default_logger(logger);
  spdlog::set_level(parsed);
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ [%P] %v");
}

}  // namespace tcopt::cli
