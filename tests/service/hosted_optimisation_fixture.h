#pragma once
// What the tests of hosted optimisations share: a cheap optimisation case (synthetic jobs of
// known duration, real runs of 4 m for its initial and optimum curves), following an
// optimisation to its end, its outputs compared with a direct run's, and the coordinator's
// children found in /proc.

#include <gtest/gtest.h>
#include <sys/types.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "client/service_client.h"
#include "tests/service/service_fixture.h"
#include "tests/support/csv_cells.h"

namespace tcopt::test_support {

/// parallel_powell on the synthetic quadratic, two points per batch whatever the workers (so
/// that every run of it is the same search), jobs sleeping `cost_s` in the worker.
inline nlohmann::json hosted_case(double cost_s, int budget) {
  nlohmann::json c = route_case(4.0);
  c["name"] = "hosted-quadratic";
  c["synthetic"] = {{"problem", "quadratic"}, {"cost_s", cost_s}, {"cost_mode", "sleep"}};
  c["optimisation"] = {
      {"objective", "QF7"},
      {"optimiser",
       {{"algorithm", "parallel_powell"}, {"max_evaluations", budget}, {"parallel_points", 2}}}};
  return c;
}

inline std::string write_case(const std::filesystem::path& dir, const nlohmann::json& c) {
  const auto path = dir / (c.at("name").get<std::string>() + ".json");
  std::ofstream(path) << c.dump(2);
  return path.string();
}

/// Polls the optimisation's status until it has ended (or `timeout_s` passes); its last status.
inline proto::OptimisationStatusReply follow(coordinator::ServiceClient& client, std::int64_t id,
                                             double timeout_s = 120.0) {
  proto::OptimisationStatusReply status;
  wait_until(
      [&] {
        try {
          status = client.optimisation_status(id);
        } catch (const std::exception&) {
          return false;  // a restarting coordinator
        }
        return status.state != "queued" && status.state != "running";
      },
      timeout_s);
  return status;
}

/// A CSV file's rows, each a list of cells, without the column named `drop` (if any).
inline std::vector<std::vector<std::string>> csv_without(const std::filesystem::path& path,
                                                         const std::string& drop) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::ptrdiff_t column = -1;
  for (std::string line; std::getline(in, line);) {
    auto cells = split_csv_line(line);
    if (rows.empty()) {
      for (std::size_t i = 0; i < cells.size(); ++i)
        if (cells[i] == drop) column = static_cast<std::ptrdiff_t>(i);
    }
    if (column >= 0 && column < static_cast<std::ptrdiff_t>(cells.size()))
      cells.erase(cells.begin() + column);
    rows.push_back(std::move(cells));
  }
  return rows;
}

/// The cells of column `name` of a CSV file, header excluded.
inline std::vector<std::string> csv_column(const std::filesystem::path& path,
                                           const std::string& name) {
  std::ifstream in(path);
  std::vector<std::string> out;
  std::ptrdiff_t column = -1;
  for (std::string line; std::getline(in, line);) {
    const auto cells = split_csv_line(line);
    if (column < 0) {
      for (std::size_t i = 0; i < cells.size(); ++i)
        if (cells[i] == name) column = static_cast<std::ptrdiff_t>(i);
      continue;
    }
    out.push_back(cells.at(static_cast<std::size_t>(column)));
  }
  return out;
}

/// What must equal between two runs of one search in optimum.json: the result, not the wall
/// times, the service's busy fraction or where the simulations were written.
inline nlohmann::json optimum_result(const std::filesystem::path& optimum_json) {
  nlohmann::json j = read_json_file(optimum_json.string());
  for (const char* curve : {"initial", "optimum"}) j[curve].erase("simulation");
  j.erase("service");
  j.erase("wall_time_s");
  return j;
}

/// Expects the outputs in `got` to be those of `want`'s run of the same search: steps.csv in
/// every column but from_store, shapes.csv and optimum.json's result alike, the recorded
/// simulations of the initial and optimum curves in both.
inline void expect_same_search(const std::filesystem::path& got,
                               const std::filesystem::path& want) {
  const auto steps = csv_without(got / "steps.csv", "from_store");
  EXPECT_GT(steps.size(), 2u);
  EXPECT_EQ(steps, csv_without(want / "steps.csv", "from_store"));
  EXPECT_EQ(read_text(got / "shapes.csv"), read_text(want / "shapes.csv"));
  EXPECT_EQ(optimum_result(got / "optimum.json"), optimum_result(want / "optimum.json"));
  for (const char* run : {"initial/summary.json", "optimum/summary.json"}) {
    ASSERT_TRUE(std::filesystem::exists(got / run)) << run;
    // The same simulation, but for how long it took.
    auto summary = [](const std::filesystem::path& p) {
      nlohmann::json j = read_json_file(p.string());
      j["solver"].erase("wall_time_s");
      return j;
    };
    EXPECT_EQ(summary(got / run), summary(want / run)) << run;
    EXPECT_TRUE(std::filesystem::exists((got / run).parent_path() / "history.csv")) << run;
  }
}

/// The processes whose parent is `parent` (from /proc).
inline std::set<pid_t> children_of(pid_t parent) {
  std::set<pid_t> out;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream file(entry.path() / "stat");
    std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    const auto close = text.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(text.substr(close + 1));
    char state = '?';
    long ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent && state != 'Z') out.insert(static_cast<pid_t>(std::stol(name)));
  }
  return out;
}

/// True once none of `pids` runs any more (or is a zombie: ended, not yet reaped).
inline bool all_gone(const std::set<pid_t>& pids) {
  for (pid_t pid : pids) {
    std::ifstream file("/proc/" + std::to_string(pid) + "/stat");
    if (!file) continue;
    std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    const auto close = text.rfind(')');
    if (close != std::string::npos && close + 2 < text.size() && text[close + 2] != 'Z' &&
        text[close + 2] != 'X')
      return false;
  }
  return true;
}

}  // namespace tcopt::test_support
