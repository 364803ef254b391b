#!/usr/bin/python3
"""Scale benchmark of the evaluation service: one coordinator and W worker processes on this
machine, sleeping synthetic jobs (docs/case-format.md, "synthetic"; default 1 s each, so the
workers cost no CPU and the figures are the service's own).

First a zero-cost throughput run: a fresh coordinator, 4 workers of 2 threads, one
submission of 20,000 jobs that cost nothing, so what limits it is the service itself
(results/s from the submission to the client's last page, the sustained results/s from 10 to
90 % of the results committed, coordinator CPU per job over the whole run including the
submission, results per group commit).

Then for each W, on a fresh coordinator (own store) and W `tcopt worker` processes over
ipc:// sockets each time:
  (a) a sweep: one submission of 10*W distinct jobs, waited for with `tcopt results`;
  (b) an optimisation that needs W workers: `tcopt optimise --to` with the asynchronous DE
      (async_de, parallel_points W, so 4W trials in evaluation; population 4W,
      20W evaluations, so about 20 jobs per worker) on the synthetic Rosenbrock problem;
and prints per run: jobs/s, worker busy fraction (sum of the workers' evaluate_s over
W x wall), the coordinator's CPU per job (utime + stime from /proc over the run), dispatch
latency p50/p99 (the coordinator's own: from when a job could first be sent, queued with a
worker slot free, to its send; `tcopt status 0`), commits/s and results per commit.

    /usr/bin/python3 bench/scale_service.py [--tcopt build/bin/tcopt] [--workers 1,2,16,64,256]
        [--cost-s 1.0] [--jobs-per-worker 10] [--throughput-jobs 20000]
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TICKS = os.sysconf("SC_CLK_TCK")


def cpu_s(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TICKS


def tcopt_json(tcopt, *args):
    out = subprocess.run([tcopt, *args], check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def wait_workers(tcopt, api, n, timeout_s):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        try:
            if tcopt_json(tcopt, "status", "0", "--to", api)["workers"] >= n:
                return True
        except (subprocess.CalledProcessError, json.JSONDecodeError, KeyError):
            pass
        time.sleep(0.2)
    return False


def synthetic_case(cost_s, tag):
    with open(os.path.join(ROOT, "cases", "paper-route.json")) as f:
        case = json.load(f)
    case["description"] = f"scale benchmark {tag}"  # its own case hash: nothing from a store
    case["synthetic"] = {"problem": "rosenbrock", "cost_s": cost_s, "cost_mode": "sleep"}
    return case


class Service:
    """A fresh coordinator (own store) and W `tcopt worker` processes over ipc:// sockets."""

    def __init__(self, tcopt, w, d, threads=1, prefetch=1):
        os.makedirs(d)
        self.tcopt, self.w = tcopt, w
        wsock, self.api = f"ipc://{d}/w.sock", f"ipc://{d}/a.sock"
        self.logs = open(os.path.join(d, "processes.log"), "w")
        self.coordinator = subprocess.Popen(
            [tcopt, "coordinator", "--bind", wsock, "--api", self.api, "--store",
             os.path.join(d, "store"), "--prefetch", str(prefetch), "--log-level", "warn"],
            stdout=self.logs, stderr=self.logs)
        self.workers = []
        try:
            for _ in range(w):
                self.workers.append(subprocess.Popen(
                    [tcopt, "worker", "--connect", wsock, "--threads", str(threads),
                     "--log-level", "warn"], stdout=self.logs, stderr=self.logs))
            if not wait_workers(tcopt, self.api, w, 60 + w):
                raise RuntimeError(f"only some of {w} workers joined")
        except BaseException:
            self.close()
            raise

    def status(self):
        return tcopt_json(self.tcopt, "status", "0", "--to", self.api)

    def cpu_s(self):
        return cpu_s(self.coordinator.pid)

    def close(self):
        for p in self.workers:
            p.terminate()
        self.coordinator.terminate()
        for p in self.workers + [self.coordinator]:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
        self.logs.close()


def service_figures(service, jobs, wall, cpu, status0, status1):
    """What the coordinator says of a run: its CPU per job, commits and dispatch latency."""
    commits = status1["commits"] - status0["commits"]
    return dict(coordinator_cpu_us_per_job=1e6 * cpu / jobs, commits_per_s=commits / wall,
                results_per_commit=(status1["committed"] - status0["committed"]) / max(1, commits),
                dispatch_p50_us=status1["dispatch_p50_us"], dispatch_p99_us=status1["dispatch_p99_us"],
                queue_wait_p50_s=status1["queue_wait_p50_us"] * 1e-6,
                queue_wait_p99_s=status1["queue_wait_p99_us"] * 1e-6)


class CommitSampler:
    """Samples the coordinator's committed count 4 times a second during a run, for the
    sustained rate: results/s between 10 % and 90 % of the run's results (without the
    submission before and the client's last pages after)."""

    def __init__(self, service, committed0):
        self.service, self.committed0, self.samples = service, committed0, []
        self.stopped = threading.Event()
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        while not self.stopped.wait(0.25):
            try:
                n = self.service.status()["committed"] - self.committed0
            except (subprocess.CalledProcessError, json.JSONDecodeError, KeyError):
                continue
            self.samples.append((time.monotonic(), n))

    def rate(self, jobs):
        self.stopped.set()
        self.thread.join()
        inside = [(t, n) for t, n in self.samples if 0.1 * jobs <= n <= 0.9 * jobs]
        if len(inside) < 2 or inside[-1][0] <= inside[0][0]:
            return None
        return (inside[-1][1] - inside[0][1]) / (inside[-1][0] - inside[0][0])


def sweep(service, jobs, cost_s, d, tag, sample=False):
    """One submission of `jobs` distinct synthetic jobs, waited for with `tcopt results`."""
    tcopt = service.tcopt
    case_path = os.path.join(d, f"{tag}.json")
    with open(case_path, "w") as f:
        json.dump(synthetic_case(cost_s, tag), f)
    status0 = service.status()
    sampler = CommitSampler(service, status0["committed"]) if sample else None
    cpu0 = service.cpu_s()
    t0 = time.monotonic()
    sub = tcopt_json(tcopt, "submit", case_path, "--grid",
                     f"-0.3:-0.25:{jobs},1.25,-2,1.1666666666666667", "--to", service.api)
    results_path = os.path.join(d, f"{tag}-results.json")
    subprocess.run([tcopt, "results", str(sub["campaign"]), "--wait-s", "3600", "--format",
                    "json", "--out", results_path, "--to", service.api], check=True,
                   stdout=subprocess.DEVNULL)
    wall = time.monotonic() - t0
    cpu = service.cpu_s() - cpu0
    sustained = sampler.rate(jobs) if sampler else None
    status1 = service.status()
    with open(results_path) as f:
        results = json.load(f)
    rows = results["results"] if isinstance(results, dict) else results
    if len(rows) != jobs:
        raise RuntimeError(f"sweep returned {len(rows)} of {jobs} results")
    busy = sum(r["evaluate_s"] for r in rows) / (service.w * wall)
    row = dict(jobs=jobs, wall_s=wall, jobs_per_s=jobs / wall, busy=busy)
    if sampler:
        row["sustained_results_per_s"] = sustained
    row.update(service_figures(service, jobs, wall, cpu, status0, status1))
    return row


def optimisation(service, cost_s, d):
    """An optimisation that needs W workers: asynchronous DE, parallel_points W."""
    w = service.w
    opt_case = synthetic_case(cost_s, f"optimise W={w}")
    population = max(5, 4 * w)
    opt_case["optimisation"] = {"objective": "QF7", "optimiser": {
        "algorithm": "async_de", "parallel_points": w, "population_size": population,
        "max_evaluations": max(population, 20 * w)}}
    opt_path = os.path.join(d, "optimise.json")
    with open(opt_path, "w") as f:
        json.dump(opt_case, f)
    status0 = service.status()
    cpu0 = service.cpu_s()
    t0 = time.monotonic()
    subprocess.run([service.tcopt, "optimise", opt_path, "--to", service.api, "--no-plot",
                    "--no-record", "--out", os.path.join(d, "opt")], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.monotonic() - t0
    cpu = service.cpu_s() - cpu0
    status1 = service.status()
    with open(os.path.join(d, "opt", "optimum.json")) as f:
        optimum = json.load(f)
    jobs = optimum["evaluations"]
    row = dict(jobs=jobs, wall_s=wall, jobs_per_s=jobs / wall,
               busy=optimum["service"]["busy_fraction"])
    row.update(service_figures(service, jobs, wall, cpu, status0, status1))
    return row


def run_w(tcopt, w, cost_s, jobs_per_worker, tmp):
    """Per W: a sweep of jobs_per_worker * W jobs, then (on a fresh service, so the dispatch
    latency is its own) the optimisation."""
    row = {"W": w}
    d = os.path.join(tmp, f"w{w}-sweep")
    service = Service(tcopt, w, d)
    try:
        row["sweep"] = sweep(service, jobs_per_worker * w, cost_s, d, f"sweep W={w}")
    finally:
        service.close()
    d = os.path.join(tmp, f"w{w}-optimise")
    service = Service(tcopt, w, d)
    try:
        row["optimise"] = optimisation(service, cost_s, d)
    finally:
        service.close()
    return row


def run_throughput(tcopt, w, threads, prefetch, jobs, tmp):
    """Zero-cost jobs: the coordinator's own ceiling (results/s, CPU per job)."""
    d = os.path.join(tmp, "throughput")
    service = Service(tcopt, w, d, threads, prefetch)
    try:
        row = sweep(service, jobs, 0.0, d, "throughput", sample=True)
    finally:
        service.close()
    row.update(W=w, threads=threads, prefetch=prefetch)
    return row


COLUMNS = ("jobs", "jobs_per_s", "busy", "coordinator_cpu_us_per_job", "dispatch_p50_us",
           "dispatch_p99_us", "commits_per_s", "results_per_commit")


def print_table(rows):
    print("\nrun  W  " + "  ".join(COLUMNS))
    for r in rows:
        for kind in ("sweep", "optimise"):
            if kind in r:
                print(f"{kind}  {r['W']}  " + "  ".join(f"{r[kind][c]:.3g}" for c in COLUMNS))


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--tcopt", default=os.path.join(ROOT, "build", "bin", "tcopt"))
    p.add_argument("--workers", default="1,2,16,64,256")
    p.add_argument("--cost-s", type=float, default=1.0)
    p.add_argument("--jobs-per-worker", type=int, default=10)
    p.add_argument("--throughput-jobs", type=int, default=20000,
                   help="zero-cost jobs of the throughput run (0: skip it)")
    p.add_argument("--throughput-workers", type=int, default=4)
    p.add_argument("--throughput-threads", type=int, default=2)
    p.add_argument("--throughput-prefetch", type=int, default=1,
                   help="the coordinator's --prefetch in the throughput run")
    args = p.parse_args(argv)
    counts = [int(w) for w in args.workers.split(",") if w]
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    # Each worker is one connection on the coordinator's ROUTER socket (and a few fds of its
    # own); raise the soft limit for the children.
    resource.setrlimit(resource.RLIMIT_NOFILE, (min(hard, max(soft, 4 * max(counts + [1]) + 256)), hard))
    print(f"sleeping synthetic jobs of {args.cost_s} s; open-file limit "
          f"{resource.getrlimit(resource.RLIMIT_NOFILE)[0]}", flush=True)
    rows = []
    with tempfile.TemporaryDirectory(prefix="tcopt_scale_") as tmp:
        if args.throughput_jobs > 0:
            row = run_throughput(args.tcopt, args.throughput_workers, args.throughput_threads,
                                 args.throughput_prefetch, args.throughput_jobs, tmp)
            print(json.dumps(row), flush=True)
            sustained = row["sustained_results_per_s"]
            print(f"zero-cost throughput: {row['jobs']} jobs on {row['W']} workers x "
                  f"{row['threads']} threads: {row['jobs_per_s']:.0f} results/s (submission "
                  f"to the last page; sustained "
                  f"{'?' if sustained is None else format(sustained, '.0f')} results/s "
                  f"from 10 to 90 % committed), coordinator "
                  f"{row['coordinator_cpu_us_per_job']:.1f} us CPU per job, "
                  f"{row['results_per_commit']:.1f} results per commit, dispatch p50/p99 "
                  f"{row['dispatch_p50_us']}/{row['dispatch_p99_us']} us", flush=True)
        for w in counts:
            row = run_w(args.tcopt, w, args.cost_s, args.jobs_per_worker, tmp)
            rows.append(row)
            print(json.dumps(row), flush=True)
    print_table(rows)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
