#include "common/vehicle/track_parameters.h"

#include <filesystem>

#include "common/util/input_error.h"
#include "common/util/json_reader.h"

namespace tcopt::vehicle {
namespace {

std::string join(const std::string& path, const char* field) {
  return path.empty() ? std::string(field) : path + "." + field;
}

TrackDirection read_direction(JsonReader r, const std::string& path) {
  TrackDirection d;
  d.mass_kg = r.number("mass_kg");
  d.stiffness_npm = r.number("stiffness_npm");
  d.damping_nspm = r.number("damping_nspm");
  if (r.string("source").empty()) {
    throw InputError(join(path, "source"), "must say where the numbers come from, got \"\"");
  }
  r.finish();
  return d;
}

void validate_direction(const TrackDirection& d, const std::string& path) {
  require_positive(join(path, "mass_kg"), d.mass_kg);
  require_positive(join(path, "stiffness_npm"), d.stiffness_npm);
  require_non_negative(join(path, "damping_nspm"), d.damping_nspm);
}

}  // namespace

void TrackParameters::validate(const std::string& path) const {
  validate_direction(lateral, join(path, "lateral"));
  validate_direction(vertical, join(path, "vertical"));
  const std::string r = join(path, "rail");
  if (rail.profile.empty()) throw InputError(join(r, "profile"), "must not be empty");
  require_in_range(join(r, "inclination"), rail.inclination, 0.0, 0.1);
  require_in_range(join(r, "gauge_m"), rail.gauge_m, 0.9, 1.7);
}

TrackParameters parse_track_parameters(const nlohmann::json& json, const std::string& path,
                                       const std::string& base_directory) {
  JsonReader r(json, path);
  TrackParameters p;
  p.name = r.string("name");
  r.string_or("source", "");
  p.lateral = read_direction(r.object("lateral"), join(path, "lateral"));
  p.vertical = read_direction(r.object("vertical"), join(path, "vertical"));
  {
    JsonReader rail = r.object("rail");
    p.rail.profile = rail.string("profile");
    p.rail.inclination = rail.number("inclination");
    p.rail.gauge_m = rail.number("gauge_m");
    if (rail.string("source").empty()) {
      throw InputError(join(path, "rail.source"), "must say where the numbers come from");
    }
    rail.finish();
  }
  if (r.has("irregularities")) {
    p.irregularities = track::parse_irregularities(r.value("irregularities"),
                                                   join(path, "irregularities"), base_directory);
  }
  r.finish();
  p.validate(path);
  return p;
}

TrackParameters load_track_parameters(const std::string& file) {
  return parse_track_parameters(read_json_file(file), "track",
                                std::filesystem::path(file).parent_path().string());
}

}  // namespace tcopt::vehicle
