#pragma once
// Design limits as data (cases/design-limits.json, docs/alignment-export.md "Design limits"):
// each limit names a quantity, its largest allowed value with an explicit unit, the source it
// comes from (a standard's clause, a regulation, a published table) and whether the project
// checked the value against that source. check_design_limits compares the route's maxima with
// every limit, for every train speed the limit depends on, and reports the margin.
//
// Quantities and the units a file may give them in:
//   cant                   |h| (outer rail above inner)             mm, m
//   cant_deficiency        |I| = 2b |a| / g (setting_out.h)          mm, m
//   cant_gradient          |dh/dl|                                   mm/m, 1
//   cant_rate              |dh/dt| = v |dh/dl| (rate of change of cant)  mm/s, m/s
//   cant_deficiency_rate   |dI/dt| = 2b |psi| / g                    mm/s, m/s
//   a                      unbalanced lateral acceleration |a|       m/s^2
//   psi                    its rate |da/dt|                           m/s^3
//   f                      rise rate of the outer wheel |dh/dt|      m/s, mm/s

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "alignment/setting_out.h"
#include "common/track/route.h"

namespace tcopt::alignment {

struct DesignLimit {
  std::string id;        ///< unique in the file, [A-Za-z0-9_-]
  std::string quantity;  ///< one of the quantities above
  double max = 0.0;      ///< in `unit`, > 0
  std::string unit;
  double max_si = 0.0;   ///< in SI (m, dimensionless, m/s, m/s^2, m/s^3)
  std::string source;    ///< where the value comes from
  bool checked = false;  ///< whether the value was checked against `source`
  std::string note;
};

struct DesignLimits {
  std::string name;
  std::string description;
  std::vector<DesignLimit> limits;
};

/// Parses a limits object; `origin` names it in errors (a file path). Throws InputError
/// naming the field ("limits[2].unit") for an unknown key, a missing or unknown unit, a
/// value that is not positive, a duplicate id.
DesignLimits parse_design_limits(const nlohmann::json& root, const std::string& origin);
/// Reads and parses a limits file.
DesignLimits load_design_limits(const std::string& path);
/// The shipped cases/design-limits.json, compiled in.
const DesignLimits& default_design_limits();

/// Whether `quantity` (one of the quantities above) depends on the train's speed: every one
/// but cant and cant_gradient. Throws std::invalid_argument for an unknown quantity.
bool depends_on_speed(const std::string& quantity);

/// |quantity| at one point of a route, SI, for a train at `speed` (m/s) with gravity g (m/s^2)
/// and rail-head distance 2b (m). Throws std::invalid_argument for an unknown quantity.
double quantity_at(const std::string& quantity, const track::TrackPoint& p, double speed,
                   double gravity, double rail_head_distance);

/// Largest |quantity| (SI) over one section of the route, on the grid check_design_limits
/// uses (at most `step` m, both section ends). Throws std::invalid_argument for an unknown
/// quantity.
double section_maximum(const track::Route& route, int section, const std::string& quantity,
                       double speed, double gravity, double step);

/// One limit checked on one route (for a speed-dependent quantity, at one speed).
struct LimitCheckResult {
  DesignLimit limit;
  std::string condition;  ///< the speed's name ("" for the case's speed or a speed-free quantity)
  double speed = 0.0;     ///< m/s; 0 for a speed-free quantity
  double maximum = 0.0;   ///< largest value along the route, in the limit's unit
  double at_m = 0.0;      ///< arc length where it occurs
  double margin = 0.0;    ///< limit - maximum, in the limit's unit
  bool passed = false;    ///< margin >= 0
};

/// Every limit against the route's maxima on a grid of at most `step` m per section (both
/// ends of every section included), for each speed where the quantity depends on it.
std::vector<LimitCheckResult> check_design_limits(const track::Route& route,
                                                  const std::vector<SpeedCondition>& speeds,
                                                  double gravity, const DesignLimits& limits,
                                                  double step);

/// "cant_deficiency [45 m/s]: 353.3 mm at l = 152.5 m, limit 150 mm, margin -203.3 mm
/// EXCEEDED (source; not checked against the source)".
std::string describe(const LimitCheckResult& check);
nlohmann::json checks_json(const std::vector<LimitCheckResult>& checks);

}  // namespace tcopt::alignment
