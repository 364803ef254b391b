// Self-contained cases: parameter files referenced by name travel as their content, so a
// worker anywhere reads the same parameters and the content hash follows the files.
#include "common/case/case_file.h"

#include <gtest/gtest.h>

#include <fstream>

#include "common/case/case.h"
#include "common/util/input_error.h"
#include "common/util/json_reader.h"
#include "tests/support/run_command.h"

namespace tcopt::cases {
namespace {

using test_support::fresh_dir;
using test_support::source_path;

// A case in its own folder naming the shipped parameter files relative to that folder.
std::string write_case_with_files(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir / "params");
  std::filesystem::copy_file(source_path("cases/vehicles/two-axle-freight-car.json"),
                             dir / "params" / "car.json");
  std::filesystem::copy_file(source_path("cases/tracks/ballasted-track.json"),
                             dir / "params" / "track.json");
  nlohmann::json c = read_json_file(source_path("cases/paper-route.json"));
  c["vehicle"] = "params/car.json";
  c["track"] = "params/track.json";
  const auto path = dir / "case.json";
  std::ofstream(path) << c.dump(2);
  return path.string();
}

TEST(CaseFile, FileReferencesBecomeTheirContent) {
  const auto dir = fresh_dir("case_file_inline");
  const std::string path = write_case_with_files(dir);
  const nlohmann::json inlined = read_self_contained_case(path);
  EXPECT_EQ(inlined.at("vehicle"), read_json_file((dir / "params" / "car.json").string()));
  EXPECT_EQ(inlined.at("track"), read_json_file((dir / "params" / "track.json").string()));
  // Parsed without any base directory (as a worker does), it is the case the file describes.
  const Case from_file = load_case(path);
  const Case from_content = parse_case(inlined);
  EXPECT_EQ(from_content.vehicle.bodies[0].mass_kg, from_file.vehicle.bodies[0].mass_kg);
  EXPECT_EQ(from_content.track.lateral.stiffness_npm, from_file.track.lateral.stiffness_npm);
}

TEST(CaseFile, InlineParametersAndDefaultsAreLeftAsTheyAre) {
  const nlohmann::json paper = read_json_file(source_path("cases/paper-route.json"));
  EXPECT_EQ(read_self_contained_case(source_path("cases/paper-route.json")), paper);
}

TEST(CaseFile, MissingParameterFileNamesTheField) {
  nlohmann::json c = read_json_file(source_path("cases/paper-route.json"));
  c["track"] = "no-such-track.json";
  try {
    self_contained_case(c, fresh_dir("case_file_missing").string());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "track");
    EXPECT_NE(std::string(e.what()).find("no-such-track.json"), std::string::npos) << e.what();
  }
}

// A limits file named by the optimisation section travels as its "limits" array.
TEST(CaseFile, ADesignLimitsFileBecomesItsLimits) {
  const auto dir = fresh_dir("case_file_limits");
  std::filesystem::copy_file(source_path("cases/design-limits.json"), dir / "limits.json");
  nlohmann::json c = read_json_file(source_path("cases/paper-route.json"));
  c["optimisation"] = {{"objective", "QF7"},
                       {"design_limits", {{"file", "limits.json"}, {"hold", {"ebo-cant"}}}}};
  const nlohmann::json inlined = self_contained_case(c, dir.string());
  const nlohmann::json& limits = inlined.at("optimisation").at("design_limits");
  EXPECT_FALSE(limits.contains("file"));
  EXPECT_EQ(limits.at("limits"),
            read_json_file(source_path("cases/design-limits.json")).at("limits"));
  EXPECT_EQ(limits.at("hold"), nlohmann::json::array({"ebo-cant"}));
  const auto refused = [&](nlohmann::json design_limits) {
    c["optimisation"]["design_limits"] = std::move(design_limits);
    try {
      self_contained_case(c, dir.string());
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string();
  };
  EXPECT_EQ(refused({{"file", "no-such-limits.json"}, {"hold", {"ebo-cant"}}}),
            "optimisation.design_limits.file");
  EXPECT_EQ(refused({{"file", "limits.json"}, {"limits", nlohmann::json::array()}}),
            "optimisation.design_limits.file");
  std::ofstream(dir / "not-limits.json") << R"({"name": "x"})";
  EXPECT_EQ(refused({{"file", "not-limits.json"}}), "optimisation.design_limits.file");
}

}  // namespace
}  // namespace tcopt::cases
