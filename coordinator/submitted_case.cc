#include "coordinator/submitted_case.h"

#include <string>

#include "common/util/input_error.h"
#include "proto/printable.h"

namespace tcopt::coordinator {
namespace {

[[noreturn]] void refuse(const std::string& field, const nlohmann::json& value) {
  throw InputError(field, "names a file (" + proto::printable(value.get<std::string>(), 100) +
                              "); a submitted case carries the content, never a file name (the "
                              "coordinator reads no file a client names: `tcopt submit`, `sweep` "
                              "and `optimise --detach` put the files' content in place)");
}

/// `object[key]` when `object` is an object holding it, else null.
const nlohmann::json* member(const nlohmann::json& object, const char* key) {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

void require_content(const nlohmann::json& object, const char* key, const std::string& field) {
  const nlohmann::json* value = member(object, key);
  if (value && value->is_string()) refuse(field, *value);
}

void require_measured_content(const nlohmann::json& owner, const std::string& field) {
  const nlohmann::json* irregularities = member(owner, "irregularities");
  if (!irregularities) return;
  if (const nlohmann::json* measured = member(*irregularities, "measured")) {
    require_content(*measured, "file", field + ".irregularities.measured.file");
  }
}

/// A profile name other than the built-in one is a file's name (common/sim/simulation.cc).
void require_built_in_profile(const nlohmann::json* owner, const char* part, const char* built_in,
                              const std::string& field) {
  if (!owner) return;
  const nlohmann::json* p = member(*owner, part);
  const nlohmann::json* profile = p ? member(*p, "profile") : nullptr;
  if (profile && profile->is_string() && profile->get<std::string>() != built_in) {
    refuse(field + "." + part + ".profile", *profile);
  }
}

}  // namespace

void require_self_contained(const nlohmann::json& case_content) {
  if (!case_content.is_object()) return;  // the model's check names what is wrong with it
  require_content(case_content, "vehicle", "vehicle");
  require_content(case_content, "track", "track");
  if (const nlohmann::json* track = member(case_content, "track")) {
    require_measured_content(*track, "track");
  }
  require_built_in_profile(member(case_content, "vehicle"), "wheel", "S1002", "vehicle");
  require_built_in_profile(member(case_content, "track"), "rail", "60E1", "track");
  if (const nlohmann::json* optimisation = member(case_content, "optimisation")) {
    if (const nlohmann::json* limits = member(*optimisation, "design_limits")) {
      require_content(*limits, "file", "optimisation.design_limits.file");
    }
  }
  const nlohmann::json* conditions = member(case_content, "conditions");
  if (!conditions || !conditions->is_array()) return;
  for (std::size_t i = 0; i < conditions->size(); ++i) {
    const nlohmann::json& c = (*conditions)[i];
    const std::string at = "conditions[" + std::to_string(i) + "]";
    require_content(c, "vehicle", at + ".vehicle");
    require_measured_content(c, at);
    require_built_in_profile(member(c, "vehicle"), "wheel", "S1002", at + ".vehicle");
  }
}

}  // namespace tcopt::coordinator
