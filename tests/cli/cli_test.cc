#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "common/sim/model_version.h"
#include "tests/support/run_command.h"

namespace tcopt {
namespace {

using test_support::run_tcopt;

TEST(Cli, HelpListsUsageAndVersionPrints) {
  const auto help = run_tcopt("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("tcopt"), std::string::npos);
  const auto version = run_tcopt("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.output.find("tcopt "), std::string::npos);
}

// What ran, in three lines: the release, the commit of the sources (this test runs in a git
// checkout: a hexadecimal abbreviation, "-dirty" when the tree has changes) and the model
// version the results are keyed by.
TEST(Cli, VersionNamesTheSourceRevisionAndTheModelVersion) {
  const auto version = run_tcopt("--version");
  ASSERT_EQ(version.exit_code, 0);
  EXPECT_NE(version.output.find(std::string("\nmodel ") + sim::kModelVersion + "\n"),
            std::string::npos)
      << version.output;
  const auto at = version.output.find("\nsource ");
  ASSERT_NE(at, std::string::npos) << version.output;
  const std::string revision =
      version.output.substr(at + 8, version.output.find('\n', at + 1) - at - 8);
  ASSERT_GE(revision.size(), 12u) << revision;
  EXPECT_EQ(revision.substr(0, 12).find_first_not_of("0123456789abcdef"), std::string::npos)
      << revision;
}

// Every output says what ran (issue 34): summary.json and optimum.json carry the release,
// source commit and model version that `tcopt --version` prints.
TEST(Cli, OutputsRecordWhatRanAsVersionPrintsIt) {
  const auto version = run_tcopt("--version");
  ASSERT_EQ(version.exit_code, 0);
  const auto read = [](const std::filesystem::path& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
  };
  const auto expect_as_printed = [&](const nlohmann::json& t, const std::string& file) {
    ASSERT_TRUE(t.is_object()) << file;
    EXPECT_EQ(version.output.rfind("tcopt " + t["release"].get<std::string>() + "\n", 0), 0u)
        << file << ": " << t.dump();
    EXPECT_NE(version.output.find("\nsource " + t["source"].get<std::string>() + "\n"),
              std::string::npos)
        << file << ": " << t.dump();
    EXPECT_EQ(t["model_version"], sim::kModelVersion) << file;
  };
  const auto dir = test_support::fresh_dir("cli_outputs_versions");
  auto run =
      run_tcopt("simulate " + test_support::source_path("tests/data/short-route-optimise.json") +
                " --no-plot --out " + (dir / "simulate").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  expect_as_printed(read(dir / "simulate" / "summary.json")["tcopt"], "summary.json");
  run = run_tcopt("optimise " + test_support::source_path("tests/data/short-route-optimise.json") +
                  " --no-plot --no-record --out " + (dir / "optimise").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  expect_as_printed(read(dir / "optimise" / "optimum.json")["tcopt"], "optimum.json");
}

TEST(Cli, UnknownSubcommandFails) { EXPECT_NE(run_tcopt("no-such-command").exit_code, 0); }

}  // namespace
}  // namespace tcopt
