#include "common/track/irregularities.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "common/util/content_cache.h"
#include "common/util/deterministic_math.h"
#include "common/util/input_error.h"
#include "common/util/json_reader.h"
#include "common/util/key_bytes.h"

namespace tcopt::track {
namespace {

constexpr double kMetresPerMillimetre = 1e-3;
// A realisation's grid: at most a quarter metre, and at least 12 points per shortest
// wavelength, so the cubic spline between grid points is within 0.1 % of the sum of harmonics.
constexpr double kLargestGridStep_m = 0.25;
constexpr double kPointsPerShortestWavelength = 12.0;
constexpr std::size_t kMaxGridPoints = std::size_t{1} << 22;

std::string mm(double metres) {
  std::ostringstream o;
  o.precision(4);
  o << metres * 1e3 << " mm";
  return o.str();
}

std::string column_name(IrregularityQuantity q) {
  return std::string(irregularity_quantity_name(q)) + "_mm";
}

// ---------------------------------------------------------------------------- case file

SyntheticIrregularitySpec parse_synthetic(JsonReader r) {
  SyntheticIrregularitySpec s;
  const std::string family = r.string("spectrum");
  if (family == "erri_b176") {
    s.spectrum.family = SpectrumFamily::kErriB176;
    const std::string level = r.string("level");
    if (level == "low") {
      s.spectrum.level = 0;
    } else if (level == "high") {
      s.spectrum.level = 1;
    } else {
      throw InputError(r.field("level"),
                       "must be \"low\" or \"high\" (ERRI B176's levels), got \"" + level + "\"");
    }
  } else if (family == "fra") {
    s.spectrum.family = SpectrumFamily::kFra;
    const long long track_class = r.integer("class");
    if (track_class < 1 || track_class > 6) {
      throw InputError(r.field("class"),
                       "must be an FRA track class 1..6, got " + std::to_string(track_class));
    }
    s.spectrum.level = static_cast<int>(track_class);
  } else {
    throw InputError(r.field("spectrum"), "must be one of erri_b176, fra, got \"" + family + "\"");
  }
  const long long seed = r.integer("seed");
  if (seed < 0) {
    throw InputError(r.field("seed"), "must be an integer >= 0, got " + std::to_string(seed));
  }
  s.seed = static_cast<std::uint64_t>(seed);
  if (r.has("wavelength_band_m")) {
    const std::vector<double> band = r.number_array("wavelength_band_m");
    const std::string field = r.field("wavelength_band_m");
    if (band.size() != 2) {
      throw InputError(
          field, "must be [shortest, longest] (m), got " + std::to_string(band.size()) + " values");
    }
    for (double w : band) {
      if (!(w > kMinWavelength_m && w < kMaxWavelength_m)) {
        throw InputError(field, "wavelength " + std::to_string(w) +
                                    " m is outside (0.5, 500) m, the wavelengths a spectrum "
                                    "may be generated for");
      }
    }
    if (!(band[0] < band[1])) {
      throw InputError(field, "the shortest wavelength (" + std::to_string(band[0]) +
                                  " m) must be below the longest (" + std::to_string(band[1]) +
                                  " m)");
    }
    s.shortest_wavelength_m = band[0];
    s.longest_wavelength_m = band[1];
  }
  if (r.has("quantities")) {
    const nlohmann::json& list = r.value("quantities");
    const std::string field = r.field("quantities");
    if (!list.is_array() || list.empty()) {
      throw InputError(field, "must be a non-empty array of alignment, level, cross_level, gauge");
    }
    s.quantities.fill(false);
    for (const nlohmann::json& item : list) {
      const auto q = item.is_string() ? irregularity_quantity_from_name(item.get<std::string>())
                                      : std::nullopt;
      if (!q) {
        throw InputError(field,
                         "must name alignment, level, cross_level or gauge, got " + item.dump());
      }
      const auto i = static_cast<std::size_t>(*q);
      if (s.quantities[i]) throw InputError(field, "names " + item.dump() + " twice");
      s.quantities[i] = true;
    }
  }
  r.finish();
  return s;
}

// The samples of a measured file (mm, as given) in the case file's form, checked and
// converted to metres.
MeasuredIrregularitySpec measured_from_columns(JsonReader& r) {
  MeasuredIrregularitySpec m;
  m.s_m = r.number_array("s_m");
  const std::string s_field = r.field("s_m");
  for (IrregularityQuantity q : kIrregularityQuantities) {
    const std::string name = column_name(q);
    std::vector<double> values = r.number_array(name);
    if (values.size() != m.s_m.size()) {
      throw InputError(r.field(name), "has " + std::to_string(values.size()) + " values for " +
                                          std::to_string(m.s_m.size()) + " samples of s_m");
    }
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!(std::abs(values[i]) * kMetresPerMillimetre <= kMaxIrregularity_m)) {
        throw InputError(r.field(name), "is " + std::to_string(values[i]) +
                                            " mm at s = " + std::to_string(m.s_m[i]) +
                                            " m; at most 50 mm in magnitude");
      }
      values[i] *= kMetresPerMillimetre;
    }
    m.values_m[static_cast<std::size_t>(q)] = std::move(values);
  }
  if (m.s_m.size() < 3) {
    throw InputError(s_field, "needs at least 3 samples, got " + std::to_string(m.s_m.size()));
  }
  if (!(m.s_m.front() >= 0.0)) {
    throw InputError(s_field, "the first sample at " + std::to_string(m.s_m.front()) +
                                  " m is before the route's start (0 m)");
  }
  for (std::size_t i = 1; i < m.s_m.size(); ++i) {
    const double gap = m.s_m[i] - m.s_m[i - 1];
    if (!(gap > 0.0)) {
      throw InputError(s_field, "must increase: sample " + std::to_string(i) + " at " +
                                    std::to_string(m.s_m[i]) + " m follows " +
                                    std::to_string(m.s_m[i - 1]) + " m");
    }
    if (!(gap <= kMaxSampleSpacing_m)) {
      throw InputError(s_field, "samples " + std::to_string(i - 1) + " and " + std::to_string(i) +
                                    " are " + std::to_string(gap) +
                                    " m apart; the spacing may be at most 1 m");
    }
  }
  return m;
}

MeasuredIrregularitySpec parse_measured(JsonReader r, const std::string& base_directory) {
  MeasuredIrregularitySpec m;
  if (r.has("file")) {
    const std::string field = r.field("file");
    std::filesystem::path file(r.string("file"));
    if (file.is_relative() && !base_directory.empty()) file = base_directory / file;
    const nlohmann::json columns = read_irregularity_csv(file.string(), field);
    JsonReader c(columns, field);
    m = measured_from_columns(c);
  } else {
    m = measured_from_columns(r);
  }
  const std::string taper_field = r.field("taper_m");
  m.taper_m = r.number_or("taper_m", 10.0);
  if (!(m.taper_m >= 0.0)) {
    throw InputError(taper_field, "must be >= 0 m, got " + std::to_string(m.taper_m));
  }
  const double span = m.s_m.back() - m.s_m.front();
  if (!(2.0 * m.taper_m <= span)) {
    throw InputError(taper_field, "tapers of " + std::to_string(m.taper_m) +
                                      " m at both ends do not fit the samples' " +
                                      std::to_string(span) + " m");
  }
  if (m.taper_m == 0.0) {
    // Without a taper the rails would step from the design geometry to the first sample.
    for (IrregularityQuantity q : kIrregularityQuantities) {
      const std::vector<double>& v = m.values_m[static_cast<std::size_t>(q)];
      if (v.front() != 0.0 || v.back() != 0.0) {
        throw InputError(taper_field,
                         "is 0, so every quantity must start and end at 0 mm (the track is at "
                         "its design position outside the samples), but " +
                             column_name(q) + " is " + mm(v.front()) + " ... " + mm(v.back()));
      }
    }
  }
  r.finish();
  return m;
}

// ---------------------------------------------------------------------------- splines

// Natural cubic spline on uniform knots: M_i = m_i·h²/6 from
// M_{i−1} + 4 M_i + M_{i+1} = f_{i+1} − 2 f_i + f_{i−1}, M_0 = M_{n−1} = 0 (Thomas).
std::vector<double> uniform_spline_moments(const std::vector<double>& f) {
  const std::size_t n = f.size();
  std::vector<double> m(n, 0.0), c(n, 0.0), d(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double denom = 4.0 - c[i - 1];
    c[i] = 1.0 / denom;
    d[i] = (f[i + 1] - 2.0 * f[i] + f[i - 1] - d[i - 1]) / denom;
  }
  for (std::size_t i = n - 2; i >= 1; --i) m[i] = d[i] - c[i] * m[i + 1];
  return m;
}

// Natural cubic spline on any increasing knots: the second derivatives m_i.
std::vector<double> spline_second_derivatives(const std::vector<double>& x,
                                              const std::vector<double>& f) {
  const std::size_t n = x.size();
  std::vector<double> m(n, 0.0), c(n, 0.0), d(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = x[i] - x[i - 1], h1 = x[i + 1] - x[i];
    const double a = h0 / 6.0, b = (h0 + h1) / 3.0, cc = h1 / 6.0;
    const double rhs = (f[i + 1] - f[i]) / h1 - (f[i] - f[i - 1]) / h0;
    const double denom = b - a * c[i - 1];
    c[i] = cc / denom;
    d[i] = (rhs - a * d[i - 1]) / denom;
  }
  for (std::size_t i = n - 2; i >= 1; --i) m[i] = d[i] - c[i] * m[i + 1];
  return m;
}

// Quintic smoothstep: 0 at u <= 0, 1 at u >= 1, C2 at both ends.
double smoothstep(double u) {
  if (u <= 0.0) return 0.0;
  if (u >= 1.0) return 1.0;
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

std::string cache_key(const IrregularitySpec& spec, double route_length_m) {
  KeyBytes key;
  key.add(route_length_m);
  if (const auto* s = std::get_if<SyntheticIrregularitySpec>(&spec.source)) {
    key.add("synthetic");
    key.add(static_cast<int>(s->spectrum.family)).add(s->spectrum.level);
    key.add(static_cast<std::size_t>(s->seed));
    key.add(s->shortest_wavelength_m).add(s->longest_wavelength_m);
    for (bool on : s->quantities) key.add(on ? 1 : 0);
  } else {
    const auto& m = std::get<MeasuredIrregularitySpec>(spec.source);
    key.add("measured");
    key.add(std::span<const double>(m.s_m));
    for (const auto& v : m.values_m) key.add(std::span<const double>(v));
    key.add(m.taper_m);
  }
  return key.str();
}

}  // namespace

IrregularitySpec parse_irregularities(const nlohmann::json& json, const std::string& path,
                                      const std::string& base_directory) {
  JsonReader r(json, path);
  IrregularitySpec spec;
  const bool synthetic = r.has("synthetic"), measured = r.has("measured");
  if (synthetic == measured || !json.is_object() || json.size() != 1) {
    throw InputError(path, "must be an object with exactly one key, synthetic or measured, got " +
                               json.dump().substr(0, 200));
  }
  if (synthetic) {
    spec.source = parse_synthetic(r.object("synthetic"));
  } else {
    spec.source = parse_measured(r.object("measured"), base_directory);
  }
  r.finish();
  return spec;
}

nlohmann::json parse_irregularity_csv(std::istream& in, const std::string& source,
                                      const std::string& field) {
  const auto where = [&](std::size_t line) { return source + " line " + std::to_string(line); };
  const auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream s(line);
    while (std::getline(s, cell, ',')) {
      const auto b = cell.find_first_not_of(" \t\r");
      const auto e = cell.find_last_not_of(" \t\r");
      cells.push_back(b == std::string::npos ? std::string() : cell.substr(b, e - b + 1));
    }
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
  };
  std::string line;
  std::size_t line_no = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line.front() == '#') continue;
    header = split(line);
    break;
  }
  if (header.empty()) throw InputError(field, source + " has no header line");
  std::vector<std::string> wanted = {"s_m"};
  for (IrregularityQuantity q : kIrregularityQuantities) wanted.push_back(column_name(q));
  std::vector<int> column_of(wanted.size(), -1);
  for (std::size_t c = 0; c < header.size(); ++c) {
    const auto it = std::find(wanted.begin(), wanted.end(), header[c]);
    if (it == wanted.end()) {
      throw InputError(field, where(line_no) + ": unknown column \"" + header[c] +
                                  "\" (the columns are s_m, alignment_mm, level_mm, "
                                  "cross_level_mm, gauge_mm)");
    }
    int& slot = column_of[static_cast<std::size_t>(it - wanted.begin())];
    if (slot >= 0) throw InputError(field, where(line_no) + ": column \"" + header[c] + "\" twice");
    slot = static_cast<int>(c);
  }
  for (std::size_t w = 0; w < wanted.size(); ++w) {
    if (column_of[w] < 0) {
      throw InputError(field, where(line_no) + ": column \"" + wanted[w] + "\" is missing");
    }
  }
  std::vector<std::vector<double>> columns(wanted.size());
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line.front() == '#') continue;
    const std::vector<std::string> cells = split(line);
    if (cells.size() != header.size()) {
      throw InputError(field, where(line_no) + ": " + std::to_string(cells.size()) +
                                  " values for " + std::to_string(header.size()) + " columns");
    }
    for (std::size_t w = 0; w < wanted.size(); ++w) {
      const std::string& text = cells[static_cast<std::size_t>(column_of[w])];
      double value = 0.0;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
      if (text.empty() || error != std::errc() || end != text.data() + text.size() ||
          !std::isfinite(value)) {
        throw InputError(field, where(line_no) + ", column " + wanted[w] + ": \"" + text +
                                    "\" is not a finite number");
      }
      columns[w].push_back(value);
    }
  }
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t w = 0; w < wanted.size(); ++w) out[wanted[w]] = columns[w];
  return out;
}

nlohmann::json read_irregularity_csv(const std::string& file, const std::string& field) {
  std::ifstream in(file);
  if (!in) throw InputError(field, "cannot read the irregularity file " + file);
  return parse_irregularity_csv(in, file, field);
}

void inline_measured_file(nlohmann::json& irregularities, const std::string& base_directory,
                          const std::string& field) {
  if (!irregularities.is_object()) return;
  const auto measured = irregularities.find("measured");
  if (measured == irregularities.end() || !measured->is_object()) return;
  const auto file_it = measured->find("file");
  if (file_it == measured->end() || !file_it->is_string()) return;
  std::filesystem::path file(file_it->get<std::string>());
  if (file.is_relative() && !base_directory.empty()) file = base_directory / file;
  nlohmann::json samples = read_irregularity_csv(file.string(), field);
  measured->erase("file");
  for (auto& [key, value] : samples.items()) (*measured)[key] = std::move(value);
}

void check_within_route(const IrregularitySpec& spec, double route_length_m,
                        const std::string& path) {
  const auto* m = std::get_if<MeasuredIrregularitySpec>(&spec.source);
  if (m == nullptr) return;
  if (!(m->s_m.back() <= route_length_m)) {
    throw InputError(path + ".measured.s_m", "the last sample at " + std::to_string(m->s_m.back()) +
                                                 " m is beyond the route's end (" +
                                                 std::to_string(route_length_m) +
                                                 " m); samples must lie on the route");
  }
}

Irregularities::Irregularities(const IrregularitySpec& spec, double route_length_m,
                               const std::string& path) {
  if (const auto* m = std::get_if<MeasuredIrregularitySpec>(&spec.source)) {
    knots_ = m->s_m;
    taper_m_ = m->taper_m;
    for (std::size_t q = 0; q < kIrregularityQuantityCount; ++q) {
      f_[q] = m->values_m[q];
      active_[q] = std::any_of(f_[q].begin(), f_[q].end(), [](double v) { return v != 0.0; });
      m_[q] = active_[q] ? spline_second_derivatives(knots_, f_[q])
                         : std::vector<double>(knots_.size(), 0.0);
    }
    return;
  }
  const auto& s = std::get<SyntheticIrregularitySpec>(spec.source);
  synthetic_ = true;
  step_m_ = std::min(kLargestGridStep_m, s.shortest_wavelength_m / kPointsPerShortestWavelength);
  inv_step_ = 1.0 / step_m_;
  front_m_ = -kMargin_m;
  // The grid covers the route and its margins, and its period (the FFT's length) holds at
  // least four of the longest waves.
  const double needed_m = std::max(route_length_m + 2.0 * kMargin_m, 4.0 * s.longest_wavelength_m);
  std::size_t n = 2;
  while (static_cast<double>(n - 1) * step_m_ < needed_m) {
    n <<= 1;
    if (n > kMaxGridPoints) {
      throw InputError(path + ".synthetic",
                       "the route of " + std::to_string(route_length_m) + " m at the grid of " +
                           std::to_string(step_m_) +
                           " m the shortest wavelength needs takes more than 2^22 points; "
                           "choose a longer shortest wavelength");
    }
  }
  const double period_m = static_cast<double>(n) * step_m_;
  d_omega_ = 2.0 * 3.141592653589793 / period_m;
  // Harmonics k·Δω whose wavelengths period/k lie in the band.
  const auto k_lo = static_cast<std::size_t>(std::ceil(period_m / s.longest_wavelength_m));
  const auto k_hi =
      std::min(static_cast<std::size_t>(std::floor(period_m / s.shortest_wavelength_m)), n / 2 - 1);
  // One independent stream per quantity: its seed is the seed's SplitMix64 output number q.
  SplitMix64 streams(s.seed);
  for (std::size_t q = 0; q < kIrregularityQuantityCount; ++q) {
    const std::uint64_t stream_seed = streams.next();
    active_[q] = s.quantities[q];
    if (!active_[q]) {
      f_[q].assign(n, 0.0);
      m_[q].assign(n, 0.0);
      continue;
    }
    SplitMix64 rng(stream_seed);
    std::vector<double> re(n, 0.0), im(n, 0.0);
    for (std::size_t k = k_lo; k <= k_hi; ++k) {
      const double omega = static_cast<double>(k) * d_omega_;
      // One cosine of amplitude a has variance a²/2 = S(Ω) ΔΩ: the one-sided density.
      const double amplitude = std::sqrt(
          2.0 * spectral_density(s.spectrum, kIrregularityQuantities[q], omega) * d_omega_);
      const SinCos phase = sincos_turns(rng.uniform());
      re[k] = amplitude * phase.cos;
      im[k] = amplitude * phase.sin;
    }
    // z_j = Re Σ_k c_k exp(2πi·k·j/n) = Σ_k a_k cos(Ω_k (s_j − front) + φ_k).
    fft_in_place(re, im, +1);
    double largest = 0.0;
    std::size_t at = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (std::abs(re[j]) > largest) {
        largest = std::abs(re[j]);
        at = j;
      }
    }
    if (largest > kMaxIrregularity_m) {
      throw InputError(
          path + ".synthetic",
          "the realisation of " + s.spectrum.name() + " (seed " + std::to_string(s.seed) +
              ") reaches " + mm(largest) + " in " +
              std::string(irregularity_quantity_name(kIrregularityQuantities[q])) +
              " at s = " + std::to_string(front_m_ + static_cast<double>(at) * step_m_) +
              " m; at most 50 mm: choose a better level or class or a shorter band");
    }
    m_[q] = uniform_spline_moments(re);
    f_[q] = std::move(re);
  }
}

std::array<double, kIrregularityQuantityCount> Irregularities::values(double s_m) const noexcept {
  std::array<double, kIrregularityQuantityCount> v{};
  if (synthetic_) {
    const std::size_t last = f_[0].size() - 2;
    const double x = (s_m - front_m_) * inv_step_;
    // The grid covers every arc length a body can reach; nothing beyond it is invented.
    if (!(x >= 0.0 && x <= static_cast<double>(last + 1))) return v;
    const std::size_t i = std::min(static_cast<std::size_t>(x), last);
    const double t = x - static_cast<double>(i), u = 1.0 - t;
    const double wu = u * u * u - u, wt = t * t * t - t;
    for (std::size_t q = 0; q < kIrregularityQuantityCount; ++q) {
      if (!active_[q]) continue;
      const std::vector<double>& f = f_[q];
      const std::vector<double>& m = m_[q];
      v[q] = u * f[i] + t * f[i + 1] + wu * m[i] + wt * m[i + 1];
    }
    return v;
  }
  if (!(s_m >= knots_.front() && s_m <= knots_.back())) return v;
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), s_m);
  const std::size_t i =
      std::min(static_cast<std::size_t>(it - knots_.begin()), knots_.size() - 1) - 1;
  const double h = knots_[i + 1] - knots_[i];
  const double t = (s_m - knots_[i]) / h, u = 1.0 - t;
  const double wu = (u * u * u - u) * h * h / 6.0, wt = (t * t * t - t) * h * h / 6.0;
  const double weight =
      taper_m_ > 0.0 ? smoothstep(std::min(s_m - knots_.front(), knots_.back() - s_m) / taper_m_)
                     : 1.0;
  for (std::size_t q = 0; q < kIrregularityQuantityCount; ++q) {
    if (!active_[q]) continue;
    const std::vector<double>& f = f_[q];
    const std::vector<double>& m = m_[q];
    v[q] = weight * (u * f[i] + t * f[i + 1] + wu * m[i] + wt * m[i + 1]);
  }
  return v;
}

RailOffsets Irregularities::rail_offsets(double s_m) const noexcept {
  const auto v = values(s_m);
  const double a = v[static_cast<std::size_t>(IrregularityQuantity::kAlignment)];
  const double l = v[static_cast<std::size_t>(IrregularityQuantity::kLevel)];
  const double c = v[static_cast<std::size_t>(IrregularityQuantity::kCrossLevel)];
  const double g = v[static_cast<std::size_t>(IrregularityQuantity::kGauge)];
  return {a + 0.5 * g, l + 0.5 * c, a - 0.5 * g, l - 0.5 * c};
}

std::shared_ptr<const Irregularities> shared_irregularities(const IrregularitySpec& spec,
                                                            double route_length_m) {
  static ContentCache<std::shared_ptr<const Irregularities>> cache(8);
  return cache.get_or_make(cache_key(spec, route_length_m), [&] {
    return std::make_shared<const Irregularities>(spec, route_length_m);
  });
}

}  // namespace tcopt::track
