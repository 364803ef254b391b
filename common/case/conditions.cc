#include "common/case/conditions.h"
#include "common/util/relative_path.h"

#include <filesystem>
#include <set>

#include "common/case/case_limits.h"
#include "common/track/irregularities.h"
#include "common/util/csv_writer.h"
#include "common/util/input_error.h"
#include "common/util/json_reader.h"
#include "common/vehicle/default_parameters.h"

namespace tcopt::cases {
namespace {

constexpr double kMaxWeight = 1.0e6;
constexpr std::size_t kMaxNameLength = 40;

std::string element_path(std::size_t i) { return "conditions[" + std::to_string(i) + "]"; }

// A condition's name names its output folder (DIR/<condition>/) and its columns
// (<condition>/QF7), so it is kept to characters safe in both.
void check_name(const std::string& field, const std::string& name) {
  bool ok = !name.empty() && name.size() <= kMaxNameLength;
  for (char ch : name) {
    const bool allowed = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                         (ch >= '0' && ch <= '9') || ch == '_' || ch == '-';
    ok = ok && allowed;
  }
  if (!ok) {
    throw InputError(field, "must be 1 to " + std::to_string(kMaxNameLength) +
                                " characters of A-Z, a-z, 0-9, '_' and '-', got \"" + name + "\"");
  }
}

nlohmann::json vehicle_content(const nlohmann::json& given, const std::string& field,
                               const std::string& base_directory) {
  if (given.is_null()) return nlohmann::json::parse(vehicle::default_vehicle_json());
  if (!given.is_string()) return given;  // parse_case names what is wrong with it
  const std::filesystem::path file = resolve_relative(given.get<std::string>(), base_directory);
  try {
    return read_json_file(file.string());
  } catch (const InputError& e) {
    throw InputError(field, std::string("names a vehicle file that cannot be used: ") + e.what());
  }
}

// The case's track as content: the shipped default, a file's content (relative to
// `base_directory`), or the inline object.
nlohmann::json track_content(const nlohmann::json& given, const std::string& base_directory) {
  if (given.is_null()) return nlohmann::json::parse(vehicle::default_track_json());
  if (!given.is_string()) return given;  // parse_case names what is wrong with it
  std::filesystem::path file(given.get<std::string>());
  if (file.is_relative() && !base_directory.empty()) file = base_directory / file;
  try {
    return read_json_file(file.string());
  } catch (const InputError& e) {
    throw InputError("track", std::string("names a track file that cannot be used: ") + e.what());
  }
}

// An entry's "seeds": unique integers >= 0, one realisation each of its synthetic
// irregularities, which then give no "seed" of their own.
std::vector<std::uint64_t> read_seeds(JsonReader& r, const nlohmann::json& entry) {
  const std::string field = r.field("seeds");
  const std::vector<long long> given = r.integer_array("seeds");
  if (given.empty()) throw InputError(field, "must list at least one seed");
  std::set<long long> seen;
  std::vector<std::uint64_t> seeds;
  for (long long s : given) {
    if (s < 0) throw InputError(field, "must be integers >= 0, got " + std::to_string(s));
    if (!seen.insert(s).second) throw InputError(field, "lists " + std::to_string(s) + " twice");
    seeds.push_back(static_cast<std::uint64_t>(s));
  }
  const auto irr = entry.find("irregularities");
  const bool synthetic = irr != entry.end() && irr->is_object() && irr->contains("synthetic") &&
                         irr->at("synthetic").is_object();
  if (!synthetic) {
    throw InputError(field,
                     "needs the condition's own synthetic irregularities "
                     "(\"irregularities\": {\"synthetic\": {...}}) to take the seeds");
  }
  if (irr->at("synthetic").contains("seed")) {
    throw InputError(r.field("irregularities") + ".synthetic.seed",
                     "is given by the condition's seeds; leave it out");
  }
  return seeds;
}

}  // namespace

std::vector<ConditionSource> condition_sources(const nlohmann::json& root) {
  std::vector<ConditionSource> out;
  if (!root.is_object() || !root.contains("conditions") || !root.at("conditions").is_array()) {
    return out;
  }
  const nlohmann::json& list = root.at("conditions");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const nlohmann::json& c = list[i];
    const auto seeds = c.is_object() ? c.find("seeds") : c.end();
    if (!c.is_object() || seeds == c.end() || !seeds->is_array()) {
      out.push_back({i, std::nullopt});
      continue;
    }
    for (const nlohmann::json& s : *seeds) {
      if (s.is_number_integer() && s.get<long long>() >= 0) {
        out.push_back({i, static_cast<std::uint64_t>(s.get<long long>())});
      }
    }
  }
  return out;
}

std::vector<OperatingCondition> parse_conditions(const nlohmann::json& conditions) {
  if (!conditions.is_array() || conditions.empty()) {
    throw InputError("conditions", std::string("must be a non-empty array of conditions, got ") +
                                       conditions.dump());
  }
  if (conditions.size() > kMaxConditions) {
    throw InputError("conditions", "has " + std::to_string(conditions.size()) +
                                       " conditions, at most " + std::to_string(kMaxConditions) +
                                       " allowed");
  }
  std::vector<OperatingCondition> out;
  std::set<std::string> names;
  const auto add = [&](OperatingCondition c, const std::string& field) {
    check_name(field, c.name);
    if (!names.insert(c.name).second) {
      throw InputError(field, "\"" + c.name + "\" names two conditions");
    }
    out.push_back(std::move(c));
    if (out.size() > kMaxConditions) {
      throw InputError("conditions", "has more than " + std::to_string(kMaxConditions) +
                                         " conditions (each of an entry's seeds counts one)");
    }
  };
  for (std::size_t i = 0; i < conditions.size(); ++i) {
    if (!conditions[i].is_object()) {
      throw InputError(element_path(i),
                       std::string("must be an object, got ") + conditions[i].type_name());
    }
    JsonReader r(conditions[i], element_path(i));
    OperatingCondition c;
    c.entry = i;
    c.name = r.string("name");
    c.description = r.string_or("description", "");
    c.speed = r.number("speed_mps");
    require_positive(r.field("speed_mps"), c.speed);
    c.weight = r.number_or("weight", 1.0);
    if (!(c.weight > 0.0 && c.weight <= kMaxWeight)) {
      throw InputError(r.field("weight"), "must be in (0, 1e6], got " + format_number(c.weight));
    }
    c.friction_coefficient = r.optional_number("friction_coefficient");
    if (c.friction_coefficient &&
        !(*c.friction_coefficient > 0.0 && *c.friction_coefficient <= 1.0)) {
      throw InputError(r.field("friction_coefficient"),
                       "must be in (0, 1], got " + format_number(*c.friction_coefficient));
    }
    if (r.has("irregularities")) {
      c.own_irregularities = true;
      // Checked in full by parse_case on the condition's case (its track carries them).
      const nlohmann::json& irr = r.value("irregularities");
      if (!irr.is_object()) {
        throw InputError(
            r.field("irregularities"),
            "must be an irregularities object (docs/case-format.md), got " + irr.dump());
      }
    }
    if (r.has("vehicle")) {
      const nlohmann::json& v = r.value("vehicle");
      if (!v.is_object() && !v.is_string()) {
        throw InputError(r.field("vehicle"),
                         "must be a parameter object or a file name, got " + v.dump());
      }
    }
    std::vector<std::uint64_t> seeds;
    if (r.has("seeds")) seeds = read_seeds(r, conditions[i]);
    r.finish();
    if (seeds.empty()) {
      add(std::move(c), r.field("name"));
      continue;
    }
    for (std::uint64_t seed : seeds) {
      OperatingCondition realisation = c;
      realisation.name = c.name + "-s" + std::to_string(seed);
      realisation.seed = seed;
      add(std::move(realisation), r.field("seeds"));
    }
  }
  return out;
}

nlohmann::json condition_case(const nlohmann::json& root, std::size_t index,
                              const std::string& base_directory) {
  const nlohmann::json& list = root.at("conditions");
  const std::vector<ConditionSource> sources = condition_sources(root);
  const ConditionSource source = sources.at(index);
  const nlohmann::json& condition = list.at(source.entry);
  nlohmann::json out = root;
  out.erase("conditions");
  out.erase("optimisation");
  std::string condition_name = condition.at("name").get<std::string>();
  if (source.seed) condition_name += "-s" + std::to_string(*source.seed);
  const auto case_name = root.find("name");
  out["name"] = case_name != root.end() && case_name->is_string()
                    ? case_name->get<std::string>() + "-" + condition_name
                    : condition_name;
  if (condition.contains("description")) out["description"] = condition.at("description");
  out["speed_mps"] = condition.at("speed_mps");
  const std::string path = element_path(source.entry);
  nlohmann::json vehicle =
      condition.contains("vehicle")
          ? vehicle_content(condition.at("vehicle"), path + ".vehicle", base_directory)
          : vehicle_content(root.contains("vehicle") ? root.at("vehicle") : nlohmann::json(),
                            "vehicle", base_directory);
  if (condition.contains("friction_coefficient")) {
    // Never dropped silently: a vehicle without wheel data to override is an error.
    if (!vehicle.is_object() || !vehicle.contains("wheel") || !vehicle.at("wheel").is_object()) {
      throw InputError(path + ".friction_coefficient",
                       "the condition's vehicle has no \"wheel\" object whose "
                       "friction_coefficient it could replace");
    }
    vehicle["wheel"]["friction_coefficient"] = condition.at("friction_coefficient");
  }
  out["vehicle"] = std::move(vehicle);
  if (condition.contains("irregularities")) {
    // The case's track (or the shipped one) with the condition's irregularities, a measured
    // file's samples in place: one realisation or measured line per condition.
    nlohmann::json track =
        track_content(root.contains("track") ? root.at("track") : nlohmann::json(), base_directory);
    nlohmann::json irregularities = condition.at("irregularities");
    track::inline_measured_file(irregularities, base_directory,
                                path + ".irregularities.measured.file");
    if (source.seed && irregularities.contains("synthetic")) {
      irregularities["synthetic"]["seed"] = *source.seed;
    }
    if (track.is_object()) track["irregularities"] = std::move(irregularities);
    out["track"] = std::move(track);
  }
  return out;
}

std::vector<std::string> condition_names(const nlohmann::json& root) {
  std::vector<std::string> names;
  for (const ConditionSource& s : condition_sources(root)) {
    std::string name = root.at("conditions").at(s.entry).at("name").get<std::string>();
    if (s.seed) name += "-s" + std::to_string(*s.seed);
    names.push_back(std::move(name));
  }
  return names;
}

}  // namespace tcopt::cases
