#!/usr/bin/python3
"""`gsph_study preset --resume` keeps the rows already measured and runs only the others.

Seeds OUT/runs.csv with every other row of a reference run of the same preset (the first, third,
... rows, byte for byte) and a damaged line, resumes the preset, and checks that the seeded rows
come back unchanged (their timing columns too: they were not run again), that the other runs
were run, and that all rows equal the reference's, timing columns aside, in the preset's order.

    resume_check.py GSPH_STUDY PRESET REFERENCE_CSV OUT_DIR [--jobs J]"""
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import same_runs  # noqa: E402


def main(study, preset, reference, out, jobs="1"):
    lines = open(reference).read().splitlines()
    header, rows = lines[0], lines[1:]
    seeded = {k: rows[k] for k in range(0, len(rows), 2)}
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "runs.csv"), "w") as f:
        f.write(header + "\n")
        for k in sorted(seeded, reverse=True):  # another order than the preset's: matched by run
            f.write(seeded[k] + "\n")
        f.write("plate2d,standard,3,not-a-number\n")
    run = subprocess.run([study, "preset", preset, "--out", out, "--resume", "--jobs", jobs, "--check"],
                         capture_output=True, text=True)
    print(run.stderr.splitlines()[0] if run.stderr else "(no output)")
    if run.returncode != 0:
        print(run.stderr)
        return 1
    expected = f"resume: {len(seeded)} of {len(rows)} runs kept"
    if expected not in run.stderr:
        print(f"expected '{expected}'")
        return 1
    got = open(os.path.join(out, "runs.csv")).read().splitlines()
    if len(got) != len(lines):
        print(f"{len(got) - 1} rows, expected {len(rows)}")
        return 1
    bad = [k for k in seeded if got[k + 1] != seeded[k]]
    if bad:
        print(f"seeded rows changed: {bad}")
        return 1
    rerun = [k for k in range(len(rows)) if k not in seeded and got[k + 1] == rows[k]]
    if len(rerun) == len(rows) - len(seeded) and rerun:
        print("every unseeded row equals the reference byte for byte: were they run?")
        return 1
    return same_runs.main(reference, os.path.join(out, "runs.csv"))


if __name__ == "__main__":
    args = sys.argv[1:]
    jobs = "1"
    if "--jobs" in args:
        i = args.index("--jobs")
        jobs = args[i + 1]
        del args[i:i + 2]
    sys.exit(main(*args, jobs=jobs))
