"""Shape figures of an optimisation run (seed Figs. 3-7), from the shapes.csv and optimum.json
that tcopt optimise writes.

optimise-search: the curvature and the cant of every tested curve along the transition (the
search), the initial and the optimum curves drawn over them.

optimise-shapes: the initial against the optimum curve: plan offset y, curvature, cant and
ramp slope along the transition.

shapes.csv has one block of rows per evaluation and optimised transition: evaluation,
transition (1 = first along the route), l_m (from the low-curvature end), y_m, k_1pm, h_m,
ramp_slope.
"""
import json

import matplotlib.pyplot as plt

from tcopt_plot.registry import figure, read_csv


def read_shapes(path):
    """shapes.csv as {(evaluation, transition): {column: [values]}}, in file order."""
    table = read_csv(path)
    if not table or not table.get("evaluation"):
        raise SystemExit(f"{path}: no shapes")
    curves = {}
    for i, (e, t) in enumerate(zip(table["evaluation"], table["transition"])):
        key = (int(e), int(t))
        curve = curves.setdefault(key, {name: [] for name in table})
        for name, values in table.items():
            curve[name].append(values[i])
    return curves


def transitions_of(curves):
    return sorted({t for _, t in curves})


def _search_args(p):
    p.add_argument("shapes", help="shapes.csv of the run")
    p.add_argument("--out", required=True, help="PNG to write")
    p.add_argument("--title", default="")


@figure("optimise-search", "curvature and cant of every tested curve (seed Figs. 3-4)",
        _search_args)
def optimise_search(args):
    curves = read_shapes(args.shapes)
    transitions = transitions_of(curves)
    fig, axes = plt.subplots(2, len(transitions), figsize=(7.5 * len(transitions), 6.5),
                             squeeze=False, sharex="col")
    evaluations = sorted({e for e, _ in curves})
    last = evaluations[-1]
    for col, t in enumerate(transitions):
        k_ax, h_ax = axes[0][col], axes[1][col]
        for e in evaluations:
            c = curves.get((e, t))
            if c is None:
                continue
            # Later evaluations darker: the search closing in.
            shade = 0.85 - 0.6 * (e - 1) / max(last - 1, 1)
            k_ax.plot(c["l_m"], [k * 1e3 for k in c["k_1pm"]], color=str(shade), lw=0.6)
            h_ax.plot(c["l_m"], [h * 1e3 for h in c["h_m"]], color=str(shade), lw=0.6)
        first = curves.get((evaluations[0], t))
        if first:
            k_ax.plot(first["l_m"], [k * 1e3 for k in first["k_1pm"]], color="C0", lw=1.5,
                      label="initial curve")
            h_ax.plot(first["l_m"], [h * 1e3 for h in first["h_m"]], color="C0", lw=1.5)
        k_ax.set_ylabel("curvature k, 1/km")
        h_ax.set_ylabel("cant h, mm")
        h_ax.set_xlabel("l from the low-curvature end, m")
        k_ax.set_title(f"transition {t}: {len(evaluations)} tested curves"
                       + (f" ({args.title})" if args.title else ""))
        k_ax.grid(alpha=0.3)
        h_ax.grid(alpha=0.3)
        k_ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    plt.close(fig)


def _shapes_args(p):
    p.add_argument("shapes", help="shapes.csv of the run")
    p.add_argument("optimum", help="optimum.json of the run (initial and optimum evaluation)")
    p.add_argument("--out", required=True, help="PNG to write")


@figure("optimise-shapes",
        "initial against optimum curve: plan y, curvature, cant, ramp slope (seed Figs. 5-7)",
        _shapes_args)
def optimise_shapes(args):
    curves = read_shapes(args.shapes)
    with open(args.optimum) as f:
        optimum = json.load(f)
    initial_e = int(optimum["initial"]["evaluation"])
    best_e = int(optimum["optimum"]["evaluation"])
    transitions = transitions_of(curves)
    panels = (("y_m", 1e3, "plan offset y, mm"), ("k_1pm", 1e3, "curvature k, 1/km"),
              ("h_m", 1e3, "cant h, mm"), ("ramp_slope", 1e3, "ramp slope dh/dl, mm/m"))
    fig, axes = plt.subplots(len(panels), len(transitions),
                             figsize=(7.5 * len(transitions), 9), squeeze=False, sharex="col")
    for col, t in enumerate(transitions):
        for key, style, label in ((initial_e, "--", f"initial (evaluation {initial_e})"),
                                  (best_e, "-", f"optimum (evaluation {best_e})")):
            c = curves.get((key, t))
            if c is None:
                raise SystemExit(f"{args.shapes}: no rows for evaluation {key}, transition {t}")
            for row, (name, scale, _) in enumerate(panels):
                axes[row][col].plot(c["l_m"], [v * scale for v in c[name]], style, lw=1.4,
                                    label=label)
        for row, (_, _, ylabel) in enumerate(panels):
            axes[row][col].set_ylabel(ylabel)
            axes[row][col].grid(alpha=0.3)
        axes[0][col].set_title(f"transition {t}: {optimum.get('case', '')}")
        axes[0][col].legend(fontsize=7)
        axes[-1][col].set_xlabel("l from the low-curvature end, m")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    plt.close(fig)
