// One simulation of the seed's route (cases/paper-route.json, Eq. 11 curve, 45 m/s): wall
// time, solver steps, right-hand-side evaluations and real-time factor; 2 m jobs as a worker
// evaluates them (sim::evaluate, what evaluation/'s SimulationEvaluator calls), with the
// contact geometry shared between jobs and built afresh for each; and a sweep of 20 seed-route
// jobs with different coefficients in one process, as one worker runs an optimiser's jobs.
// The seed route on irregular track (cases/paper-route-irregular.json: ERRI low, seed 1,
// 3-70 m), all four quantities and each of alignment and level alone, over the whole route
// and with the car body stopping at 145 m (the leading wheelset at 149 m, 3.5 m before the circle),
// with the solver's error-test failures and Jacobians (docs/model.md Sec. 11, "What it costs").
// Report the medians of the repetitions (5 here); the first repetition of a shared-geometry run
// builds the geometry. Uses only interfaces that main at 97c2ded has too, so the same file measures
// a previous build beside the new one (docs/model.md Sec. 9). Where the time goes:
// bench/time_split.py.
#include <optional>
#include <vector>

#include <benchmark/benchmark.h>

#include "common/case/case.h"
#include "common/sim/evaluate.h"
#include "common/sim/simulation.h"
#include "common/track/irregularities.h"
#include "common/track/route.h"
#include "common/vehicle/track_route_geometry.h"

namespace {

tcopt::cases::Case seed_route() {
  return tcopt::cases::load_case(TCOPT_SOURCE_DIR "/cases/paper-route.json");
}

void BM_SeedRouteSimulation(benchmark::State& state) {
  const tcopt::cases::Case c = seed_route();
  tcopt::sim::Evaluation e;
  for (auto _ : state) {
    e = tcopt::sim::evaluate(c, {});
    benchmark::DoNotOptimize(e.run.qf);
  }
  const double simulated_s = e.run.reached_m / c.speed;
  state.counters["steps"] = static_cast<double>(e.run.statistics.steps);
  state.counters["rhs_evaluations"] = static_cast<double>(e.run.statistics.rhs_evaluations);
  state.counters["jacobian_rhs_evaluations"] =
      static_cast<double>(e.run.statistics.jacobian_rhs_evaluations);
  state.counters["jacobians"] = static_cast<double>(e.run.statistics.jacobian_evaluations);
  state.counters["simulated_s"] = simulated_s;
  state.counters["real_time_factor"] = e.run.wall_time_s / simulated_s;
  state.counters["ok"] = e.run.status == tcopt::sim::RunStatus::kOk ? 1.0 : 0.0;
}
BENCHMARK(BM_SeedRouteSimulation)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(5);

// Which irregularities of the irregular seed route run, and how far.
enum class IrregularQuantities { kAll, kAlignmentOnly, kLevelOnly };

tcopt::cases::Case irregular_seed_route(IrregularQuantities which, std::optional<double> end_m) {
  tcopt::cases::Case c =
      tcopt::cases::load_case(TCOPT_SOURCE_DIR "/cases/paper-route-irregular.json");
  auto& spec = std::get<tcopt::track::SyntheticIrregularitySpec>(c.track.irregularities->source);
  using Q = tcopt::track::IrregularityQuantity;
  if (which != IrregularQuantities::kAll) {
    spec.quantities = {false, false, false, false};
    const Q on = which == IrregularQuantities::kAlignmentOnly ? Q::kAlignment : Q::kLevel;
    spec.quantities[static_cast<std::size_t>(on)] = true;
  }
  c.simulation.end_m = end_m;
  return c;
}

// One simulation per iteration; the CPU time column is what the performance goal counts
// (issue 29: the irregular seed route <= 0.15 s CPU per simulation).
void BM_IrregularSeedRoute(benchmark::State& state, IrregularQuantities which,
                           std::optional<double> end_m) {
  const tcopt::cases::Case c = irregular_seed_route(which, end_m);
  tcopt::sim::Evaluation e;
  for (auto _ : state) {
    e = tcopt::sim::evaluate(c, {});
    benchmark::DoNotOptimize(e.run.qf);
  }
  const tcopt::sim::IntegratorStatistics& st = e.run.statistics;
  state.counters["steps"] = static_cast<double>(st.steps);
  state.counters["error_test_failures"] = static_cast<double>(st.error_test_failures);
  state.counters["convergence_failures"] = static_cast<double>(st.convergence_failures);
  state.counters["jacobians"] = static_cast<double>(st.jacobian_evaluations);
  state.counters["rhs_evaluations"] = static_cast<double>(st.rhs_evaluations);
  state.counters["max_y_over_q"] = e.run.max_y_over_q;
  state.counters["ok"] = e.run.status == tcopt::sim::RunStatus::kOk ? 1.0 : 0.0;
}
BENCHMARK_CAPTURE(BM_IrregularSeedRoute, erri_low_all, IrregularQuantities::kAll, std::nullopt)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(5);
BENCHMARK_CAPTURE(BM_IrregularSeedRoute, erri_low_alignment, IrregularQuantities::kAlignmentOnly,
                  std::nullopt)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(5);
BENCHMARK_CAPTURE(BM_IrregularSeedRoute, erri_low_level, IrregularQuantities::kLevelOnly,
                  std::nullopt)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(5);
BENCHMARK_CAPTURE(BM_IrregularSeedRoute, erri_low_all_first_145m, IrregularQuantities::kAll, 145.0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(5);

tcopt::cases::Case two_metre_job(double start_m) {
  tcopt::cases::Case c = seed_route();
  c.simulation.start_m = start_m;
  c.simulation.end_m = start_m + 2.0;
  return c;
}

// The case's coefficients moved by a small amount that differs from job to job, as an
// optimiser's line search moves them. The first (A9) is moved: the case's tangency
// condition recomputes the second (A8) from the others.
std::vector<double> moved_coefficients(const tcopt::cases::Case& c, int job) {
  std::vector<double> k = c.route.sections[1].shape.polynomial.coefficients;
  k[0] += 1e-3 * job;
  return k;
}

// In the transition (100-102 m): the same job again and again, so a worker's caches answer
// everything that does not depend on time.
void BM_TwoMetreJobSharedGeometry(benchmark::State& state) {
  const tcopt::cases::Case c = two_metre_job(100.0);
  for (auto _ : state) benchmark::DoNotOptimize(tcopt::sim::evaluate(c, {}).run.qf);
}
BENCHMARK(BM_TwoMetreJobSharedGeometry)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5)
    ->Repetitions(5);

// In the transition with other coefficients in every job: the start's route geometry, and
// with it the static equilibrium (steady curving there), differs from job to job.
void BM_TwoMetreJobInTransitionNewCoefficients(benchmark::State& state) {
  const tcopt::cases::Case c = two_metre_job(100.0);
  static int job = 0;  // over all repetitions: every job is new
  for (auto _ : state) {
    benchmark::DoNotOptimize(tcopt::sim::evaluate(c, moved_coefficients(c, job++)).run.qf);
  }
}
BENCHMARK(BM_TwoMetreJobInTransitionNewCoefficients)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5)
    ->Repetitions(5);

// On the straight before the transition (40-42 m), other coefficients in every job: what the
// route's start shares between jobs.
void BM_TwoMetreJobOnStraightNewCoefficients(benchmark::State& state) {
  const tcopt::cases::Case c = two_metre_job(40.0);
  static int job = 0;  // over all repetitions: every job is new
  for (auto _ : state) {
    benchmark::DoNotOptimize(tcopt::sim::evaluate(c, moved_coefficients(c, job++)).run.qf);
  }
}
BENCHMARK(BM_TwoMetreJobOnStraightNewCoefficients)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5)
    ->Repetitions(5);

void BM_TwoMetreJobFreshGeometry(benchmark::State& state) {
  const tcopt::cases::Case c = two_metre_job(100.0);
  for (auto _ : state) {
    const tcopt::track::Route route(tcopt::sim::route_with_coefficients(c, {}));
    const tcopt::vehicle::TrackRouteGeometry geometry(route);
    const auto contact = tcopt::sim::make_contact_geometry(c.vehicle, c.track);
    const tcopt::sim::RunResult r =
        tcopt::sim::run_simulation({geometry, route.length(), c.speed, c.vehicle, c.track, *contact,
                                    c.simulation, c.gravity, std::nullopt});
    benchmark::DoNotOptimize(r.qf);
  }
}
BENCHMARK(BM_TwoMetreJobFreshGeometry)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5)
    ->Repetitions(5);

// 20 seed-route jobs with different coefficients in one process (one repetition: ~10 s).
void BM_SweepOf20SeedRouteJobs(benchmark::State& state) {
  const tcopt::cases::Case c = seed_route();
  long long steps = 0;
  for (auto _ : state) {
    for (int job = 0; job < 20; ++job) {
      const tcopt::sim::Evaluation e = tcopt::sim::evaluate(c, moved_coefficients(c, job));
      steps += e.run.statistics.steps;
      benchmark::DoNotOptimize(e.run.qf);
    }
  }
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_SweepOf20SeedRouteJobs)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(1);

}  // namespace
