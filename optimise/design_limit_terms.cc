#include "optimise/design_limit_terms.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "alignment/limit_bounds.h"
#include "common/util/csv_writer.h"
#include "common/util/input_error.h"

namespace tcopt::coordinator {
namespace {

/// One held limit at one speed, with what every function of a point measures against.
struct HeldCheck {
  alignment::DesignLimit limit;
  alignment::SpeedCondition speed;  ///< speed 0 for a speed-free quantity
  OptimisedTransitions transitions;
  track::RouteSpec route;
  std::vector<int> free_sections;
  double gravity = 0.0;
  double step = 0.0;
  double fixed_maximum = 0.0;  ///< SI, over the sections no coefficient changes
};

std::vector<int> free_sections(const OptimisedTransitions& transitions) {
  std::vector<int> out;
  for (const auto& t : transitions.transitions()) out.push_back(t.section);
  return out;
}

/// The SI value of limit `id` of the set.
double limit_si(const DesignLimitHold& hold, const std::string& id) {
  for (const auto& l : hold.limits.limits) {
    if (l.id == id) return l.max_si;
  }
  throw std::invalid_argument("design_limits_json: no limit " + id);
}

/// The candidate's largest value, SI.
double largest(const HeldCheck& h, const std::vector<double>& x) {
  const track::Route r(h.transitions.simulated_route(h.route, x));
  double m = h.fixed_maximum;
  for (int sec : h.free_sections) {
    m = std::max(
        m, alignment::section_maximum(r, sec, h.limit.quantity, h.speed.speed, h.gravity, h.step));
  }
  return m;
}

/// A value for a message, 4 significant digits.
std::string short_number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

std::string speed_text(const alignment::SpeedCondition& s) {
  if (s.speed <= 0.0) return "";
  return " at " + (s.name.empty() ? "" : s.name + ", ") + format_number(s.speed) + " m/s";
}

/// Refuses a limit no shape of the transitions can hold, naming `field`.
void require_attainable(const HeldCheck& h, const track::Route& initial, const std::string& field) {
  const alignment::LeastMaximum least = alignment::least_maximum(
      initial, h.free_sections, h.limit.quantity, h.speed.speed, h.gravity, h.step);
  if (!(least.value > h.limit.max_si)) return;
  const double to_unit = h.limit.max / h.limit.max_si;
  const bool free = std::find(h.free_sections.begin(), h.free_sections.end(), least.section) !=
                    h.free_sections.end();
  const std::string where =
      free ? "over the optimised transition route.sections[" + std::to_string(least.section) +
                 "] any shape keeping its end values reaches at least " +
                 short_number(least.value * to_unit) + " " + h.limit.unit +
                 " (the change over the transition divided by its length: a longer transition" +
                 (alignment::depends_on_speed(h.limit.quantity) ? " or a lower speed" : "") +
                 " is needed)"
           : "route.sections[" + std::to_string(least.section) +
                 "], which the optimisation does not change, reaches " +
                 short_number(least.value * to_unit) + " " + h.limit.unit;
  throw InputError(field, "limit \"" + h.limit.id + "\" (" + h.limit.quantity +
                              " <= " + format_number(h.limit.max) + " " + h.limit.unit +
                              speed_text(h.speed) + ") cannot hold on this route: " + where);
}

}  // namespace

std::vector<alignment::SpeedCondition> design_limit_speeds(const cases::Case& c) {
  std::vector<alignment::SpeedCondition> out;
  if (c.conditions.empty()) out.push_back({"", c.speed});
  for (const auto& k : c.conditions) out.push_back({k.name, k.speed});
  return out;
}

std::string unit_token(const std::string& unit) {
  if (unit == "1") return "";
  if (unit.rfind("m/s", 0) == 0) {  // m/s, m/s^2, m/s^3: the project's mps, mps2, mps3
    std::string power = unit.substr(3);
    if (!power.empty() && power[0] == '^') power.erase(0, 1);
    return "mps" + power;
  }
  std::string out = unit;
  if (const auto slash = out.find('/'); slash != std::string::npos) out.replace(slash, 1, "_per_");
  return out;
}

DesignLimitTerms design_limit_terms(const OptimisedTransitions& transitions,
                                    const track::RouteSpec& route,
                                    const std::vector<alignment::SpeedCondition>& speeds,
                                    double gravity, const DesignLimitHold& hold,
                                    double feasibility_tolerance, const std::string& path) {
  const track::Route initial(route);
  const std::vector<int> free = free_sections(transitions);
  DesignLimitTerms terms;
  for (std::size_t i = 0; i < hold.held.size(); ++i) {
    const auto& set = hold.limits.limits;
    const auto limit =
        std::find_if(set.begin(), set.end(), [&](const auto& l) { return l.id == hold.held[i]; });
    if (limit == set.end()) {
      throw InputError(path + ".hold[" + std::to_string(i) + "]",
                       "no limit \"" + hold.held[i] + "\" in the set");
    }
    const bool per_speed = alignment::depends_on_speed(limit->quantity);
    for (std::size_t k = 0; k < speeds.size(); ++k) {
      if (!per_speed && k > 0) break;
      HeldCheck h{*limit,      per_speed ? speeds[k] : alignment::SpeedCondition{},
                  transitions, route,
                  free,        gravity,
                  hold.step_m, 0.0};
      for (int sec = 0; sec < initial.section_count(); ++sec) {
        if (std::find(free.begin(), free.end(), sec) != free.end()) continue;
        h.fixed_maximum = std::max(h.fixed_maximum,
                                   alignment::section_maximum(initial, sec, limit->quantity,
                                                              h.speed.speed, gravity, hold.step_m));
      }
      require_attainable(h, initial, path + ".hold[" + std::to_string(i) + "]");
      const auto measured = std::make_shared<const HeldCheck>(std::move(h));
      const double unit_si = limit->max_si / limit->max;
      const std::string condition =
          per_speed && !speeds[k].name.empty() ? "." + speeds[k].name : "";
      const std::string token = unit_token(limit->unit);
      terms.values.push_back({limit->id + condition + "_max" + (token.empty() ? "" : "_" + token),
                              [measured, unit_si](const std::vector<double>& x) {
                                return largest(*measured, x) / unit_si;
                              }});
      const double bound_si = limit->max_si - feasibility_tolerance * unit_si;
      terms.constraints.push_back({limit->id + ": " + limit->quantity +
                                       " <= " + format_number(limit->max) + " " + limit->unit +
                                       speed_text(measured->speed),
                                   [measured, bound_si](const std::vector<double>& x) {
                                     return largest(*measured, x) - bound_si;
                                   },
                                   unit_si});
    }
  }
  return terms;
}

nlohmann::json design_limits_json(const OptimisedTransitions& transitions,
                                  const track::RouteSpec& route,
                                  const std::vector<alignment::SpeedCondition>& speeds,
                                  double gravity, const DesignLimitHold& hold,
                                  const std::vector<double>& initial,
                                  const std::vector<double>& optimum) {
  const auto checks = [&](const std::vector<double>& x) {
    const track::Route r(transitions.simulated_route(route, x));
    nlohmann::json out = alignment::checks_json(
        alignment::check_design_limits(r, speeds, gravity, hold.limits, hold.step_m));
    for (auto& c : out) {
      const std::string id = c["id"].get<std::string>();
      c["held"] = std::find(hold.held.begin(), hold.held.end(), id) != hold.held.end();
    }
    return out;
  };
  // The least any shape allows, per check: a limit above it no optimisation can meet.
  nlohmann::json initial_checks = checks(initial);
  const track::Route case_route(route);
  for (auto& c : initial_checks) {
    const std::string quantity = c["quantity"].get<std::string>();
    const double to_unit = c["limit"].get<double>() / limit_si(hold, c["id"].get<std::string>());
    c["least_possible"] =
        to_unit * alignment::least_maximum(case_route, free_sections(transitions), quantity,
                                           c.value("speed_mps", 0.0), gravity, hold.step_m)
                      .value;
  }
  return {{"name", hold.limits.name},
          {"step_m", hold.step_m},
          {"held", hold.held},
          {"initial", initial_checks},
          {"optimum", checks(optimum)}};
}

}  // namespace tcopt::coordinator
