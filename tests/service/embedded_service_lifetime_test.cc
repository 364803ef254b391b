// The embedded service's coordinator and workers stop when the command that started them is
// killed outright (SIGKILL: no destructor runs to stop them), instead of running on as orphans.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/util/json_reader.h"
#include "tests/support/run_command.h"

extern char** environ;

namespace tcopt {
namespace {

using Clock = std::chrono::steady_clock;

struct ProcessInfo {
  char state = '?';
  long parent = 0;
};

/// State and parent of a process from /proc/PID/stat; state '?' when it does not exist.
ProcessInfo process_info(pid_t pid) {
  std::ifstream file("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  ProcessInfo info;
  const auto close = text.rfind(')');
  if (close == std::string::npos) return info;
  std::istringstream rest(text.substr(close + 1));
  rest >> info.state >> info.parent;
  return info;
}

std::set<pid_t> children_of(pid_t parent) {
  std::set<pid_t> out;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(name));
    if (process_info(pid).parent == parent) out.insert(pid);
  }
  return out;
}

bool gone(pid_t pid) {
  const char state = process_info(pid).state;
  return state == '?' || state == 'Z' || state == 'X';
}

TEST(EmbeddedService, ItsProcessesStopWhenTheCommandIsKilled) {
  const auto dir = test_support::fresh_dir("embedded_service_lifetime");
  nlohmann::json c = read_json_file(test_support::source_path("cases/paper-route.json"));
  // Sleeping jobs of 1 s: the optimisation is still running when the command is killed.
  c["synthetic"] = {{"problem", "rosenbrock"}, {"cost_s", 1.0}, {"cost_mode", "sleep"}};
  c["optimisation"] = {{"objective", "QF7"},
                       {"optimiser", {{"algorithm", "powell"}, {"max_evaluations", 50}}}};
  const std::string case_path = (dir / "case.json").string();
  std::ofstream(case_path) << c.dump(2);

  const std::string binary = TCOPT_BINARY, out = (dir / "out").string();
  std::vector<std::string> args{binary,      "optimise",    case_path,   "--out", out,
                                "--no-plot", "--no-record", "--workers", "2"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string log = (dir / "optimise.log").string();
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t command = 0;
  ASSERT_EQ(posix_spawn(&command, binary.c_str(), &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);

  // Killed once the coordinator and both workers exist (started or still starting: a child
  // that comes up after its parent is gone stops at once, too).
  std::set<pid_t> service;
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  while (Clock::now() < deadline) {
    service = children_of(command);
    if (service.size() >= 3) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_GE(service.size(), 3u) << "the embedded service did not start";

  ASSERT_EQ(kill(command, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(command, &status, 0), command);
  const auto stop_deadline = Clock::now() + std::chrono::seconds(30);
  for (pid_t pid : service) {
    while (!gone(pid) && Clock::now() < stop_deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    EXPECT_TRUE(gone(pid)) << "process " << pid << " outlived the killed command";
    if (!gone(pid)) kill(pid, SIGKILL);  // leave nothing behind for the next test
  }
}

}  // namespace
}  // namespace tcopt
