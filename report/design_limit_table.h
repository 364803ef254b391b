#pragma once
// The report's table of design-limit checks (docs/results.template.md, {{design_limit_checks}}):
// every limit of the set, at every speed it depends on, on each initial curve and each
// optimum of the plan's cases, with its margin, read from optimum.json's "design_limits".

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tcopt::coordinator::report {

/// One check as optimum.json records it (alignment::checks_json), values in the limit's unit.
struct DesignLimitCheck {
  std::string id;
  std::string quantity;
  std::string unit;
  std::string condition;   ///< "" without conditions
  double speed_mps = 0.0;  ///< 0 for a speed-free quantity
  double limit = 0.0;
  double maximum = 0.0;
  double margin = 0.0;  ///< limit - maximum
  bool passed = false;
  bool checked_against_source = false;
  bool held = false;  ///< the optimisation held it as a constraint
  /// The least largest value any transition shape allows on the route (absent: not recorded).
  std::optional<double> least_possible;
};

/// optimum.json's "design_limits"."initial" or ."optimum" array. Throws std::runtime_error
/// naming `where` for a malformed entry.
std::vector<DesignLimitCheck> read_design_limit_checks(const nlohmann::json& array,
                                                       const std::string& where);

/// One curve's column.
struct LimitCurve {
  std::string label;  ///< column heading, e.g. "initial, Fig. 3" or "optimum, Fig. 5"
  const std::vector<DesignLimitCheck>* checks;
};

/// The Markdown table: one row per check of the first curve (limit id, quantity and speed,
/// limit with its unit, whether checked against its source, the least any shape allows), one
/// column per curve with "maximum (margin)", an exceeded limit in bold, a held one marked.
/// Curves whose checks do not line up with the first curve's (another set) get "–". Empty
/// text when no curve has checks.
std::string design_limit_table(const std::vector<LimitCurve>& curves);

}  // namespace tcopt::coordinator::report
