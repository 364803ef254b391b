#include "run/critical_speed_study.h"

#include <filesystem>
#include <fstream>
#include <ostream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "common/case/case.h"
#include "common/sim/simulation.h"
#include "common/util/csv_writer.h"
#include "common/util/input_error.h"

namespace tcopt::cli {

namespace {

/// The search's checks, naming the command's options (critical_speed.low_mps -> --low-mps).
void validate_options(const sim::CriticalSpeedOptions& search) {
  try {
    search.validate("critical_speed");
  } catch (const InputError& e) {
    std::string option = e.field().substr(std::string("critical_speed.").size());
    for (char& ch : option) ch = ch == '_' ? '-' : ch;
    const std::string what = e.what();
    throw InputError("--" + option, what.substr(e.field().size() + 2));
  }
}

}  // namespace

int critical_speed_study(const CriticalSpeedStudyOptions& o, std::ostream& out) {
  validate_options(o.search);
  const cases::Case c = cases::load_case(o.case_file);
  const auto contact = sim::make_contact_geometry(c.vehicle, c.track);
  const sim::CriticalSpeedResult r =
      sim::critical_speed(c.vehicle, c.track, *contact, c.simulation, o.search);

  const std::filesystem::path dir(o.out);
  std::filesystem::create_directories(dir);
  {
    CsvWriter csv((dir / "runs.csv").string(), {"run", "speed_mps", "status", "stable",
                                                "middle_amplitude_mm", "late_amplitude_mm"});
    for (std::size_t i = 0; i < r.runs.size(); ++i) {
      const sim::StabilityRun& run = r.runs[i];
      csv.text_row({std::to_string(i + 1), format_number(run.speed_mps),
                    std::string(sim::to_string(run.status)), run.stable ? "1" : "0",
                    format_number(run.middle_amplitude_m * 1e3),
                    format_number(run.late_amplitude_m * 1e3)});
    }
  }
  const nlohmann::json summary = {
      {"case", c.name},
      {"vehicle", c.vehicle.name},
      {"bracketed", r.bracketed},
      {"critical_speed_mps", r.bracketed ? nlohmann::json(r.critical_speed_mps) : nullptr},
      {"highest_stable_mps", r.highest_stable_mps},
      {"lowest_unstable_mps", r.lowest_unstable_mps},
      {"runs", r.runs.size()},
      {"options",
       {{"low_mps", o.search.low_mps},
        {"high_mps", o.search.high_mps},
        {"tolerance_mps", o.search.tolerance_mps},
        {"offset_m", o.search.offset_m},
        {"length_m", o.search.length_m},
        {"residual_fraction", o.search.residual_fraction}}}};
  const std::string json_path = (dir / "critical-speed.json").string();
  std::ofstream file(json_path);
  file << summary.dump(2) << '\n';
  if (!file) throw std::runtime_error("cannot write " + json_path);

  for (const sim::StabilityRun& run : r.runs) {
    out << "  v = " << run.speed_mps << " m/s: " << (run.stable ? "stable" : "unstable")
        << " (late amplitude " << run.late_amplitude_m * 1e3 << " mm, "
        << sim::to_string(run.status) << ")\n";
  }
  if (!r.bracketed) {
    out << "critical-speed: not bracketed in [" << o.search.low_mps << ", " << o.search.high_mps
        << "] m/s ("
        << (r.runs.empty() || !r.runs.front().stable ? "the low speed is unstable"
                                                     : "the high speed is stable")
        << "); wrote " << json_path << '\n';
    return 3;
  }
  out << "critical-speed: " << r.critical_speed_mps << " m/s (stable at " << r.highest_stable_mps
      << ", unstable at " << r.lowest_unstable_mps << " m/s) for " << c.vehicle.name << "; wrote "
      << json_path << ", " << (dir / "runs.csv").string() << '\n';
  return 0;
}

}  // namespace tcopt::cli
