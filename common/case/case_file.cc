#include "common/case/case_file.h"

#include <filesystem>

#include "common/track/irregularities.h"
#include "common/util/input_error.h"
#include "common/util/json_reader.h"

namespace tcopt::cases {

namespace {

// A measured irregularity file named in the track ("irregularities.measured.file", relative
// to `base_directory`) becomes its samples, as the case file may give them inline.
void inline_irregularity_file(nlohmann::json& track, const std::string& base_directory) {
  if (!track.is_object()) return;
  const auto irregularities = track.find("irregularities");
  if (irregularities == track.end() || !irregularities->is_object()) return;
  const auto measured = irregularities->find("measured");
  if (measured == irregularities->end() || !measured->is_object()) return;
  const auto file_it = measured->find("file");
  if (file_it == measured->end() || !file_it->is_string()) return;
  std::filesystem::path file(file_it->get<std::string>());
  if (file.is_relative() && !base_directory.empty()) file = base_directory / file;
  nlohmann::json samples =
      track::read_irregularity_csv(file.string(), "track.irregularities.measured.file");
  measured->erase("file");
  for (auto& [key, value] : samples.items()) (*measured)[key] = std::move(value);
}

}  // namespace

nlohmann::json self_contained_case(nlohmann::json root, const std::string& base_directory) {
  if (!root.is_object()) return root;  // parse_case names the problem
  // A track file's own references are relative to its folder.
  std::string track_directory = base_directory;
  for (const char* field : {"vehicle", "track"}) {
    auto it = root.find(field);
    if (it == root.end() || !it->is_string()) continue;
    std::filesystem::path file(it->get<std::string>());
    if (file.is_relative() && !base_directory.empty()) file = base_directory / file;
    try {
      *it = read_json_file(file.string());
    } catch (const InputError& e) {
      throw InputError(field,
                       std::string("names a parameter file that cannot be used: ") + e.what());
    }
    if (std::string(field) == "track") track_directory = file.parent_path().string();
  }
  if (auto track = root.find("track"); track != root.end()) {
    inline_irregularity_file(*track, track_directory);
  }
  // Each condition's own vehicle file travels as its content too.
  auto conditions = root.find("conditions");
  if (conditions != root.end() && conditions->is_array()) {
    for (std::size_t i = 0; i < conditions->size(); ++i) {
      auto& c = (*conditions)[i];
      if (!c.is_object()) continue;
      auto it = c.find("vehicle");
      if (it == c.end() || !it->is_string()) continue;
      std::filesystem::path file(it->get<std::string>());
      if (file.is_relative() && !base_directory.empty()) file = base_directory / file;
      const std::string field = "conditions[" + std::to_string(i) + "].vehicle";
      try {
        *it = read_json_file(file.string());
      } catch (const InputError& e) {
        throw InputError(field,
                         std::string("names a parameter file that cannot be used: ") + e.what());
      }
    }
  }
  return root;
}

nlohmann::json read_self_contained_case(const std::string& path) {
  return self_contained_case(read_json_file(path),
                             std::filesystem::path(path).parent_path().string());
}

}  // namespace tcopt::cases
