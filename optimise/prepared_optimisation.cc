#include "optimise/prepared_optimisation.h"

#include <set>

#include "common/case/conditions.h"
#include "common/util/input_error.h"
#include "common/util/json_reader.h"
#include "optimise/design_limit_terms.h"

namespace tcopt::coordinator {
namespace {

/// The optimisation section, or the defaults (parallel_powell, i_lim 100, QF7) without one.
OptimisationSpec read_optimisation(const nlohmann::json& root) {
  if (!root.contains("optimisation")) {
    OptimisationSpec spec;
    spec.objectives.push_back(single_value_objective("QF7"));
    return spec;
  }
  JsonReader section(root.at("optimisation"), "optimisation");
  return parse_optimisation_section(section);
}

/// The conditions' job cases, and the checks of what the optimisation section says of them.
void prepare_conditions(PreparedOptimisation& p, const std::string& name) {
  if (p.parsed.conditions.empty()) {
    if (p.spec.aggregate) {
      throw InputError("optimisation.aggregate", "is for a case with \"conditions\"");
    }
    return;
  }
  p.aggregate = p.spec.aggregate.value_or(AggregateRule{});
  nlohmann::json named = p.job_case;
  if (!named.contains("name")) named["name"] = name;
  std::set<std::string> condition_names;
  for (std::size_t i = 0; i < p.parsed.conditions.size(); ++i) {
    p.condition_jobs.push_back(cases::condition_case(named, i));
    p.condition_cases.push_back(cases::parse_case(p.condition_jobs.back(), name));
    condition_names.insert(p.parsed.conditions[i].name);
  }
  // Over conditions a limit is on one condition's value ("<condition>/<value>") or on an
  // aggregated QF; a plain criterion would never be found in a run.
  for (std::size_t i = 0; i < p.problem.value_limits.size(); ++i) {
    const std::string& value = p.problem.value_limits[i].value_name;
    const auto slash = value.find('/');
    const bool aggregated_qf = slash == std::string::npos && value.rfind("QF", 0) == 0;
    const bool of_condition =
        slash != std::string::npos && condition_names.count(value.substr(0, slash)) > 0;
    if (!aggregated_qf && !of_condition) {
      throw InputError("optimisation.constraints[" + std::to_string(i) + "].value",
                       "'" + value +
                           "' is not a condition's value: in a case with conditions a limit "
                           "names \"<condition>/<value>\" (e.g. \"" +
                           p.parsed.conditions.front().name + "/a_max_mps2\") or an aggregated QF");
    }
  }
}

}  // namespace

PreparedOptimisation prepare_optimisation(const nlohmann::json& root, const std::string& name) {
  if (!root.is_object()) throw InputError("case", "must be a JSON object");
  PreparedOptimisation p;
  p.spec = read_optimisation(root);
  // The jobs carry the case without its optimisation section: the simulation does not
  // depend on it, so runs with other optimiser settings reuse the same stored results.
  p.job_case = root;
  p.job_case.erase("optimisation");
  p.parsed = cases::parse_case(p.job_case, name);
  p.transitions = std::make_shared<OptimisedTransitions>(p.parsed.route, p.spec.sharing);
  p.problem = p.transitions->problem(p.spec.objectives);
  p.problem.value_limits = p.spec.value_limits;
  if (p.spec.end_angle_tolerance) {
    for (auto& k : p.transitions->end_angle_constraints(*p.spec.end_angle_tolerance)) {
      p.problem.coefficient_constraints.push_back(std::move(k));
    }
  }
  if (p.spec.end_offset) {
    const auto& y = *p.spec.end_offset;
    for (auto& k :
         p.transitions->end_offset_constraints(p.parsed.route, y.lower_m, y.upper_m, y.scale_m)) {
      p.problem.coefficient_constraints.push_back(std::move(k));
    }
  }
  if (p.spec.same_alignment) {
    SameAlignmentTerms terms = same_alignment(
        *p.transitions, p.parsed.route, *p.spec.same_alignment, "optimisation.same_alignment");
    for (auto& k : terms.constraints) p.problem.coefficient_constraints.push_back(std::move(k));
    for (auto& v : terms.values) p.problem.coefficient_values.push_back(std::move(v));
  }
  if (p.spec.design_limits) {
    DesignLimitTerms terms = design_limit_terms(
        *p.transitions, p.parsed.route, design_limit_speeds(p.parsed), p.parsed.gravity,
        *p.spec.design_limits, p.spec.settings.penalty.feasibility_tolerance,
        "optimisation.design_limits");
    for (auto& k : terms.constraints) p.problem.coefficient_constraints.push_back(std::move(k));
    for (auto& v : terms.values) p.problem.coefficient_values.push_back(std::move(v));
  }
  p.problem.validate(p.spec.settings.algorithm);
  p.spec.settings.validate();
  prepare_conditions(p, name);
  return p;
}

}  // namespace tcopt::coordinator
