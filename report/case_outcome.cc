#include "report/case_outcome.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/util/json_reader.h"
#include "report/csv_table.h"

namespace tcopt::coordinator::report {
namespace {

EvaluatedPoint point_from_json(const nlohmann::json& j) {
  EvaluatedPoint p;
  p.evaluation = j.at("evaluation").get<int>();
  p.coefficients = j.at("coefficients").get<std::vector<double>>();
  for (const auto& [name, value] : j.at("values").items()) p.values[name] = value.get<double>();
  p.objective = j.at("objectives").at(0).get<double>();
  p.usable = j.at("usable").get<bool>();
  p.status = j.at("status").get<std::string>();
  return p;
}

bool is_coefficient_or_bookkeeping(const std::string& column,
                                   const std::vector<std::string>& coefficients) {
  for (const char* c : {"evaluation", "phase", "iteration", "start", "penalised", "max_violation",
                        "status", "from_store", "message"}) {
    if (column == c) return true;
  }
  if (column.starts_with("objective_")) return true;
  for (const auto& c : coefficients) {
    if (column == c) return true;
  }
  return false;
}

}  // namespace

std::optional<double> change_percent(double before, double after) {
  if (before == 0.0) return std::nullopt;
  return 100.0 * (after - before) / std::abs(before);
}

std::optional<double> CaseOutcome::improvement_percent() const {
  if (!initial.usable || !optimum.usable || initial.objective == 0.0) return std::nullopt;
  return 100.0 * (initial.objective - optimum.objective) / std::abs(initial.objective);
}

CaseOutcome read_case_outcome(const std::filesystem::path& run_directory) {
  const std::string optimum_path = (run_directory / "optimum.json").string();
  const nlohmann::json j = read_json_file(optimum_path);
  CaseOutcome o;
  try {
    o.name = j.at("case").get<std::string>();
    o.objective = j.at("objectives").at(0).get<std::string>();
    o.termination = j.at("termination").get<std::string>();
    o.message = j.at("message").get<std::string>();
    o.coefficient_names = j.at("coefficient_names").get<std::vector<std::string>>();
    o.evaluations = j.at("evaluations").get<int>();
    o.max_evaluations = j.at("max_evaluations").get<int>();
    o.wall_time_s = j.at("wall_time_s").get<double>();
    o.initial = point_from_json(j.at("initial"));
    o.optimum = point_from_json(j.at("optimum"));
    if (j.contains("best_known")) {
      const nlohmann::json& b = j.at("best_known");
      if (b.at("value").is_number()) o.best_known = b.at("value").get<double>();
      if (b.contains("gap_percent") && b.at("gap_percent").is_number()) {
        o.best_known_gap_percent = b.at("gap_percent").get<double>();
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(optimum_path + ": " + e.what());
  }
  if (const auto limits = j.find("design_limits"); limits != j.end()) {
    o.initial_limits = read_design_limit_checks(limits->value("initial", nlohmann::json::array()),
                                                optimum_path + ": design_limits.initial");
    o.optimum_limits = read_design_limit_checks(limits->value("optimum", nlohmann::json::array()),
                                                optimum_path + ": design_limits.optimum");
  }

  const CsvTable steps = read_csv_table((run_directory / "steps.csv").string());
  for (std::size_t r = 0; r < steps.rows.size(); ++r) {
    EvaluatedPoint p;
    p.evaluation = static_cast<int>(steps.number(r, "evaluation"));
    for (const auto& name : o.coefficient_names) p.coefficients.push_back(steps.number(r, name));
    for (std::size_t c = 0; c < steps.header.size(); ++c) {
      const std::string& column = steps.header[c];
      if (is_coefficient_or_bookkeeping(column, o.coefficient_names)) continue;
      if (steps.rows[r][c].empty()) continue;
      p.values[column] = steps.number(r, column);
    }
    p.objective = steps.number(r, "objective_1");
    p.status = steps.rows[r][steps.column("status")];
    // An objective that is one named value must be present; a weighted sum's terms are
    // checked by the optimiser, whose verdict optimum.json holds for the initial and best.
    const bool named =
        std::find(steps.header.begin(), steps.header.end(), o.objective) != steps.header.end();
    p.usable = p.status == "ok" && (!named || p.values.contains(o.objective));
    o.steps.push_back(std::move(p));
  }
  if (o.steps.empty()) throw std::runtime_error(steps.path + ": no evaluation");
  return o;
}

std::string unusable_reason(const CaseOutcome& o) {
  if (!o.initial.usable) {
    return "the initial curve's run is unusable (" + o.initial.status + ", objective " +
           o.objective + " not computed)";
  }
  if (!o.optimum.usable) {
    return "no usable run (" + o.optimum.status + ")";
  }
  return "";
}

}  // namespace tcopt::coordinator::report
