#include "report/design_limit_table.h"

#include <cstdio>
#include <stdexcept>

namespace tcopt::coordinator::report {
namespace {

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", v + 0.0);
  return buffer;
}

std::string quantity_text(const DesignLimitCheck& c) {
  if (c.speed_mps <= 0.0) return c.quantity;
  return c.quantity + " at " + (c.condition.empty() ? "" : c.condition + ", ") +
         number(c.speed_mps) + " m/s";
}

bool same_check(const DesignLimitCheck& a, const DesignLimitCheck& b) {
  return a.id == b.id && a.condition == b.condition && a.speed_mps == b.speed_mps;
}

std::string cell(const DesignLimitCheck& c) {
  const std::string text = number(c.maximum) + " (" + number(c.margin) + ")";
  return (c.passed ? text : "**" + text + "**") + (c.held ? " held" : "");
}

std::string table_row(const std::vector<std::string>& cells) {
  std::string out = "|";
  for (const auto& c : cells) out += " " + c + " |";
  return out + "\n";
}

}  // namespace

std::vector<DesignLimitCheck> read_design_limit_checks(const nlohmann::json& array,
                                                       const std::string& where) {
  std::vector<DesignLimitCheck> out;
  try {
    for (const auto& j : array) {
      DesignLimitCheck c;
      c.id = j.at("id").get<std::string>();
      c.quantity = j.at("quantity").get<std::string>();
      c.unit = j.at("unit").get<std::string>();
      c.condition = j.value("condition", "");
      c.speed_mps = j.value("speed_mps", 0.0);
      c.limit = j.at("limit").get<double>();
      c.maximum = j.at("maximum").get<double>();
      c.margin = j.at("margin").get<double>();
      c.passed = j.at("passed").get<bool>();
      c.checked_against_source = j.at("checked_against_source").get<bool>();
      c.held = j.value("held", false);
      if (j.contains("least_possible")) c.least_possible = j.at("least_possible").get<double>();
      out.push_back(std::move(c));
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(where + ": " + e.what());
  }
  return out;
}

std::string design_limit_table(const std::vector<LimitCurve>& curves) {
  const std::vector<DesignLimitCheck>* rows = nullptr;
  for (const LimitCurve& c : curves) {
    if (c.checks && !c.checks->empty()) {
      rows = c.checks;
      break;
    }
  }
  if (!rows) return "";
  std::vector<std::string> head = {"limit", "quantity", "limit value", "checked against source",
                                   "least any shape allows"};
  for (const LimitCurve& c : curves) head.push_back(c.label);
  std::string out = table_row(head) + "|";
  for (std::size_t i = 0; i < head.size(); ++i) out += "---|";
  out += "\n";
  for (std::size_t r = 0; r < rows->size(); ++r) {
    const DesignLimitCheck& k = (*rows)[r];
    std::vector<std::string> cells = {
        "`" + k.id + "`", quantity_text(k), number(k.limit) + " " + k.unit,
        k.checked_against_source ? "yes" : "no",
        k.least_possible
            ? number(*k.least_possible) + (*k.least_possible > k.limit ? " (exceeds)" : "")
            : "–"};
    for (const LimitCurve& c : curves) {
      const bool aligned = c.checks && r < c.checks->size() && same_check((*c.checks)[r], k);
      cells.push_back(aligned ? cell((*c.checks)[r]) : "–");
    }
    out += table_row(cells);
  }
  return out;
}

}  // namespace tcopt::coordinator::report
