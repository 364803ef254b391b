#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace tcopt::cases {

/// Reads a case file for evaluation elsewhere (a worker on another machine, the campaign
/// store): "vehicle" and "track" given as file names (relative to the case file's folder) are
/// replaced by the files' contents, and a measured irregularity file the track names
/// ("track.irregularities.measured.file", relative to the track file's folder, or the case's
/// for an inline track) by its samples. The case then means the same on every worker whatever its
/// working directory, and its content hash changes when a parameter file does, so the store
/// never answers a job with results of other parameters. A limits file the optimisation
/// section names ("optimisation.design_limits.file") becomes its "limits" array. Throws InputError
/// naming the field when a referenced file cannot be read or is not JSON.
nlohmann::json read_self_contained_case(const std::string& path);

/// The same for a case already read from `base_directory`.
nlohmann::json self_contained_case(nlohmann::json root, const std::string& base_directory);

}  // namespace tcopt::cases
