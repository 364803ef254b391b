// The report's design-limit table: optimum.json's checks read back, one row per check, one
// column per curve with "largest (margin)", exceeded limits in bold, held ones marked.
#include "report/design_limit_table.h"

#include <gtest/gtest.h>

#include <sstream>

#include "alignment/design_limits.h"
#include "common/case/case.h"
#include "common/util/json_reader.h"
#include "tests/support/run_command.h"

namespace tcopt::coordinator::report {
namespace {

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

DesignLimitCheck check(const std::string& id, double limit, double maximum, bool held = false) {
  DesignLimitCheck c;
  c.id = id;
  c.quantity = id == "psi" ? "psi" : "cant";
  c.unit = id == "psi" ? "m/s^3" : "mm";
  c.speed_mps = id == "psi" ? 45.0 : 0.0;
  c.limit = limit;
  c.maximum = maximum;
  c.margin = limit - maximum;
  c.passed = c.margin >= 0.0;
  c.checked_against_source = id != "psi";
  c.held = held;
  return c;
}

TEST(DesignLimitTable, EveryCheckARowEveryCurveAColumn) {
  std::vector<DesignLimitCheck> initial = {check("cant", 180, 160), check("psi", 0.5, 1.9)};
  initial[1].least_possible = 1.02;
  const std::vector<DesignLimitCheck> optimum = {check("cant", 180, 160, true),
                                                 check("psi", 0.5, 0.45)};
  const std::vector<DesignLimitCheck> other_set = {check("psi", 0.5, 0.4)};
  const auto table = lines(design_limit_table(
      {{"initial, Fig. 5", &initial}, {"optimum, Fig. 5", &optimum}, {"other", &other_set}}));
  ASSERT_EQ(table.size(), 4u);
  EXPECT_EQ(table[0],
            "| limit | quantity | limit value | checked against source | least any shape allows | "
            "initial, Fig. 5 | optimum, Fig. 5 | other |");
  EXPECT_EQ(table[1], "|---|---|---|---|---|---|---|---|");
  EXPECT_EQ(table[2], "| `cant` | cant | 180 mm | yes | – | 160 (20) | 160 (20) held | – |");
  EXPECT_EQ(table[3],
            "| `psi` | psi at 45 m/s | 0.5 m/s^3 | no | 1.02 (exceeds) | **1.9 (-1.4)** | "
            "0.45 (0.05) | – |");
  EXPECT_EQ(design_limit_table({{"none", nullptr}}), "");
}

// optimum.json's entries are alignment::checks_json's: read back unchanged.
TEST(DesignLimitTable, ReadsWhatTheChecksRecord) {
  const cases::Case c =
      cases::parse_case(read_json_file(test_support::source_path("cases/paper-route.json")));
  const track::Route route(c.route);
  const auto checks = alignment::check_design_limits(route, {{"", c.speed}}, c.gravity,
                                                     alignment::default_design_limits(), 0.05);
  nlohmann::json recorded = alignment::checks_json(checks);
  recorded[0]["held"] = true;
  const auto read = read_design_limit_checks(recorded, "optimum.json");
  ASSERT_EQ(read.size(), checks.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].id, checks[i].limit.id);
    EXPECT_EQ(read[i].unit, checks[i].limit.unit);
    EXPECT_EQ(read[i].speed_mps, checks[i].speed);
    EXPECT_EQ(read[i].maximum, checks[i].maximum);
    EXPECT_EQ(read[i].margin, checks[i].margin);
    EXPECT_EQ(read[i].passed, checks[i].passed);
    EXPECT_EQ(read[i].held, i == 0);
    EXPECT_FALSE(read[i].least_possible.has_value());
  }
  recorded[1].erase("maximum");
  EXPECT_THROW(read_design_limit_checks(recorded, "optimum.json"), std::runtime_error);
}

}  // namespace
}  // namespace tcopt::coordinator::report
