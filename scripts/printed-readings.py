#!/usr/bin/python3
"""Every reading of the seed's four printed coefficient sets (seed Sec. 5), scored against the
seed's own conditions and simulated on its case's route (docs/track-geometry.md, "Readings of
the printed sets").

The family of readings, per printed set of m coefficients (highest order first):
  - highest exponent n: the figure caption's order (Fig. 6 also 9, the order of Eq. 11 its
    optimisation started from, seed Sec. 4.2);
  - exponents: m of the m + 1 exponents n, n-1, ..., n-m, always with n: the contiguous run
    (the last one left out) or one term dropped inside it (seed Sec. 5: the QF2 optimum has
    "one term less");
  - signs: every subset of sign flips of the printed coefficients (2^m);
  - for figures with tangency: as printed, or with Eq. 8 recomputing the second coefficient
    (the seed's example, A''_(n-1)), whose printed sign is then irrelevant (2^(m-1) signs).
Lost powers of ten are not enumerated: the text gives no hint of any (Fig. 5's "1,3646" is a
decimal comma).

Criteria, from the seed's text (Eqs. 4-8) and figure captions:
  - wsr: Eq. 5 of the set as read; the text calls the printed numbers A'_i, so WSR = 1 would
    mean "printed after normalisation" (|WSR - 1| <= WSR_TOLERANCE);
  - tangent_at_0: no l^3 term (seed Sec. 3.2: Eq. 4 is 0 at l = 0 only without its last term);
  - eq8_residual: |sum i(i-1)(i-2) A_i| / sum |i(i-1)(i-2) A_i| of the set as read (printed
    digits give about 1e-4); for Eq. 8 readings the relative change of the recomputed
    coefficient instead;
  - end_slope_ratio: |i(L)| / max |i| of the ramp slope of the curve as simulated (after Eq. 8
    where the reading applies it); tangency at l = L (Figs. 4-6) needs it below
    END_SLOPE_TOLERANCE, the free end of Fig. 3 does not;
  - untrimmed: 0 <= g <= 1 on [0, 1] (no trimming, seed Sec. 4.1).
A reading is consistent when it meets every end condition of its figure and is untrimmed.
The best reading per set: consistent, then the fewest changes to the printed text (lost signs,
dropped terms, a changed order, a coefficient Eq. 8 moves by more than EQ8_TOLERANCE), then
WSR closest to 1, then Eq. 8 applied where the figure has tangency, and only then the
simulated QF.

Usage: printed-readings.py [--tcopt build/bin/tcopt] [--out DIR] [--markdown FILE] [--jobs N]
                           [--no-simulate]
Writes DIR/printed-readings.csv and DIR/printed-readings.json; with --markdown, the table for
docs/track-geometry.md.
"""
import argparse
import concurrent.futures
import csv
import itertools
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
WSR_TOLERANCE = 1e-2
EQ8_TOLERANCE = 1e-3
END_SLOPE_TOLERANCE = 0.05
SAMPLES = 2001


def weights2(i):
    return i * (i - 1)


def weights3(i):
    return i * (i - 1) * (i - 2)


def figure_orders(key, printed_order):
    # Fig. 6: the caption says 7th order, but its optimisation started from Eq. 11 (9th).
    return [printed_order, 9] if key == "fig6" and printed_order != 9 else [printed_order]


def apply_eq8(terms, coefficients, selected):
    """Seed Eq. 8: the selected coefficient makes sum i(i-1)(i-2) A_i = 0."""
    others = sum(weights3(t) * a for j, (t, a) in enumerate(zip(terms, coefficients)) if j != selected)
    out = list(coefficients)
    out[selected] = -others / weights3(terms[selected])
    return out


def shape(terms, coefficients):
    """g(eta) = sum i(i-1) A'_i eta^(i-2) and g'(eta), normalised by WSR (Eqs. 2, 5, 6)."""
    wsr = sum(weights2(t) * a for t, a in zip(terms, coefficients))
    if abs(wsr) < 1e-12 * sum(abs(weights2(t) * a) for t, a in zip(terms, coefficients)):
        return None, wsr

    def g(eta):
        return sum(weights2(t) * a * eta ** (t - 2) for t, a in zip(terms, coefficients)) / wsr

    def dg(eta):
        return sum(weights3(t) * a * eta ** (t - 3) for t, a in zip(terms, coefficients)) / wsr

    return (g, dg), wsr


def criteria(terms, printed, read, eq8_selected, tangent):
    """The seed's conditions for one reading. printed: the coefficients as read (signs flipped),
    read: after Eq. 8 where the reading applies it."""
    w3 = [weights3(t) * a for t, a in zip(terms, printed)]
    residual = abs(sum(w3)) / sum(abs(x) for x in w3)
    if eq8_selected is not None:
        j = eq8_selected
        residual = abs(read[j] - printed[j]) / max(abs(printed[j]), 1e-300)
    fn, wsr_read = shape(terms, read)
    wsr_printed = sum(weights2(t) * a for t, a in zip(terms, printed))
    row = {
        "wsr": wsr_printed,
        "wsr_normalised": abs(wsr_printed - 1.0) <= WSR_TOLERANCE,
        "tangent_at_0": min(terms) > 3,
        "eq8_residual": residual,
        "eq8_as_printed": residual <= EQ8_TOLERANCE,
    }
    if fn is None:
        row.update(end_slope_ratio=float("nan"), untrimmed=False, g_min=float("nan"),
                   g_max=float("nan"), consistent=False, zero_wsr=True)
        return row
    g, dg = fn
    etas = [k / (SAMPLES - 1) for k in range(SAMPLES)]
    gs = [g(e) for e in etas]
    slopes = [abs(dg(e)) for e in etas]
    row["g_min"] = min(gs)
    row["g_max"] = max(gs)
    row["untrimmed"] = row["g_min"] >= -1e-9 and row["g_max"] <= 1.0 + 1e-9
    row["end_slope_ratio"] = slopes[-1] / max(slopes)
    row["zero_wsr"] = False
    end_ok = row["end_slope_ratio"] <= END_SLOPE_TOLERANCE and row["tangent_at_0"] if tangent else True
    row["end_conditions"] = bool(end_ok)
    row["consistent"] = bool(end_ok and row["untrimmed"])
    return row


def readings(key, published):
    """The bounded family of readings of one printed set (module docstring)."""
    printed = published.get("printed", published["coefficients"])
    m = len(printed)
    tangent = published["tangent_at_end"]
    out = []
    for n in figure_orders(key, published["terms"][0]):
        run = list(range(n, n - m - 1, -1))  # n .. n-m
        for skip in range(m, 0, -1):  # skip = m: the contiguous run n .. n-m+1
            terms = [t for j, t in enumerate(run) if j != skip]
            for eq8 in ([None, 1] if tangent else [None]):
                for flips in itertools.product([False, True], repeat=m):
                    if eq8 is not None and flips[eq8]:
                        continue  # the recomputed coefficient's printed sign is irrelevant
                    coefs = [-a if f else a for a, f in zip(printed, flips)]
                    read = apply_eq8(terms, coefs, eq8) if eq8 is not None else coefs
                    row = {
                        "figure": key,
                        "order": n,
                        "terms": terms,
                        "sign_flips": [t for t, f in zip(terms, flips) if f],
                        "dropped_term": run[skip] if skip != m else None,
                        "eq8_on": terms[eq8] if eq8 is not None else None,
                        "coefficients": coefs,
                        "coefficients_read": read,
                        "tangent_at_end": tangent,
                    }
                    row.update(criteria(terms, coefs, read, eq8, tangent))
                    # Eq. 8 changes the printed text only where it moves the coefficient beyond
                    # the printed digits; otherwise it only restores the exact tangency the
                    # seed's software imposed on every candidate.
                    row["eq8_moves"] = eq8 is not None and row["eq8_residual"] > EQ8_TOLERANCE
                    row["changes"] = (len(row["sign_flips"]) + (row["dropped_term"] is not None)
                                      + row["eq8_moves"] + (n != published["terms"][0]))
                    out.append(row)
    return out


def rank_key(row):
    qf = row.get("qf")
    # Among equal readings, Eq. 8 applied (exact tangency) before as printed.
    return (not row["consistent"], row["changes"], abs(row["wsr"] - 1.0),
            row["tangent_at_end"] and row["eq8_on"] is None, qf if qf is not None else float("inf"))


def replace_shape(case, terms, coefficients):
    for section in case["route"]["sections"]:
        tc = section.get("transition")
        if tc and tc["shape"].get("family") == "polynomial":
            # No Eq. 8 in the simulated case: the reading's coefficients already hold it where
            # the reading applies it, and an as-printed reading is simulated as printed.
            tc["shape"] = {"family": "polynomial", "order": terms[0], "terms": terms,
                           "coefficients": coefficients, "tangent_at_end": False}
            return
    raise ValueError("case has no polynomial transition")


def simulate(tcopt, case_path, row, objective, work, index):
    with open(case_path) as f:
        case = json.load(f)
    case.pop("optimisation", None)
    replace_shape(case, row["terms"], row["coefficients_read"])
    # Vehicle and track files are relative to the case's folder.
    path = os.path.join(os.path.dirname(case_path),
                        ".printed-reading-%d-%d.json" % (os.getpid(), index))
    with open(path, "w") as f:
        json.dump(case, f)
    try:
        out = os.path.join(work, "sim-%d" % index)
        p = subprocess.run([tcopt, "simulate", path, "--out", out, "--no-plot"],
                           capture_output=True, text=True)
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
    finally:
        os.remove(path)
    status = summary.get("status", "unknown")
    qf = summary.get("qf", {}).get(objective) if isinstance(summary.get("qf"), dict) else summary.get(objective)
    return status, qf, p.returncode


def fmt(x, digits=4):
    if x is None:
        return "–"
    if isinstance(x, float):
        return "%.*g" % (digits, 0.0 if x == 0.0 else x)
    return str(x)


def markdown(rows_by_set, best):
    lines = ["# Readings of the seed's printed coefficient sets", "",
             "Generated by `scripts/printed-readings.py --markdown docs/printed-readings.md` (do not "
             "edit by hand); the family of readings, the criteria and the choice are explained in "
             "docs/track-geometry.md (\"Readings of the printed sets\") and in the script's "
             "docstring. Rows are ranked best first; the QF is simulated with `tcopt simulate` on "
             "the figure's case route (v = 45 m/s), the reading's coefficients given as read (Eq. 8 "
             "already applied where the reading says so). WSR is Eq. 5 of the set as read (1 would "
             "mean the print is normalised); the Eq. 8 residual is |sum i(i-1)(i-2) A_i| / sum "
             "|i(i-1)(i-2) A_i| as read, or, where Eq. 8 is applied, the relative change of the "
             "recomputed coefficient; end slope / max is |i(L)| / max |i| of the ramp slope; g "
             "range is the normalised curvature shape's range on [0, 1] (outside [0, 1]: trimmed)."]
    for key, rows in rows_by_set.items():
        lines.append("")
        lines.append("**%s** (%d readings; best: %s)" % (key, len(rows), describe(best[key])))
        lines.append("")
        lines.append("| order | terms | sign flips | dropped | Eq. 8 on | WSR | Eq. 8 residual | "
                     "end slope / max | g range | consistent | %s | status |" % rows[0]["objective"])
        lines.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
        for r in sorted(rows, key=rank_key):
            lines.append("| %d | %s | %s | %s | %s | %s | %s | %s | [%s, %s] | %s | %s | %s |" % (
                r["order"], ",".join(map(str, r["terms"])),
                ",".join("A%d" % t for t in r["sign_flips"]) or "–", fmt(r["dropped_term"]),
                fmt(r["eq8_on"]), fmt(r["wsr"]), fmt(r["eq8_residual"], 2),
                fmt(r["end_slope_ratio"], 2), fmt(r.get("g_min"), 3), fmt(r.get("g_max"), 3),
                "yes" if r["consistent"] else "no", fmt(r.get("qf")), r.get("status", "–")))
    return "\n".join(lines) + "\n"


def describe(r):
    parts = ["terms " + ",".join(map(str, r["terms"]))]
    if r["sign_flips"]:
        parts.append("lost minus on " + ",".join("A%d" % t for t in r["sign_flips"]))
    if r["dropped_term"] is not None:
        parts.append("term %d dropped" % r["dropped_term"])
    if r["eq8_on"] is not None:
        parts.append("Eq. 8 on A%d" % r["eq8_on"])
    if not (r["sign_flips"] or r["dropped_term"] is not None or r["eq8_on"] is not None):
        parts.append("as printed")
    return ", ".join(parts)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tcopt", default=os.path.join(ROOT, "build", "bin", "tcopt"))
    ap.add_argument("--plan", default=os.path.join(ROOT, "cases", "seed", "report.json"))
    ap.add_argument("--out", default="printed-readings")
    ap.add_argument("--markdown", help="write the docs table to this file")
    ap.add_argument("--no-simulate", action="store_true")
    ap.add_argument("--jobs", type=int, default=1, help="simulations run at once")
    args = ap.parse_args()
    with open(args.plan) as f:
        plan = json.load(f)
    os.makedirs(args.out, exist_ok=True)
    rows_by_set, best = {}, {}
    with tempfile.TemporaryDirectory() as work:
        for entry in plan["cases"]:
            if "published" not in entry:
                continue
            key = entry["key"]
            case_path = os.path.join(os.path.dirname(args.plan), entry["case"])
            with open(case_path) as f:
                objective = json.load(f)["optimisation"]["objective"]
            rows = readings(key, entry["published"])
            for r in rows:
                r["objective"] = objective
            if not args.no_simulate:
                def run(item):
                    i, r = item
                    if not r["zero_wsr"]:
                        r["status"], r["qf"], _ = simulate(args.tcopt, case_path, r, objective,
                                                           work, i)
                with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
                    list(pool.map(run, enumerate(rows)))
            rows_by_set[key] = rows
            best[key] = min(rows, key=rank_key)
            print("%s: %d readings, best %s (%s %s)" % (key, len(rows), describe(best[key]),
                  objective, fmt(best[key].get("qf"))), file=sys.stderr)
    all_rows = [r for rows in rows_by_set.values() for r in rows]
    for key, b in best.items():
        for r in rows_by_set[key]:
            r["best"] = r is b
    with open(os.path.join(args.out, "printed-readings.json"), "w") as f:
        json.dump({"readings": all_rows, "best": {k: describe(b) for k, b in best.items()}}, f,
                  indent=1)
    fields = ["figure", "order", "terms", "sign_flips", "dropped_term", "eq8_on", "coefficients",
              "coefficients_read", "wsr", "wsr_normalised", "tangent_at_0", "eq8_residual",
              "eq8_as_printed", "end_slope_ratio", "g_min", "g_max", "untrimmed", "consistent",
              "changes", "objective", "qf", "status", "best"]
    with open(os.path.join(args.out, "printed-readings.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        for r in all_rows:
            w.writerow({k: (" ".join(map(str, r[k])) if isinstance(r.get(k), list) else r.get(k))
                        for k in fields})
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(markdown(rows_by_set, best))


if __name__ == "__main__":
    main()
