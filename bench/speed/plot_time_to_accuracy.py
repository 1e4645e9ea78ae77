#!/usr/bin/python3
"""Time-to-accuracy chart of the 2-D plate (docs/speed_accuracy.md, "Time to accuracy"): period error
against CPU seconds per simulated second, one line per build tree, from the CSV of
bench/speed/time_to_accuracy.sh; optionally PySPH's point from bench/peers/pysph_compare.py's summary.

  plot_time_to_accuracy.py CSV OUT.png [--pysph SUMMARY.json]
"""
import argparse
import csv
import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("csv")
    ap.add_argument("out")
    ap.add_argument("--pysph", help="pysph_compare.py summary JSON (its plate entry)")
    a = ap.parse_args()
    rows = list(csv.DictReader(open(a.csv)))
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for build in dict.fromkeys(r["build"] for r in rows):
        rs = sorted((r for r in rows if r["build"] == build), key=lambda r: int(r["resolution"]))
        x = [float(r["cpu_s"]) / float(r["t_end"]) for r in rs]
        y = [100 * abs(float(r["period_error"])) for r in rs]
        ax.plot(x, y, "o-", label=f"gsph {build}")
        for r, xi, yi in zip(rs, x, y):
            ax.annotate(f"n={r['resolution']}", (xi, yi), textcoords="offset points", xytext=(4, 4), fontsize=7)
    if a.pysph:
        p = json.load(open(a.pysph))["plate"]["pysph"]
        ax.plot([p["cpu_s"] / p["t_end"]], [100 * abs(p["period_error"])], "s", color="k", label="PySPH (n = 10)")
    ax.axhline(1.0, color="grey", lw=0.8, ls="--")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("CPU seconds per simulated second (one thread)")
    ax.set_ylabel("|period error| against the thin-plate period, %")
    ax.set_title("2-D plate, V_f = 0.001, godunov_auto_riemann")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print("wrote", a.out)


if __name__ == "__main__":
    main()
