#!/usr/bin/python3
"""The criteria of scripts/printed-readings.py against analytic references (the seed's own
initial curves, Eqs. 9-11), the Fig. 4 end slope as printed and as read, and the plan's
published sets against the script's choice (docs/track-geometry.md, "Readings of the printed
sets")."""
import importlib.util
import json
import os
import re
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
spec = importlib.util.spec_from_file_location(
    "printed_readings", os.path.join(ROOT, "scripts", "printed-readings.py"))
pr = importlib.util.module_from_spec(spec)
spec.loader.exec_module(pr)

FIG4_PRINTED = [1.3015, 2.4063, -0.26081, 0.0081477]


def plan():
    with open(os.path.join(ROOT, "cases", "seed", "report.json")) as f:
        return {c["key"]: c["published"] for c in json.load(f)["cases"] if "published" in c}


class Criteria(unittest.TestCase):
    def test_seed_initial_curves_are_normalised_and_tangent(self):
        # Eqs. 9-11 are normalised (WSR = 1) and tangent at both ends by construction:
        # Bloss g = 3 eta^2 - 2 eta^3, Eq. 10 g = 10 eta^3 - 15 eta^4 + 6 eta^5, Eq. 11.
        for terms, a in [([5, 4], [-1 / 10, 1 / 4]), ([7, 6, 5], [1 / 7, -1 / 2, 1 / 2]),
                         ([9, 8, 7, 6], [-5 / 18, 5 / 4, -2, 7 / 6])]:
            row = pr.criteria(terms, a, a, None, True)
            self.assertAlmostEqual(row["wsr"], 1.0, places=12)
            self.assertTrue(row["wsr_normalised"])
            self.assertLess(row["eq8_residual"], 1e-12)
            self.assertLess(row["end_slope_ratio"], 1e-9)
            self.assertTrue(row["untrimmed"])
            self.assertTrue(row["consistent"])

    def test_l3_term_breaks_tangency_at_the_start(self):
        # g = 6 eta - 6 eta^2... from A4 = -1/2, A3 = 1: WSR = 12 * -0.5 + 6 = 0: take A3 = 2.
        row = pr.criteria([4, 3], [-0.5, 2.0], [-0.5, 2.0], None, True)
        self.assertFalse(row["tangent_at_0"])
        self.assertFalse(row["consistent"])

    def test_eq8_makes_the_end_slope_zero(self):
        read = pr.apply_eq8([7, 6, 5, 4], FIG4_PRINTED, 1)
        self.assertAlmostEqual(sum(pr.weights3(t) * a for t, a in zip([7, 6, 5, 4], read)), 0.0,
                               places=12)
        # -(210 * 1.3015 + 60 * -0.26081 + 24 * 0.0081477) / 120
        self.assertAlmostEqual(read[1], -257.8619448 / 120, places=10)


class Fig4(unittest.TestCase):
    def test_as_printed_ends_at_its_steepest(self):
        row = pr.criteria([7, 6, 5, 4], FIG4_PRINTED, FIG4_PRINTED, None, True)
        self.assertGreater(row["end_slope_ratio"], 0.99)
        self.assertFalse(row["consistent"])

    def test_former_reading_is_trimmed(self):
        # Eq. 8 recomputing A6 of the printed set: WSR = -14.9 and k < 0 for l/L < 0.0157.
        read = pr.apply_eq8([7, 6, 5, 4], FIG4_PRINTED, 1)
        row = pr.criteria([7, 6, 5, 4], FIG4_PRINTED, read, 1, True)
        self.assertLess(row["g_min"], 0.0)
        self.assertFalse(row["untrimmed"])
        self.assertFalse(row["consistent"])

    def test_lost_minus_on_a7_is_tangent_as_printed(self):
        a = [-FIG4_PRINTED[0]] + FIG4_PRINTED[1:]
        row = pr.criteria([7, 6, 5, 4], a, a, None, True)
        self.assertLess(row["eq8_residual"], 1e-4)  # the printed digits' rounding
        self.assertLess(row["end_slope_ratio"], 1e-3)
        self.assertTrue(row["consistent"])
        # The ramp slope at l = L in m/m, H = 0.16 m, L = 102.5 m (issue: 0.00015; as printed 0.0069).
        g, dg = pr.shape([7, 6, 5, 4], a)[0]
        self.assertLess(abs(0.16 * dg(1.0) / 102.5), 2e-4)
        g0, dg0 = pr.shape([7, 6, 5, 4], FIG4_PRINTED)[0]
        self.assertGreater(abs(0.16 * dg0(1.0) / 102.5), 0.006)


class Choice(unittest.TestCase):
    def test_plan_holds_the_best_reading_of_each_set(self):
        published = plan()
        for key, p in published.items():
            best = min(pr.readings(key, p), key=pr.rank_key)
            self.assertEqual(best["terms"], p["terms"], key)
            self.assertEqual(best["coefficients"], p["coefficients"], key)
            # The plan's tangent_at_end applies Eq. 8 on terms[1], as the chosen reading does.
            self.assertEqual(best["eq8_on"] is not None, p["tangent_at_end"], key)
            if best["eq8_on"] is not None:
                self.assertEqual(best["eq8_on"], p["terms"][1], key)
            self.assertTrue(best["consistent"], key)

    def test_docs_table_names_the_same_choice(self):
        with open(os.path.join(ROOT, "docs", "printed-readings.md")) as f:
            text = f.read()
        published = plan()
        for key, p in published.items():
            best = min(pr.readings(key, p), key=pr.rank_key)
            m = re.search(r"\*\*%s\*\* \((\d+) readings; best: ([^)]*)\)" % key, text)
            self.assertIsNotNone(m, key)
            self.assertEqual(m.group(2), pr.describe(best), key)


if __name__ == "__main__":
    unittest.main()
