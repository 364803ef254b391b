#!/usr/bin/python3
"""Wall time and evaluations of the seed route's 9th-order QF7 optimisation (seed Sec. 4,
cases/paper-route.json) with 1 and 2 local workers, for Powell (PRAXIS, sequential), the
parallel Powell (parallel_powell, the default of `tcopt optimise`; parallel_points = the
workers), the asynchronous DE (async_de) and the generational pso, with each method's
speed-up T_1 / T_2, parallel efficiency E = T_1 / (2 T_2), the workers' busy fraction, and
the issue's goal: parallel_powell on 2 workers against Powell on 1 worker (wall-time ratio,
QF7), all measured in the same run.

Each configuration is a real `tcopt optimise` run through the embedded service with a fresh
store (no reuse), repeated --repeats times; the median wall time is reported. Each run's line
also says, from its store, how many batches it sent (the initial point's included), the sum
of every batch's slowest simulation (what a run waits for when a batch's simulations run
side by side: its wall time's floor on enough workers) and its longest single simulation. The budget is
--evaluations simulations for Powell (the seed's i_lim is 100) and a population of
--population for --generations generations (+1 initial) for pso.

    /usr/bin/python3 bench/seed_route_optimisation.py [--tcopt build/bin/tcopt]
        [--evaluations 100] [--population 8] [--generations 3] [--repeats 1]
        [--methods powell,parallel_powell,async_de,pso] [--async-evaluations 48]
        [--runs METHOD:WORKERS,...] [--no-bounds] [--population-bound-margin M]

For async_de each run's line also gives its trials' simulation times and its schedule
replayed from them with nothing else costing time (trial k goes out once trials
0..k - in_flight are taken, in submission order): the busy fraction that leaves and where the
idle slot time goes (behind an initial-population trial, behind a later one, the drain).
"""
import argparse
import json
import os
import sqlite3
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(tcopt, case, workers, out):
    store = out + "-store"
    started = time.monotonic()
    subprocess.run([tcopt, "optimise", case, "--workers", str(workers), "--store", store,
                    "--no-plot", "--no-record", "--out", out], check=True,
                   stdout=subprocess.DEVNULL)
    wall = time.monotonic() - started
    with open(os.path.join(out, "optimum.json")) as f:
        optimum = json.load(f)
    return wall, optimum, batch_costs(store)


def store_rows(store, sql):
    """The rows of one query on the run's campaign store."""
    db = sqlite3.connect(os.path.join(store, "campaign.sqlite"))
    try:
        return db.execute(sql).fetchall()
    finally:
        db.close()


def batch_costs(store):
    """Per batch (one campaign of the run's fresh store: the optimiser's batches, the
    initial point first) the evaluation seconds of its slowest simulation and of all, and
    how many of its simulations stopped at their bound (status bounded)."""
    return store_rows(
        store, "SELECT MAX(r.evaluate_s), SUM(r.evaluate_s), SUM(r.status = 'bounded') FROM "
        "jobs j JOIN results r ON r.id = j.result GROUP BY j.campaign ORDER BY j.campaign")


def trial_costs(store):
    """Every job's evaluation seconds and status in submission order (campaign, then index):
    for async_de, its trials in the order drawn (a point drawn again is not sent again)."""
    return store_rows(
        store, "SELECT r.evaluate_s, r.status FROM jobs j JOIN results r ON r.id = j.result "
        "ORDER BY j.campaign, j.idx")


def async_schedule(durations, workers, in_flight, population):
    """async_de's schedule replayed from its trials' simulation times, with nothing else
    costing time: trial k may go out once trials 0..k - in_flight are taken (results are
    taken in submission order), workers take trials first come first served. Returns the
    modelled busy fraction and where the idle slot time goes, as fractions of the slot time:
    waiting behind an initial-population trial (k < population) as the oldest not taken,
    waiting behind a later trial, and the drain after the last trial is out."""
    import heapq
    n = len(durations)
    free = [(0.0, w) for w in range(workers)]
    heapq.heapify(free)
    finish, taken = [0.0] * n, [0.0] * n
    waits = []  # (idle from, idle to)
    for k in range(n):
        submit = 0.0 if k < in_flight else taken[k - in_flight]
        t_free, w = heapq.heappop(free)
        start = max(submit, t_free)
        if start > t_free:
            waits.append((t_free, start))
        finish[k] = start + durations[k]
        taken[k] = max(finish[k], taken[k - 1] if k else 0.0)
        heapq.heappush(free, (finish[k], w))
    end = max(finish)
    slot = workers * end
    initial = later = 0.0
    for a, b in waits:
        # The oldest trial not taken at `a` is what the worker waits for.
        j = next(i for i in range(n) if taken[i] > a)
        if j < population:
            initial += b - a
        else:
            later += b - a
    drain = sum(end - t for t, _ in free)
    return sum(durations) / slot, initial / slot, later / slot, drain / slot


def describe_batches(costs):
    """Batches, the sum of each batch's slowest simulation (what the run waits for when
    every batch's simulations run side by side) and the slowest single simulation."""
    slowest = [c[0] for c in costs]
    total = sum(c[1] for c in costs)
    bounded = sum(c[2] or 0 for c in costs)
    return (f"{len(costs)} batches, slowest simulation per batch summed {sum(slowest):.1f} s "
            f"of {total:.1f} s evaluated (modelled 1 -> 2 workers {total / sum(slowest):.2f}x), "
            f"longest simulation {max(slowest):.1f} s ({100 * max(slowest) / total:.0f} %), "
            f"{bounded} stopped at their bound")


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--tcopt", default=os.path.join(ROOT, "build", "bin", "tcopt"))
    p.add_argument("--case", default=os.path.join(ROOT, "cases", "paper-route.json"))
    p.add_argument("--evaluations", type=int, default=100, help="Powell's i_lim")
    p.add_argument("--population", type=int, default=8)
    p.add_argument("--generations", type=int, default=3)
    p.add_argument("--repeats", type=int, default=1)
    p.add_argument("--methods", default="powell,parallel_powell,async_de,pso")
    p.add_argument("--async-evaluations", type=int, default=48, help="async_de's budget")
    p.add_argument("--population-bound-margin", type=float, default=None,
                   help="async_de's population_bound_margin (default: not set)")
    p.add_argument("--no-bounds", action="store_true",
                   help="async_de and parallel_powell with \"bounded_evaluations\": false")
    p.add_argument("--runs", default="",
                   help="METHOD:WORKERS,... instead of every method on 1 and 2 workers "
                        "(e.g. powell:1,parallel_powell:1,parallel_powell:2)")
    args = p.parse_args(argv)

    with open(args.case) as f:
        base = json.load(f)
    runs = {}
    if args.runs:
        for item in args.runs.split(","):
            method, workers = item.split(":")
            runs.setdefault(method, []).append(int(workers))
    else:
        runs = {method: [1, 2] for method in args.methods.split(",")}
    results = {}
    print(f"load average {os.getloadavg()[0]:.1f}", flush=True)
    with tempfile.TemporaryDirectory(prefix="tcopt_bench_") as tmp:
        for method in runs:
            case = dict(base)
            optimiser = {"algorithm": method}
            if method in ("powell", "parallel_powell"):
                optimiser["max_evaluations"] = args.evaluations
            elif method == "async_de":
                optimiser.update(population_size=args.population,
                                 max_evaluations=args.async_evaluations)
            else:
                optimiser.update(population_size=args.population, generations=args.generations,
                                 max_evaluations=args.population * (args.generations + 1))
            if method == "async_de" and args.population_bound_margin is not None:
                optimiser["population_bound_margin"] = args.population_bound_margin
            if args.no_bounds and method in ("parallel_powell", "async_de"):
                optimiser["bounded_evaluations"] = False
            case["optimisation"] = {"objective": "QF7", "optimiser": optimiser}
            case_path = os.path.join(tmp, f"{method}.json")
            with open(case_path, "w") as f:
                json.dump(case, f)
            for workers in runs[method]:
                walls = []
                for r in range(args.repeats):
                    out = os.path.join(tmp, f"{method}-{workers}-{r}")
                    wall, optimum, costs = run(args.tcopt, case_path, workers, out)
                    walls.append(wall)
                    schedule = ""
                    if method == "async_de":
                        trials = trial_costs(out + "-store")
                        in_flight = min(4 * optimum["parallel_points"], args.population)
                        busy, initial, later, drain = async_schedule(
                            [t[0] for t in trials], workers, in_flight, args.population)
                        times = sorted(t[0] for t in trials)
                        schedule = (
                            f"; trials {times[0]:.2f}-{times[-1]:.2f} s (median "
                            f"{times[len(times) // 2]:.2f} s), replayed without overheads: "
                            f"busy {busy:.3f}, idle behind an initial-population trial "
                            f"{initial:.3f}, behind a later trial {later:.3f}, drain {drain:.3f}")
                    print(f"  {method} {workers} worker(s) run {r + 1}: {wall:.1f} s, "
                          f"{optimum['evaluations']} evaluations, QF7 "
                          f"{optimum['initial']['objectives'][0]:.6g} -> "
                          f"{optimum['optimum']['objectives'][0]:.6g} "
                          f"({optimum['termination']}), busy "
                          f"{optimum['service']['busy_fraction']:.3f}; "
                          f"{describe_batches(costs)}{schedule}", flush=True)
                results[(method, workers)] = (statistics.median(walls), optimum)

    print("\nmethod  workers  evaluations  wall_s  s_per_evaluation  QF7_initial  QF7_best  "
          "improvement_pct  busy_fraction")
    for (method, workers), (wall, o) in results.items():
        n = o["evaluations"]
        imp = o["improvement_percent"]
        print(f"{method:7s} {workers:7d}  {n:11d}  {wall:6.1f}  {wall / n:16.2f}  "
              f"{o['initial']['objectives'][0]:11.6g}  {o['optimum']['objectives'][0]:8.6g}  "
              f"{imp if imp is None else round(imp, 2)}  {o['service']['busy_fraction']:.3f}")
    print(f"load average {os.getloadavg()[0]:.1f}")
    for method in runs:
        if (method, 1) in results and (method, 2) in results:
            t1, t2 = results[(method, 1)][0], results[(method, 2)][0]
            print(f"{method}: speed-up T1/T2 = {t1 / t2:.2f}, parallel efficiency "
                  f"T1/(2 T2) = {t1 / (2 * t2):.2f}")
    if ("parallel_powell", 1) in results and ("parallel_powell", 2) in results:
        q1 = results[("parallel_powell", 1)][1]["optimum"]["objectives"][0]
        q2 = results[("parallel_powell", 2)][1]["optimum"]["objectives"][0]
        print(f"default (parallel_powell, P = max(2, workers)) 1 -> 2 workers: QF7 {q1:.6g} -> {q2:.6g}")
    if ("powell", 1) in results and ("parallel_powell", 2) in results:
        t1, o1 = results[("powell", 1)]
        t2, o2 = results[("parallel_powell", 2)]
        q1, q2 = o1["optimum"]["objectives"][0], o2["optimum"]["objectives"][0]
        print(f"goal: parallel_powell on 2 workers {t2:.1f} s = {t2 / t1:.3f} x powell on 1 "
              f"worker ({t1:.1f} s; speed-up {t1 / t2:.2f}), QF7 {q2:.6g} vs {q1:.6g} "
              f"({'at least as low' if q2 <= q1 else 'higher'})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
