#include "common/track/irregularity_spectra.h"

#include <stdexcept>

namespace tcopt::track {
namespace {

// ORE B176 / ERRI (ORE B176 RP1, 1989, as restated for vehicle dynamics, e.g. the German
// "low/high disturbance" spectra). Ω in rad/m, A in m·rad:
//   alignment, level:  S = A Ωc² / ((Ω² + Ωr²)(Ω² + Ωc²))                       [m²/(rad/m)]
//   cross-level angle: S = (Av/b²) Ωc² Ω² / ((Ω² + Ωr²)(Ω² + Ωc²)(Ω² + Ωs²))    [rad²/(rad/m)]
//   gauge:             S = Ag Ωc² Ω² / ((Ω² + Ωr²)(Ω² + Ωc²)(Ω² + Ωs²))         [m²/(rad/m)]
// The lateral and vertical forms and the high-level Aa, Av were checked against GENSYS'
// TRC_IPSD tables of "ORE B176 high level" (m²/(cycles/m) = 2π × these at Ω = 2π·f: 2.3194e-4
// for alignment at 50 m, 6.1608e-6 at 10 m, 4.6657e-3 at 314 m; 4.0897e-4 and 8.2268e-3 for
// level), the low-level values and the cross-level and gauge forms against a public
// restatement of the "German" spectra (docs/model.md). The angle is the height difference
// over 2b (b = 0.75 m, half the distance of the rails' contact points in the source), so the
// height difference has (2b)² times the angle's density: 4 Av Ωc² Ω² / (...).
constexpr double kErriOmegaC = 0.8246, kErriOmegaR = 0.0206, kErriOmegaS = 0.438;
constexpr double kErriB = 0.75;
struct ErriLevel {
  double a_alignment, a_level, a_gauge;  // m·rad
};
constexpr ErriLevel kErri[2] = {{2.119e-7, 4.032e-7, 5.32e-8}, {6.125e-7, 1.08e-6, 1.032e-7}};

// FRA (Hamid & Yang's analytical descriptions of US track, classes 1-6, as tabulated by Garg
// & Dukkipati, Dynamics of Railway Vehicle Systems, 1984), Ω in rad/m, A in cm²·rad/m:
//   level, alignment:       S = k A Ωc² / (Ω² (Ω² + Ωc²))                 [cm²/(rad/m)]
//   cross-level and gauge:  S = 4 k Av Ωc² / ((Ω² + Ωc²)(Ω² + Ωs²))        [cm²/(rad/m)]
// k = 0.25. Av, Ωc and k were checked against two public implementations (TTB-2D's options
// file citing Berawi's thesis, and a bridge-dynamics script); Aa and Ωs are the table's values
// as commonly restated and could not be checked against a stored source (docs/model.md).
constexpr double kFraK = 0.25, kFraOmegaC = 0.8245;
struct FraClass {
  double a_level, a_alignment;  // cm²·rad/m
  double omega_s;               // rad/m
};
constexpr FraClass kFra[6] = {{1.2107, 3.3634, 0.6046}, {1.0181, 1.2107, 0.9308},
                              {0.6816, 0.4128, 0.8520}, {0.5376, 0.3027, 1.1312},
                              {0.2095, 0.0762, 0.8209}, {0.0339, 0.0339, 0.4380}};
constexpr double kSquareCentimetre_m2 = 1e-4;

double erri(int level, IrregularityQuantity q, double omega) {
  const ErriLevel& a = kErri[level];
  const double w2 = omega * omega;
  const double c2 = kErriOmegaC * kErriOmegaC, r2 = kErriOmegaR * kErriOmegaR,
               s2 = kErriOmegaS * kErriOmegaS;
  const double base = c2 / ((w2 + r2) * (w2 + c2));
  switch (q) {
    case IrregularityQuantity::kAlignment:
      return a.a_alignment * base;
    case IrregularityQuantity::kLevel:
      return a.a_level * base;
    case IrregularityQuantity::kCrossLevel: {
      const double angle = a.a_level / (kErriB * kErriB) * base * w2 / (w2 + s2);
      return (2.0 * kErriB) * (2.0 * kErriB) * angle;
    }
    case IrregularityQuantity::kGauge:
      return a.a_gauge * base * w2 / (w2 + s2);
  }
  throw std::logic_error("spectral_density: unknown quantity");
}

double fra(int track_class, IrregularityQuantity q, double omega) {
  const FraClass& f = kFra[track_class - 1];
  const double w2 = omega * omega, c2 = kFraOmegaC * kFraOmegaC;
  double s_cm2 = 0.0;
  switch (q) {
    case IrregularityQuantity::kLevel:
      s_cm2 = kFraK * f.a_level * c2 / (w2 * (w2 + c2));
      break;
    case IrregularityQuantity::kAlignment:
      s_cm2 = kFraK * f.a_alignment * c2 / (w2 * (w2 + c2));
      break;
    case IrregularityQuantity::kCrossLevel:
    case IrregularityQuantity::kGauge:
      s_cm2 = 4.0 * kFraK * f.a_level * c2 / ((w2 + c2) * (w2 + f.omega_s * f.omega_s));
      break;
  }
  return s_cm2 * kSquareCentimetre_m2;
}

}  // namespace

std::string_view irregularity_quantity_name(IrregularityQuantity q) {
  switch (q) {
    case IrregularityQuantity::kAlignment:
      return "alignment";
    case IrregularityQuantity::kLevel:
      return "level";
    case IrregularityQuantity::kCrossLevel:
      return "cross_level";
    case IrregularityQuantity::kGauge:
      return "gauge";
  }
  return "?";
}

std::optional<IrregularityQuantity> irregularity_quantity_from_name(std::string_view name) {
  for (IrregularityQuantity q : kIrregularityQuantities) {
    if (irregularity_quantity_name(q) == name) return q;
  }
  return std::nullopt;
}

std::string IrregularitySpectrum::name() const {
  if (family == SpectrumFamily::kErriB176) return level == 0 ? "ERRI B176 low" : "ERRI B176 high";
  return "FRA class " + std::to_string(level);
}

double spectral_density(const IrregularitySpectrum& spectrum, IrregularityQuantity quantity,
                        double omega_radpm) {
  if (spectrum.family == SpectrumFamily::kErriB176) {
    if (spectrum.level != 0 && spectrum.level != 1) {
      throw std::invalid_argument("spectral_density: ERRI level must be 0 (low) or 1 (high)");
    }
    return erri(spectrum.level, quantity, omega_radpm);
  }
  if (spectrum.level < 1 || spectrum.level > 6) {
    throw std::invalid_argument("spectral_density: FRA class must be 1..6");
  }
  return fra(spectrum.level, quantity, omega_radpm);
}

}  // namespace tcopt::track
