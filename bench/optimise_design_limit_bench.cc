// Cost of a held design limit per point (optimise/design_limit_terms.h) on the seed route
// (cases/paper-route.json: transition 102.5 m), at the grid steps a case may set: what a
// constrained optimisation adds to each evaluation, beside a simulation's seconds.
#include <benchmark/benchmark.h>

#include "common/util/json_reader.h"
#include "optimise/prepared_optimisation.h"

namespace tcopt::coordinator {
namespace {

PreparedOptimisation seed_route(double step_m) {
  nlohmann::json c = read_json_file(std::string(TCOPT_SOURCE_DIR) + "/cases/paper-route.json");
  c["optimisation"] = {{"objective", "QF7"},
                       {"design_limits", {{"hold", {"ebo-cant-gradient"}}, {"step_m", step_m}}}};
  return prepare_optimisation(c, "paper-route");
}

// One evaluation of the held limit's constraint at a point off the initial curve.
void BM_HeldCantGradient(benchmark::State& state) {
  const double step_m = static_cast<double>(state.range(0)) * 1e-3;
  const PreparedOptimisation p = seed_route(step_m);
  const CoefficientConstraint& held = p.problem.coefficient_constraints.back();
  std::vector<double> x = p.problem.initial;
  x[0] -= 0.1;
  for (auto _ : state) benchmark::DoNotOptimize(held.function(x));
  state.SetLabel("step " + std::to_string(step_m) + " m");
}
BENCHMARK(BM_HeldCantGradient)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tcopt::coordinator
