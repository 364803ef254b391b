// The standard spectra and their realisations against independent references: GENSYS'
// tabulated ORE B176 values, and the formulas integrated here (Simpson) over third-octave
// bands and over the EN 13848 wavelength bands, compared with Welch estimates of generated
// realisations (the mean over 20 seeds).
#include "common/track/irregularity_spectra.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "common/track/irregularities.h"
#include "common/util/deterministic_math.h"
#include "common/util/input_error.h"

namespace tcopt::track {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<IrregularitySpectrum> all_spectra() {
  std::vector<IrregularitySpectrum> s = {{SpectrumFamily::kErriB176, 0},
                                         {SpectrumFamily::kErriB176, 1}};
  for (int c = 1; c <= 6; ++c) s.push_back({SpectrumFamily::kFra, c});
  return s;
}

// ∫ S dΩ over the wavelengths [lo, hi] (m), by Simpson's rule in ln Ω.
double band_variance(const IrregularitySpectrum& sp, IrregularityQuantity q, double lo_m,
                     double hi_m) {
  const double a = std::log(2.0 * kPi / hi_m), b = std::log(2.0 * kPi / lo_m);
  const int n = 4000;
  const double h = (b - a) / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double omega = std::exp(a + i * h);
    const double f = spectral_density(sp, q, omega) * omega;
    sum += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * f;
  }
  return sum * h / 3.0;
}

// One quantity's realisation (the others off: each quantity has its own stream, so it is the
// same as with all four). Empty when it reaches beyond 50 mm and is refused, as the roughest
// FRA classes' alignment does over long bands; that is checked to be a spectrum whose
// standard deviation over the band is at least 8 mm (a realisation of a smoother one does not
// reach 6 standard deviations).
std::optional<Irregularities> realisation(const IrregularitySpectrum& sp, IrregularityQuantity q,
                                          std::uint64_t seed, double lo_m, double hi_m,
                                          double length_m);

double band_variance(const IrregularitySpectrum& sp, IrregularityQuantity q, double lo_m,
                     double hi_m);

std::optional<Irregularities> realisation(const IrregularitySpectrum& sp, IrregularityQuantity q,
                                          std::uint64_t seed, double lo_m, double hi_m,
                                          double length_m) {
  SyntheticIrregularitySpec s;
  s.spectrum = sp;
  s.seed = seed;
  s.shortest_wavelength_m = lo_m;
  s.longest_wavelength_m = hi_m;
  s.quantities.fill(false);
  s.quantities[static_cast<std::size_t>(q)] = true;
  try {
    return Irregularities(IrregularitySpec{s}, length_m);
  } catch (const InputError&) {
    EXPECT_GT(std::sqrt(band_variance(sp, q, lo_m, hi_m)), 8e-3)
        << sp.name() << " " << irregularity_quantity_name(q) << " refused";
    return std::nullopt;
  }
}

TEST(Spectra, ErriHighMatchesGensysTables) {
  // GENSYS TRC_IPSD, "ORE B176 high level", m²/(cycles/m) at wavelengths 50, 10, 5 m: the
  // density per cycle/m is 2π times the density per rad/m.
  const IrregularitySpectrum high{SpectrumFamily::kErriB176, 1};
  const struct {
    IrregularityQuantity q;
    double wavelength_m, gensys;
  } rows[] = {{IrregularityQuantity::kAlignment, 50.0, 2.3194e-4},
              {IrregularityQuantity::kAlignment, 10.0, 6.1608e-6},
              {IrregularityQuantity::kAlignment, 5.0, 7.3333e-7},
              {IrregularityQuantity::kAlignment, 2.0 * kPi / 0.02, 4.6657e-3},
              {IrregularityQuantity::kLevel, 50.0, 4.0897e-4},
              {IrregularityQuantity::kLevel, 10.0, 1.0863e-5},
              {IrregularityQuantity::kLevel, 5.0, 1.2931e-6},
              {IrregularityQuantity::kLevel, 2.0 * kPi / 0.02, 8.2268e-3}};
  for (const auto& r : rows) {
    const double per_cycle = 2.0 * kPi * spectral_density(high, r.q, 2.0 * kPi / r.wavelength_m);
    EXPECT_NEAR(per_cycle / r.gensys, 1.0, 2e-4)
        << irregularity_quantity_name(r.q) << " at " << r.wavelength_m << " m";
  }
  // The low level differs by the ratio of the published A values alone.
  const IrregularitySpectrum low{SpectrumFamily::kErriB176, 0};
  EXPECT_NEAR(spectral_density(low, IrregularityQuantity::kLevel, 0.3) /
                  spectral_density(high, IrregularityQuantity::kLevel, 0.3),
              4.032e-7 / 1.08e-6, 1e-12);
}

TEST(Spectra, FraClassesFollowTheirRoughnessParameters) {
  // S = k A Ωc² / (Ω²(Ω² + Ωc²)), k = 0.25, Ωc = 0.8245 rad/m, A in cm²·rad/m: class 6's level
  // at Ω = 1 rad/m is 0.25·0.0339·0.8245²/(1 + 0.8245²) cm²/(rad/m).
  const IrregularitySpectrum c6{SpectrumFamily::kFra, 6};
  const double expected = 0.25 * 0.0339 * 0.8245 * 0.8245 / (1.0 + 0.8245 * 0.8245) * 1e-4;
  EXPECT_NEAR(spectral_density(c6, IrregularityQuantity::kLevel, 1.0) / expected, 1.0, 1e-12);
  // Better classes are smoother at every wavelength.
  for (IrregularityQuantity q : kIrregularityQuantities) {
    for (int c = 1; c < 6; ++c) {
      EXPECT_GE(spectral_density({SpectrumFamily::kFra, c}, q, 0.5),
                spectral_density({SpectrumFamily::kFra, c + 1}, q, 0.5) * 0.999)
          << irregularity_quantity_name(q) << " class " << c;
    }
  }
}

// One-sided Welch estimate (Hann window, half overlap) of `x` sampled every `step_m`, per
// rad/m, accumulated into `sum` bin by bin.
void add_welch(const std::vector<double>& x, double step_m, std::size_t segment,
               std::vector<double>& sum, int& segments) {
  std::vector<double> w(segment);
  double w2 = 0.0;
  for (std::size_t j = 0; j < segment; ++j) {
    w[j] = 0.5 * (1.0 - std::cos(2.0 * kPi * static_cast<double>(j) / segment));
    w2 += w[j] * w[j];
  }
  for (std::size_t start = 0; start + segment <= x.size(); start += segment / 2) {
    std::vector<double> re(segment), im(segment, 0.0);
    double mean = 0.0;
    for (std::size_t j = 0; j < segment; ++j) mean += x[start + j];
    mean /= static_cast<double>(segment);
    for (std::size_t j = 0; j < segment; ++j) re[j] = (x[start + j] - mean) * w[j];
    fft_in_place(re, im, -1);
    // Per cycle/m: 2|X|²·Δs/Σw²; per rad/m a further 1/(2π).
    for (std::size_t k = 1; k < segment / 2; ++k) {
      sum[k] += 2.0 * (re[k] * re[k] + im[k] * im[k]) * step_m / w2 / (2.0 * kPi);
    }
    ++segments;
  }
}

TEST(Spectra, RealisationsMatchTheTargetInThirdOctaveBands) {
  constexpr double kLength_m = 10000.0, kShortest_m = 3.0, kLongest_m = 70.0;
  constexpr int kSeeds = 20;
  constexpr std::size_t kSegment = 8192;
  for (const IrregularitySpectrum& sp : all_spectra()) {
    for (IrregularityQuantity q : kIrregularityQuantities) {
      const std::string what = sp.name() + " " + std::string(irregularity_quantity_name(q));
      std::vector<double> psd(kSegment / 2, 0.0);
      int segments = 0;
      double step_m = 0.0;
      for (int seed = 1; seed <= kSeeds; ++seed) {
        const std::optional<Irregularities> irr = realisation(
            sp, q, static_cast<std::uint64_t>(seed), kShortest_m, kLongest_m, kLength_m);
        if (!irr) break;
        step_m = irr->grid_step_m();
        const auto n = static_cast<std::size_t>(kLength_m / step_m);
        std::vector<double> x(n);
        for (std::size_t j = 0; j < n; ++j)
          x[j] = irr->values(static_cast<double>(j) * step_m)[static_cast<std::size_t>(q)];
        add_welch(x, step_m, kSegment, psd, segments);
      }
      if (segments == 0) {
        std::printf("[measured] %s: beyond 50 mm over 3-70 m, not generated\n", what.c_str());
        continue;
      }
      const double df = 1.0 / (static_cast<double>(kSegment) * step_m);  // cycles/m per bin
      double worst = 0.0;
      int bands = 0;
      // Base-2 third octaves f_c = 2^(n/3) cycles/m whose edges f_c·2^(±1/6) lie in the band.
      for (int nb = -30; nb <= 0; ++nb) {
        const double fc = std::pow(2.0, nb / 3.0);
        const double lo = fc * std::pow(2.0, -1.0 / 6.0), hi = fc * std::pow(2.0, 1.0 / 6.0);
        if (lo < 1.0 / kLongest_m || hi > 1.0 / kShortest_m) continue;
        double estimate = 0.0, target = 0.0;
        int bins = 0;
        for (std::size_t k = 1; k < kSegment / 2; ++k) {
          const double f = static_cast<double>(k) * df;
          if (f < lo || f >= hi) continue;
          estimate += psd[k] / segments;
          target += spectral_density(sp, q, 2.0 * kPi * f);
          ++bins;
        }
        ASSERT_GT(bins, 3);
        const double error = estimate / target - 1.0;
        worst = std::max(worst, std::abs(error));
        ++bands;
        EXPECT_LT(std::abs(error), 0.10)
            << what << " band at " << 1.0 / fc << " m: Welch / target = " << 1.0 + error;
      }
      EXPECT_EQ(bands, 12);
      std::printf("[measured] %s: largest third-octave band error %.2f %% over %d bands\n",
                  what.c_str(), 100.0 * worst, bands);
    }
  }
}

TEST(Spectra, StandardDeviationsPerEn13848BandMatchTheSpectrum) {
  // D1 3-25 m, D2 25-70 m (both directions), D3 70-150 m (lateral) and 70-200 m (vertical;
  // EN 13848-1). Each band generated alone; the mean variance over 20 seeds of a 6 km stretch
  // against ∫ S dΩ over the band.
  struct Band {
    const char* name;
    double lo, hi_lateral, hi_vertical;
  };
  const Band bands[] = {
      {"D1", 3.0, 25.0, 25.0}, {"D2", 25.0, 70.0, 70.0}, {"D3", 70.0, 150.0, 200.0}};
  constexpr int kSeeds = 20;
  constexpr double kLength_m = 6000.0;
  for (const IrregularitySpectrum& sp : all_spectra()) {
    for (const Band& b : bands) {
      std::printf("[measured] %-14s %s:", sp.name().c_str(), b.name);
      for (IrregularityQuantity q : kIrregularityQuantities) {
        const bool lateral =
            q == IrregularityQuantity::kAlignment || q == IrregularityQuantity::kGauge;
        const double hi = lateral ? b.hi_lateral : b.hi_vertical;
        const double target = band_variance(sp, q, b.lo, hi);
        double variance = 0.0;
        int seeds = 0;
        for (int seed = 1; seed <= kSeeds; ++seed) {
          const std::optional<Irregularities> irr =
              realisation(sp, q, static_cast<std::uint64_t>(seed), b.lo, hi, kLength_m);
          if (!irr) break;
          const auto n = static_cast<std::size_t>(kLength_m / irr->grid_step_m());
          double sum = 0.0, sum2 = 0.0;
          for (std::size_t j = 0; j < n; ++j) {
            const double v = irr->values(static_cast<double>(j) *
                                         irr->grid_step_m())[static_cast<std::size_t>(q)];
            sum += v;
            sum2 += v * v;
          }
          variance += (sum2 - sum * sum / static_cast<double>(n)) / static_cast<double>(n - 1);
          ++seeds;
        }
        const std::string name(irregularity_quantity_name(q));
        if (seeds == 0) {
          std::printf(" %s (beyond 50 mm; target %.1f)", name.c_str(), 1e3 * std::sqrt(target));
          continue;
        }
        variance /= seeds;
        // A 6 km stretch holds 40 to 2000 waves of a band: the longest bands scatter most.
        const double tolerance = b.lo >= 70.0 ? 0.10 : 0.05;
        EXPECT_NEAR(std::sqrt(variance / target), 1.0, tolerance)
            << sp.name() << " " << b.name << " " << name;
        std::printf(" %s %.2f mm (target %.2f)", name.c_str(), 1e3 * std::sqrt(variance),
                    1e3 * std::sqrt(target));
      }
      std::printf("\n");
    }
  }
}

}  // namespace
}  // namespace tcopt::track
