#include "alignment/design_limits.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "common/track/criteria.h"
#include "common/util/csv_writer.h"
#include "common/util/input_error.h"
#include "common/util/json_reader.h"

namespace tcopt::alignment {

std::string_view default_design_limits_json();  // generated from cases/design-limits.json

namespace {

struct Unit {
  const char* name;
  double to_si;
};

struct QuantityInfo {
  const char* name;
  bool speed_dependent;
  std::vector<Unit> units;
};

const std::vector<QuantityInfo>& quantities() {
  static const std::vector<QuantityInfo> table = {
      {"cant", false, {{"mm", 1e-3}, {"m", 1.0}}},
      {"cant_deficiency", true, {{"mm", 1e-3}, {"m", 1.0}}},
      {"cant_gradient", false, {{"mm/m", 1e-3}, {"1", 1.0}}},
      {"cant_rate", true, {{"mm/s", 1e-3}, {"m/s", 1.0}}},
      {"cant_deficiency_rate", true, {{"mm/s", 1e-3}, {"m/s", 1.0}}},
      {"a", true, {{"m/s^2", 1.0}}},
      {"psi", true, {{"m/s^3", 1.0}}},
      {"f", true, {{"m/s", 1.0}, {"mm/s", 1e-3}}},
  };
  return table;
}

const QuantityInfo* find_quantity(const std::string& name) {
  for (const QuantityInfo& q : quantities()) {
    if (name == q.name) return &q;
  }
  return nullptr;
}

std::string quantity_names() {
  std::string out;
  for (const QuantityInfo& q : quantities()) out += (out.empty() ? "" : ", ") + std::string(q.name);
  return out;
}

/// Largest |value| of each quantity along the route and where, in SI.
struct Maxima {
  std::array<double, 8> value{};
  std::array<double, 8> at{};
  void update(int q, double v, double s) {
    if (std::abs(v) > value[q]) value[q] = std::abs(v), at[q] = s;
  }
};

int index_of(const std::string& quantity) {
  const auto& table = quantities();
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (quantity == table[i].name) return static_cast<int>(i);
  }
  return -1;
}

/// Every quantity's signed value at one point, SI, in the order of quantities().
std::array<double, 8> values_at(const track::TrackPoint& p, double speed, double gravity,
                                double two_b) {
  const track::CriteriaPoint c = track::criteria_at(p, speed, gravity);
  return {
      p.h, two_b * c.a / gravity, p.dh_ds, speed * p.dh_ds, two_b * c.jerk / gravity, c.a, c.jerk,
      c.f};
}

Maxima route_maxima(const track::Route& route, double speed, double gravity, double step) {
  Maxima m;
  const double two_b = route.rail_head_distance();
  for (int sec = 0; sec < route.section_count(); ++sec) {
    const double s0 = route.section_begin(sec), len = route.section_length(sec);
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int j = 0; j <= n; ++j) {
      const double s = s0 + len * j / n;
      const track::TrackPoint p = route.at_in_section(sec, s, track::PositionMode::kSkip);
      const std::array<double, 8> v = values_at(p, speed, gravity, two_b);
      for (int q = 0; q < 8; ++q) m.update(q, v[q], s);
    }
  }
  return m;
}

}  // namespace

DesignLimits parse_design_limits(const nlohmann::json& root, const std::string& origin) {
  if (!root.is_object()) throw InputError(origin, "must be a JSON object");
  JsonReader reader(root, "");
  DesignLimits out;
  out.name = reader.string_or("name", "");
  out.description = reader.string_or("description", "");
  const nlohmann::json& list = reader.value("limits");
  if (!list.is_array() || list.empty()) {
    throw InputError("limits", "must be a non-empty array of limits");
  }
  std::set<std::string> ids;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = "limits[" + std::to_string(i) + "]";
    if (!list[i].is_object()) throw InputError(path, "must be an object");
    JsonReader r(list[i], path);
    DesignLimit limit;
    limit.id = r.string("id");
    if (limit.id.empty() ||
        limit.id.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijkl"
                                   "mnopqrstuvwxyz0123456789_-") != std::string::npos) {
      throw InputError(r.field("id"),
                       "must be 1 or more of [A-Za-z0-9_-], got \"" + limit.id + "\"");
    }
    if (!ids.insert(limit.id).second) {
      throw InputError(r.field("id"), "\"" + limit.id + "\" is used twice");
    }
    limit.quantity = r.string("quantity");
    const QuantityInfo* q = find_quantity(limit.quantity);
    if (!q) {
      throw InputError(r.field("quantity"),
                       "unknown quantity \"" + limit.quantity + "\"; known: " + quantity_names());
    }
    limit.max = r.number("max");
    require_positive(r.field("max"), limit.max);
    if (!r.has("unit")) {
      throw InputError(r.field("unit"), "missing: every value needs its unit (" + limit.quantity +
                                            " in one of the units below)");
    }
    limit.unit = r.string("unit");
    const auto unit = std::find_if(q->units.begin(), q->units.end(),
                                   [&](const Unit& u) { return limit.unit == u.name; });
    if (unit == q->units.end()) {
      std::string known;
      for (const Unit& u : q->units) known += (known.empty() ? "" : ", ") + std::string(u.name);
      throw InputError(r.field("unit"), "\"" + limit.unit + "\" is not a unit of " +
                                            limit.quantity + "; allowed: " + known);
    }
    limit.max_si = limit.max * unit->to_si;
    limit.source = r.string("source");
    if (limit.source.empty())
      throw InputError(r.field("source"), "must name where the value comes from");
    limit.checked = r.boolean_or("checked", false);
    limit.note = r.string_or("note", "");
    r.finish();
    out.limits.push_back(limit);
  }
  reader.finish();
  return out;
}

DesignLimits load_design_limits(const std::string& path) {
  try {
    return parse_design_limits(read_json_file(path), path);
  } catch (const InputError& e) {
    if (e.field().rfind(path, 0) == 0) throw;
    throw InputError(path + ": " + e.field(), std::string(e.what()).substr(e.field().size() + 2));
  }
}

bool depends_on_speed(const std::string& quantity) {
  const QuantityInfo* q = find_quantity(quantity);
  if (!q) throw std::invalid_argument("depends_on_speed: unknown quantity " + quantity);
  return q->speed_dependent;
}

double quantity_at(const std::string& quantity, const track::TrackPoint& p, double speed,
                   double gravity, double rail_head_distance) {
  const int q = index_of(quantity);
  if (q < 0) throw std::invalid_argument("quantity_at: unknown quantity " + quantity);
  return std::abs(values_at(p, speed, gravity, rail_head_distance)[q]);
}

double section_maximum(const track::Route& route, int section, const std::string& quantity,
                       double speed, double gravity, double step) {
  const int q = index_of(quantity);
  if (q < 0) throw std::invalid_argument("section_maximum: unknown quantity " + quantity);
  const double s0 = route.section_begin(section), len = route.section_length(section);
  const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
  double largest = 0.0;
  for (int j = 0; j <= n; ++j) {
    const track::TrackPoint p =
        route.at_in_section(section, s0 + len * j / n, track::PositionMode::kSkip);
    largest =
        std::max(largest, std::abs(values_at(p, speed, gravity, route.rail_head_distance())[q]));
  }
  return largest;
}

const DesignLimits& default_design_limits() {
  static const DesignLimits limits = parse_design_limits(
      nlohmann::json::parse(default_design_limits_json()), "cases/design-limits.json");
  return limits;
}

std::vector<LimitCheckResult> check_design_limits(const track::Route& route,
                                                  const std::vector<SpeedCondition>& speeds,
                                                  double gravity, const DesignLimits& limits,
                                                  double step) {
  require_positive("--criteria-step-m", step);
  std::vector<Maxima> maxima;
  for (const SpeedCondition& c : speeds)
    maxima.push_back(route_maxima(route, c.speed, gravity, step));
  std::vector<LimitCheckResult> out;
  for (const DesignLimit& limit : limits.limits) {
    const int q = index_of(limit.quantity);
    const double to_unit = limit.max / limit.max_si;
    const bool per_speed = find_quantity(limit.quantity)->speed_dependent;
    for (std::size_t k = 0; k < speeds.size(); ++k) {
      if (!per_speed && k > 0) break;
      LimitCheckResult r;
      r.limit = limit;
      if (per_speed) r.condition = speeds[k].name, r.speed = speeds[k].speed;
      r.maximum = maxima[k].value[q] * to_unit;
      r.at_m = maxima[k].at[q];
      r.margin = limit.max - r.maximum;
      r.passed = r.margin >= 0.0;
      out.push_back(r);
    }
  }
  return out;
}

std::string describe(const LimitCheckResult& c) {
  const auto round = [](double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.4g", v);
    return std::string(buffer);
  };
  std::string where;
  if (c.speed > 0.0) {
    where = " [" + (c.condition.empty() ? "" : c.condition + ", ") + round(c.speed) + " m/s]";
  }
  return c.limit.quantity + where + ": " + round(c.maximum) + " " + c.limit.unit +
         " at l = " + round(c.at_m) + " m, limit " + round(c.limit.max) + " " + c.limit.unit +
         ", margin " + round(c.margin) + " " + c.limit.unit + (c.passed ? "  ok" : "  EXCEEDED") +
         " (" + c.limit.source + (c.limit.checked ? "" : "; not checked against the source") + ")";
}

nlohmann::json checks_json(const std::vector<LimitCheckResult>& checks) {
  nlohmann::json out = nlohmann::json::array();
  for (const LimitCheckResult& c : checks) {
    nlohmann::json j = {{"id", c.limit.id},         {"quantity", c.limit.quantity},
                        {"unit", c.limit.unit},     {"limit", c.limit.max},
                        {"maximum", c.maximum},     {"l_m", c.at_m},
                        {"margin", c.margin},       {"passed", c.passed},
                        {"source", c.limit.source}, {"checked_against_source", c.limit.checked}};
    if (c.speed > 0.0) {
      j["speed_mps"] = c.speed;
      if (!c.condition.empty()) j["condition"] = c.condition;
    }
    out.push_back(j);
  }
  return out;
}

}  // namespace tcopt::alignment
