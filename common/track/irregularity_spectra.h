#pragma once
// Standard spectra of track irregularities (docs/model.md, "Track irregularities"): the ORE
// B176 / ERRI spectra at their low and high levels and the FRA spectra of track classes 1-6,
// for the four quantities of EN 13848-1 as this project defines them
// (IrregularityQuantity). All densities are one-sided and per unit of wavenumber Ω in rad/m:
// the variance of a quantity over a band of wavelengths is ∫ S(Ω) dΩ over the band, Ω = 2π/λ.

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace tcopt::track {

/// The irregularities of the track, each a function of arc length (m, SI in the code):
/// - alignment: lateral displacement of the track centre line (the mean of the two rails),
///   + to the left (y);
/// - level: vertical displacement of the track centre line (the mean of the two rails' top),
///   + up (z);
/// - cross_level: height of the left rail minus that of the right (+ lifts the left rail, as
///   a positive roll about the direction of travel does);
/// - gauge: the distance of the rails' gauge faces minus the nominal gauge, + wider.
/// So the left rail is displaced by (alignment + gauge/2, level + cross_level/2) and the right
/// rail by (alignment − gauge/2, level − cross_level/2).
enum class IrregularityQuantity { kAlignment = 0, kLevel = 1, kCrossLevel = 2, kGauge = 3 };
inline constexpr std::size_t kIrregularityQuantityCount = 4;
inline constexpr std::array<IrregularityQuantity, kIrregularityQuantityCount>
    kIrregularityQuantities = {IrregularityQuantity::kAlignment, IrregularityQuantity::kLevel,
                               IrregularityQuantity::kCrossLevel, IrregularityQuantity::kGauge};

/// "alignment", "level", "cross_level", "gauge" (the case file's and the CSV's names, the CSV
/// columns with the suffix "_mm").
std::string_view irregularity_quantity_name(IrregularityQuantity q);
std::optional<IrregularityQuantity> irregularity_quantity_from_name(std::string_view name);

enum class SpectrumFamily { kErriB176, kFra };

/// One standard spectrum: ERRI B176 at level 0 (low) or 1 (high), or FRA track class 1-6.
struct IrregularitySpectrum {
  SpectrumFamily family = SpectrumFamily::kErriB176;
  int level = 0;
  /// "ERRI B176 low", "FRA class 4", ...
  std::string name() const;
};

/// One-sided spectral density S(Ω) of `quantity` (m²/(rad/m)) at wavenumber Ω > 0 (rad/m);
/// cross-level as the height difference of the rails (m).
double spectral_density(const IrregularitySpectrum& spectrum, IrregularityQuantity quantity,
                        double omega_radpm);

}  // namespace tcopt::track
