#!/usr/bin/python3
"""Tip amplitude per period of a plate run (gsph_elastic_runs plate ... out=DIR, the *_series.csv):
the extremes of the tip displacement between zero crossings, the period from the crossings, and
the mean ratio of successive maxima of |tip| one period apart (amplitude kept per period).

usage: plate_decay.py SERIES.csv [SERIES.csv ...]
"""
import csv
import sys


def extremes(ts, ys):
    """(t, y) of the largest |y| between successive sign changes of y, and the crossing times."""
    out, cross, best = [], [], None
    for k in range(1, len(ys)):
        if (ys[k - 1] < 0) != (ys[k] < 0):
            t0 = ts[k - 1] - ys[k - 1] * (ts[k] - ts[k - 1]) / (ys[k] - ys[k - 1])
            cross.append(t0)
            if best is not None:
                out.append(best)
            best = None
        if best is None or abs(ys[k]) > abs(best[1]):
            best = (ts[k], ys[k])
    return out, cross


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    print("series,half_cycles,period,amplitude_first,amplitude_last,kept_per_period,energy_change")
    for path in sys.argv[1:]:
        with open(path) as f:
            rows = list(csv.DictReader(f))
        ts = [float(r["t"]) for r in rows]
        ys = [float(r["tip"]) for r in rows]
        e = [float(r["kinetic"]) + float(r["elastic"]) for r in rows]
        ext, cross = extremes(ts, ys)
        # Successive full periods: crossing k and k + 2.
        periods = [cross[k + 2] - cross[k] for k in range(len(cross) - 2)]
        period = sum(periods) / len(periods) if periods else float("nan")
        amps = [abs(y) for _, y in ext]
        ratios = [amps[k + 2] / amps[k] for k in range(len(amps) - 2)]
        kept = (amps[-1] / amps[0]) ** (2.0 / (len(amps) - 1)) if len(amps) > 1 else float("nan")
        print(f"{path},{len(ext)},{period:.6f},{amps[0] if amps else float('nan'):.6g},"
              f"{amps[-1] if amps else float('nan'):.6g},{kept:.5f},{e[-1] / e[0] - 1:.5f}")
        if ratios:
            print("  ratios one period apart: " + " ".join(f"{r:.4f}" for r in ratios))


if __name__ == "__main__":
    main()
