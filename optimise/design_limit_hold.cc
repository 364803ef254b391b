#include "optimise/design_limit_hold.h"

#include <algorithm>

#include "common/util/csv_writer.h"
#include "common/util/input_error.h"
#include "common/util/json_reader.h"

namespace tcopt::coordinator {
namespace {

/// The inline set, its errors named from `path` ("<path>.limits[2].unit").
alignment::DesignLimits inline_limits(const nlohmann::json& limits, const std::string& path) {
  try {
    return alignment::parse_design_limits({{"limits", limits}}, path);
  } catch (const InputError& e) {
    const std::string message = std::string(e.what()).substr(e.field().size() + 2);
    throw InputError(path + "." + e.field(), message);
  }
}

std::string known_ids(const alignment::DesignLimits& limits) {
  std::string out;
  for (const auto& l : limits.limits) out += (out.empty() ? "" : ", ") + l.id;
  return out;
}

}  // namespace

DesignLimitHold default_design_limit_hold() {
  DesignLimitHold hold;
  hold.limits = alignment::default_design_limits();
  return hold;
}

DesignLimitHold parse_design_limit_hold(const nlohmann::json& value, const std::string& path) {
  if (!value.is_object()) {
    throw InputError(path,
                     "must be an object: {\"hold\": [limit ids], \"limits\": [...], "
                     "\"step_m\": ...}");
  }
  JsonReader r(value, path);
  if (r.has("file")) {
    throw InputError(r.field("file"),
                     "names a limits file, which only a case read from its file can do (its "
                     "limits are then put in place as \"limits\"); give the limits inline");
  }
  DesignLimitHold hold = default_design_limit_hold();
  if (r.has("limits")) hold.limits = inline_limits(r.value("limits"), path);
  hold.step_m = r.number_or("step_m", hold.step_m);
  if (!(hold.step_m > 0.0 && hold.step_m <= kMaxDesignLimitStepM)) {
    throw InputError(r.field("step_m"), "must be in (0, " + format_number(kMaxDesignLimitStepM) +
                                            "] m, got " + format_number(hold.step_m));
  }
  if (!r.has("hold")) {
    throw InputError(r.field("hold"), "is required: the ids of the limits to hold (known: " +
                                          known_ids(hold.limits) + ")");
  }
  const nlohmann::json& ids = r.value("hold");
  if (!ids.is_array() || ids.empty()) {
    throw InputError(r.field("hold"), "must be a non-empty array of limit ids (known: " +
                                          known_ids(hold.limits) + ")");
  }
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::string field = r.field("hold") + "[" + std::to_string(i) + "]";
    if (!ids[i].is_string()) throw InputError(field, "must be a limit's id (a string)");
    const std::string id = ids[i].get<std::string>();
    const auto& set = hold.limits.limits;
    if (std::none_of(set.begin(), set.end(), [&](const auto& l) { return l.id == id; })) {
      throw InputError(field,
                       "no limit \"" + id + "\" in the set; known: " + known_ids(hold.limits));
    }
    if (std::find(hold.held.begin(), hold.held.end(), id) != hold.held.end()) {
      throw InputError(field, "\"" + id + "\" is held twice");
    }
    hold.held.push_back(id);
  }
  r.finish();
  return hold;
}

}  // namespace tcopt::coordinator
