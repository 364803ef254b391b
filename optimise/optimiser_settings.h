#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace tcopt::coordinator {

/// The optimisation methods offered. Local methods run inside the moving exterior penalty
/// (seed Sec. 3.3) and evaluate one point per batch; population methods evaluate a whole
/// generation as one batch.
enum class Algorithm {
  kPowell,            ///< Powell's conjugate directions (NLopt PRAXIS) in a moving penalty
  kBobyqa,            ///< NLopt BOBYQA (quadratic models) in a moving penalty
  kCobyla,            ///< NLopt COBYLA (linear models) in a moving penalty
  kSbplx,             ///< NLopt Sbplx (Nelder-Mead on subspaces) in a moving penalty
  kPso,               ///< pagmo generational particle swarm (pso_gen), one batch per generation
  kGaco,              ///< pagmo extended ant colony (gaco), one batch per generation
  kHybrid,            ///< kPso first, then Powell polish from the best point found
  kMultiStartPowell,  ///< Powell from several starts at once, their points batched together
  kNsga2,             ///< pagmo NSGA-II for two objectives: a Pareto front, not one point
  /// Powell's conjugate directions with line searches of parallel_points trial points per
  /// batch, in a moving penalty (parallel_powell.h): the default, all workers busy.
  kParallelPowell,
  /// Asynchronous steady-state differential evolution (async_de.h): a new trial as soon as
  /// the oldest result returns, 4 * parallel_points in evaluation, no generation barrier.
  kAsyncDe,
};

/// File and command-line spelling: "powell", "bobyqa", "cobyla", "sbplx", "pso", "gaco",
/// "hybrid", "multistart_powell", "nsga2", "parallel_powell", "async_de".
std::string_view to_string(Algorithm algorithm);
std::optional<Algorithm> algorithm_from_string(std::string_view name);
/// The accepted names, comma separated, for error messages.
std::string algorithm_names();

/// True for the methods that evaluate one point per batch (the NLopt ones).
bool is_local(Algorithm algorithm);

/// Moving (sequential) exterior penalty: outer iteration k minimises
/// F_k(x) = f(x) + r_k * sum_j v_j(x)^2, where v_j >= 0 are the normalised constraint
/// violations (bounds b_i < A'_i < c_i and the extra inequality constraints) and
/// r_k = initial_weight * growth_factor^k. Each outer iteration starts from the previous
/// one's best point.
struct PenaltySchedule {
  /// r_0, weight of the squared normalised violation in the first outer iteration. > 0.
  double initial_weight = 100.0;
  /// r_{k+1} / r_k. > 1.
  double growth_factor = 10.0;
  /// Largest number of outer iterations (penalty weights tried). >= 1.
  int max_outer_iterations = 6;
  /// A point whose largest normalised violation is at most this counts as feasible and
  /// ends the outer loop. In [0, 1). The exterior penalty's minimiser lies outside an
  /// active constraint by about |grad f| / (2 r) in normalised units, so this tolerance and
  /// the weights decide how many outer iterations an active bound costs.
  double feasibility_tolerance = 1e-4;

  /// r_k for outer iteration k (0-based).
  double weight(int outer_iteration) const;
  /// The weight of the last outer iteration; population methods use it as a static penalty.
  double final_weight() const { return weight(max_outer_iterations - 1); }

  /// Throws InputError naming `prefix`.field, its value and the rule.
  void validate(const std::string& prefix) const;
};

/// Settings of one optimisation run (plain struct, Ceres style). Every field has a usable
/// default; validate() rejects an unusable combination naming the field.
struct OptimiserSettings {
  /// The method: by default Powell's method with parallel line searches, which keeps every
  /// worker busy; the same for a case file's or campaign's "optimiser" object without
  /// "algorithm" and a case without an optimisation section. The seed's sequential Powell
  /// is kPowell.
  Algorithm algorithm = Algorithm::kParallelPowell;
  /// i_lim: the most evaluations (simulations) the run may request in total, over every
  /// outer iteration, start and generation. Repeats of an already evaluated point are
  /// answered from memory and not counted. >= 1. The seed used 100.
  int max_evaluations = 100;
  /// A local run has converged when a step changes every coefficient by less than this
  /// fraction of its bound width (c_i - b_i). In (0, 1).
  double x_tolerance = 1e-4;
  /// A local run has also converged when the penalised objective changes by less than this
  /// fraction of its magnitude. In [0, 1); 0 disables the test.
  double f_tolerance = 1e-10;
  /// First step of a local method, as a fraction of each bound width. In (0, 1].
  double initial_step = 0.1;
  /// The moving penalty of the local methods (and the static weight of the population ones).
  PenaltySchedule penalty;
  /// Individuals per generation of the population methods (one batch each). >= 2; NSGA-II
  /// needs a multiple of 4 of at least 8.
  int population_size = 16;
  /// Generations after the initial population. >= 1. A population method evaluates
  /// population_size * (generations + 1) points, which must fit in max_evaluations
  /// (and leave at least 2 for the polish of the hybrid).
  int generations = 5;
  /// Seed of every random choice (random starts, initial population, algorithm internals).
  /// The same seed and inputs give the same sequence of evaluations.
  unsigned seed = 1;
  /// Number of concurrent Powell starts of kMultiStartPowell (the problem's starting
  /// points first, then random points within the bounds). >= 2; each start gets
  /// max_evaluations / starts evaluations, which must be at least 2.
  int starts = 4;
  /// Points kParallelPowell evaluates per batch, and a quarter of the points kAsyncDe keeps in
  /// evaluation. 0: the evaluator's parallelism (the service's workers), resolved when the
  /// run starts and reported (OptimisationResult::parallel_points); the path depends on it,
  /// so a run is reproduced with the same value. In [0, 4096].
  int parallel_points = 0;
  /// kParallelPowell's bounded evaluations (docs/optimiser.md, "Bounded evaluations"): each
  /// batch of a line search is sent with the bound f_best + bound_margin * |f_best| (f_best
  /// the line's best so far), and a point above it counts only as "worse than the bound".
  /// Sent only for an objective of one QF with a positive weight; then a point above the
  /// bound is censored whether the evaluator stopped it early or not, so the path is the same
  /// either way.
  bool bounded_evaluations = true;
  /// In [0, 1000]: the relative margin above the line's best.
  double bound_margin = 0.5;
  /// kParallelPowell's restarts (docs/optimiser.md, "Restarts"): when the conjugate directions
  /// have converged, the search starts again from its best point with the axes and the first
  /// step of the outer iteration, at most this many times in each outer iteration, and stops
  /// restarting once a restart lowers the penalised objective by less than
  /// restart_tolerance of its magnitude: a converged search whose line searches stopped on
  /// the objective's noise or in the first basin they reached gets another look from afar.
  /// In [0, 100]; 0: no restarts.
  int max_restarts = 3;
  /// In [0, 1): the relative gain below which a restart ends the restarts. Above the
  /// objective's noise (1e-4 for QF7 on the seed route, docs/model.md Sec. 10).
  double restart_tolerance = 1e-3;
  /// kParallelPowell's global phase (docs/optimiser.md, "Global phase"): after the first
  /// local run (directions and restarts), this many quasi-random (Halton) points over the
  /// box of the free coefficients, inside every coefficient constraint, are evaluated in
  /// batches of parallel_points (bounded at the best so far plus bound_margin), and a local
  /// run starts from each of the global_starts lowest that lie away from the optima found.
  /// In [0, 4096]; 0: no global phase.
  int global_samples = 0;
  /// In [1, 100]: local runs of the global phase.
  int global_starts = 1;
  /// kAsyncDe, opt-in (docs/optimiser.md, "async_de"): when set, in [0, 1000], a trial is
  /// bounded at min(its slot's member, f_best + this * |f_best|) (f_best the population's best
  /// when it is drawn) and loses above it: slow, wild curves drawn against a failed or poor
  /// member stop early, at the price of a greedier search. nullopt: the member's value only.
  std::optional<double> population_bound_margin;

  /// Throws InputError naming "<prefix>.<field>", its value and the allowed range.
  void validate(const std::string& prefix = "optimiser") const;
};

}  // namespace tcopt::coordinator
