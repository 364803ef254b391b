#include "cli/service_process.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <unistd.h>

#include <chrono>
#include <csignal>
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

void stop_when_parent_exits(long parent_pid) {
  if (parent_pid == 0) return;
  std::thread([parent_pid] {
    while (static_cast<long>(getppid()) == parent_pid) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    spdlog::warn("the process that started this one ({}) is gone: stopping", parent_pid);
    stop_requested = true;
  }).detach();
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
