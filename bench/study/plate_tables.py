#!/usr/bin/python3
"""The plate tables of docs/speed_accuracy.md from a study's runs.csv: per scene (plate2d, plate3d)
and kappa, one row per method with the period error |T/T_thin - 1| at each resolution (or why the
run has none), the CPU seconds and the largest bond stretch at the finest resolution.

  plate_tables.py --csv bench/study/results/full_engine_2925df5/runs.csv [--scene plate2d] [--kappa 3]
"""
import argparse
import csv
import sys


def cell(r):
    if r["outcome"] == "completed":
        e = float(r["period_error"])
        return f"{abs(e):.3f}" if e > -1 else "no zero crossing"
    if r["outcome"] == "unstable":
        return f"unstable at t = {float(r['fail_time']):.3g}"
    return r["outcome"]


def table(rows, scene, kappa):
    sel = [r for r in rows if r["scene"] == scene and float(r["kappa"]) == kappa]
    if not sel:
        return ""
    ns = sorted({int(r["resolution"]) for r in sel})
    methods = list(dict.fromkeys(r["method"] for r in sel))  # in the preset's order
    top = ns[-1]
    out = [f"| method (κ = {kappa:g}) | " + " | ".join(f"n = {n}" for n in ns) +
           f" | CPU s (n = {top}) | max bond stretch (n = {top}) |",
           "|---" * (len(ns) + 3) + "|"]
    for m in methods:
        by_n = {int(r["resolution"]): r for r in sel if r["method"] == m}
        cells = [cell(by_n[n]) if n in by_n else "—" for n in ns]
        last = by_n.get(top)
        cpu = f"{float(last['cpu_s']):.1f}" if last else "—"
        bond = f"{float(last['bond_stretch']):.3f}" if last and float(last["bond_stretch"]) > 0 else "—"
        out.append(f"| {m} | " + " | ".join(cells) + f" | {cpu} | {bond} |")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--csv", required=True)
    ap.add_argument("--scene", action="append")
    ap.add_argument("--kappa", type=float, action="append")
    a = ap.parse_args()
    rows = list(csv.DictReader(open(a.csv)))
    scenes = a.scene or ["plate2d", "plate3d"]
    for s in scenes:
        kappas = a.kappa or sorted({float(r["kappa"]) for r in rows if r["scene"] == s})
        for k in kappas:
            t = table(rows, s, k)
            if t:
                print(f"{s}, κ = {k:g}\n\n{t}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
