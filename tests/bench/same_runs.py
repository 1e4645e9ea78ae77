#!/usr/bin/python3
"""Two study CSVs hold the same runs with the same results, timing columns aside.

Used to check that `gsph_study preset --jobs J` (runs in child processes) gives the rows of the
in-process runner, in the same order."""
import csv
import sys

TIMING = {"cpu_s", "wall_s", "setup_cpu_s", "diag_cpu_s", "particle_steps_per_cpu_s"}


def main(a_path, b_path):
    a = list(csv.DictReader(open(a_path)))
    b = list(csv.DictReader(open(b_path)))
    if not a or len(a) != len(b):
        print(f"row counts differ or empty: {len(a)} vs {len(b)}")
        return 1
    bad = 0
    for k, (x, y) in enumerate(zip(a, b)):
        for col in x:
            if col not in TIMING and x[col] != y.get(col):
                print(f"row {k} ({x['scene']} {x['method']} n={x['resolution']}): {col} {x[col]} != {y.get(col)}")
                bad += 1
    print(f"{len(a)} rows compared, {bad} differences")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
