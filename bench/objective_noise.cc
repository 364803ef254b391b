// The objective's noise (issue 28, item 1): QF1-QF9 of a case sampled along lines in its free
// coefficients, at steps from 1e-7 to 1e-2 of the bound widths, on several directions and base
// points; prints the noise amplitude against the step and which part of the run changed
// between neighbouring candidates.
//
// For each line (base point x0, unit direction d in coefficients scaled by their bound widths
// w) and step h the case is simulated at x0 + j h (d * w), j = -m..m. Noise is the rms second
// difference over sqrt(6), relative to |f(x0)|: for a smooth f the second difference is
// h^2 f'' and vanishes as h^2, for independent noise of standard deviation sigma its rms is
// sqrt(6) sigma at every h. So the table shows a floor at small steps (the noise) and the
// curvature above it. Sign changes of the first differences count how often a line search
// would see the objective turn.
//
// Attribution: each pair of neighbouring candidates is put in the class of the first thing
// that differs between their runs, in this order: the transition's trimmed pieces (a
// coefficient-dependent kink of the curvature), the number of times a contact point took up
// or gave up load (RunResult::contact_changes), the integrator's error-test failures, its
// convergence failures, its step count, its Jacobians and Newton-matrix set-ups, its Newton
// iterations, the number of QF samples (the sample grid follows the steps), or nothing. For
// each class it prints how far the pair's first difference lies from the line's trend (the
// median first difference at that step), relative to |f(x0)|.
//
//   build/bin/objective_noise                          # seed route, two-axle car
//   build/bin/objective_noise --vehicle vehicles/bogie-passenger-car.json --bases initial
//   build/bin/objective_noise --rtol 1e-7 --atol 1e-9   # the same lines at other settings
//   build/bin/objective_noise --simulation '{"max_order": 2}'
//   build/bin/objective_noise --convergence yes        # also tolerances / 10, / 100, grid / 5
//
// A timed command, not a Google Benchmark: one run takes seconds to minutes (every candidate
// is one simulation). CPU time is that of the simulations' threads.
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "common/case/case.h"
#include "common/case/case_file.h"
#include "common/sim/evaluate.h"
#include "common/sim/simulation.h"
#include "common/track/free_coefficients.h"
#include "common/track/polynomial_transition.h"
#include "common/track/route.h"
#include "common/util/input_error.h"
#include "common/util/json_reader.h"

namespace {

using namespace tcopt;
constexpr int kQf = sim::kQualityFunctionCount;

struct Options {
  std::string case_path = TCOPT_SOURCE_DIR "/cases/paper-route.json";
  std::string vehicle;  // replaces the case's vehicle (relative to the case's folder)
  std::vector<std::string> bases = {"initial", "fig6"};
  std::vector<double> steps = {1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2};
  int points = 3;      // m: candidates on each side of the base point
  int directions = 3;  // the axes first, then (1, 1, ...) / sqrt(n), then (1, -1, ...)
  int threads = 1;
  bool convergence = false;       // also the QFs' convergence in tolerance and sampling
  double noise_steps_max = 1e-4;  // pairs at steps up to this are attributed
  std::optional<double> rtol, atol, sample_step_m, output_step_m;
  nlohmann::json simulation = nlohmann::json::object();  // merged into the case's "simulation"
  std::string csv;
};

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "objective_noise: " << why << "\n"
            << "options: --case PATH --vehicle PATH --bases initial,fig6,A:B,... "
               "--steps 1e-7,1e-6,... --points M --directions K --threads N "
               "--attribute-up-to H --rtol R --atol A --sample-step-m S --output-step-m S "
               "--simulation JSON (keys of a case's \"simulation\") --convergence yes|no "
               "--csv PATH\n";
  std::exit(2);
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, sep);) out.push_back(item);
  return out;
}

double number(const std::string& text, const std::string& option) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(v)) throw std::invalid_argument(text);
    return v;
  } catch (const std::exception&) {
    usage(option + " needs a number, got '" + text + "'");
  }
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) usage(a + " needs a value");
    const std::string v = argv[++i];
    if (a == "--case") {
      o.case_path = v;
    } else if (a == "--vehicle") {
      o.vehicle = v;
    } else if (a == "--bases") {
      o.bases = split(v, ',');
    } else if (a == "--steps") {
      o.steps.clear();
      for (const std::string& s : split(v, ',')) o.steps.push_back(number(s, a));
      for (double h : o.steps) {
        if (!(h > 0.0 && h <= 0.1)) usage("--steps must lie in (0, 0.1]");
      }
    } else if (a == "--points") {
      o.points = static_cast<int>(number(v, a));
      if (o.points < 2 || o.points > 20) usage("--points must be in [2, 20]");
    } else if (a == "--directions") {
      o.directions = static_cast<int>(number(v, a));
      if (o.directions < 1 || o.directions > 8) usage("--directions must be in [1, 8]");
    } else if (a == "--threads") {
      o.threads = static_cast<int>(number(v, a));
      if (o.threads < 1 || o.threads > 64) usage("--threads must be in [1, 64]");
    } else if (a == "--attribute-up-to") {
      o.noise_steps_max = number(v, a);
    } else if (a == "--rtol") {
      o.rtol = number(v, a);
    } else if (a == "--atol") {
      o.atol = number(v, a);
    } else if (a == "--sample-step-m") {
      o.sample_step_m = number(v, a);
    } else if (a == "--output-step-m") {
      o.output_step_m = number(v, a);
    } else if (a == "--simulation") {
      try {
        o.simulation = nlohmann::json::parse(v);
      } catch (const std::exception&) {
        usage("--simulation needs a JSON object, got '" + v + "'");
      }
      if (!o.simulation.is_object()) usage("--simulation needs a JSON object");
    } else if (a == "--convergence") {
      if (v != "yes" && v != "no") usage("--convergence takes yes or no");
      o.convergence = v == "yes";
    } else if (a == "--csv") {
      o.csv = v;
    } else {
      usage("unknown option " + a);
    }
  }
  return o;
}

// The case's polynomial transition: its section and spec.
struct Transition {
  int section = -1;
  track::PolynomialSpec spec;
};

Transition polynomial_transition(const cases::Case& c) {
  for (std::size_t k = 0; k < c.route.sections.size(); ++k) {
    const track::SectionSpec& s = c.route.sections[k];
    if (s.kind == track::SectionKind::kTransition &&
        s.shape.family == track::ShapeFamily::kPolynomial) {
      return {static_cast<int>(k), s.shape.polynomial};
    }
  }
  throw std::runtime_error("the case has no polynomial transition");
}

// What one candidate's run gave.
struct Run {
  std::vector<double> free, full;
  sim::RunStatus status = sim::RunStatus::kOk;
  std::array<double, kQf> qf{};
  sim::IntegratorStatistics stats;
  long long samples = 0, contact_changes = 0;
  int trims = 0;
  double cpu_s = 0.0;
};

double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void simulate(const cases::Case& c, const Transition& tr, Run& r) {
  const double started = thread_cpu_s();
  const sim::Evaluation e = sim::evaluate(c, r.full);
  r.cpu_s = thread_cpu_s() - started;
  r.status = e.run.status;
  r.qf = e.run.qf;
  r.stats = e.run.statistics;
  r.samples = e.run.samples;
  r.contact_changes = e.run.contact_changes;
  const track::Route route(sim::route_with_coefficients(c, r.full));
  const auto* shape =
      dynamic_cast<const track::PolynomialTransition*>(route.section_shape(tr.section));
  r.trims = shape ? static_cast<int>(shape->trimmed().size()) : 0;
}

// The classes of the attribution, in the order they are tested.
const std::vector<std::string> kCauses = {
    "trimmed pieces",    "contact load changes", "error-test fails",
    "convergence fails", "step count",           "Jacobians/set-ups",
    "Newton iterations", "QF samples",           "none of these"};

int cause(const Run& a, const Run& b) {
  if (a.trims != b.trims) return 0;
  if (a.contact_changes != b.contact_changes) return 1;
  if (a.stats.error_test_failures != b.stats.error_test_failures) return 2;
  if (a.stats.convergence_failures != b.stats.convergence_failures) return 3;
  if (a.stats.steps != b.stats.steps) return 4;
  if (a.stats.jacobian_evaluations != b.stats.jacobian_evaluations ||
      a.stats.linear_setups != b.stats.linear_setups)
    return 5;
  if (a.stats.nonlinear_iterations != b.stats.nonlinear_iterations) return 6;
  if (a.samples != b.samples) return 7;
  return 8;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string sci(double v, int digits = 1) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*e", digits, v);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  try {
    nlohmann::json root = read_json_file(o.case_path);
    const std::string folder = std::filesystem::path(o.case_path).parent_path().string();
    if (!o.vehicle.empty()) root["vehicle"] = o.vehicle;
    root.erase("optimisation");
    if (!o.simulation.empty()) {
      if (!root.contains("simulation")) root["simulation"] = nlohmann::json::object();
      root["simulation"].update(o.simulation);
    }
    cases::Case c = cases::parse_case(cases::self_contained_case(root, folder),
                                      std::filesystem::path(o.case_path).stem().string());
    if (o.rtol) c.simulation.solver.relative_tolerance = *o.rtol;
    if (o.atol) c.simulation.solver.absolute_tolerance = *o.atol;
    if (o.sample_step_m) c.simulation.sample_step_m = *o.sample_step_m;
    if (o.output_step_m) c.simulation.output_step_m = *o.output_step_m;
    c.simulation.validate();

    const Transition tr = polynomial_transition(c);
    const track::FreeCoefficients free(tr.spec, "route");
    const std::size_t n = free.free_terms().size();
    std::vector<double> width(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto at = std::find(free.terms().begin(), free.terms().end(), free.free_terms()[i]) -
                      free.terms().begin();
      if (tr.spec.lower_bounds.empty()) throw std::runtime_error("the case's curve has no bounds");
      width[i] = tr.spec.upper_bounds[at] - tr.spec.lower_bounds[at];
    }

    // Base points: the case's curve, the seed study's Fig. 6 optimum (docs/results-data, for a
    // case of the seed's terms 9, 8, 7, 6) or free values given as A:B:...
    std::vector<std::pair<std::string, std::vector<double>>> bases;
    for (const std::string& b : o.bases) {
      if (b == "initial") {
        bases.push_back({b, free.free_of(tr.spec.coefficients)});
      } else if (b == "fig6") {
        if (free.terms() != std::vector<int>{9, 8, 7, 6} || n != 2) usage("fig6 needs terms 9-6");
        bases.push_back({b, {-0.27732910129023797, -1.9335663111049404}});
      } else {
        std::vector<double> x;
        for (const std::string& v : split(b, ':')) x.push_back(number(v, "--bases"));
        if (x.size() != n) usage("a base point needs " + std::to_string(n) + " free values");
        bases.push_back({b, x});
      }
    }
    std::vector<std::pair<std::string, std::vector<double>>> dirs;
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<double> d(n, 0.0);
      d[i] = 1.0;
      dirs.push_back({free.names()[i], d});
    }
    if (n > 1) {
      dirs.push_back({"diagonal", std::vector<double>(n, 1.0 / std::sqrt(double(n)))});
      std::vector<double> anti(n, 1.0 / std::sqrt(double(n)));
      for (std::size_t i = 1; i < n; i += 2) anti[i] = -anti[i];
      dirs.push_back({"anti-diagonal", anti});
    }
    if (static_cast<int>(dirs.size()) > o.directions) dirs.resize(o.directions);

    // Every candidate once: the base point is shared by the steps of its lines.
    const int m = o.points;
    struct Line {
      std::string name;
      std::size_t centre = 0;
      std::vector<std::vector<std::size_t>> at;  // [step][j + m] -> run
    };
    std::vector<Line> lines;
    std::vector<Run> runs;
    std::map<std::string, std::size_t> centre_of;
    for (const auto& [bname, x0] : bases) {
      if (!centre_of.count(bname)) {
        Run r;
        r.free = x0;
        r.full = free.full(x0);
        centre_of[bname] = runs.size();
        runs.push_back(r);
      }
      for (const auto& [dname, d] : dirs) {
        Line line{bname + " along " + dname, centre_of[bname], {}};
        for (double h : o.steps) {
          std::vector<std::size_t> row;
          for (int j = -m; j <= m; ++j) {
            if (j == 0) {
              row.push_back(line.centre);
              continue;
            }
            Run r;
            r.free = x0;
            for (std::size_t i = 0; i < n; ++i) r.free[i] += j * h * d[i] * width[i];
            r.full = free.full(r.free);
            row.push_back(runs.size());
            runs.push_back(r);
          }
          line.at.push_back(row);
        }
        lines.push_back(line);
      }
    }

    std::cout << "case " << c.name << " (" << c.vehicle.name << "), " << runs.size()
              << " simulations on " << o.threads << " thread(s): rtol "
              << c.simulation.solver.relative_tolerance << ", atol "
              << c.simulation.solver.absolute_tolerance << ", sample_step_m "
              << c.simulation.sample_step_m << ", output_step_m " << c.simulation.output_step_m
              << "\nfree coefficients";
    for (std::size_t i = 0; i < n; ++i)
      std::cout << " " << free.names()[i] << " (width " << width[i] << ")";
    std::cout << "; " << 2 * m + 1 << " candidates per step and line\n" << std::flush;

    std::atomic<std::size_t> next{0};
    const auto worker = [&] {
      for (std::size_t k; (k = next++) < runs.size();) simulate(c, tr, runs[k]);
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < o.threads; ++t) pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool) t.join();

    if (!o.csv.empty()) {
      std::ofstream f(o.csv);
      f << "run,status";
      for (std::size_t i = 0; i < n; ++i) f << "," << free.names()[i];
      for (int q = 0; q < kQf; ++q) f << "," << sim::quality_function_name(q);
      f << ",steps,error_test_failures,convergence_failures,jacobians,linear_setups,"
           "nonlinear_iterations,rhs_evaluations,samples,contact_changes,trimmed_pieces,cpu_s\n";
      f.precision(17);
      for (std::size_t k = 0; k < runs.size(); ++k) {
        const Run& r = runs[k];
        f << k << "," << sim::to_string(r.status);
        for (double v : r.free) f << "," << v;
        for (double v : r.qf) f << "," << v;
        f << "," << r.stats.steps << "," << r.stats.error_test_failures << ","
          << r.stats.convergence_failures << "," << r.stats.jacobian_evaluations << ","
          << r.stats.linear_setups << "," << r.stats.nonlinear_iterations << ","
          << r.stats.rhs_evaluations << "," << r.samples << "," << r.contact_changes << ","
          << r.trims << "," << r.cpu_s << "\n";
      }
    }

    // Noise against the step: per line and QF, rms second difference / sqrt(6) / |f(x0)|.
    std::vector<std::vector<std::vector<double>>> noise(  // [step][qf][line]
        o.steps.size(), std::vector<std::vector<double>>(kQf));
    std::vector<std::vector<int>> turns(o.steps.size(), std::vector<int>(kQf, 0));
    int failed = 0;
    for (const Run& r : runs) failed += r.status != sim::RunStatus::kOk;
    for (const Line& line : lines) {
      for (std::size_t h = 0; h < o.steps.size(); ++h) {
        bool ok = true;
        for (std::size_t k : line.at[h]) ok = ok && runs[k].status == sim::RunStatus::kOk;
        if (!ok) continue;
        for (int q = 0; q < kQf; ++q) {
          std::vector<double> f;
          for (std::size_t k : line.at[h]) f.push_back(runs[k].qf[q]);
          double sum2 = 0.0;
          for (std::size_t j = 1; j + 1 < f.size(); ++j) {
            const double d2 = f[j + 1] - 2.0 * f[j] + f[j - 1];
            sum2 += d2 * d2;
          }
          noise[h][q].push_back(std::sqrt(sum2 / (6.0 * double(f.size() - 2))) / std::abs(f[m]));
          for (std::size_t j = 1; j + 1 < f.size(); ++j) {
            if ((f[j] - f[j - 1]) * (f[j + 1] - f[j]) < 0.0) ++turns[h][q];
          }
        }
      }
    }
    std::cout << "\nnoise amplitude (rms second difference / sqrt(6) / |f|), median over "
              << lines.size() << " lines [largest]; " << failed << " runs not ok\n";
    std::cout << "step/width";
    for (int q = 0; q < kQf; ++q)
      std::cout << "  " << std::setw(15) << sim::quality_function_name(q);
    std::cout << "\n";
    for (std::size_t h = 0; h < o.steps.size(); ++h) {
      std::cout << std::setw(10) << sci(o.steps[h], 0);
      for (int q = 0; q < kQf; ++q) {
        const auto& v = noise[h][q];
        const double largest = v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end());
        std::cout << "  " << std::setw(15) << (sci(median(v)) + " [" + sci(largest, 0) + "]");
      }
      std::cout << "\n";
    }
    const int pairs_per_step = static_cast<int>(lines.size()) * (2 * m - 1);
    std::cout << "\nturns of the line (sign changes of successive first differences, of "
              << pairs_per_step << ")\nstep/width";
    for (int q = 0; q < kQf; ++q) std::cout << std::setw(6) << sim::quality_function_name(q);
    std::cout << "\n";
    for (std::size_t h = 0; h < o.steps.size(); ++h) {
      std::cout << std::setw(10) << sci(o.steps[h], 0);
      for (int q = 0; q < kQf; ++q) std::cout << std::setw(6) << turns[h][q];
      std::cout << "\n";
    }

    // QF7 line by line.
    std::cout << "\nQF7 noise line by line\nstep/width";
    for (const Line& line : lines) std::cout << "  " << std::setw(22) << line.name;
    std::cout << "\n";
    for (std::size_t h = 0; h < o.steps.size(); ++h) {
      std::cout << std::setw(10) << sci(o.steps[h], 0);
      for (std::size_t l = 0; l < lines.size(); ++l) {
        std::vector<double> f;
        bool ok = true;
        for (std::size_t k : lines[l].at[h]) {
          ok = ok && runs[k].status == sim::RunStatus::kOk;
          f.push_back(runs[k].qf[6]);
        }
        double sum2 = 0.0;
        for (std::size_t j = 1; j + 1 < f.size(); ++j) {
          const double d2 = f[j + 1] - 2.0 * f[j] + f[j - 1];
          sum2 += d2 * d2;
        }
        const double v = std::sqrt(sum2 / (6.0 * double(f.size() - 2))) / std::abs(f[m]);
        std::cout << "  " << std::setw(22) << (ok ? sci(v) : std::string("failed"));
      }
      std::cout << "\n";
    }

    // Attribution of the pairs at noise-dominated steps.
    std::vector<std::vector<std::vector<double>>> dev(  // [cause][qf] -> |deviation| / |f|
        kCauses.size(), std::vector<std::vector<double>>(kQf));
    std::vector<int> differs(kCauses.size(), 0);
    int attributed = 0;
    for (const Line& line : lines) {
      for (std::size_t h = 0; h < o.steps.size(); ++h) {
        if (o.steps[h] > o.noise_steps_max) continue;
        bool ok = true;
        for (std::size_t k : line.at[h]) ok = ok && runs[k].status == sim::RunStatus::kOk;
        if (!ok) continue;
        std::vector<std::vector<double>> first(kQf);
        for (int q = 0; q < kQf; ++q) {
          for (std::size_t j = 0; j + 1 < line.at[h].size(); ++j) {
            first[q].push_back(runs[line.at[h][j + 1]].qf[q] - runs[line.at[h][j]].qf[q]);
          }
        }
        for (std::size_t j = 0; j + 1 < line.at[h].size(); ++j) {
          const Run& a = runs[line.at[h][j]];
          const Run& b = runs[line.at[h][j + 1]];
          const int why = cause(a, b);
          ++attributed;
          ++differs[why];
          for (int q = 0; q < kQf; ++q) {
            dev[why][q].push_back(std::abs(first[q][j] - median(first[q])) /
                                  std::abs(runs[line.centre].qf[q]));
          }
        }
      }
    }
    std::cout << "\nattribution: " << attributed
              << " pairs of neighbouring candidates at steps <= " << sci(o.noise_steps_max, 0)
              << "; per class the median [largest] |first difference - line's trend| / |f|\n"
              << std::setw(22) << "first difference in" << std::setw(7) << "pairs";
    for (int q = 0; q < kQf; ++q) std::cout << std::setw(17) << sim::quality_function_name(q);
    std::cout << "\n";
    for (std::size_t k = 0; k < kCauses.size(); ++k) {
      if (differs[k] == 0) continue;
      std::cout << std::setw(22) << kCauses[k] << std::setw(7) << differs[k];
      for (int q = 0; q < kQf; ++q) {
        const auto& v = dev[k][q];
        std::cout << std::setw(17)
                  << (sci(median(v)) + " [" + sci(*std::max_element(v.begin(), v.end()), 0) + "]");
      }
      std::cout << "\n";
    }

    std::vector<double> cpu, steps;
    for (const Run& r : runs) {
      cpu.push_back(r.cpu_s);
      steps.push_back(static_cast<double>(r.stats.steps));
    }
    const Run& c0 = runs[lines.front().centre];
    std::cout << "\nbase point " << bases.front().first << ": QF7 " << c0.qf[6] << ", "
              << c0.stats.steps << " steps, " << c0.stats.error_test_failures
              << " error-test failures, " << c0.samples << " samples, " << c0.contact_changes
              << " contact load changes, " << c0.trims << " trimmed pieces\n"
              << "CPU per simulation: median " << median(cpu) << " s; steps median "
              << median(steps) << "\n";
    if (o.convergence) {
      // Convergence: the base points and, on each line, the candidate j = m at the step
      // closest to 1e-3, simulated again with both tolerances 10 and 100 times tighter and
      // with a sample grid 5 times finer. Relative changes |QF' - QF| / |QF|.
      std::vector<std::size_t> points;
      for (const auto& [name, k] : centre_of) points.push_back(k);
      std::size_t h3 = 0;
      for (std::size_t h = 0; h < o.steps.size(); ++h) {
        if (std::abs(std::log10(o.steps[h]) + 3.0) < std::abs(std::log10(o.steps[h3]) + 3.0))
          h3 = h;
      }
      for (const Line& line : lines) points.push_back(line.at[h3].back());
      struct Variant {
        std::string name;
        cases::Case c;
      };
      std::vector<Variant> variants = {
          {"tolerances / 10", c}, {"tolerances / 100", c}, {"sample grid / 5", c}};
      for (int v = 0; v < 2; ++v) {
        const double f = v == 0 ? 0.1 : 0.01;
        variants[v].c.simulation.solver.relative_tolerance *= f;
        variants[v].c.simulation.solver.absolute_tolerance *= f;
      }
      variants[2].c.simulation.sample_step_m /= 5.0;
      std::vector<std::vector<Run>> again(variants.size());
      std::vector<std::pair<std::size_t, std::size_t>> jobs;
      for (std::size_t v = 0; v < variants.size(); ++v) {
        again[v].resize(points.size());
        for (std::size_t p = 0; p < points.size(); ++p) {
          again[v][p].free = runs[points[p]].free;
          again[v][p].full = runs[points[p]].full;
          jobs.push_back({v, p});
        }
      }
      std::atomic<std::size_t> job{0};
      const auto redo = [&] {
        for (std::size_t k; (k = job++) < jobs.size();) {
          simulate(variants[jobs[k].first].c, tr, again[jobs[k].first][jobs[k].second]);
        }
      };
      std::vector<std::thread> threads;
      for (int t = 1; t < o.threads; ++t) threads.emplace_back(redo);
      redo();
      for (std::thread& t : threads) t.join();
      std::cout << "\nconvergence at " << points.size()
                << " points (the base points and each line's candidate j = " << m << " at step "
                << sci(o.steps[h3], 0)
                << "): median [largest] |QF' - QF| / |QF| against the case's settings\n"
                << std::setw(18) << "settings";
      for (int q = 0; q < kQf; ++q) std::cout << std::setw(17) << sim::quality_function_name(q);
      std::cout << std::setw(12) << "CPU ratio\n";
      for (std::size_t v = 0; v < variants.size(); ++v) {
        std::cout << std::setw(18) << variants[v].name;
        std::vector<double> ratio;
        for (std::size_t p = 0; p < points.size(); ++p) {
          ratio.push_back(again[v][p].cpu_s / runs[points[p]].cpu_s);
        }
        for (int q = 0; q < kQf; ++q) {
          std::vector<double> change;
          for (std::size_t p = 0; p < points.size(); ++p) {
            const Run& a = runs[points[p]];
            const Run& b = again[v][p];
            if (a.status != sim::RunStatus::kOk || b.status != sim::RunStatus::kOk) continue;
            change.push_back(std::abs(b.qf[q] - a.qf[q]) / std::abs(a.qf[q]));
          }
          const double largest =
              change.empty() ? std::nan("") : *std::max_element(change.begin(), change.end());
          std::cout << std::setw(17) << (sci(median(change)) + " [" + sci(largest, 0) + "]");
        }
        std::cout << std::setw(11) << sci(median(ratio), 2) << "\n";
      }
    }
    return failed == static_cast<int>(runs.size()) ? 1 : 0;
  } catch (const InputError& e) {
    std::cerr << "objective_noise: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "objective_noise: " << e.what() << "\n";
    return 1;
  }
}
