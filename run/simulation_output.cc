#include "run/simulation_output.h"

#include <cmath>
#include <fstream>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/util/csv_writer.h"
#include "common/vehicle/state_layout.h"
#include "run/build_info.h"
#include "run/plot_runner.h"

namespace tcopt::cli {
namespace {

// Velocity column name from a position column: body_y_m -> body_y_vel_mps.
std::string velocity_name(std::string_view position) {
  std::string name(position);
  if (name.ends_with("_rad")) return name.substr(0, name.size() - 4) + "_vel_radps";
  return name.substr(0, name.size() - 2) + "_vel_mps";
}

// Columns named after the vehicle's bodies (docs/case-format.md "history.csv"): for the
// two-axle car body_*, ws1_*, ws2_*, track1_*, track2_*, as they always were.
std::vector<std::string> history_columns(const vehicle::StateLayout& layout) {
  std::vector<std::string> c = {"s_m", "t_s"};
  for (const std::string& name : layout.position_names()) c.push_back(name);
  for (const std::string& name : layout.position_names()) c.push_back(velocity_name(name));
  for (std::size_t k = 0; k < layout.wheelset_count(); ++k) {
    c.push_back(layout.wheelset_name(k) + "_spin_perturbation_radps");
  }
  for (std::size_t b = 0; b < layout.body_count(); ++b) {
    c.push_back(layout.body_name(b) + "_y_acc_mps2");
  }
  c.push_back(layout.car_body_name() + "_accelerometer_y_mps2");
  for (std::size_t k = 0; k < layout.wheelset_count(); ++k) {
    for (const char* side : {"left", "right"}) {
      const std::string w = layout.wheelset_name(k) + "_" + side + "_";
      c.insert(c.end(), {w + "Q_n", w + "Y_n", w + "y_over_q"});
      for (int p = 1; p <= contact::kMaxContactsPerWheel; ++p) {
        const std::string q = w + "p" + std::to_string(p) + "_";
        c.insert(c.end(), {q + "normal_force_n", q + "creepage_x", q + "creepage_y", q + "spin_1pm",
                           q + "creep_force_x_n", q + "creep_force_y_n", q + "wheel_s_mm",
                           q + "rail_lateral_mm", q + "contact_angle_rad", q + "frictional_power_w",
                           q + "contact_lead_mm"});
      }
    }
  }
  return c;
}

std::vector<double> history_row(const sim::RunSample& s) {
  const vehicle::StateLayout& layout = *s.layout;
  std::vector<double> r = {s.s_m, s.t_s};
  r.insert(r.end(), s.state.begin(), s.state.begin() + static_cast<std::ptrdiff_t>(layout.size()));
  // A body's lateral coordinate is its first (rigid body and wheelset alike).
  for (std::size_t b = 0; b < layout.body_count(); ++b) {
    r.push_back(s.derivative[layout.velocity(layout.body(b))]);
  }
  r.push_back(s.outputs->body_lateral_specific_force_mps2);
  for (const auto& ws : s.outputs->wheels) {
    for (const auto& w : ws) {
      r.insert(r.end(), {w.vertical_force_q_n, w.lateral_force_y_n, w.y_over_q()});
      for (const auto& p : w.points) {
        r.insert(r.end(),
                 {p.normal_force_n, p.creepage_x, p.creepage_y, p.spin_1pm, p.creep_force_x_n,
                  p.creep_force_y_n, p.wheel_s_m * 1e3, p.rail_lateral_m * 1e3, p.contact_angle_rad,
                  p.frictional_power_w, p.lead_m * 1e3});
      }
    }
  }
  return r;
}

}  // namespace

SimulationOutput write_simulation(const cases::Case& c, std::span<const double> coefficients,
                                  const std::filesystem::path& out, bool plot) {
  std::filesystem::create_directories(out);
  SimulationOutput o;
  o.history_csv = out / "history.csv";
  o.summary_json = out / "summary.json";
  std::optional<CsvWriter> csv;
  const vehicle::StateLayout layout(c.vehicle);
  csv.emplace(o.history_csv.string(), history_columns(layout));
  o.evaluation = sim::evaluate(
      c, coefficients, [&](const sim::RunSample& sample) { csv->row(history_row(sample)); });
  csv.reset();
  const sim::Evaluation& e = o.evaluation;

  nlohmann::json summary;
  summary["case"] = c.name;
  summary["speed_mps"] = c.speed;
  // What history.csv's columns are named after, for the figures.
  nlohmann::json bodies = nlohmann::json::array();
  for (const vehicle::Body& b : c.vehicle.bodies) {
    bodies.push_back({{"name", b.name}, {"kind", vehicle::to_string(b.kind)}, {"x_m", b.x_m}});
  }
  summary["vehicle"] = {{"name", c.vehicle.name}, {"bodies", bodies}};
  summary["coefficients"] = std::vector<double>(coefficients.begin(), coefficients.end());
  summary["status"] = std::string(sim::to_string(e.run.status));
  summary["message"] = e.run.message;
  summary["reached_m"] = e.run.reached_m;
  nlohmann::json qf;
  for (int i = 0; i < sim::kQualityFunctionCount; ++i) {
    qf[sim::quality_function_name(i)] = e.run.qf[static_cast<std::size_t>(i)];
  }
  summary["tcopt"] = build_info_json();
  summary["qf"] = qf;
  // QF7-QF9 with absolute lateral accelerations (docs/model.md, "QF7-QF9: relative or absolute
  // accelerations"); null when the run did not reach its end.
  nlohmann::json qf_absolute;
  for (int i = 0; i < 3; ++i) {
    const double v = e.run.qf_absolute[static_cast<std::size_t>(i)];
    qf_absolute[sim::quality_function_name(6 + i)] = std::isfinite(v) ? nlohmann::json(v) : nullptr;
  }
  summary["qf_absolute"] = qf_absolute;
  summary["criteria"] = e.criteria;
  summary["solver"] = {{"steps", e.run.statistics.steps},
                       {"rhs_evaluations", e.run.statistics.rhs_evaluations},
                       {"jacobian_rhs_evaluations", e.run.statistics.jacobian_rhs_evaluations},
                       {"jacobian_evaluations", e.run.statistics.jacobian_evaluations},
                       {"error_test_failures", e.run.statistics.error_test_failures},
                       {"convergence_failures", e.run.statistics.convergence_failures},
                       {"samples", e.run.samples},
                       {"wall_time_s", e.run.wall_time_s}};
  {
    std::ofstream file(o.summary_json);
    file << summary.dump(2) << '\n';
    if (!file) throw std::runtime_error("cannot write " + o.summary_json.string());
  }
  if (plot) {
    const PlotRequest request = simulation_plot(o);
    if (run_plot(request.figure, request.args)) o.plot_png = request.outputs.front();
  }
  return o;
}

PlotRequest simulation_plot(const SimulationOutput& o) {
  const std::filesystem::path png = o.history_csv.parent_path() / "simulation.png";
  return {"simulation",
          {"--csv", o.history_csv.string(), "--summary", o.summary_json.string(), "--out",
           png.string()},
          {png}};
}

void print_simulation(std::ostream& out, const cases::Case& c, const SimulationOutput& o) {
  const sim::RunResult& run = o.evaluation.run;
  out << "case " << c.name << ": " << sim::to_string(run.status)
      << (run.message.empty() ? "" : " (" + run.message + ")") << ", reached " << run.reached_m
      << " m in " << run.wall_time_s << " s wall, " << run.statistics.steps << " steps\n";
  for (int i = 0; i < sim::kQualityFunctionCount; ++i) {
    out << "  " << sim::quality_function_name(i) << " = " << run.qf[static_cast<std::size_t>(i)]
        << '\n';
  }
  out << "  wrote " << o.history_csv.string() << ", " << o.summary_json.string() << '\n';
  if (!o.plot_png.empty()) out << "  wrote " << o.plot_png.string() << '\n';
}

}  // namespace tcopt::cli
