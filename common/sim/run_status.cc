#include "common/sim/run_status.h"

#include <array>
#include <utility>

namespace tcopt::sim {
namespace {
constexpr std::array<std::pair<RunStatus, std::string_view>, 7> kNames = {{
    {RunStatus::kOk, "ok"},
    {RunStatus::kDerailed, "derailed"},
    {RunStatus::kSolverFailed, "solver_failed"},
    {RunStatus::kTimeout, "timeout"},
    {RunStatus::kInvalidInput, "invalid_input"},
    {RunStatus::kWorkerFailed, "worker_failed"},
    {RunStatus::kBounded, "bounded"},
}};
}  // namespace

std::string_view to_string(RunStatus status) {
  for (const auto& [s, name] : kNames) {
    if (s == status) return name;
  }
  return "unknown";
}

std::optional<RunStatus> run_status_from_string(std::string_view text) {
  for (const auto& [s, name] : kNames) {
    if (name == text) return s;
  }
  return std::nullopt;
}

}  // namespace tcopt::sim
