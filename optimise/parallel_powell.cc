#include "optimise/parallel_powell.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include "common/util/csv_writer.h"
#include "optimise/objective_bound.h"
#include "optimise/quasi_random.h"

namespace tcopt::coordinator {
namespace {

/// Ends the run when the evaluation budget cannot take another batch.
struct BudgetSpent {};

/// A point on the current line: x = x0 + t * d * width. A censored sample is known only
/// to lie above the bound its batch was sent with (bounded evaluations): its f is never
/// used beyond "worse than every uncensored sample".
struct Sample {
  double t = 0.0;
  double f = 0.0;
  std::vector<double> x;
  bool censored = false;
};

class Search {
 public:
  Search(const OptimisationProblem& problem, const OptimiserSettings& settings,
         ScoredEvaluator& scored, int budget, LocalRunResult& result)
      : problem_(problem),
        settings_(settings),
        scored_(scored),
        budget_left_(budget),
        result_(result),
        n_(problem.dimension()),
        width_(n_),
        tol_(settings.x_tolerance) {
    for (std::size_t i = 0; i < n_; ++i) width_[i] = problem.upper[i] - problem.lower[i];
  }

  void set_tag(const PointTag& tag) { tag_ = tag; }
  const PointTag& tag() const { return tag_; }
  int evaluations() const { return result_.evaluations; }

  /// The penalised value of each point, one batch; at most the budget's fresh points (points
  /// evaluated before cost nothing and are kept). With a bound (penalised), the batch is
  /// bounded and `censored` says which points lie above it.
  std::vector<double> values(std::vector<std::vector<double>> points,
                             std::optional<double> bound = std::nullopt,
                             std::vector<bool>* censored = nullptr,
                             std::vector<bool>* failed = nullptr) {
    const int allowed = std::min(budget_left_, scored_.remaining());
    if (allowed <= 0) throw BudgetSpent{};
    int fresh_points = 0;
    for (std::size_t k = 0; k < points.size(); ++k) {
      if (known_.contains(points[k])) continue;
      if (++fresh_points > allowed) {
        points.resize(k);
        break;
      }
    }
    std::optional<ValueBound> sent;
    if (bound) sent = objective_bound(problem_, *bound);
    std::vector<bool> fresh;
    std::vector<LogEntry> entries;
    try {
      entries = scored_.evaluate(points, std::vector<PointTag>(points.size(), tag_), &fresh,
                                 sent ? &*sent : nullptr);
    } catch (const EvaluationLimitReached&) {
      throw BudgetSpent{};
    }
    std::vector<double> out;
    if (censored) censored->clear();
    if (failed) failed->clear();
    for (std::size_t k = 0; k < entries.size(); ++k) {
      if (failed) failed->push_back(entries[k].failed);
      if (fresh[k]) {
        --budget_left_;
        ++result_.evaluations;
      }
      known_.insert(points[k]);
      out.push_back(entries[k].penalised);
      // Whether the evaluator stopped the run early or ran it in full, and whether it failed
      // or not: above the bound it is only "worse", so the path never depends on which. An
      // objective no evaluator can bound has every value used as it is.
      if (censored) {
        censored->push_back(sent && (entries[k].failed || !(entries[k].penalised <= *bound)));
      }
      consider(entries[k]);
      result_.entries.push_back(std::move(entries[k]));
    }
    return out;
  }

  double value(const std::vector<double>& x) { return values({x}).front(); }
  bool known(const std::vector<double>& x) const { return known_.contains(x); }

  /// The best entry of the current outer iteration.
  const LogEntry& best() const { return best_; }
  void reset_best() {
    has_best_ = false;
    has_local_best_ = false;
  }
  /// The best entry since the last start_local_run(): a local run from a global phase's
  /// sample restarts from its own best, not from the best of another basin.
  const LogEntry& local_best() const { return local_best_; }
  void start_local_run() { has_local_best_ = false; }

  /// Line search from (x0, f0) along the normalised direction d (largest |d_i| = 1) with
  /// first step h; returns the best sample (t = 0: x0 itself).
  Sample line_search(const std::vector<double>& x0, double f0, const std::vector<double>& d,
                     double h) {
    std::vector<Sample> samples{{0.0, f0, x0, false}};
    const int b = settings_.parallel_points;
    std::vector<double> ts;
    // t = h, -h, 2h, -2h, ... until b of them are new: a point evaluated before (the start
    // of the sweep, for Powell's step) costs nothing, so the batch still holds b new ones.
    int new_points = 0;
    for (int j = 1; new_points < b && j <= 4 * b; ++j) {
      for (const double t : {j * h, -j * h}) {
        if (new_points >= b) break;
        ts.push_back(t);
        if (!known(point(x0, d, t))) ++new_points;
      }
    }
    probe(samples, x0, d, ts);
    // Extend while the best point is the outermost one on its side; a side not probed yet
    // (one point per batch) is probed first.
    for (int extension = 0; extension < kMaxExtensions; ++extension) {
      sort(samples);
      const std::size_t best = best_index(samples);
      const bool right_end = best + 1 == samples.size();
      const bool left_end = best == 0;
      if (!right_end && !left_end) break;
      ts.clear();
      if (samples[best].t == 0.0) {  // the start is best and one side is unexplored
        ts.push_back(right_end ? h : -h);
      } else {
        const double sign = right_end ? 1.0 : -1.0;
        const double step = std::abs(samples[best].t - samples[right_end ? best - 1 : best + 1].t);
        for (int j = 1; j <= b; ++j) ts.push_back(samples[best].t + sign * step * std::pow(2.0, j));
      }
      probe(samples, x0, d, ts);
    }
    for (int refinement = 0; refinement < kMaxRefinements; ++refinement) {
      sort(samples);
      const std::size_t best = best_index(samples);
      if (best == 0 || best + 1 == samples.size()) break;  // extensions ran out
      const Sample& l = samples[best - 1];
      const Sample& m = samples[best];
      const Sample& r = samples[best + 1];
      if (r.t - l.t < 2.0 * tol_) break;
      // A censored neighbour's value is only a bound: no parabola through it.
      ts = refinement_points(samples, l, m, r, b);
      if (ts.empty()) break;
      probe(samples, x0, d, ts);
    }
    sort(samples);
    return samples[best_index(samples)];
  }

 private:
  static constexpr int kMaxExtensions = 8;
  static constexpr int kMaxRefinements = 2;

  std::vector<double> point(const std::vector<double>& x0, const std::vector<double>& d,
                            double t) const {
    std::vector<double> x = x0;
    for (std::size_t i = 0; i < n_; ++i) x[i] += t * d[i] * width_[i];
    return x;
  }

  /// Evaluates the points at `ts` as one batch, bounded (when on) by the line's best so
  /// far plus the margin: the bound depends only on values returned.
  void probe(std::vector<Sample>& samples, const std::vector<double>& x0,
             const std::vector<double>& d, const std::vector<double>& ts) {
    std::vector<std::vector<double>> xs;
    for (double t : ts) xs.push_back(point(x0, d, t));
    std::optional<double> bound;
    if (settings_.bounded_evaluations) {
      const double best = samples[best_index(samples)].f;
      bound = best + settings_.bound_margin * std::abs(best);
    }
    std::vector<bool> censored;
    const std::vector<double> f = values(xs, bound, &censored);
    for (std::size_t k = 0; k < f.size(); ++k) {
      samples.push_back({ts[k], f[k], xs[k], censored[k]});
    }
  }

  static void sort(std::vector<Sample>& samples) {
    std::stable_sort(samples.begin(), samples.end(),
                     [](const Sample& a, const Sample& b) { return a.t < b.t; });
  }

  /// Lowest value among the uncensored samples (t = 0 always is); a tie goes to the
  /// smallest |t| (stay rather than move).
  static std::size_t best_index(const std::vector<Sample>& samples) {
    std::size_t best = samples.size();
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const Sample& s = samples[i];
      if (s.censored) continue;
      if (best == samples.size()) {
        best = i;
        continue;
      }
      const Sample& c = samples[best];
      if (s.f < c.f || (s.f == c.f && std::abs(s.t) < std::abs(c.t))) best = i;
    }
    return best;
  }

  std::vector<double> refinement_points(const std::vector<Sample>& samples, const Sample& l,
                                        const Sample& m, const Sample& r, int b) const {
    std::vector<double> out;
    auto fresh = [&](double t) {
      if (!(t > l.t && t < r.t)) return false;
      for (const Sample& s : samples)
        if (std::abs(s.t - t) < 0.5 * tol_) return false;
      for (double o : out)
        if (std::abs(o - t) < 0.5 * tol_) return false;
      return true;
    };
    // The vertex of the parabola through the three points, when it opens upwards and both
    // neighbours' values are known (not censored).
    const double p = (m.t - l.t) * (m.f - r.f);
    const double q = (m.t - r.t) * (m.f - l.f);
    const double denominator = 2.0 * (p - q);
    if (denominator != 0.0 && !l.censored && !r.censored) {
      const double vertex = m.t - ((m.t - l.t) * p - (m.t - r.t) * q) / denominator;
      const bool convex = (l.f - m.f) / (m.t - l.t) + (r.f - m.f) / (r.t - m.t) > 0.0;
      if (convex && std::isfinite(vertex) && fresh(vertex)) out.push_back(vertex);
    }
    // Points splitting the two sides, the larger side first, ever finer.
    const bool left_larger = m.t - l.t >= r.t - m.t;
    const std::pair<double, double> sides[2] = {
        left_larger ? std::pair{l.t, m.t} : std::pair{m.t, r.t},
        left_larger ? std::pair{m.t, r.t} : std::pair{l.t, m.t}};
    for (int parts = 2; static_cast<int>(out.size()) < b && parts <= 4 * b + 2; ++parts) {
      for (const auto& [a, z] : sides) {
        for (int j = 1; j < parts && static_cast<int>(out.size()) < b; ++j) {
          const double t = a + (z - a) * j / parts;
          if (fresh(t)) out.push_back(t);
        }
      }
    }
    return out;
  }

  void consider(const LogEntry& e) {
    if (!has_best_ || e.penalised < best_.penalised) {
      best_ = e;
      has_best_ = true;
    }
    if (!has_local_best_ || e.penalised < local_best_.penalised) {
      local_best_ = e;
      has_local_best_ = true;
    }
  }

  const OptimisationProblem& problem_;
  const OptimiserSettings& settings_;
  ScoredEvaluator& scored_;
  int budget_left_;
  LocalRunResult& result_;
  std::size_t n_;
  std::vector<double> width_;
  double tol_;
  std::set<std::vector<double>> known_;  ///< every point evaluated in this run
  PointTag tag_;
  LogEntry best_;
  bool has_best_ = false;
  LogEntry local_best_;
  bool has_local_best_ = false;
};

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double a : v) m = std::max(m, std::abs(a));
  return m;
}

/// Powell sweeps at one penalty weight from x; returns true when converged.
/// The directions a sweep starts with and their first steps.
struct DirectionSet {
  std::vector<std::vector<double>> directions;
  std::vector<double> steps;
  /// A restart's first line search, before the sweeps: towards a model's minimum.
  std::optional<std::pair<std::vector<double>, double>> first_search;
};

DirectionSet axes(std::size_t n, double first_step) {
  DirectionSet set{std::vector<std::vector<double>>(n, std::vector<double>(n, 0.0)),
                   std::vector<double>(n, first_step), std::nullopt};
  for (std::size_t i = 0; i < n; ++i) set.directions[i][i] = 1.0;
  return set;
}

/// Powell sweeps at one penalty weight from x, starting with `start`'s directions and
/// steps (the axes and the first step unless a restart's model gives others).
bool minimise(Search& search, const OptimisationProblem& problem, const OptimiserSettings& settings,
              std::vector<double>& x, DirectionSet start) {
  const std::size_t n = problem.dimension();
  const double tol = settings.x_tolerance;
  std::vector<std::vector<double>> directions = std::move(start.directions);
  std::vector<double> steps = std::move(start.steps);
  double f = search.value(x);
  if (start.first_search) {
    const Sample s =
        search.line_search(x, f, start.first_search->first, start.first_search->second);
    x = s.x;
    f = s.f;
  }
  for (;;) {
    const int used_before = search.evaluations();
    const std::vector<double> x_start = x;
    const double f_start = f;
    double largest_decrease = -1.0;
    std::size_t largest = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Sample s = search.line_search(x, f, directions[i], steps[i]);
      if (f - s.f > largest_decrease) {
        largest_decrease = f - s.f;
        largest = i;
      }
      steps[i] = std::max(s.t != 0.0 ? std::abs(s.t) : 0.1 * steps[i], 2.0 * tol);
      x = s.x;
      f = s.f;
    }
    std::vector<double> move(n);
    for (std::size_t i = 0; i < n; ++i)
      move[i] = (x[i] - x_start[i]) / (problem.upper[i] - problem.lower[i]);
    const double moved = max_abs(move);
    // A sweep answered wholly from memory has nothing new to learn. A sweep that did not
    // move has only shrunk its steps: converged when they are down to the tolerance.
    if (search.evaluations() == used_before) return true;
    if (moved < tol) {
      if (*std::max_element(steps.begin(), steps.end()) <= 2.0 * tol) return true;
      continue;
    }
    const double decrease = f_start - f;
    if (settings.f_tolerance > 0.0 && decrease <= settings.f_tolerance * std::abs(f_start))
      return true;
    // Powell's step: a search along the sweep's move, whose direction then replaces the
    // one of largest decrease (unless that would make the set degenerate).
    for (double& m : move) m /= moved;
    const Sample s = search.line_search(x, f, move, moved);
    if (s.f < f) {
      x = s.x;
      f = s.f;
      std::vector<std::vector<double>> candidate = directions;
      candidate[largest] = move;
      Eigen::MatrixXd m(n, n);
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) m(i, j) = candidate[i][j];
      if (std::abs(m.determinant()) > 1e-6) {
        directions = std::move(candidate);
        steps[largest] = std::max(std::abs(s.t), 2.0 * tol);
      }
    }
  }
}

/// A restart's directions from a quadratic model of the penalised objective at x, in
/// variables scaled by the bound widths: central differences with step h (n(n + 1) points,
/// x ± h e_i and x ± h (e_i + e_j), an even number, so batches of 2 are full) give the
/// gradient g and the Hessian H. The
/// restart's directions are H's eigenvectors, flattest first, each with the step over which
/// the model rises by a hundredth of |f| (at least 10 x tolerances, at most the first step),
/// and, when H is positive definite, the model's minimum -H⁻¹g first. A narrow valley
/// across the axes (the seed route's QF7 in A9 and A7) is thus searched along its floor,
/// which steps along the axes, shrunk to the tolerance, cannot do. nullopt when the probes
/// fail or are censored.
std::optional<DirectionSet> model_directions(Search& search, const OptimisationProblem& problem,
                                             const OptimiserSettings& settings,
                                             const std::vector<double>& x, double f, double h,
                                             double first_step) {
  const std::size_t n = problem.dimension();
  std::vector<double> width(n);
  for (std::size_t i = 0; i < n; ++i) width[i] = problem.upper[i] - problem.lower[i];
  const auto at = [&](const std::vector<std::pair<std::size_t, double>>& moves) {
    std::vector<double> y = x;
    for (const auto& [i, t] : moves) y[i] += t * width[i];
    return y;
  };
  std::vector<std::vector<double>> points;
  for (std::size_t i = 0; i < n; ++i) {
    points.push_back(at({{i, h}}));
    points.push_back(at({{i, -h}}));
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      points.push_back(at({{i, h}, {j, h}}));
      points.push_back(at({{i, -h}, {j, -h}}));
    }
  }
  // Not bounded: the model needs their values, and near the best point they are no rough
  // curves whose simulations a bound would cut short (across a steep valley the values rise
  // far above the best, which is what the model is to measure).
  // In batches of parallel_points, as every batch of the search.
  std::vector<double> v;
  const std::size_t b = static_cast<std::size_t>(std::max(settings.parallel_points, 1));
  for (std::size_t first = 0; first < points.size(); first += b) {
    const std::vector<std::vector<double>> batch(
        points.begin() + static_cast<std::ptrdiff_t>(first),
        points.begin() + static_cast<std::ptrdiff_t>(std::min(first + b, points.size())));
    std::vector<bool> failed;
    const std::vector<double> values = search.values(batch, std::nullopt, nullptr, &failed);
    if (values.size() != batch.size()) return std::nullopt;
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (failed[k] || !std::isfinite(values[k])) return std::nullopt;
      v.push_back(values[k]);
    }
  }
  Eigen::VectorXd g(n);
  Eigen::MatrixXd hessian(n, n);
  for (std::size_t i = 0; i < n; ++i) {
    g(i) = (v[2 * i] - v[2 * i + 1]) / (2.0 * h);
    hessian(i, i) = (v[2 * i] - 2.0 * f + v[2 * i + 1]) / (h * h);
  }
  // The symmetric cross difference (second order, like the others).
  std::size_t k = 2 * n;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j, k += 2) {
      hessian(i, j) = hessian(j, i) =
          (v[k] - v[2 * i] - v[2 * j] + 2.0 * f - v[2 * i + 1] - v[2 * j + 1] + v[k + 1]) /
          (2.0 * h * h);
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(hessian);
  if (eigen.info() != Eigen::Success) return std::nullopt;
  DirectionSet set;
  const double tol = settings.x_tolerance;
  const auto normalised = [](const Eigen::VectorXd& d) {
    const double m = d.cwiseAbs().maxCoeff();
    std::vector<double> out(static_cast<std::size_t>(d.size()));
    for (Eigen::Index i = 0; i < d.size(); ++i) out[static_cast<std::size_t>(i)] = d(i) / m;
    return std::make_pair(out, m);
  };
  if (eigen.eigenvalues().minCoeff() > 0.0) {
    const Eigen::VectorXd newton = -eigen.eigenvectors() *
                                   eigen.eigenvalues().cwiseInverse().asDiagonal() *
                                   eigen.eigenvectors().transpose() * g;
    if (newton.cwiseAbs().maxCoeff() > 0.0) {
      const auto [d, length] = normalised(newton);
      set.first_search = std::make_pair(d, std::clamp(length, 10.0 * tol, first_step));
    }
  }
  // Eigen orders the eigenvalues ascending: the flattest direction first.
  for (Eigen::Index c = 0; c < eigen.eigenvalues().size(); ++c) {
    const double lambda = eigen.eigenvalues()(c);
    const auto [d, length] = normalised(eigen.eigenvectors().col(c));
    const double rise = 0.01 * std::abs(f);
    const double step = lambda > 0.0 ? std::sqrt(2.0 * rise / lambda) / length : first_step;
    set.directions.push_back(d);
    set.steps.push_back(std::clamp(step, 10.0 * tol, first_step));
  }
  return set;
}

/// What one local run (the conjugate directions and their restarts) did.
struct LocalOutcome {
  int restarts = 0;
  double last_gain = 0.0;  ///< the last restart's gain of the penalised objective
  /// How far the last restart moved the run's best point: the largest change of a
  /// coefficient, as a fraction of its bound width.
  double last_move = 0.0;
};

/// The conjugate directions from x (the axes, `first_step`), then the restarts: converged
/// directions and steps say only that the line searches found no way down near the point,
/// which noise, a narrow valley across the axes or the first basin's edge can make them say.
/// A restart starts from the run's best point along the directions of a quadratic model there
/// (model_directions, with steps of 10 x tolerances, above the objective's noise), or the axes
/// again with the first step when no model can be fitted; a restart that gains less than
/// restart_tolerance ends them. `outcome` is filled as the run goes (a spent budget ends it
/// with BudgetSpent).
void local_run(Search& search, const OptimisationProblem& problem,
               const OptimiserSettings& settings, std::vector<double> x, double first_step,
               LocalOutcome& outcome) {
  search.start_local_run();
  (void)minimise(search, problem, settings, x, axes(problem.dimension(), first_step));
  while (outcome.restarts < settings.max_restarts) {
    const LogEntry before = search.local_best();
    x = before.coefficients;
    ++outcome.restarts;
    std::optional<DirectionSet> model = model_directions(
        search, problem, settings, x, before.penalised, 10.0 * settings.x_tolerance, first_step);
    (void)minimise(search, problem, settings, x,
                   model ? std::move(*model) : axes(problem.dimension(), first_step));
    outcome.last_gain = before.penalised - search.local_best().penalised;
    outcome.last_move = 0.0;
    for (std::size_t i = 0; i < problem.dimension(); ++i) {
      outcome.last_move = std::max(outcome.last_move, std::abs(search.local_best().coefficients[i] -
                                                               before.coefficients[i]) /
                                                          (problem.upper[i] - problem.lower[i]));
    }
    if (!(outcome.last_gain > settings.restart_tolerance * std::abs(before.penalised))) break;
  }
}

/// The global phase's points: the Halton sequence from `next_index` on, mapped onto the
/// bounds' box, keeping the points that satisfy the bounds and the coefficient constraints
/// (computed without a simulation: a polynomial's solved coefficients within theirs), `count`
/// of them, or fewer when the next 1000 x count points of the sequence hold fewer.
/// `next_index` moves past the points drawn, so a further phase takes new ones.
std::vector<std::vector<double>> global_points(const OptimisationProblem& problem, int count,
                                               double feasibility_tolerance,
                                               std::size_t& next_index) {
  std::vector<std::vector<double>> out;
  const std::size_t n = problem.dimension();
  const std::size_t last = next_index + 1000 * static_cast<std::size_t>(count);
  for (; next_index < last && static_cast<int>(out.size()) < count; ++next_index) {
    const std::vector<double> u = halton_point(next_index, n);
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i)
      x[i] = problem.lower[i] + u[i] * (problem.upper[i] - problem.lower[i]);
    if (measure_violation(problem, x, Evaluation{}).largest <= feasibility_tolerance)
      out.push_back(std::move(x));
  }
  return out;
}

/// Global phases at most (each one after another that gained): a bound on the loop, far
/// beyond what a budget of a few hundred evaluations reaches.
constexpr int kMaxGlobalPhases = 100;

/// What the global phases did, for the result's message, and where the next one goes on.
struct GlobalOutcome {
  int phases = 0;                         ///< global phases run
  std::size_t next_index = 1;             ///< the Halton sequence's next point
  std::vector<std::vector<double>> ends;  ///< where the local runs ended
  int samples = 0;                        ///< points evaluated
  int usable = 0;                         ///< of them, not failed and below the phase's bound
  int local_runs = 0;                     ///< local runs started from samples
  double gain = 0.0;                      ///< lowering of the penalised objective by every phase
  double last_gain = 0.0;                 ///< by the last phase
};

/// One global phase (docs/optimiser.md, "Global phase"): a local run ends in the basin its
/// start lies in. `global_samples` quasi-random points (rounded up to full batches) spread
/// over the feasible box, in batches of parallel_points, bounded at the best so far plus
/// bound_margin (a curve far above it, or one that derails, stops early: cheap), show where
/// else the objective is low; a local run (with its restarts) starts from each of the
/// `global_starts` lowest that lie farther than the first step from every point a local run
/// ended at, lowest first.
void global_phase(Search& search, const OptimisationProblem& problem,
                  const OptimiserSettings& settings, double first_step, LocalOutcome& local,
                  GlobalOutcome& global) {
  // Rounded up to full batches: every worker busy.
  const int p = std::max(settings.parallel_points, 1);
  const std::vector<std::vector<double>> points =
      global_points(problem, (settings.global_samples + p - 1) / p * p,
                    settings.penalty.feasibility_tolerance, global.next_index);
  ++global.phases;
  const double before = search.best().penalised;
  std::vector<std::vector<double>>& ends = global.ends;
  if (ends.empty()) ends.push_back(search.best().coefficients);
  const double bound = before + settings.bound_margin * std::abs(before);
  std::vector<std::pair<double, std::vector<double>>> usable;
  // Its points are logged as phase "global" (steps.csv), the local runs from them as the rest.
  const PointTag local_tag = search.tag();
  PointTag sample_tag = local_tag;
  sample_tag.phase = "global";
  search.set_tag(sample_tag);
  const std::size_t b = static_cast<std::size_t>(p);
  for (std::size_t first = 0; first < points.size(); first += b) {
    const std::vector<std::vector<double>> batch(
        points.begin() + static_cast<std::ptrdiff_t>(first),
        points.begin() + static_cast<std::ptrdiff_t>(std::min(first + b, points.size())));
    std::vector<bool> censored;
    std::vector<bool> failed;
    const std::vector<double> f = search.values(
        batch, settings.bounded_evaluations ? std::optional<double>(bound) : std::nullopt,
        &censored, &failed);
    for (std::size_t k = 0; k < f.size(); ++k) {
      ++global.samples;
      const bool above = settings.bounded_evaluations ? censored[k] : false;
      if (!failed[k] && !above) usable.emplace_back(f[k], batch[k]);
    }
  }
  search.set_tag(local_tag);
  global.usable += static_cast<int>(usable.size());
  std::stable_sort(usable.begin(), usable.end(),
                   [](const auto& a, const auto& c) { return a.first < c.first; });
  const auto far_from_ends = [&](const std::vector<double>& x) {
    for (const std::vector<double>& e : ends) {
      double distance = 0.0;
      for (std::size_t i = 0; i < x.size(); ++i)
        distance =
            std::max(distance, std::abs(x[i] - e[i]) / (problem.upper[i] - problem.lower[i]));
      if (distance <= first_step) return false;
    }
    return true;
  };
  int runs = 0;
  global.last_gain = 0.0;
  for (const auto& [f, x] : usable) {
    if (runs >= settings.global_starts) break;
    if (!far_from_ends(x)) continue;
    ++runs;
    ++global.local_runs;
    LocalOutcome outcome;
    try {
      local_run(search, problem, settings, x, first_step, outcome);
    } catch (const BudgetSpent&) {
      global.last_gain = before - search.best().penalised;
      global.gain += global.last_gain;
      throw;
    }
    ends.push_back(search.local_best().coefficients);
    if (search.local_best().penalised <= search.best().penalised) local = outcome;
  }
  global.last_gain = before - search.best().penalised;
  global.gain += global.last_gain;
}

}  // namespace

LocalRunResult run_parallel_powell(const OptimisationProblem& problem,
                                   const OptimiserSettings& settings,
                                   const std::vector<double>& start_point, int budget,
                                   const std::string& phase, ScoredEvaluator& scored) {
  LocalRunResult result;
  Search search(problem, settings, scored, budget, result);
  std::vector<double> x = start_point;
  const double tolerance = settings.penalty.feasibility_tolerance;
  GlobalOutcome global;
  bool global_ran = false;
  for (int k = 0; k < settings.penalty.max_outer_iterations; ++k) {
    result.outer_iterations = k + 1;
    const double weight = settings.penalty.weight(k);
    search.set_tag({phase, k, 0, weight});
    search.reset_best();
    // As run_moving_penalty: later outer iterations start with a step shrunk by the growth.
    const double first_step =
        std::max(settings.initial_step / std::pow(settings.penalty.growth_factor, k),
                 10.0 * settings.x_tolerance);
    bool spent = false;
    LocalOutcome local;
    try {
      local_run(search, problem, settings, x, first_step, local);
      // The global phase once, in the first outer iteration: later ones start from its best.
      // Further phases, each with the sequence's next points, while the last one gained more
      // than restart_tolerance: it found a lower basin, so there may be more.
      if (k == 0 && settings.global_samples > 0) {
        global_ran = true;
        do {
          const double before = search.best().penalised;
          global_phase(search, problem, settings, first_step, local, global);
          if (!(global.last_gain > settings.restart_tolerance * std::abs(before))) break;
        } while (global.phases < kMaxGlobalPhases);
      }
    } catch (const BudgetSpent&) {
      spent = true;
    }
    if (result.entries.empty()) {
      result.termination = Termination::kEvaluationLimit;
      result.message = "no evaluation left for outer iteration " + std::to_string(k);
      return result;
    }
    const LogEntry best = search.best();
    x = best.coefficients;
    const bool feasible = !best.failed && best.max_violation <= tolerance;
    if (outer_iteration_ends(result, k, spent, feasible, weight)) {
      const int restarts = local.restarts;
      const double last_gain = local.last_gain;
      if (restarts > 0) {
        const double gain_percent =
            100.0 * last_gain / std::max(std::abs(best.penalised + last_gain), 1e-300);
        result.message += "; " + std::to_string(restarts) + " restart(s) of the directions";
        if (!spent) {
          result.message += ", the last gaining " + format_number(gain_percent) + " %";
          // Still descending when the restarts ran out (a gain above the tolerance and a move
          // above the x tolerance, as a sweep's convergence): not converged (issue 28).
          if (last_gain > settings.restart_tolerance * std::abs(best.penalised + last_gain) &&
              local.last_move > settings.x_tolerance) {
            result.termination = Termination::kRestartLimit;
            result.message += " (restart limit " + std::to_string(settings.max_restarts) +
                              " reached while restarts still gained more than " +
                              format_number(100.0 * settings.restart_tolerance) + " %)";
          }
        }
      }
      if (global_ran) {
        result.message += "; " + std::to_string(global.phases) +
                          " global phase(s): " + std::to_string(global.samples) +
                          " quasi-random point(s), " + std::to_string(global.usable) +
                          " below the bound, local run(s) from " +
                          std::to_string(global.local_runs) + ", gaining " +
                          format_number(100.0 * global.gain /
                                        std::max(std::abs(best.penalised + global.gain), 1e-300)) +
                          " %";
      }
      return result;
    }
  }
  end_still_infeasible(result, settings);
  return result;
}

}  // namespace tcopt::coordinator
