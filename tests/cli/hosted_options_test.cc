// The command-line options of hosted optimisations refused before anything is sent: exit 2
// and the option or field named (the service tests run them against a coordinator).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/support/run_command.h"

namespace tcopt {
namespace {

using test_support::fresh_dir;
using test_support::run_tcopt;
using test_support::source_path;
using testing::HasSubstr;

TEST(HostedOptions, BadCombinationsAreRefusedNamingTheOption) {
  const auto dir = fresh_dir("hosted_options");
  const std::string c = source_path("cases/paper-route.json");
  // Nothing listens here: each refusal comes before a connection is tried.
  const std::string to = " --to ipc://" + (dir / "nobody.sock").string();

  auto run = run_tcopt("optimise " + c + " --detach");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("--detach: needs --to"));

  run = run_tcopt("optimise " + c + to + " --detach --out " + dir.string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("--out: is the coordinator's with --detach"));

  run = run_tcopt("optimise " + c + to + " --detach --progress-file p.json");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("--progress-file"));

  run = run_tcopt("optimise " + c);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("--out: must name the output directory"));

  // The case is checked here as tcopt optimise checks it, before it is sent.
  nlohmann::json bad = nlohmann::json::parse(std::ifstream(c));
  bad["optimisation"] = {{"optimiser", {{"algorithm", "gradient-magic"}}}};
  const auto bad_file = dir / "bad.json";
  std::ofstream(bad_file) << bad.dump();
  run = run_tcopt("optimise " + bad_file.string() + to + " --detach");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("optimisation.optimiser.algorithm"));

  run = run_tcopt("status" + to);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("campaign: give a campaign id"));

  run = run_tcopt("status 3 --optimisation 4" + to);
  EXPECT_NE(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("excludes"));

  run = run_tcopt("results --optimisation 4" + to);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("--out: must name the directory"));

  run = run_tcopt("results --optimisation 4 --format csv --out x" + to);
  EXPECT_NE(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("excludes"));
}

}  // namespace
}  // namespace tcopt
