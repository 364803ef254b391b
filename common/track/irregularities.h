#pragma once
// Track irregularities (docs/model.md "Track irregularities", docs/case-format.md
// "irregularities"): the rails displaced from their design position, either as measured
// (samples of the four EN 13848 quantities read from a CSV file) or as a realisation of a
// standard spectrum (irregularity_spectra.h) drawn from a seed. The realisation is a sum of
// harmonics with random phases, computed by a deterministic FFT on a uniform grid and
// interpolated by a natural cubic spline: for one seed, spectrum, band and route length it is
// the same bit for bit on every machine (common/util/deterministic_math.h).

#include <array>
#include <cstdint>
#include <istream>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/track/irregularity_spectra.h"

namespace tcopt::track {

/// Largest |value| of any quantity, measured or generated (m): beyond it the irregularity is
/// not a geometry the contact model or the standards describe.
inline constexpr double kMaxIrregularity_m = 0.050;
/// The wavelength band's limits (m), exclusive.
inline constexpr double kMinWavelength_m = 0.5, kMaxWavelength_m = 500.0;
/// Largest spacing of measured samples (m).
inline constexpr double kMaxSampleSpacing_m = 1.0;

/// A realisation of a standard spectrum.
struct SyntheticIrregularitySpec {
  IrregularitySpectrum spectrum;
  std::uint64_t seed = 0;
  /// The band of wavelengths generated (m), shortest < longest, both in (0.5, 500);
  /// EN 13848's D1 and D2 (3-70 m) by default.
  double shortest_wavelength_m = 3.0;
  double longest_wavelength_m = 70.0;
  /// Which quantities are generated (by IrregularityQuantity); the others stay zero.
  std::array<bool, kIrregularityQuantityCount> quantities{true, true, true, true};
};

/// Measured irregularities: samples at increasing arc lengths inside the route.
struct MeasuredIrregularitySpec {
  std::vector<double> s_m;
  /// Per quantity (IrregularityQuantity order), one value per sample (m).
  std::array<std::vector<double>, kIrregularityQuantityCount> values_m;
  /// Over this length at each end of the samples (m), the data are blended from and to the
  /// design geometry (a quintic smoothstep), so the rails have no step; outside the samples
  /// the track is at its design position.
  double taper_m = 10.0;
};

struct IrregularitySpec {
  std::variant<SyntheticIrregularitySpec, MeasuredIrregularitySpec> source;
};

/// Reads the case file's "irregularities" object (`path` its dotted name, e.g.
/// "track.irregularities"); a measured "file" is resolved relative to `base_directory`.
/// Throws InputError naming the field for any problem that needs no route (unknown keys,
/// spectra, levels, classes, the band, sample order and spacing, amplitudes over 50 mm).
IrregularitySpec parse_irregularities(const nlohmann::json& json, const std::string& path,
                                      const std::string& base_directory = "");

/// The case file's form of a measured file's content: {"s_m": [...], "alignment_mm": [...],
/// "level_mm": [...], "cross_level_mm": [...], "gauge_mm": [...]} (a self-contained case
/// carries it instead of the file name). Throws InputError naming `field` and the file's line
/// and column for a missing, unknown or non-numeric column.
nlohmann::json read_irregularity_csv(const std::string& file, const std::string& field);
nlohmann::json parse_irregularity_csv(std::istream& in, const std::string& source,
                                      const std::string& field);

/// In an "irregularities" object of a case file: a measured "file" (relative to
/// `base_directory`) replaced by its samples, read_irregularity_csv()'s form; anything else
/// left as it is (the parser names what is wrong with it). Throws InputError naming `field`.
void inline_measured_file(nlohmann::json& irregularities, const std::string& base_directory,
                          const std::string& field);

/// Throws InputError (`path`.measured.s_m) when measured samples lie beyond the route's end.
void check_within_route(const IrregularitySpec& spec, double route_length_m,
                        const std::string& path);

/// Displacement of each rail from its design position (m), in the track frame (y left, z up).
struct RailOffsets {
  double left_lateral_m = 0.0;
  double left_vertical_m = 0.0;
  double right_lateral_m = 0.0;
  double right_vertical_m = 0.0;
};

/// The irregularities of one route: the four quantities at any arc length from
/// −kMargin_m to the route's length + kMargin_m (every body of a vehicle is within 30 m of the
/// car body's centre, which stays on the route). Read-only and thread-safe once built.
class Irregularities {
 public:
  static constexpr double kMargin_m = 32.0;
  /// Throws InputError naming `path` when a realisation reaches more than 50 mm or needs more
  /// than 2^22 grid points.
  Irregularities(const IrregularitySpec& spec, double route_length_m,
                 const std::string& path = "track.irregularities");

  /// The quantities at arc length s (m), in IrregularityQuantity order. Never throws, never
  /// allocates; zero outside measured samples.
  std::array<double, kIrregularityQuantityCount> values(double s_m) const noexcept;
  RailOffsets rail_offsets(double s_m) const noexcept;

  /// Grid of a synthetic realisation (its uniform spacing and first abscissa, and how many
  /// points), for tests and plots; 0 points for measured irregularities.
  double grid_step_m() const { return step_m_; }
  double grid_front_m() const { return front_m_; }
  std::size_t grid_points() const { return synthetic_ ? f_[0].size() : 0; }
  /// The harmonics' wavenumber spacing 2π/period (rad/m) of a synthetic realisation.
  double wavenumber_step_radpm() const { return d_omega_; }

 private:
  // A natural cubic spline per quantity: ordinates f and second derivatives times h²/6 (m)
  // at the knots; uniform knots (front_m_, step_m_) for a realisation, knots_ for samples.
  bool synthetic_ = false;
  double front_m_ = 0.0, step_m_ = 0.0, inv_step_ = 0.0, d_omega_ = 0.0;
  std::vector<double> knots_;
  std::array<std::vector<double>, kIrregularityQuantityCount> f_, m_;
  std::array<bool, kIrregularityQuantityCount> active_{};
  double taper_m_ = 0.0;
};

/// The irregularities `spec` gives on a route of `route_length_m`, shared with every earlier
/// call for the same spec and length bit for bit (a realisation is built once per process:
/// each optimisation's candidates share it). Throws as the constructor does.
std::shared_ptr<const Irregularities> shared_irregularities(const IrregularitySpec& spec,
                                                            double route_length_m);

}  // namespace tcopt::track
