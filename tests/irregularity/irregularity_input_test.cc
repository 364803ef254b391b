// Irregularities in the case file: what is accepted, what is refused (the field named), the
// measured file carried by a self-contained case, and a realisation's bits per seed.
#include "common/track/irregularities.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>

#include "common/case/case.h"
#include "common/case/case_file.h"
#include "common/case/conditions.h"
#include "common/util/input_error.h"
#include "tests/irregularity/irregularity_fixtures.h"

namespace tcopt::track {
namespace {

using test_irregularity::measured;
using test_irregularity::straight_case;
using test_irregularity::track_with;

nlohmann::json synthetic(const nlohmann::json& fields) {
  nlohmann::json s = {{"spectrum", "erri_b176"}, {"level", "low"}, {"seed", 1}};
  for (auto& [k, v] : fields.items()) {
    if (v.is_null()) {
      s.erase(k);  // null: leave the key out
    } else {
      s[k] = v;
    }
  }
  return {{"synthetic", s}};
}

// The field of the InputError parse_case throws for the straight case on this track.
std::string refused_field(const nlohmann::json& irregularities, double length_m = 200.0) {
  try {
    (void)cases::parse_case(straight_case(length_m, 20.0, track_with(irregularities)));
  } catch (const InputError& e) {
    return e.field() + " | " + e.what();
  }
  return "accepted";
}

void expect_refused(const nlohmann::json& irregularities, const std::string& field,
                    double length_m = 200.0) {
  const std::string got = refused_field(irregularities, length_m);
  EXPECT_EQ(got.substr(0, got.find(" | ")), field) << got;
}

TEST(IrregularityInput, SyntheticSpectraAndBandsAreRead) {
  const cases::Case c = cases::parse_case(
      straight_case(200.0, 20.0,
                    track_with(synthetic({{"spectrum", "fra"},
                                          {"class", 5},
                                          {"level", nullptr},
                                          {"seed", 7},
                                          {"wavelength_band_m", {2.0, 150.0}},
                                          {"quantities", {"alignment", "gauge"}}}))));
  ASSERT_TRUE(c.track.irregularities);
  const auto& s = std::get<SyntheticIrregularitySpec>(c.track.irregularities->source);
  EXPECT_EQ(s.spectrum.family, SpectrumFamily::kFra);
  EXPECT_EQ(s.spectrum.level, 5);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.shortest_wavelength_m, 2.0);
  EXPECT_EQ(s.longest_wavelength_m, 150.0);
  EXPECT_TRUE(s.quantities[0]);
  EXPECT_FALSE(s.quantities[1]);
  EXPECT_FALSE(s.quantities[2]);
  EXPECT_TRUE(s.quantities[3]);
  // The shipped examples parse: the seed route on ERRI low and on ERRI high (levels 0, 1).
  const std::pair<const char*, int> shipped[] = {{"cases/paper-route-irregular.json", 0},
                                                 {"cases/paper-route-irregular-high.json", 1}};
  for (const auto& [file, level] : shipped) {
    const cases::Case example = cases::load_case(test_support::source_path(file));
    ASSERT_TRUE(example.track.irregularities) << file;
    const auto* shipped_spec =
        std::get_if<track::SyntheticIrregularitySpec>(&example.track.irregularities->source);
    ASSERT_NE(shipped_spec, nullptr) << file;
    EXPECT_EQ(shipped_spec->spectrum.family, track::SpectrumFamily::kErriB176) << file;
    EXPECT_EQ(shipped_spec->spectrum.level, level) << file;
    EXPECT_EQ(shipped_spec->seed, 1u) << file;
  }
}

TEST(IrregularityInput, BadSyntheticSettingsNameTheirField) {
  const std::string p = "track.irregularities.synthetic";
  expect_refused(synthetic({{"spectrum", "ore"}}), p + ".spectrum");
  expect_refused(synthetic({{"level", "medium"}}), p + ".level");
  expect_refused(synthetic({{"spectrum", "fra"}, {"class", 7}, {"level", nullptr}}), p + ".class");
  expect_refused(synthetic({{"spectrum", "fra"}, {"class", 3}}), p + ".level");
  expect_refused(synthetic({{"seed", -1}}), p + ".seed");
  expect_refused(synthetic({{"wavelength_band_m", {0.5, 70.0}}}), p + ".wavelength_band_m");
  expect_refused(synthetic({{"wavelength_band_m", {3.0, 500.0}}}), p + ".wavelength_band_m");
  expect_refused(synthetic({{"wavelength_band_m", {70.0, 3.0}}}), p + ".wavelength_band_m");
  expect_refused(synthetic({{"wavelength_band_m", {3.0}}}), p + ".wavelength_band_m");
  expect_refused(synthetic({{"quantities", {"twist"}}}), p + ".quantities");
  expect_refused(synthetic({{"quantities", {"level", "level"}}}), p + ".quantities");
  expect_refused(synthetic({{"colour", "red"}}), p + ".colour");
  expect_refused({{"synthetic", synthetic({})["synthetic"]}, {"measured", {}}},
                 "track.irregularities");
  // FRA class 1 with waves up to 490 m is far beyond 50 mm: the realisation is refused.
  const nlohmann::json rough = synthetic(
      {{"spectrum", "fra"}, {"class", 1}, {"level", nullptr}, {"wavelength_band_m", {3.0, 490.0}}});
  const std::string got = refused_field(rough);
  EXPECT_EQ(got.substr(0, got.find(" | ")), p) << got;
  EXPECT_NE(got.find("50 mm"), std::string::npos) << got;
}

TEST(IrregularityInput, BadMeasuredSamplesNameTheirField) {
  const std::string p = "track.irregularities.measured";
  const auto flat = [](int, double) { return 0.0; };
  nlohmann::json m = measured(100.0, 0.5, 10.0, flat);
  m["measured"]["s_m"][5] = 1.0;  // not increasing
  expect_refused(m, p + ".s_m");
  m = measured(100.0, 2.0, 10.0, flat);  // spacing over 1 m
  expect_refused(m, p + ".s_m");
  m = measured(300.0, 0.5, 10.0, flat);  // beyond the 200 m route
  expect_refused(m, p + ".s_m");
  m = measured(100.0, 0.5, 10.0, [](int q, double s) { return q == 3 && s > 50.0 ? 51.0 : 0.0; });
  expect_refused(m, p + ".gauge_mm");
  m = measured(100.0, 0.5, 10.0, flat);
  m["measured"]["level_mm"].erase(3);
  expect_refused(m, p + ".level_mm");
  m = measured(100.0, 0.5, 0.0, [](int, double) { return 1.0; });  // no taper, a step
  expect_refused(m, p + ".taper_m");
  m = measured(100.0, 0.5, 60.0, flat);  // tapers longer than the samples
  expect_refused(m, p + ".taper_m");
  m = measured(100.0, 0.5, 10.0, flat);
  m["measured"].erase("cross_level_mm");
  expect_refused(m, p + ".cross_level_mm");
}

std::string csv_error(const std::string& text) {
  std::istringstream in(text);
  try {
    (void)parse_irregularity_csv(in, "x.csv", "track.irregularities.measured.file");
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "track.irregularities.measured.file");
    return e.what();
  }
  return "accepted";
}

TEST(IrregularityInput, CsvColumnsAreCheckedByName) {
  const std::string header = "s_m,alignment_mm,level_mm,cross_level_mm,gauge_mm\n";
  std::istringstream good("# comment\n" + header + "0,0,0,0,0\n0.5, 1.5 ,-2,0.25,1e-1\n");
  const nlohmann::json j = parse_irregularity_csv(good, "x.csv", "f");
  EXPECT_EQ(j.at("alignment_mm").at(1), 1.5);
  EXPECT_EQ(j.at("gauge_mm").at(1), 0.1);
  // Any column order.
  std::istringstream reordered("gauge_mm,s_m,level_mm,cross_level_mm,alignment_mm\n3,0.5,0,0,7\n");
  const nlohmann::json r = parse_irregularity_csv(reordered, "x.csv", "f");
  EXPECT_EQ(r.at("gauge_mm").at(0), 3.0);
  EXPECT_EQ(r.at("alignment_mm").at(0), 7.0);
  EXPECT_NE(csv_error("s_m,alignment_mm,level_mm,cross_level_mm\n0,0,0,0\n").find("gauge_mm"),
            std::string::npos);
  EXPECT_NE(csv_error(header + "0,0,abc,0,0\n").find("line 2, column level_mm"), std::string::npos);
  EXPECT_NE(csv_error(header + "0,0,0,0\n").find("line 2"), std::string::npos);
  EXPECT_NE(
      csv_error("s_m,alignment_mm,level_mm,cross_level_mm,gauge_mm,twist_mm\n").find("twist_mm"),
      std::string::npos);
  EXPECT_NE(csv_error(header + "0,0,nan,0,0\n").find("not a finite number"), std::string::npos);
}

TEST(IrregularityInput, ASelfContainedCaseCarriesTheMeasuredSamples) {
  const auto dir = test_support::fresh_dir("irregularity_csv");
  std::filesystem::create_directories(dir / "tracks" / "data");
  {
    std::ofstream csv(dir / "tracks" / "data" / "line.csv");
    csv << "s_m,alignment_mm,level_mm,cross_level_mm,gauge_mm\n";
    for (int j = 0; j <= 200; ++j) csv << 0.5 * j << "," << 0.01 * j << ",0,0,0\n";
  }
  nlohmann::json track = track_with({{"measured", {{"file", "data/line.csv"}, {"taper_m", 5.0}}}});
  std::ofstream(dir / "tracks" / "track.json") << track.dump(2);
  nlohmann::json c = straight_case(200.0, 20.0, "tracks/track.json");
  std::ofstream(dir / "case.json") << c.dump(2);

  const nlohmann::json inlined = cases::read_self_contained_case((dir / "case.json").string());
  const nlohmann::json& m = inlined.at("track").at("irregularities").at("measured");
  EXPECT_FALSE(m.contains("file"));
  EXPECT_EQ(m.at("s_m").size(), 201u);
  EXPECT_EQ(m.at("alignment_mm").at(200), 2.0);
  EXPECT_EQ(m.at("taper_m"), 5.0);
  // Parsed without a base directory (as a worker does) it is the case the files describe.
  const cases::Case from_content = cases::parse_case(inlined);
  const cases::Case from_file = cases::load_case((dir / "case.json").string());
  const auto& a = std::get<MeasuredIrregularitySpec>(from_content.track.irregularities->source);
  const auto& b = std::get<MeasuredIrregularitySpec>(from_file.track.irregularities->source);
  EXPECT_EQ(a.s_m, b.s_m);
  EXPECT_EQ(a.values_m, b.values_m);
  EXPECT_EQ(a.values_m[0][50], 0.5e-3);  // mm in the file, m inside
  // A condition's measured file is relative to the case file, and travels as its samples too.
  c["conditions"] = {{{"name", "measured"},
                      {"speed_mps", 20.0},
                      {"irregularities", {{"measured", {{"file", "tracks/data/line.csv"}}}}}}};
  std::ofstream(dir / "case.json") << c.dump(2);
  const nlohmann::json with_condition =
      cases::read_self_contained_case((dir / "case.json").string());
  const nlohmann::json& cm =
      with_condition.at("conditions").at(0).at("irregularities").at("measured");
  EXPECT_FALSE(cm.contains("file"));
  EXPECT_EQ(cm.at("alignment_mm").at(200), 2.0);
  EXPECT_NO_THROW((void)cases::parse_case(with_condition));
  // A missing file names the field.
  track["irregularities"]["measured"]["file"] = "data/none.csv";
  std::ofstream(dir / "tracks" / "track.json") << track.dump(2);
  try {
    (void)cases::read_self_contained_case((dir / "case.json").string());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "track.irregularities.measured.file");
  }
}

TEST(IrregularityInput, MeasuredSamplesAreInterpolatedAndTapered) {
  // A cubic spline through samples of a smooth wave reproduces it between the samples, the
  // taper blends it in from zero, and outside the samples the track is at its design.
  const double k = 2.0 * 3.141592653589793 / 20.0;
  const nlohmann::json m = measured(200.0, 0.5, 10.0, [&](int q, double s) {
    return q == 0 ? 2.0 * std::sin(k * s) : (q == 2 ? 1.0 : 0.0);
  });
  const IrregularitySpec spec = parse_irregularities(m, "irr");
  const Irregularities irr(spec, 200.0);
  for (double s = 20.0; s <= 180.0; s += 0.37) {
    EXPECT_NEAR(irr.values(s)[0], 2e-3 * std::sin(k * s), 2e-8) << s;
    EXPECT_NEAR(irr.values(s)[2], 1e-3, 1e-15) << s;
  }
  EXPECT_EQ(irr.values(-1.0)[2], 0.0);
  EXPECT_EQ(irr.values(0.0)[2], 0.0);
  EXPECT_NEAR(irr.values(5.0)[2], 0.5e-3, 1e-15);  // halfway through the taper
  EXPECT_EQ(irr.values(200.5)[2], 0.0);
  const RailOffsets r = irr.rail_offsets(100.0);
  EXPECT_NEAR(r.left_vertical_m, 0.5e-3, 1e-15);
  EXPECT_NEAR(r.right_vertical_m, -0.5e-3, 1e-15);
  EXPECT_EQ(r.left_lateral_m, r.right_lateral_m);
}

TEST(IrregularityInput, EachConditionCanRunOnItsOwnRealisation) {
  nlohmann::json root = straight_case(200.0, 20.0, track_with(synthetic({{"seed", 9}})));
  root["conditions"] = nlohmann::json::array();
  for (int seed : {1, 2}) {
    root["conditions"].push_back({{"name", "r" + std::to_string(seed)},
                                  {"speed_mps", 20.0},
                                  {"irregularities", synthetic({{"seed", seed}})}});
  }
  root["conditions"].push_back({{"name", "track"}, {"speed_mps", 20.0}});
  const cases::Case c = cases::parse_case(root);
  ASSERT_EQ(c.conditions.size(), 3u);
  EXPECT_TRUE(c.conditions[0].own_irregularities);
  EXPECT_FALSE(c.conditions[2].own_irregularities);
  std::vector<std::uint64_t> seeds;
  for (std::size_t i = 0; i < 3; ++i) {
    const cases::Case k = cases::parse_case(cases::condition_case(root, i));
    seeds.push_back(std::get<SyntheticIrregularitySpec>(k.track.irregularities->source).seed);
    // The rest of the track is the case's.
    EXPECT_EQ(k.track.lateral.stiffness_npm, c.track.lateral.stiffness_npm);
  }
  EXPECT_EQ(seeds, (std::vector<std::uint64_t>{1, 2, 9}));
  // A condition's error names the condition.
  root["conditions"][1]["irregularities"]["synthetic"]["level"] = "medium";
  try {
    (void)cases::parse_case(root);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "conditions[1].irregularities.synthetic.level") << e.what();
  }
  root["conditions"][1]["irregularities"] = 3;
  try {
    (void)cases::parse_case(root);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "conditions[1].irregularities") << e.what();
  }
}

TEST(IrregularityInput, AConditionsSeedsAreItsRealisations) {
  nlohmann::json root = straight_case(200.0, 20.0, track_with(synthetic({})));
  nlohmann::json spectrum = synthetic({{"level", "high"}});
  spectrum["synthetic"].erase("seed");
  root["conditions"] = {{{"name", "fast"}, {"speed_mps", 40.0}},
                        {{"name", "rough"},
                         {"speed_mps", 30.0},
                         {"weight", 0.5},
                         {"seeds", {3, 5, 8}},
                         {"irregularities", spectrum}}};
  const cases::Case c = cases::parse_case(root);
  ASSERT_EQ(c.conditions.size(), 4u);
  EXPECT_EQ(cases::condition_names(root),
            (std::vector<std::string>{"fast", "rough-s3", "rough-s5", "rough-s8"}));
  for (std::size_t i = 1; i < 4; ++i) {
    EXPECT_EQ(c.conditions[i].entry, 1u);
    EXPECT_EQ(c.conditions[i].weight, 0.5);
    const nlohmann::json job = cases::condition_case(root, i);
    EXPECT_EQ(job.at("name"), "straight-irregular-" + c.conditions[i].name);
    const cases::Case k = cases::parse_case(job);
    const auto& s = std::get<SyntheticIrregularitySpec>(k.track.irregularities->source);
    EXPECT_EQ(s.seed, *c.conditions[i].seed);
    EXPECT_EQ(s.spectrum.level, 1);
    EXPECT_EQ(k.speed, 30.0);
  }
  // Refusals name the entry.
  const auto refused = [](nlohmann::json r) {
    try {
      (void)cases::parse_case(r);
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("accepted");
  };
  nlohmann::json bad = root;
  bad["conditions"][1]["irregularities"]["synthetic"]["seed"] = 1;
  EXPECT_EQ(refused(bad), "conditions[1].irregularities.synthetic.seed");
  bad = root;
  bad["conditions"][1].erase("irregularities");
  EXPECT_EQ(refused(bad), "conditions[1].seeds");
  bad = root;
  bad["conditions"][1]["seeds"] = {3, 3};
  EXPECT_EQ(refused(bad), "conditions[1].seeds");
  bad = root;
  bad["conditions"][1]["seeds"] = nlohmann::json::array();
  for (int i = 0; i < 16; ++i) bad["conditions"][1]["seeds"].push_back(i);
  EXPECT_EQ(refused(bad), "conditions");  // 17 conditions
  bad = root;
  bad["conditions"][1]["irregularities"]["synthetic"]["level"] = "medium";
  EXPECT_EQ(refused(bad), "conditions[1].irregularities.synthetic.level");
}

std::string bits(double v) {
  std::uint64_t u;
  std::memcpy(&u, &v, sizeof u);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(u));
  return buf;
}

TEST(IrregularityInput, ARealisationIsItsSeedsBitForBit) {
  SyntheticIrregularitySpec s;
  s.seed = 2024;
  const IrregularitySpec spec{s};
  const Irregularities a(spec, 252.5), b(spec, 252.5);
  for (double x = -30.0; x < 280.0; x += 0.731) {
    const auto va = a.values(x), vb = b.values(x);
    for (std::size_t q = 0; q < 4; ++q) ASSERT_EQ(bits(va[q]), bits(vb[q])) << x;
  }
  SyntheticIrregularitySpec other = s;
  other.seed = 2025;
  EXPECT_NE(Irregularities(IrregularitySpec{other}, 252.5).values(100.0)[0], a.values(100.0)[0]);
  // Switching a quantity off leaves the others' streams as they were.
  SyntheticIrregularitySpec level_only = s;
  level_only.quantities = {false, true, false, false};
  const Irregularities c(IrregularitySpec{level_only}, 252.5);
  EXPECT_EQ(bits(c.values(100.0)[1]), bits(a.values(100.0)[1]));
  EXPECT_EQ(c.values(100.0)[0], 0.0);
  // The recorded bits of this realisation: the same on every machine and C library (the
  // generator uses only correctly rounded operations, deterministic_math.h).
  const auto v = a.values(100.0);
  EXPECT_EQ(bits(v[0]) + " " + bits(v[1]) + " " + bits(v[2]) + " " + bits(v[3]),
            "bf5476269a0553af bf641fdb7655be70 bf122949767de3e0 3ef0e46bd2c8bc2a");
  // The shared realisation is the same object for the same spec and length.
  EXPECT_EQ(shared_irregularities(spec, 252.5).get(), shared_irregularities(spec, 252.5).get());
}

}  // namespace
}  // namespace tcopt::track
