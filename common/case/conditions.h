#pragma once
// Operating conditions of a case (docs/case-format.md, "conditions"): the trains that run
// over the route, each a vehicle at a speed with a weight in the objective. A case with
// conditions is evaluated as one single-condition case per condition; condition_case() is the
// one way such a case is made, for the jobs sent to workers and for `tcopt simulate` alike.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tcopt::cases {

/// One train of the traffic mix, as the case file states it (validated).
struct OperatingCondition {
  std::string name;  ///< [A-Za-z0-9_-], 1..40 characters, unique in the case
  std::string description;
  double speed = 0.0;   ///< m/s, > 0
  double weight = 1.0;  ///< share in a weighted-sum objective, in (0, 1e6]
  /// Overrides the vehicle's wheel/rail friction coefficient (wet or dry rail), in (0, 1].
  std::optional<double> friction_coefficient;
  /// The condition has its own track irregularities (its "irregularities", in place of the
  /// track's): one realisation or one measured line per condition.
  bool own_irregularities = false;
  /// Its entry in the file's "conditions" array: an entry that lists "seeds" is one condition
  /// per seed, each a realisation of its synthetic irregularities, named "<name>-s<seed>".
  std::size_t entry = 0;
  std::optional<std::uint64_t> seed;
};

/// Where each condition of `root` comes from, in order: its entry in root["conditions"] and,
/// for an entry with "seeds", the seed of its realisation. Reads what it needs without
/// validating (parse_conditions does).
struct ConditionSource {
  std::size_t entry = 0;
  std::optional<std::uint64_t> seed;
};
std::vector<ConditionSource> condition_sources(const nlohmann::json& root);

/// Reads and checks the "conditions" array (path "conditions"): strict keys, names unique,
/// at most kMaxConditions (an entry's "seeds" counted one condition each). Throws InputError naming
/// conditions[i].field with the allowed range. The vehicles are checked by parse_case on each
/// condition_case().
std::vector<OperatingCondition> parse_conditions(const nlohmann::json& conditions);

/// The single-condition case of condition `index` of `root` (a case with "conditions"; the
/// index counts an entry's "seeds" one condition each, as parse_conditions does): the
/// case without "conditions" and "optimisation", with the condition's speed_mps, its vehicle
/// (the condition's, else the case's, else the shipped default) as content, the friction
/// override written into that vehicle's wheel data, the condition's own "irregularities" (if
/// any) in the case's track (as content, a measured file's samples in place), and the name
/// "<case>-<condition>".
/// `base_directory` resolves vehicle file names ("" = as given, e.g. for a case that is
/// already self-contained). Throws InputError naming conditions[index].vehicle when a
/// vehicle file cannot be read.
nlohmann::json condition_case(const nlohmann::json& root, std::size_t index,
                              const std::string& base_directory = "");

/// The names of the conditions of `root`, in order (empty without "conditions"). Does not
/// validate beyond what it reads.
std::vector<std::string> condition_names(const nlohmann::json& root);

}  // namespace tcopt::cases
