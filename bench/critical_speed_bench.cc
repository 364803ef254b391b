// The car's critical speed on straight track (docs/model.md Sec. 8): bisection on speed
// between 45 and 150 m/s, each speed a run of 150 m from a 3 mm lateral offset, unstable
// when the leading wheelset's amplitude over the last third is still at least 10 % of the
// offset. One repetition (about ten simulations); the counters are the result.
#include <cstdio>
#include <string>

#include <benchmark/benchmark.h>

#include "common/case/case.h"
#include "common/sim/critical_speed.h"
#include "common/sim/simulation.h"

namespace {

void BM_CriticalSpeed(benchmark::State& state) {
  const tcopt::cases::Case c = tcopt::cases::load_case(TCOPT_SOURCE_DIR "/cases/paper-route.json");
  const auto contact = tcopt::sim::make_contact_geometry(c.vehicle, c.track);
  const tcopt::sim::CriticalSpeedOptions options;
  tcopt::sim::CriticalSpeedResult r;
  for (auto _ : state) {
    r = tcopt::sim::critical_speed(c.vehicle, c.track, *contact, c.simulation, options);
    benchmark::DoNotOptimize(r.critical_speed_mps);
  }
  state.counters["critical_speed_mps"] = r.critical_speed_mps;
  state.counters["highest_stable_mps"] = r.highest_stable_mps;
  state.counters["lowest_unstable_mps"] = r.lowest_unstable_mps;
  state.counters["bracketed"] = r.bracketed ? 1.0 : 0.0;
  state.counters["runs"] = static_cast<double>(r.runs.size());
  for (const tcopt::sim::StabilityRun& run : r.runs) {
    const std::string status(tcopt::sim::to_string(run.status));
    std::fprintf(stderr, "v = %.2f m/s: %s, middle %.3f mm, late %.3f mm (%s)\n", run.speed_mps,
                 run.stable ? "stable" : "unstable", run.middle_amplitude_m * 1e3,
                 run.late_amplitude_m * 1e3, status.c_str());
  }
}
BENCHMARK(BM_CriticalSpeed)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(1);

}  // namespace
