#include "run/build_info.h"

#include "common/sim/model_version.h"

namespace tcopt::cli {
namespace {

struct BuildInfo {
  std::string release = "unknown";
  std::string source_revision = "unknown";
};

BuildInfo& info() {
  static BuildInfo i;
  return i;
}

}  // namespace

void set_build_info(std::string release, std::string source_revision) {
  info() = {std::move(release), std::move(source_revision)};
}

nlohmann::json build_info_json() {
  return {{"release", info().release},
          {"source", info().source_revision},
          {"model_version", sim::kModelVersion}};
}

}  // namespace tcopt::cli
