#!/usr/bin/python3
"""Speed-up of two OpenMP threads over one on the speed cases (speed_compare.py's CASES): wall
seconds of the time loop (a run to t_end minus a run to t_end/1000, which is the job start) and of
the whole run, for each build given, runs interleaved, medians.

  thread_scaling.py BUILD [BUILD ...] [--reps 3] [--cases strip3d] [--threads 2]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from speed_compare import CASES, knows_reconstruction  # noqa: E402


def wall(build, spec, threads, workdir):
    if knows_reconstruction(build) and spec["scheme"]["method"] == "godunov":
        spec = json.loads(json.dumps(spec))
        spec["scheme"].setdefault("reconstruction", "first")  # as speed_compare.py times them
    path = os.path.join(workdir, "spec.json")
    with open(path, "w") as f:
        json.dump(spec, f)
    out = os.path.join(workdir, "out")
    subprocess.run(["rm", "-rf", out])
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    t0 = time.monotonic()
    subprocess.run([os.path.join(build, "server", "gsphd"), "run", path, "-o", out, "--threads", str(threads)],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    return time.monotonic() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("builds", nargs="+")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--cases", default="strip3d")
    ap.add_argument("--threads", type=int, default=2)
    o = ap.parse_args()
    with tempfile.TemporaryDirectory() as work:
        for name in o.cases.split(","):
            spec, _, t_end = CASES[name]
            loop = {(b, t): [] for b in o.builds for t in (1, o.threads)}
            whole = {k: [] for k in loop}
            for _ in range(o.reps):
                for b in o.builds:
                    for t in (1, o.threads):
                        start = wall(b, dict(spec, tEnd=t_end * 1e-3), t, work)
                        full = wall(b, dict(spec, tEnd=t_end), t, work)
                        loop[(b, t)].append(full - start)
                        whole[(b, t)].append(full)
            for b in o.builds:
                l1, ln = statistics.median(loop[(b, 1)]), statistics.median(loop[(b, o.threads)])
                w1, wn = statistics.median(whole[(b, 1)]), statistics.median(whole[(b, o.threads)])
                print(f"{name:8s} {b}: time loop 1 thread {l1:.2f} s, {o.threads} threads {ln:.2f} s, "
                      f"speed-up {l1 / ln:.2f}; whole run {w1:.2f} s / {wn:.2f} s, {w1 / wn:.2f}", flush=True)


if __name__ == "__main__":
    main()
