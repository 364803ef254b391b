#include <filesystem>

#include "common/util/input_error.h"
#include "common/util/json_reader.h"
#include "common/util/relative_path.h"
#include "common/vehicle/default_parameters.h"

namespace tcopt::vehicle {
VehicleTopology vehicle_from_case(const nlohmann::json& json, const std::string& base_directory) {
  if (json.is_null())
    return parse_vehicle(nlohmann::json::parse(default_vehicle_json()), "vehicle");
  if (json.is_string()) {
    return parse_vehicle(
        read_json_file(resolve_relative(json.get<std::string>(), base_directory).string()),
        "vehicle");
  }
  if (json.is_object()) return parse_vehicle(json, "vehicle");
  throw InputError("vehicle", "must be a parameter object or a file name, got " + json.dump());
}

TrackParameters track_from_case(const nlohmann::json& json, const std::string& base_directory) {
  if (json.is_null()) {
    return parse_track_parameters(nlohmann::json::parse(default_track_json()), "track");
  }
  if (json.is_string()) {
    // A measured irregularity file it names is relative to the track file's folder.
    const std::string file = resolve_relative(json.get<std::string>(), base_directory).string();
    return parse_track_parameters(read_json_file(file), "track",
                                  std::filesystem::path(file).parent_path().string());
  }
  if (json.is_object()) return parse_track_parameters(json, "track", base_directory);
  throw InputError("track", "must be a parameter object or a file name, got " + json.dump());
}

}  // namespace tcopt::vehicle
