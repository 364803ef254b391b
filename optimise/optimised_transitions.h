#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/track/free_coefficients.h"
#include "common/track/route.h"
#include "optimise/problem.h"

namespace tcopt::coordinator {

/// How the optimiser's vector serves the polynomial transitions of a route.
enum class CoefficientSharing {
  kShared,    ///< one free vector for every transition (they must have the same terms)
  kSeparate,  ///< each transition its own free vector; the optimiser's vector concatenates them
};

/// "shared" / "separate".
const char* to_string(CoefficientSharing sharing);

/// The polynomial transitions of a route that an optimisation varies (the entrance curve,
/// the exit curve, or both curves of a compound route ST-TC-CC-TC-ST), and how the
/// optimiser's vector x gives each of them its normalised coefficients A'_i.
class OptimisedTransitions {
 public:
  /// One optimised transition.
  struct Transition {
    int section = 0;   ///< index in the route's sections
    std::string path;  ///< dotted field of its shape, "route.sections[1].transition.shape"
    track::PolynomialSpec spec;  ///< as given in the case
    track::FreeCoefficients free;
    std::size_t offset = 0;  ///< where its free values start in x (0 for every one when shared)
  };

  /// Every transition of family "polynomial" in `route`. Throws InputError naming
  /// "route.sections" when there is none, and, when shared, naming the terms of a transition
  /// whose terms differ from the first one's.
  OptimisedTransitions(const track::RouteSpec& route, CoefficientSharing sharing);

  CoefficientSharing sharing() const { return sharing_; }
  const std::vector<Transition>& transitions() const { return transitions_; }
  /// Length of the optimiser's vector x.
  std::size_t dimension() const { return dimension_; }

  /// The problem (seed Sec. 3.3): x's names, bounds b_i < A'_i < c_i of the free terms, the
  /// initial point (each transition's case curve), and the bounds of every solved term as
  /// coefficient constraints (`polynomial_problem` per transition). Throws InputError as
  /// `polynomial_problem` does.
  OptimisationProblem problem(std::vector<Objective> objectives) const;

  /// Names of x: "A9", "A7" (shared, or one transition); "T1.A9", "T1.A7", "T2.A9", ...
  /// (separate; T1 is the first transition along the route).
  std::vector<std::string> free_names() const;
  /// Names of full(x), in the same style: every term of every transition (shared: of the one
  /// curve), highest order first.
  std::vector<std::string> full_names() const;
  /// Every A'_i of x's curves (shared: of the one curve; separate: concatenated in route
  /// order). Precondition: x.size() == dimension().
  std::vector<double> full(const std::vector<double>& x) const;
  /// The free values of transition `t` within x.
  std::vector<double> free_values(std::size_t t, const std::vector<double>& x) const;

  /// `route` (the route these transitions were found in) with x's A'_i in each transition.
  track::RouteSpec route_with(const track::RouteSpec& route, const std::vector<double>& x) const;
  /// route_with(route, x) with every optimised transition trimmed (OutOfRangePolicy::kTrim),
  /// as the simulation treats it: the curves the geometric constraints measure.
  track::RouteSpec simulated_route(const track::RouteSpec& route,
                                   const std::vector<double>& x) const;
  /// A case's JSON content with x's A'_i written into each transition's "coefficients".
  nlohmann::json case_with(const nlohmann::json& case_content, const std::vector<double>& x) const;

  /// The geometric constraint "end tangent angle equal to the clothoid's"
  /// (`end_angle_as_clothoid`) for every transition, with relative `tolerance` >= 0.
  std::vector<CoefficientConstraint> end_angle_constraints(double tolerance) const;
  /// The geometric constraint lower_m <= y(L) <= upper_m on the plan offset at the
  /// high-curvature end of every transition (track::transition_geometry of `route` with x's
  /// curves, trimmed as simulated), violations measured in units of `scale_m` (> 0). An
  /// infinite limit is left out.
  std::vector<CoefficientConstraint> end_offset_constraints(const track::RouteSpec& route,
                                                            double lower_m, double upper_m,
                                                            double scale_m) const;

 private:
  CoefficientSharing sharing_;
  std::vector<Transition> transitions_;
  std::size_t dimension_ = 0;
};

}  // namespace tcopt::coordinator
