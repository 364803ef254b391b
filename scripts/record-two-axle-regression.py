#!/usr/bin/python3
"""Records the two-axle regression data: QF1-QF9 and every criterion, at full precision
(shortest round-trip decimal and the exact hex of each double), of the seed route (Eq. 11),
of the seed-study optima that tests/data/accuracy-guard.json lists and of each condition of
cases/paper-route-traffic-mix.json (loaded and empty car), as `tcopt simulate` computes them,
into tests/data/two-axle-regression.json. tests/sim/two_axle_regression_test.cc checks them bit
for bit.

The first record (vehicle-sim-3) was made with the model before the vehicle topology (issue 15:
the two-axle car written into the model's code), and the topology model reproduced it bit for
bit. Record again only in the commit that changes sim::kModelVersion on purpose (the test
checks that the record's version is the model's); never to make a refactoring pass.

Usage: /usr/bin/python3 scripts/record-two-axle-regression.py [build/bin/tcopt]
"""
import json
import pathlib
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
TCOPT = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "build" / "bin" / "tcopt")


def model_version():
    text = (ROOT / "common" / "sim" / "model_version.h").read_text()
    return text.split('kModelVersion = "')[1].split('"')[0]


def simulate(case, coefficients, condition=None):
    with tempfile.TemporaryDirectory() as out:
        cmd = [TCOPT, "simulate", str(ROOT / case), "--out", out, "--no-plot"]
        if coefficients:
            cmd += ["--coefficients"] + [repr(c) for c in coefficients]
        subprocess.run(cmd, check=True, capture_output=True)
        folder = pathlib.Path(out) / condition if condition else pathlib.Path(out)
        return json.loads((folder / "summary.json").read_text())


def exact(values):
    return {name: {"value": v, "hex": float(v).hex()} for name, v in sorted(values.items())}


def main():
    guard = json.loads((ROOT / "tests" / "data" / "accuracy-guard.json").read_text())
    runs = [(r["label"], r["case"], r["coefficients"], None) for r in guard["runs"]]
    mix = "cases/paper-route-traffic-mix.json"
    for condition in json.loads((ROOT / mix).read_text())["conditions"]:
        runs.append(("traffic mix, Eq. 11, " + condition["name"], mix, [], condition["name"]))
    entries = []
    for label, case, coefficients, condition in runs:
        summary = simulate(case, coefficients, condition)
        if summary["status"] != "ok":
            sys.exit(f"{label}: status {summary['status']}: {summary['message']}")
        entry = {"label": label, "case": case, "coefficients": coefficients}
        if condition:
            entry["condition"] = condition
        entry["qf"] = exact(summary["qf"])
        entry["criteria"] = exact(summary["criteria"])
        entries.append(entry)
        print(f"{label}: QF7 {summary['qf']['QF7']!r}")
    data = {
        "what": "QF1-QF9 and criteria of the two-axle car, model version " + model_version() +
                ", compared bit for bit; the first record (vehicle-sim-3) was made with the "
                "pre-topology model and reproduced by the topology model (issue 15)",
        "model_version": model_version(),
        "recorded_with": "scripts/record-two-axle-regression.py",
        "runs": entries,
    }
    path = ROOT / "tests" / "data" / "two-axle-regression.json"
    path.write_text(json.dumps(data, indent=1) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
