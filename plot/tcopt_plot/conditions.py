"""Figures of an optimisation over operating conditions (a case with "conditions").

optimise-conditions: left, each condition's value (e.g. QF7) over its value for the initial
curve against the evaluation number, with the aggregate the optimiser minimised; right, the
optimum's normalised value per condition beside the initial curve's 1, so that what one
train gains and another pays is visible at a glance.
"""
import csv
import json
import math

import matplotlib.pyplot as plt

from tcopt_plot.optimise import read_steps
from tcopt_plot.registry import figure


def _args(p):
    p.add_argument("steps", help="steps.csv of the run")
    p.add_argument("optimum", help="optimum.json of the run (its 'conditions')")
    p.add_argument("--value", required=True, help="value to show per condition, e.g. QF7")
    p.add_argument("--out", required=True, help="PNG to write")
    p.add_argument("--title", default="")


@figure("optimise-conditions", "each condition's normalised value against evaluation number",
        _args)
def optimise_conditions(args):
    fieldnames, rows = read_steps(args.steps)
    with open(args.optimum) as f:
        optimum = json.load(f)
    conditions = optimum.get("conditions")
    if not conditions:
        raise SystemExit(f"{args.optimum}: no conditions (not a case with conditions)")
    if not rows:
        raise SystemExit(f"{args.steps}: no evaluations")
    fig, (history, bars) = plt.subplots(1, 2, figsize=(12, 4.8),
                                        gridspec_kw={"width_ratios": [2, 1]})
    names, at_optimum = [], []
    for c in conditions:
        name = c["name"]
        column = f"{name}/{args.value}"
        if column not in fieldnames:
            raise SystemExit(f"{args.steps}: no column {column}")
        reference = c["initial_values"].get(args.value)
        if not reference:
            raise SystemExit(f"{args.optimum}: condition {name} has no initial {args.value}")
        xs = [r["evaluation"] for r in rows if r["status"] == "ok" and r[column] is not None]
        ys = [r[column] / reference for r in rows if r["status"] == "ok" and r[column] is not None]
        history.plot(xs, ys, ".", label=f"{name} ({c['speed_mps']:g} m/s, w = {c['weight']:g})")
        names.append(name)
        at_optimum.append(optimum["optimum"]["values"][column] / reference)
    usable = [r for r in rows if r["status"] == "ok" and r["objective_1"] is not None]
    aggregate = optimum.get("aggregate", "")
    if "aggregate_level" in optimum:
        aggregate += f" at {optimum['aggregate_level']:g}"
    history.plot([r["evaluation"] for r in usable], [r["objective_1"] for r in usable], "k-",
                 lw=0.8, label=f"aggregate ({aggregate})")
    history.axhline(1.0, color="grey", lw=0.5)
    history.set_yscale("log")
    history.set_xlabel("evaluation")
    history.set_ylabel(f"{args.value} / {args.value} of the initial curve")
    history.legend(fontsize=8)
    history.grid(alpha=0.3)
    bars.bar(names, at_optimum, color="tab:blue")
    bars.axhline(1.0, color="grey", lw=0.8, ls="--", label="initial curve")
    for i, v in enumerate(at_optimum):
        bars.text(i, v, f"{v:.3f}", ha="center", va="bottom", fontsize=8)
    bars.set_ylabel(f"{args.value} at the optimum / initial")
    bars.legend(fontsize=8)
    fig.suptitle(args.title or optimum.get("case", ""))
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)


def _cross_args(p):
    p.add_argument("--csv", required=True,
                   help="cross table: label, <condition>_normalised per condition, aggregate")
    p.add_argument("--value", required=True, help="the value the table holds, e.g. QF7")
    p.add_argument("--out", required=True, help="PNG to write")


@figure("report-cross-table", "each curve's value in each condition over the initial curve's",
        _cross_args)
def report_cross_table(args):
    with open(args.csv, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    if not body:
        raise SystemExit(f"{args.csv}: no rows")
    conditions = [h[: -len("_normalised")] for h in header[1:-1]]
    fig, ax = plt.subplots(figsize=(10, 4.8))
    width = 0.8 / (len(conditions) + 1)
    for k, name in enumerate(conditions + ["aggregate"]):
        xs = [i + (k - len(conditions) / 2) * width for i in range(len(body))]
        ys = [float(r[k + 1]) for r in body]
        ax.bar(xs, ys, width, label=name, color="black" if name == "aggregate" else None)
    ax.axhline(1.0, color="grey", lw=0.8, ls="--")
    ax.set_xticks(range(len(body)))
    ax.set_xticklabels([r[0] for r in body], rotation=15, ha="right")
    ax.set_ylabel(f"{args.value} / {args.value} of the initial curve")
    finite = [float(c) for r in body for c in r[1:] if math.isfinite(float(c))]
    if finite:
        ax.set_ylim(min(finite) * 0.95, max(finite) * 1.03)
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    ax.set_title("Each curve under every condition")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
