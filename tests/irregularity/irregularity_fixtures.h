#pragma once
// Cases with irregular track for the irregularity tests.

#include <cmath>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "common/util/json_reader.h"
#include "tests/support/run_command.h"

namespace tcopt::test_irregularity {

/// The shipped ballasted track with `irregularities` added.
inline nlohmann::json track_with(const nlohmann::json& irregularities) {
  nlohmann::json track =
      read_json_file(test_support::source_path("cases/tracks/ballasted-track.json"));
  track["irregularities"] = irregularities;
  return track;
}

/// Measured samples every `step_m` over [0, length_m] of the four quantities (mm) given by
/// `mm(quantity index, s)`.
inline nlohmann::json measured(double length_m, double step_m, double taper_m,
                               const std::function<double(int, double)>& mm) {
  nlohmann::json m;
  const char* names[] = {"alignment_mm", "level_mm", "cross_level_mm", "gauge_mm"};
  const auto n = static_cast<int>(std::llround(length_m / step_m));
  for (int j = 0; j <= n; ++j) {
    const double s = j * step_m;
    m["s_m"].push_back(s);
    for (int q = 0; q < 4; ++q) m[names[q]].push_back(mm(q, s));
  }
  m["taper_m"] = taper_m;
  return nlohmann::json{{"measured", m}};
}

/// A straight route of `length_m` at `speed_mps` on `track`.
inline nlohmann::json straight_case(double length_m, double speed_mps,
                                    const nlohmann::json& track) {
  return nlohmann::json{
      {"name", "straight-irregular"},
      {"speed_mps", speed_mps},
      {"route", {{"sections", nlohmann::json::array({{{"straight", {{"length_m", length_m}}}}})}}},
      {"track", track}};
}

}  // namespace tcopt::test_irregularity
