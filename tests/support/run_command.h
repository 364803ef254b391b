#pragma once
// Runs the built tcopt binary as a user would, for CLI tests.

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace tcopt::test_support {

struct CommandRun {
  int exit_code;
  std::string output;  // stdout and stderr together
};

/// `args` is appended to the tcopt binary's path and run by /bin/sh.
inline CommandRun run_tcopt(const std::string& args) {
  const std::string command = std::string(TCOPT_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// A fresh empty directory in the temp area, named after the test and this process, so that
/// test runs of two build trees at the same time cannot empty each other's directories.
inline std::filesystem::path fresh_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() /
             ("tcopt_test_" + std::to_string(getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Path of a file in the source tree (cases/, tests/data/ ...).
inline std::string source_path(const std::string& relative) {
  return std::string(TCOPT_SOURCE_DIR) + "/" + relative;
}

}  // namespace tcopt::test_support
