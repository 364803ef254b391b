#pragma once
// What ran, for every output the commands write (optimum.json, summary.json): the release,
// the commit the sources were at, and the model version that keys every stored result. The
// release and commit are the tcopt binary's (cli/main.cc sets them once at start-up); a
// library caller that never sets them gets "unknown".
#include <string>

#include <nlohmann/json.hpp>

namespace tcopt::cli {

/// Sets the release and source commit; called once, before any command runs.
void set_build_info(std::string release, std::string source_revision);

/// {"release": ..., "source": ..., "model_version": sim::kModelVersion}.
nlohmann::json build_info_json();

}  // namespace tcopt::cli
