#include "optimise/optimised_transitions.h"

#include <cmath>
#include <optional>

#include "common/track/criteria.h"
#include "common/util/csv_writer.h"
#include "common/util/input_error.h"
#include "optimise/polynomial_problem.h"

namespace tcopt::coordinator {
namespace {

/// `constraint` of one transition's free vector, as a constraint on the whole x.
CoefficientConstraint on_slice(CoefficientConstraint constraint, std::size_t offset,
                               std::size_t count, const std::string& prefix) {
  auto f = constraint.function;
  constraint.function = [f, offset, count](const std::vector<double>& x) {
    const auto begin = x.begin() + static_cast<std::ptrdiff_t>(offset);
    return f(std::vector<double>(begin, begin + static_cast<std::ptrdiff_t>(count)));
  };
  constraint.name = prefix + constraint.name;
  return constraint;
}

}  // namespace

const char* to_string(CoefficientSharing sharing) {
  return sharing == CoefficientSharing::kShared ? "shared" : "separate";
}

OptimisedTransitions::OptimisedTransitions(const track::RouteSpec& route,
                                           CoefficientSharing sharing)
    : sharing_(sharing) {
  for (std::size_t i = 0; i < route.sections.size(); ++i) {
    const track::SectionSpec& s = route.sections[i];
    if (s.kind != track::SectionKind::kTransition ||
        s.shape.family != track::ShapeFamily::kPolynomial) {
      continue;
    }
    const std::string path = "route.sections[" + std::to_string(i) + "].transition.shape";
    if (sharing == CoefficientSharing::kShared && !transitions_.empty() &&
        s.shape.polynomial.terms != transitions_.front().spec.terms) {
      throw InputError(path + ".terms",
                       "with shared coefficients every optimised transition takes one "
                       "coefficient vector, so its terms must equal those of " +
                           transitions_.front().path +
                           " (or set optimisation.coefficient_sharing to \"separate\")");
    }
    track::FreeCoefficients free(s.shape.polynomial, path);
    const std::size_t offset = sharing == CoefficientSharing::kShared ? 0 : dimension_;
    const std::size_t count = free.free_terms().size();
    transitions_.push_back(
        {static_cast<int>(i), path, s.shape.polynomial, std::move(free), offset});
    dimension_ = sharing == CoefficientSharing::kShared ? count : dimension_ + count;
  }
  if (transitions_.empty()) {
    throw InputError("route.sections", "has no transition of family \"polynomial\" to optimise");
  }
}

std::vector<double> OptimisedTransitions::free_values(std::size_t t,
                                                      const std::vector<double>& x) const {
  const Transition& tr = transitions_[t];
  const auto begin = x.begin() + static_cast<std::ptrdiff_t>(tr.offset);
  return {begin, begin + static_cast<std::ptrdiff_t>(tr.free.free_terms().size())};
}

OptimisationProblem OptimisedTransitions::problem(std::vector<Objective> objectives) const {
  OptimisationProblem p;
  p.objectives = std::move(objectives);
  p.coefficient_names = free_names();
  const std::size_t count = sharing_ == CoefficientSharing::kShared ? 1 : transitions_.size();
  for (std::size_t t = 0; t < count; ++t) {
    const Transition& tr = transitions_[t];
    OptimisationProblem one = polynomial_problem(tr.spec, tr.free, tr.path, {});
    p.lower.insert(p.lower.end(), one.lower.begin(), one.lower.end());
    p.upper.insert(p.upper.end(), one.upper.begin(), one.upper.end());
    p.initial.insert(p.initial.end(), one.initial.begin(), one.initial.end());
    const std::string prefix = count > 1 ? "T" + std::to_string(t + 1) + "." : "";
    for (auto& k : one.coefficient_constraints) {
      p.coefficient_constraints.push_back(
          on_slice(std::move(k), tr.offset, tr.free.free_terms().size(), prefix));
    }
  }
  // With shared coefficients the other transitions take the first one's curve; their own
  // bounds must hold for it too.
  if (sharing_ == CoefficientSharing::kShared) {
    for (std::size_t t = 1; t < transitions_.size(); ++t) {
      const Transition& tr = transitions_[t];
      if (tr.spec.lower_bounds != transitions_.front().spec.lower_bounds ||
          tr.spec.upper_bounds != transitions_.front().spec.upper_bounds) {
        throw InputError(tr.path + ".lower_bounds",
                         "with shared coefficients every optimised transition must have the "
                         "bounds of " +
                             transitions_.front().path);
      }
    }
  }
  return p;
}

std::vector<std::string> OptimisedTransitions::free_names() const {
  if (sharing_ == CoefficientSharing::kShared || transitions_.size() == 1) {
    return transitions_.front().free.names();
  }
  std::vector<std::string> names;
  for (std::size_t t = 0; t < transitions_.size(); ++t) {
    for (const auto& n : transitions_[t].free.names()) {
      names.push_back("T" + std::to_string(t + 1) + "." + n);
    }
  }
  return names;
}

std::vector<std::string> OptimisedTransitions::full_names() const {
  const bool one = sharing_ == CoefficientSharing::kShared || transitions_.size() == 1;
  std::vector<std::string> names;
  for (std::size_t t = 0; t < (one ? 1 : transitions_.size()); ++t) {
    const std::string prefix = one ? "" : "T" + std::to_string(t + 1) + ".";
    for (int term : transitions_[t].free.terms())
      names.push_back(prefix + "A" + std::to_string(term));
  }
  return names;
}

std::vector<double> OptimisedTransitions::full(const std::vector<double>& x) const {
  if (sharing_ == CoefficientSharing::kShared) return transitions_.front().free.full(x);
  std::vector<double> all;
  for (std::size_t t = 0; t < transitions_.size(); ++t) {
    const auto a = transitions_[t].free.full(free_values(t, x));
    all.insert(all.end(), a.begin(), a.end());
  }
  return all;
}

track::RouteSpec OptimisedTransitions::route_with(const track::RouteSpec& route,
                                                  const std::vector<double>& x) const {
  track::RouteSpec out = route;
  for (std::size_t t = 0; t < transitions_.size(); ++t) {
    const Transition& tr = transitions_[t];
    out.sections[static_cast<std::size_t>(tr.section)].shape.polynomial.coefficients =
        tr.free.full(free_values(t, x));
  }
  return out;
}

track::RouteSpec OptimisedTransitions::simulated_route(const track::RouteSpec& route,
                                                       const std::vector<double>& x) const {
  track::RouteSpec out = route_with(route, x);
  for (const Transition& tr : transitions_) {
    out.sections[static_cast<std::size_t>(tr.section)].shape.polynomial.out_of_range =
        track::OutOfRangePolicy::kTrim;
  }
  return out;
}

nlohmann::json OptimisedTransitions::case_with(const nlohmann::json& case_content,
                                               const std::vector<double>& x) const {
  nlohmann::json out = case_content;
  for (std::size_t t = 0; t < transitions_.size(); ++t) {
    const Transition& tr = transitions_[t];
    out.at("route")
        .at("sections")
        .at(static_cast<std::size_t>(tr.section))["transition"]["shape"]["coefficients"] =
        tr.free.full(free_values(t, x));
  }
  return out;
}

std::vector<CoefficientConstraint> OptimisedTransitions::end_angle_constraints(
    double tolerance) const {
  std::vector<CoefficientConstraint> all;
  const std::size_t count = sharing_ == CoefficientSharing::kShared ? 1 : transitions_.size();
  for (std::size_t t = 0; t < count; ++t) {
    const Transition& tr = transitions_[t];
    const std::string prefix = count > 1 ? "T" + std::to_string(t + 1) + "." : "";
    for (auto& k : end_angle_as_clothoid(tr.spec, tr.free, tolerance)) {
      all.push_back(on_slice(std::move(k), tr.offset, tr.free.free_terms().size(), prefix));
    }
  }
  return all;
}

std::vector<CoefficientConstraint> OptimisedTransitions::end_offset_constraints(
    const track::RouteSpec& route, double lower_m, double upper_m, double scale_m) const {
  require_positive("y_end_m.scale_m", scale_m);
  if (!(lower_m <= upper_m)) throw InputError("y_end_m.upper_m", "must be >= lower_m");
  std::vector<CoefficientConstraint> all;
  // Each transition's y(L) depends only on its own curve and its neighbours' curvature, so
  // the whole route is built once per point and every transition read from it.
  for (std::size_t t = 0; t < transitions_.size(); ++t) {
    const int section = transitions_[t].section;
    const std::string prefix = transitions_.size() > 1 ? "T" + std::to_string(t + 1) + "." : "";
    auto y_end = [self = *this, route, section](const std::vector<double>& x) {
      const track::Route r(self.simulated_route(route, x));  // measured as simulated
      // y_end is negative for a right-hand curve; the limits speak of the offset's size.
      return std::abs(track::transition_geometry(r, section).y_end);
    };
    if (std::isfinite(lower_m)) {
      all.push_back({prefix + "y(L) >= " + format_number(lower_m) + " m",
                     [y_end, lower_m](const std::vector<double>& x) { return lower_m - y_end(x); },
                     scale_m});
    }
    if (std::isfinite(upper_m)) {
      all.push_back({prefix + "y(L) <= " + format_number(upper_m) + " m",
                     [y_end, upper_m](const std::vector<double>& x) { return y_end(x) - upper_m; },
                     scale_m});
    }
  }
  return all;
}

}  // namespace tcopt::coordinator
