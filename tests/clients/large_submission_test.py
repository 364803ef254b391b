"""The Python client's submission in parts (docs/protocol.md, "Large submissions"): its split
keeps every set in order under the limit; 30,000 sets (1.4 MB, refused as one message) make
one campaign through a coordinator and a worker with zero-cost synthetic jobs, each result
once and for its own set; a repeated part adds nothing; a campaign whose last part has not
come stays incomplete.

    /usr/bin/python3 tests/clients/large_submission_test.py TCOPT_BINARY SOURCE_DIR
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time


def wait_for(probe, timeout_s, what):
    deadline = time.monotonic() + timeout_s
    while True:
        value = probe()
        if value:
            return value
        if time.monotonic() > deadline:
            raise TimeoutError(f"no {what} within {timeout_s} s")
        time.sleep(0.05)


def distinct_sets(n, salt=0.0):
    return [[-0.27777777777777779 + 1e-7 * x, 1.25 + x / 7.0, -2.0 - x / 11.0, x / 13.0]
            for x in ((i + 1) / 3.0 + salt for i in range(n))]


def check_results(results, sets, failures, label):
    if len(results) != len(sets):
        failures.append(f"{label}: {len(results)} results for {len(sets)} sets")
        return
    if [r["index"] for r in results] != list(range(len(sets))):
        failures.append(f"{label}: indices are not 0..{len(sets) - 1} once each")
    wrong = [r["index"] for r in results if r["coefficients"] != sets[r["index"]]
             or r["outcome"]["qf"]["QF7"] != sum(v * v for v in sets[r["index"]])]
    if wrong:
        failures.append(f"{label}: {len(wrong)} results not their set's, first index {wrong[0]}")


def main():
    tcopt, source = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    sys.path.insert(0, os.path.join(source, "clients", "python"))
    from tcopt_client import Client, ServiceError
    from tcopt_client.zmq_client import MAX_MESSAGE_BYTES, split_submission

    failures = []
    with open(os.path.join(source, "cases", "paper-route.json")) as f:
        case = json.load(f)
    case["synthetic"] = {"problem": "quadratic", "cost_s": 0.0}

    # The split alone: under the limit, in order, bounds with their sets.
    sets = distinct_sets(400)
    bounds = [{"value": "QF7", "above": i / 7.0} if i % 3 == 0 else None for i in range(400)]
    limit = len(json.dumps(case)) + 3000
    message = {"type": "submit", "case": case, "idempotency_key": "p-split",
               "coefficient_sets": sets, "bounds": bounds, "priority": 4}
    parts = split_submission(message, limit)
    sizes = [len(json.dumps(dict(m, protocol=1, campaign=2 ** 53))) for m in parts]
    if len(parts) < 5 or max(sizes) > limit:
        failures.append(f"split into {len(parts)} parts of at most {max(sizes)} bytes, limit {limit}")
    if parts[0].get("parts") != len(parts) or parts[0]["type"] != "submit":
        failures.append(f"first part: {parts[0].get('type')} with parts {parts[0].get('parts')}")
    if [m.get("part") for m in parts[1:]] != list(range(1, len(parts))):
        failures.append("parts are not numbered 1..N-1")
    if any(m["type"] != "submit_part" or "case" in m or m["priority"] != 4 for m in parts[1:]):
        failures.append("a later part is no submit_part with the priority, or carries the case")
    if sum((m["coefficient_sets"] for m in parts), []) != sets:
        failures.append("the parts' sets are not the submission's, in order")
    if sum((m["bounds"] for m in parts), []) != bounds:
        failures.append("the parts' bounds are not the submission's, in order")
    if split_submission(dict(message, coefficient_sets=sets[:3], bounds=bounds[:3])) != \
            [dict(message, coefficient_sets=sets[:3], bounds=bounds[:3])]:
        failures.append("a small submission was changed")

    work = tempfile.mkdtemp(prefix="tcopt-large-submission-")
    procs = []
    try:
        api = f"ipc://{work}/a.sock"
        procs.append(subprocess.Popen(
            [tcopt, "coordinator", "--bind", f"ipc://{work}/w.sock", "--api", api,
             "--store", os.path.join(work, "store"), "--log-level", "warn"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        procs.append(subprocess.Popen(
            [tcopt, "worker", "--connect", f"ipc://{work}/w.sock", "--threads", "8",
             "--log-level", "warn"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        with Client(api, timeout_s=60) as c:
            def workers():
                try:
                    return c.status(0)["workers"] == 1
                except (TimeoutError, ServiceError):
                    return False
            wait_for(workers, 30, "a worker")

            big = distinct_sets(30000, 0.5)
            whole = {"type": "submit", "case": case, "idempotency_key": "p-whole",
                     "coefficient_sets": big}
            try:
                c.request(whole)
                failures.append("30,000 sets in one message were accepted")
            except ServiceError as e:
                if e.code != "oversized":
                    failures.append(f"30,000 sets in one message: {e}")
            start = time.monotonic()
            reply = c.submit(case, big)
            results = c.wait_for_results(reply["campaign"], timeout_s=300)
            took_s = time.monotonic() - start
            status = c.status(reply["campaign"])
            if reply["jobs"] != 30000 or status["total"] != 30000 or status.get("parts", 1) < 2 \
                    or status["parts_received"] != status["parts"]:
                failures.append(f"30,000 sets: reply {reply}, status {status}")
            check_results(results, big, failures, "30,000 sets")
            print(f"30000 sets in {status.get('parts')} parts through the Python client: "
                  f"all results in {took_s:.2f} s")

            # By hand: a retried part adds nothing; a missing last part keeps it incomplete.
            few = distinct_sets(200, 0.25)
            parts = split_submission({"type": "submit", "case": case,
                                      "idempotency_key": "p-by-hand", "coefficient_sets": few},
                                     len(json.dumps(case)) + 4000)
            first = c.request(parts[0])
            for m in parts[1:-1]:
                c.request(dict(m, campaign=first["campaign"]))
            again = c.request(dict(parts[1], campaign=first["campaign"]))
            if again["jobs"] != len(parts[1]["coefficient_sets"]):
                failures.append(f"a repeated part: {again}")
            arrived = len(few) - len(parts[-1]["coefficient_sets"])
            wait_for(lambda: c.status(first["campaign"])["done"] == arrived, 60, "arrived jobs done")
            status = c.status(first["campaign"])
            page = c.results(first["campaign"])
            if status["total"] != arrived or status["parts_received"] != len(parts) - 1 \
                    or page["complete"]:
                failures.append(f"without its last part: status {status}, "
                                f"complete {page['complete']}")
            c.request(dict(parts[-1], campaign=first["campaign"]))
            check_results(c.wait_for_results(first["campaign"], timeout_s=60), few, failures,
                          "by hand")
    finally:
        for p in reversed(procs):
            p.terminate()
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                p.kill()
        shutil.rmtree(work, ignore_errors=True)
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
