#include "report/report_tables.h"

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "common/util/input_error.h"
#include "report/design_limit_table.h"

namespace tcopt::coordinator::report {
namespace {

const nlohmann::json& polynomial_shape(const nlohmann::json& content) {
  for (const auto& section : content.at("route").at("sections")) {
    if (!section.contains("transition")) continue;
    const auto& shape = section.at("transition").at("shape");
    if (shape.value("family", "") == "polynomial") return shape;
  }
  throw std::invalid_argument("report: a case without a polynomial transition");
}

std::string join_numbers(const std::vector<double>& values, int digits = 5) {
  std::string out;
  for (double v : values) out += (out.empty() ? "" : ", ") + format_value(v, digits);
  return out;
}

std::string terms_text(const nlohmann::json& shape) {
  std::string out;
  for (const auto& t : shape.at("terms"))
    out += (out.empty() ? "" : ", ") + std::to_string(t.get<int>());
  return out;
}

std::string figure_of(const PlannedCase& c) { return c.figure.empty() ? "–" : c.figure; }

std::string row(const std::vector<std::string>& cells) {
  std::string out = "|";
  for (const auto& c : cells) out += " " + c + " |";
  return out + "\n";
}

std::string header(const std::vector<std::string>& cells) {
  std::string out = row(cells) + "|";
  for (std::size_t i = 0; i < cells.size(); ++i) out += "---|";
  return out + "\n";
}

std::string value_or_dash(const std::map<std::string, double>& values, const std::string& name) {
  const auto it = values.find(name);
  return it == values.end() ? "–" : format_value(it->second);
}

const ReferenceRun* find_reference(const ReportData& d, const std::string& kind,
                                   const std::string& label) {
  for (const auto& r : d.references) {
    if (r.kind == kind && r.label == label) return &r;
  }
  return nullptr;
}

std::vector<std::string> qf_names() {
  std::vector<std::string> names;
  for (int i = 1; i <= 9; ++i) names.push_back("QF" + std::to_string(i));
  return names;
}

/// One row of a values table: a label, the run's status and its named values.
struct ValuesRow {
  std::string label;
  std::string status;
  const std::map<std::string, double>* values;
};

/// A table of named values, one row per run. A run that did not finish has only penalty
/// values, so its cells say its status instead.
std::string values_table(const std::vector<ValuesRow>& rows, const std::vector<std::string>& names,
                         const std::string& first_column) {
  std::vector<std::string> head{first_column};
  head.insert(head.end(), names.begin(), names.end());
  std::string out = header(head);
  for (const auto& r : rows) {
    std::vector<std::string> cells{r.label};
    for (const auto& n : names) {
      cells.push_back(r.status == "ok" ? value_or_dash(*r.values, n) : r.status);
    }
    out += row(cells);
  }
  return out;
}

std::string provenance_block(const ReportData& d) {
  std::string out;
  for (const auto& [key, value] : d.provenance) out += "- " + key + ": " + value + "\n";
  return out;
}

std::string cases_table(const ReportData& d) {
  std::string out = header({"seed figure", "case", "order, terms", "tangency at l = L", "objective",
                            "evaluations (i_lim)", "termination", "wall time, s", "initial",
                            "optimum", "improvement", "best known", "gap"});
  for (std::size_t i = 0; i < d.outcomes.size(); ++i) {
    const PlannedCase& pc = d.plan->cases[i];
    const CaseOutcome& o = d.outcomes[i];
    const auto& shape = polynomial_shape(pc.content);
    const std::string best_known = o.best_known ? format_value(*o.best_known) : "–";
    // Above the best known by this much (0: the run found it or a lower value).
    std::string gap = "–";
    if (o.best_known_gap_percent) {
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "%+.2f %%", *o.best_known_gap_percent);
      gap = buffer;
    }
    out += row({figure_of(pc), "`" + pc.name + "`",
                std::to_string(shape.at("order").get<int>()) + "; " + terms_text(shape),
                shape.value("tangent_at_end", false) ? "yes (Eq. 8)" : "no", o.objective,
                std::to_string(o.evaluations) + " (" + std::to_string(o.max_evaluations) + ")",
                o.termination, format_value(o.wall_time_s, 4), format_value(o.initial.objective),
                format_value(o.optimum.objective), format_percent(o.improvement_percent()),
                best_known, gap});
  }
  return out;
}

std::string coefficients_table(const ReportData& d) {
  std::string out = header({"seed figure", "terms", "initial A'", "optimum A' (tcopt)",
                            "seed's set as printed", "seed's set as A' (Eqs. 5-8, our reading)"});
  for (std::size_t i = 0; i < d.outcomes.size(); ++i) {
    const PlannedCase& pc = d.plan->cases[i];
    const CaseOutcome& o = d.outcomes[i];
    std::string printed = "–", normalised = "–";
    if (pc.published) {
      printed = join_numbers(pc.published->printed);
      if (const ReferenceRun* r =
              find_reference(d, "published", "seed " + figure_of(pc) + " set")) {
        normalised = join_numbers(r->normalised_coefficients);
      }
    }
    out += row({figure_of(pc), terms_text(polynomial_shape(pc.content)),
                join_numbers(o.initial.coefficients), join_numbers(o.optimum.coefficients), printed,
                normalised});
  }
  return out;
}

std::string case_sections(const ReportData& d) {
  std::string out;
  for (std::size_t i = 0; i < d.outcomes.size(); ++i) {
    const PlannedCase& pc = d.plan->cases[i];
    const CaseOutcome& o = d.outcomes[i];
    out +=
        "### " + (pc.figure.empty() ? std::string() : pc.figure + ": ") + "`" + pc.name + "`\n\n";
    out += pc.content.value("description", "") + "\n\n";
    out += o.objective + " " + format_value(o.initial.objective) + " → " +
           format_value(o.optimum.objective) + " (" + format_percent(o.improvement_percent()) +
           " improvement) after " + std::to_string(o.evaluations) + " evaluations (" +
           o.termination + ", " + format_value(o.wall_time_s, 4) + " s); best at evaluation " +
           std::to_string(o.optimum.evaluation) + ".\n\n";
    const auto fig = d.figures.find("search:" + pc.name);
    if (fig != d.figures.end()) {
      out += "![search of " + pc.name + "](" + fig->second + ")\n\n";
    }
    std::vector<std::string> names = qf_names();
    for (const auto& [name, value] : o.initial.values) {
      if (!name.starts_with("QF")) names.push_back(name);
    }
    out += header({"value", "initial", "optimum", "change"});
    for (const auto& n : names) {
      const auto a = o.initial.values.find(n);
      const auto b = o.optimum.values.find(n);
      if (a == o.initial.values.end() || b == o.optimum.values.end()) continue;
      out += row({n, format_value(a->second), format_value(b->second),
                  format_percent(change_percent(a->second, b->second))});
    }
    out += "\n";
  }
  return out;
}

std::string figure_link(const ReportData& d, const std::string& key, const std::string& alt) {
  const auto it = d.figures.find(key);
  if (it == d.figures.end()) return "(not part of this report's plan)";
  return "![" + alt + "](" + it->second + ")";
}

std::string published_table(const ReportData& d) {
  std::string out = header({"seed set", "objective", "seed set here", "case's initial curve",
                            "change", "seed Eq. 11", "change against Eq. 11", "tcopt optimum"});
  const ReferenceRun* eq11 = find_reference(d, "classic", "seed_eq11");
  for (std::size_t i = 0; i < d.outcomes.size(); ++i) {
    const PlannedCase& pc = d.plan->cases[i];
    if (!pc.published) continue;
    const ReferenceRun* r = find_reference(d, "published", "seed " + figure_of(pc) + " set");
    if (r == nullptr) continue;
    const CaseOutcome& o = d.outcomes[i];
    const auto it = r->values.find(o.objective);
    const bool ok = r->status == "ok" && it != r->values.end();
    const std::string here = ok ? format_value(it->second) : r->status;
    std::optional<double> vs_initial, vs_eq11;
    std::string eq11_text = "–";
    if (ok) vs_initial = change_percent(o.initial.objective, it->second);
    if (eq11 != nullptr && eq11->values.contains(o.objective)) {
      eq11_text = format_value(eq11->values.at(o.objective));
      if (ok) vs_eq11 = change_percent(eq11->values.at(o.objective), it->second);
    }
    out += row({figure_of(pc), o.objective, here, format_value(o.initial.objective),
                format_percent(vs_initial), eq11_text, format_percent(vs_eq11),
                format_value(o.optimum.objective)});
  }
  return out;
}

std::string published_values_table(const ReportData& d) {
  std::vector<ValuesRow> rows;
  for (const char* base : {"seed_eq10", "seed_eq11"}) {
    if (const ReferenceRun* r = find_reference(d, "classic", base)) {
      rows.push_back({base, r->status, &r->values});
    }
  }
  for (const auto& r : d.references) {
    if (r.kind == "published") rows.push_back({r.label, r.status, &r.values});
  }
  return values_table(rows, qf_names(), "curve");
}

std::vector<ValuesRow> classic_rows(const ReportData& d) {
  std::vector<ValuesRow> rows;
  for (const auto& r : d.references) {
    if (r.kind == "classic") rows.push_back({r.label, r.status, &r.values});
  }
  return rows;
}

std::string classic_criteria_table(const ReportData& d) {
  std::set<std::string> names;
  for (const auto& r : d.references) {
    if (r.kind != "classic") continue;
    for (const auto& [name, value] : r.values) {
      if (!name.starts_with("QF")) names.insert(name);
    }
  }
  return values_table(classic_rows(d), {names.begin(), names.end()}, "family");
}

/// Every distinct initial curve of the plan's cases (the first case with it names it), then
/// every case's optimum.
std::string design_limit_checks(const ReportData& d) {
  std::vector<LimitCurve> curves;
  std::vector<const std::vector<double>*> initials;
  for (std::size_t i = 0; i < d.outcomes.size(); ++i) {
    const CaseOutcome& o = d.outcomes[i];
    bool seen = false;
    for (const auto* c : initials) seen = seen || *c == o.initial.coefficients;
    if (seen) continue;
    initials.push_back(&o.initial.coefficients);
    curves.push_back({"initial, " + figure_of(d.plan->cases[i]), &o.initial_limits});
  }
  for (std::size_t i = 0; i < d.outcomes.size(); ++i) {
    curves.push_back({"optimum, " + figure_of(d.plan->cases[i]), &d.outcomes[i].optimum_limits});
  }
  const std::string table = design_limit_table(curves);
  return table.empty() ? "(no optimisation recorded design-limit checks)\n" : table;
}

}  // namespace

std::string format_value(double value, int digits) {
  if (std::isnan(value)) return "–";
  char buffer[64];
  // + 0.0 turns -0 into 0: a coefficient that is zero is printed without a sign.
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value + 0.0);
  return buffer;
}

std::string format_percent(const std::optional<double>& percent) {
  if (!percent) return "–";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%+.1f %%", *percent);
  return buffer;
}

std::map<std::string, std::string> report_blocks(const ReportData& d) {
  std::map<std::string, std::string> blocks = {
      {"provenance", provenance_block(d)},
      {"cases_table", cases_table(d)},
      {"coefficients_table", coefficients_table(d)},
      {"case_sections", case_sections(d)},
      {"shapes_figure", figure_link(d, "shapes", "optimum shapes against the initial curve")},
      {"dynamics_figures",
       figure_link(d, "displacements", "lateral displacements, initial and optimum") + "\n\n" +
           figure_link(d, "accelerations", "lateral accelerations, initial and optimum")},
      {"published_table", published_table(d)},
      {"published_values_table", published_values_table(d)},
      {"classic_qf_table", values_table(classic_rows(d), qf_names(), "family")},
      {"classic_criteria_table", classic_criteria_table(d)},
      {"design_limit_checks", design_limit_checks(d)}};
  for (const ConditionStudySection& s : condition_study_sections()) {
    const auto it = d.condition_studies.find(s.name);
    blocks[s.name] = it == d.condition_studies.end() || it->second.empty() ? s.absent : it->second;
  }
  return blocks;
}

std::vector<std::string> report_block_names() {
  std::vector<std::string> names = {"provenance",         "cases_table",
                                    "coefficients_table", "case_sections",
                                    "shapes_figure",      "dynamics_figures",
                                    "published_table",    "published_values_table",
                                    "classic_qf_table",   "classic_criteria_table",
                                    "design_limit_checks"};
  for (const ConditionStudySection& s : condition_study_sections()) names.push_back(s.name);
  return names;
}

std::string fill_template(const std::string& text, const std::map<std::string, std::string>& blocks,
                          const std::function<std::string(const std::string&)>& value,
                          const std::string& template_path) {
  constexpr std::string_view kValue = "value:";
  std::string out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t open = text.find("{{", pos);
    if (open == std::string::npos) {
      out.append(text, pos, std::string::npos);
      return out;
    }
    const std::size_t close = text.find("}}", open);
    if (close == std::string::npos) {
      throw InputError(template_path, "placeholder opened at offset " + std::to_string(open) +
                                          " is never closed with }}");
    }
    const std::string name = text.substr(open + 2, close - open - 2);
    if (name.rfind(kValue, 0) == 0) {
      out.append(text, pos, open - pos);
      out += value(name.substr(kValue.size()));
      pos = close + 2;
      continue;
    }
    const auto it = blocks.find(name);
    if (it == blocks.end()) {
      std::string known;
      for (const auto& [k, v] : blocks) known += (known.empty() ? "" : ", ") + k;
      throw InputError(template_path,
                       "unknown placeholder {{" + name + "}} (known: " + known + ")");
    }
    out.append(text, pos, open - pos);
    out += it->second;
    pos = close + 2;
  }
}

}  // namespace tcopt::coordinator::report
