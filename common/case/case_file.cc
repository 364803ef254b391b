#include "common/case/case_file.h"
#include "common/util/relative_path.h"

#include <filesystem>

#include "common/track/irregularities.h"
#include "common/util/input_error.h"
#include "common/util/json_reader.h"

namespace tcopt::cases {
namespace {

/// "optimisation.design_limits.file" (a limits file, docs/alignment-export.md) becomes the
/// file's "limits", which the optimiser reads as the inline set.
void inline_design_limits_file(nlohmann::json& root, const std::string& base_directory) {
  auto optimisation = root.find("optimisation");
  if (optimisation == root.end() || !optimisation->is_object()) return;
  auto limits = optimisation->find("design_limits");
  if (limits == optimisation->end() || !limits->is_object()) return;
  auto file = limits->find("file");
  if (file == limits->end() || !file->is_string()) return;
  const std::string field = "optimisation.design_limits.file";
  if (limits->contains("limits")) {
    throw InputError(field, "and \"limits\" both give the set: give one of them");
  }
  const std::filesystem::path path = resolve_relative(file->get<std::string>(), base_directory);
  nlohmann::json content;
  try {
    content = read_json_file(path.string());
  } catch (const InputError& e) {
    throw InputError(field, std::string("names a limits file that cannot be used: ") + e.what());
  }
  if (!content.is_object() || !content.contains("limits")) {
    throw InputError(field, "names " + path.string() + ", which has no \"limits\" array");
  }
  (*limits)["limits"] = content["limits"];
  limits->erase("file");
}

}  // namespace

nlohmann::json self_contained_case(nlohmann::json root, const std::string& base_directory) {
  if (!root.is_object()) return root;  // parse_case names the problem
  // A track file's own references are relative to its folder.
  std::string track_directory = base_directory;
  for (const char* field : {"vehicle", "track"}) {
    auto it = root.find(field);
    if (it == root.end() || !it->is_string()) continue;
    const std::filesystem::path file = resolve_relative(it->get<std::string>(), base_directory);
    try {
      *it = read_json_file(file.string());
    } catch (const InputError& e) {
      throw InputError(field,
                       std::string("names a parameter file that cannot be used: ") + e.what());
    }
    if (std::string(field) == "track") track_directory = file.parent_path().string();
  }
  // A measured irregularity file named in the track, or in a condition, becomes its samples.
  if (auto track = root.find("track"); track != root.end() && track->is_object()) {
    if (auto irr = track->find("irregularities"); irr != track->end()) {
      track::inline_measured_file(*irr, track_directory, "track.irregularities.measured.file");
    }
  }
  // Each condition's own vehicle file travels as its content too.
  auto conditions = root.find("conditions");
  if (conditions != root.end() && conditions->is_array()) {
    for (std::size_t i = 0; i < conditions->size(); ++i) {
      auto& c = (*conditions)[i];
      if (!c.is_object()) continue;
      if (auto irr = c.find("irregularities"); irr != c.end()) {
        track::inline_measured_file(
            *irr, base_directory,
            "conditions[" + std::to_string(i) + "].irregularities.measured.file");
      }
      auto it = c.find("vehicle");
      if (it == c.end() || !it->is_string()) continue;
      const std::filesystem::path file = resolve_relative(it->get<std::string>(), base_directory);
      const std::string field = "conditions[" + std::to_string(i) + "].vehicle";
      try {
        *it = read_json_file(file.string());
      } catch (const InputError& e) {
        throw InputError(field,
                         std::string("names a parameter file that cannot be used: ") + e.what());
      }
    }
  }
  inline_design_limits_file(root, base_directory);
  return root;
}

nlohmann::json read_self_contained_case(const std::string& path) {
  return self_contained_case(read_json_file(path),
                             std::filesystem::path(path).parent_path().string());
}

}  // namespace tcopt::cases
