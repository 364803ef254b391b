#include "report/condition_study.h"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "common/case/case.h"
#include "common/util/csv_writer.h"
#include "common/util/json_reader.h"
#include "report/report_tables.h"

namespace tcopt::coordinator::report {
namespace {

/// The mix's constraints as they apply to `condition` alone.
nlohmann::json constraints_for(const nlohmann::json& constraints, const std::string& condition) {
  nlohmann::json out = nlohmann::json::array();
  const std::string prefix = condition + "/";
  for (nlohmann::json limit : constraints) {
    const std::string value = limit.value("value", "");
    if (value.rfind(prefix, 0) != 0) continue;
    limit["value"] = value.substr(prefix.size());
    out.push_back(std::move(limit));
  }
  return out;
}

}  // namespace

std::vector<ConditionStudyCase> condition_study_cases(const ConditionStudyPlan& plan,
                                                      const std::optional<int>& budget) {
  nlohmann::json mix = plan.content;
  if (!mix.contains("name")) mix["name"] = plan.name;
  if (budget) mix["optimisation"]["optimiser"]["max_evaluations"] = *budget;
  std::vector<ConditionStudyCase> out{
      {plan.name, condition_study_section(plan.section).mix_label, mix}};
  const auto names = cases::condition_names(mix);
  for (std::size_t i = 0; i < names.size(); ++i) {
    nlohmann::json alone = cases::condition_case(mix, i);
    nlohmann::json optimisation = mix.at("optimisation");
    optimisation.erase("aggregate");
    optimisation.erase("aggregate_level");
    if (optimisation.contains("constraints")) {
      optimisation["constraints"] = constraints_for(optimisation["constraints"], names[i]);
      if (optimisation["constraints"].empty()) optimisation.erase("constraints");
    }
    alone["optimisation"] = optimisation;
    const std::string name = plan.name + "-only-" + names[i];
    alone["name"] = name;
    out.push_back({name, names[i], alone});
  }
  return out;
}

double CrossTable::normalised(std::size_t r, std::size_t c) const {
  const double reference = rows.front().value[c];
  const double v = rows[r].value[c];
  if (!std::isfinite(reference) || !std::isfinite(v) || reference <= 0.0) return NAN;
  return v / reference;
}

double CrossTable::aggregated(std::size_t r) const {
  std::vector<ConditionWeight> weights;
  std::vector<std::map<std::string, double>> references;
  std::vector<Evaluation> runs;
  for (std::size_t c = 0; c < conditions.size(); ++c) {
    weights.push_back({conditions[c].name, conditions[c].weight});
    references.push_back({{value_name, rows.front().value[c]}});
    Evaluation e;
    if (rows[r].status[c] != "ok") e.status = sim::RunStatus::kDerailed;
    e.values[value_name] = rows[r].value[c];
    runs.push_back(std::move(e));
  }
  const Evaluation combined = combine_conditions(weights, aggregate, references, runs);
  const auto it = combined.values.find(value_name);
  return combined.status == sim::RunStatus::kOk && it != combined.values.end() ? it->second : NAN;
}

CrossRow read_cross_row(const std::string& label, const std::vector<double>& coefficients,
                        const std::filesystem::path& directory,
                        const std::vector<cases::OperatingCondition>& conditions,
                        const std::string& value_name) {
  CrossRow row{label, coefficients, {}, {}};
  for (const auto& c : conditions) {
    const std::string file = (directory / c.name / "summary.json").string();
    nlohmann::json summary;
    try {
      summary = read_json_file(file);
    } catch (const std::exception& e) {
      throw std::runtime_error(file + ": " + e.what());
    }
    const std::string status = summary.value("status", "");
    row.status.push_back(status);
    if (status != "ok") {
      row.value.push_back(NAN);
      continue;
    }
    if (!summary.contains("qf") || !summary["qf"].contains(value_name)) {
      throw std::runtime_error(file + ": no " + value_name);
    }
    row.value.push_back(summary["qf"][value_name].get<double>());
  }
  return row;
}

void write_cross_table_csv(const CrossTable& table, const std::string& path) {
  std::vector<std::string> columns{"label"};
  for (const auto& c : table.conditions) columns.push_back(c.name + "_normalised");
  columns.push_back("aggregate");
  CsvWriter csv(path, columns);
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    std::vector<std::string> cells{table.rows[r].label};
    for (std::size_t c = 0; c < table.conditions.size(); ++c) {
      cells.push_back(format_number(table.normalised(r, c)));
    }
    cells.push_back(format_number(table.aggregated(r)));
    csv.text_row(cells);
  }
}

std::string condition_study_markdown(const CrossTable& t, const std::string& mix_name,
                                     const std::string& figure) {
  std::string md = "Case `" + mix_name + "`: ";
  for (std::size_t c = 0; c < t.conditions.size(); ++c) {
    const auto& k = t.conditions[c];
    md += (c ? "; " : "") + std::string("`") + k.name + "` at " + format_value(k.speed, 4) +
          " m/s, weight " + format_value(k.weight, 3);
  }
  md += ". Aggregate: " + describe(t.aggregate) + " of each condition's " + t.value_name +
        " over its value for the initial curve.\n\n";
  md += "| curve |";
  for (const auto& k : t.conditions) md += " " + t.value_name + " " + k.name + " |";
  for (const auto& k : t.conditions) md += " " + k.name + " / initial |";
  md += " aggregate |\n|---|";
  for (std::size_t i = 0; i < 2 * t.conditions.size() + 1; ++i) md += "---:|";
  md += "\n";
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    md += "| " + t.rows[r].label + " |";
    for (std::size_t c = 0; c < t.conditions.size(); ++c) {
      md += " " +
            (t.rows[r].status[c] == "ok" ? format_value(t.rows[r].value[c]) : t.rows[r].status[c]) +
            " |";
    }
    for (std::size_t c = 0; c < t.conditions.size(); ++c) {
      const double q = t.normalised(r, c);
      md += " " + (std::isfinite(q) ? format_value(q, 4) : std::string("–")) + " |";
    }
    const double a = t.aggregated(r);
    md += " " + (std::isfinite(a) ? format_value(a, 4) : std::string("–")) + " |\n";
  }
  md +=
      "\nEach row is one curve simulated under every condition (`tcopt simulate` of the "
      "case); \"optimum for X\" is the optimum of condition X optimised alone with the same "
      "optimiser settings.\n\n";
  md += "![" + t.value_name + " of each curve in each condition](" + figure + ")\n";
  return md;
}

}  // namespace tcopt::coordinator::report
