#!/usr/bin/python3
"""Engine speed of two build trees side by side, on the same machine in one invocation.

Each case runs `gsphd run SPEC --threads T` in both trees, alternating, R repetitions; the CPU
seconds of each child (user + system, from wait4) and the steps it reports give particle-steps
per CPU-second. The job-start cost (setup and the linear-stability probe) is measured by a
one-step run of the same spec and subtracted, so the figure is that of the time loop.
Prints a table of medians and the ratio NEW/BASE; --json writes the raw rows.

  speed_compare.py BASE_BUILD NEW_BUILD [--reps 3] [--threads 1] [--cases plate2d,strip3d,wave1d]
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

CASES = {
    # name: (spec, particles, t_end of the timed run)
    "plate2d": ({"scene": "plate", "dimension": 2,
                 "sceneParameters": {"n_thickness": 10, "vf": 0.05},
                 "scheme": {"method": "godunov", "interpolation": "auto", "interfacePressure": "riemann"}},
                1250, 0.0024),
    "strip3d": ({"scene": "plate", "dimension": 3,
                 "sceneParameters": {"n_thickness": 10},
                 "scheme": {"method": "godunov", "interpolation": "auto", "interfacePressure": "riemann"}},
                11250, 0.0006),
    "wave1d": ({"scene": "sound_wave", "dimension": 1,
                "sceneParameters": {"n": 1600},
                "scheme": {"method": "godunov", "interpolation": "auto", "interfacePressure": "riemann"}},
               1600, 0.13),
}


def knows_reconstruction(build):
    """Whether the build's gsphd parses scheme.reconstruction (its names are in the binary)."""
    with open(os.path.join(build, "server", "gsphd"), "rb") as f:
        return b"second_centred" in f.read()


def run(build, spec, threads, workdir):
    # The cases are timed with first-order states, the options of the baseline 210b552 (which
    # predates scheme.reconstruction); builds that know the field are told so, whatever their default.
    if knows_reconstruction(build) and spec["scheme"]["method"] == "godunov":
        spec = json.loads(json.dumps(spec))
        spec["scheme"].setdefault("reconstruction", "first")
    path = os.path.join(workdir, "spec.json")
    with open(path, "w") as f:
        json.dump(spec, f)
    out = os.path.join(workdir, "out")
    subprocess.run(["rm", "-rf", out])
    p = subprocess.Popen([os.path.join(build, "server", "gsphd"), "run", path, "-o", out, "--threads", str(threads)],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    text = p.stdout.read()
    _, status, ru = os.wait4(p.pid, 0)
    if status != 0:
        sys.exit(f"gsphd run failed in {build}:\n{text}")
    steps = int(re.search(r"completed (\d+) steps", text).group(1))
    return steps, ru.ru_utime + ru.ru_stime


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("base")
    ap.add_argument("new")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--cases", default="plate2d,strip3d,wave1d")
    ap.add_argument("--json")
    o = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for name in o.cases.split(","):
            spec, particles, t_end = CASES[name]
            result = {}
            for label, build in (("base", o.base), ("new", o.new)):
                result[label] = {"rates": [], "cpu": [], "start_cpu": []}
            for rep in range(o.reps):
                for label, build in (("base", o.base), ("new", o.new)):
                    s0, c0 = run(build, dict(spec, tEnd=t_end * 1e-3), o.threads, work)  # start-up + ~0 steps
                    s1, c1 = run(build, dict(spec, tEnd=t_end), o.threads, work)
                    rate = particles * (s1 - s0) / max(c1 - c0, 1e-9)
                    r = result[label]
                    r["rates"].append(rate)
                    r["cpu"].append(c1)
                    r["start_cpu"].append(c0)
                    r["steps"] = s1
                    rows.append({"case": name, "build": label, "rep": rep, "steps": s1, "cpu_s": c1,
                                 "start_steps": s0, "start_cpu_s": c0, "particle_steps_per_cpu_s": rate})
            b, n = result["base"], result["new"]
            mb, mn = statistics.median(b["rates"]), statistics.median(n["rates"])
            print(f"{name:8s} steps {n['steps']:6d}  base {mb:10.4g}  new {mn:10.4g} particle-steps/CPU-s  "
                  f"ratio {mn / mb:6.2f}   (CPU s: base {statistics.median(b['cpu']):.2f}, new {statistics.median(n['cpu']):.2f}; "
                  f"start: base {statistics.median(b['start_cpu']):.2f}, new {statistics.median(n['start_cpu']):.2f})",
                  flush=True)
    if o.json:
        with open(o.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
