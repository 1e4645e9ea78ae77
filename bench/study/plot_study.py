#!/usr/bin/python3
"""Charts and summary of a gsph_study run (docs/speed_accuracy.md).

Reads one or more runs.csv (and the threads.csv beside each, the OpenMP scaling of the largest case, if present)
and writes into --out:
  accuracy_vs_cpu_<scene>.png         accuracy against CPU seconds, log-log, one line per method
                                      and kappa; unstable / crashed / over-budget runs marked 'x'
                                      at the CPU time they had used when they stopped
  accuracy_vs_resolution_<scene>.png  accuracy against Delta x with the fitted convergence order
  growth_measured_vs_predicted.png    only with --growth (JSON of `gsph-stability confirm`)
  summary.md                          the table of results, fitted orders, the fastest method to
                                      reach given accuracies, the thread speed-up
Accuracy: wave, L2 error of rho against the linear solution at t = 1 over the amplitude; plate,
|T / T_thin - 1|. Only Debian packages: python3-numpy, python3-matplotlib.
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ACCURACY = {"wave": ("l2_error", "L2 error of rho at t = 1 / amplitude"),
            "plate2d": ("period_error", "|T / T_thin - 1|"),
            "plate3d": ("period_error", "|T / T_thin - 1|"),
            "tube": ("l1_rho", "L1 error of rho at t = 0.1"),
            "collision": ("l1_rho", "L1 error of rho at t = 0.1"),
            "pullapart": ("noise_growth", "largest spacing noise of the middle state / initial")}
TITLES = {"wave": "1-D sound wave, P0 = -0.5 rho Cs^2",
          "plate2d": "plate, 2-D plane strain",
          "plate3d": "plate, 3-D periodic strip",
          "tube": "shock tube rho_L / rho_R = 2 at rest",
          "collision": "collision u_L = -u_R = Cs",
          "pullapart": "pull-apart u_L = -u_R = -0.5 Cs, P0 = 0 (tension), to t = 100 Delta x / Cs"}
SCENES = ["wave", "plate2d", "plate3d", "tube", "collision", "pullapart"]
RIEMANN = ("tube", "collision", "pullapart")
# Thresholds for "fastest method to reach this accuracy".
THRESHOLDS = {"wave": [0.1, 0.03, 0.01, 0.003], "plate2d": [0.5, 0.3, 0.1, 0.03], "plate3d": [0.5, 0.3, 0.1, 0.03],
              "tube": [0.02, 0.01, 0.005, 0.002], "collision": [0.05, 0.02, 0.01, 0.005], "pullapart": [10.0, 3.0]}


def fnum(v):
    try:
        x = float(v)
    except (TypeError, ValueError):
        return float("nan")
    return x


def load(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def accuracy(row):
    key = ACCURACY[row["scene"]][0]
    v = fnum(row[key])
    return v if v >= 0 and math.isfinite(v) else float("nan")


def good(row):
    return row["outcome"] == "completed" and math.isfinite(accuracy(row)) and accuracy(row) > 0


def series_key(row):
    return (row["method"], fnum(row["kappa"]))


def label(key):
    return f"{key[0]} (kappa {key[1]:g})"


def styles(keys):
    cmap = plt.get_cmap("tab10")
    methods = sorted({k[0] for k in keys})
    kappas = sorted({k[1] for k in keys})
    dashes = ["-", "--", ":", "-."]
    out = {}
    for k in keys:
        c = cmap(methods.index(k[0]) % 10)
        out[k] = dict(color=c, linestyle=dashes[kappas.index(k[1]) % len(dashes)])
    return out


def signed_error(row):
    """Plate: T / T_thin - 1 (its sign says stiffer or softer); wave, Riemann problems: the error (positive)."""
    if row["scene"] == "wave" or row["scene"] in RIEMANN:
        return accuracy(row)
    return fnum(row["period"]) / fnum(row["period_analytic"]) - 1.0


def asymptotic(rows):
    """The completed runs from the finest towards coarser ones while the error keeps its sign
    and grows: a plate two particles thick is stiffer than thin-plate theory and the resolved
    ones softer, and a wave at its error floor does not converge; such runs lie outside the
    asymptotic range and would spoil the fitted order."""
    ok = sorted((r for r in rows if good(r)), key=lambda r: fnum(r["dx"]))
    if not ok:
        return ok
    sign = signed_error(ok[0]) > 0
    kept = [ok[0]]
    for r in ok[1:]:
        if (signed_error(r) > 0) != sign or not accuracy(r) > accuracy(kept[-1]):
            break
        kept.append(r)
    return kept


def fit_order(rows):
    """Least-squares slope of log(error) against log(dx) over the completed runs of the
    asymptotic range (>= 3 points)."""
    pts = sorted((fnum(r["dx"]), accuracy(r)) for r in asymptotic(rows))
    if len(pts) < 3:
        return None
    x = np.log([p[0] for p in pts])
    y = np.log([p[1] for p in pts])
    return float(np.polyfit(x, y, 1)[0])


def chart_cpu(scene, rows, out):
    keys = sorted({series_key(r) for r in rows})
    st = styles(keys)
    fig, ax = plt.subplots(figsize=(11, 6))
    finite = [accuracy(r) for r in rows if good(r)]
    top = max(finite) * 3 if finite else 1.0
    for k in keys:
        rs = sorted([r for r in rows if series_key(r) == k], key=lambda r: int(r["resolution"]))
        ok = [r for r in rs if good(r)]
        if ok:
            ax.plot([fnum(r["cpu_s"]) for r in ok], [accuracy(r) for r in ok], marker="o", label=label(k), **st[k])
        bad = [r for r in rs if not good(r) and fnum(r["cpu_s"]) > 0]  # a run that crashed at set-up has no cost
        if bad:
            ys = [accuracy(r) if math.isfinite(accuracy(r)) and accuracy(r) > 0 else top for r in bad]
            ax.scatter([fnum(r["cpu_s"]) for r in bad], ys, marker="x", s=60, color=st[k]["color"],
                       label=None if ok else label(k) + " (failed)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("CPU seconds (all threads; 1 thread)")
    ax.set_ylabel(ACCURACY[scene][1])
    ax.set_title(TITLES[scene] + ": accuracy against cost\n(x: no accuracy - unstable, crashed, over budget or no zero crossing - at the CPU time used)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6, ncol=1, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.tight_layout()
    p = os.path.join(out, f"accuracy_vs_cpu_{scene}.png")
    fig.savefig(p, dpi=110)
    plt.close(fig)
    return p


def chart_resolution(scene, rows, out):
    keys = sorted({series_key(r) for r in rows})
    st = styles(keys)
    orders = {}
    fig, ax = plt.subplots(figsize=(11, 6))
    for k in keys:
        rs = [r for r in rows if series_key(r) == k and good(r)]
        if not rs:
            continue
        rs.sort(key=lambda r: fnum(r["dx"]))
        p = fit_order(rs)
        orders[k] = p
        lab = label(k) + (f", order {p:.2f}" if p is not None else "")
        ax.plot([fnum(r["dx"]) for r in rs], [accuracy(r) for r in rs], marker="o", label=lab, **st[k])
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("particle spacing Delta x")
    ax.set_ylabel(ACCURACY[scene][1])
    ax.set_title(TITLES[scene] + ": accuracy against resolution (completed runs)\n"
                 "order: least-squares slope of log error against log Delta x from the finest run while the error keeps its sign and grows")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6, ncol=1, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.tight_layout()
    p = os.path.join(out, f"accuracy_vs_resolution_{scene}.png")
    fig.savefig(p, dpi=110)
    plt.close(fig)
    return p, orders


def chart_growth(path, out):
    with open(path) as f:
        runs = json.load(f)["runs"]
    fig, ax = plt.subplots(figsize=(6, 6))
    pr = [r["predicted_rate"] for r in runs]
    me = [r["measured_rate"] for r in runs]
    ax.scatter(pr, me)
    m = max(pr + me + [1e-3])
    ax.plot([0, m], [0, m], "k--", lw=1)
    ax.set_xlabel("predicted growth rate (Cs / Delta x)")
    ax.set_ylabel("measured growth rate (Cs / Delta x)")
    ax.set_title("growth rate: measured against predicted")
    fig.tight_layout()
    p = os.path.join(out, "growth_measured_vs_predicted.png")
    fig.savefig(p, dpi=110)
    plt.close(fig)
    return p


def fmt(v, spec=".3g"):
    x = fnum(v)
    if not math.isfinite(x) or x < 0:
        return "–"
    return format(x, spec)


def summary(rows, threads, orders, charts, growth_note, out):
    L = ["# Speed against accuracy: results", ""]
    L.append(f"{len(rows)} runs. Accuracy: wave = L2 error of rho against the linear solution at t = 1 over the "
             "amplitude; plate = |T / T_thin - 1| against the thin-plate period. CPU seconds exclude the study's own "
             "measurements (diag_cpu_s in the CSV). Charts: " + ", ".join(os.path.basename(c) for c in charts) + ".")
    L.append("")
    if growth_note:
        L += [growth_note, ""]
    for scene in SCENES:
        rs = [r for r in rows if r["scene"] == scene]
        if not rs:
            continue
        L += [f"## {TITLES[scene]}", ""]
        L.append("Fastest completed run reaching each accuracy (and, where that run lies outside the "
                 "asymptotic range of its method, the fastest inside it):")
        L.append("")
        inside = {id(r) for k in {series_key(r) for r in rs}
                  for r in asymptotic([x for x in rs if series_key(x) == k])}

        def describe(b):
            return (f"{b['method']} (kappa {fnum(b['kappa']):g}, resolution {b['resolution']}), "
                    f"{fnum(b['cpu_s']):.3g} CPU s, error {accuracy(b):.3g}")

        for th in THRESHOLDS[scene]:
            ok = [r for r in rs if good(r) and accuracy(r) <= th]
            if ok:
                b = min(ok, key=lambda r: fnum(r["cpu_s"]))
                line = f"- error <= {th:g}: {describe(b)}"
                if id(b) not in inside:
                    ok_in = [r for r in ok if id(r) in inside]
                    line += " (outside the asymptotic range); inside it: " + (
                        describe(min(ok_in, key=lambda r: fnum(r["cpu_s"]))) if ok_in else "none")
                L.append(line)
            else:
                L.append(f"- error <= {th:g}: no completed run reached it")
        L.append("")
        failed = [r for r in rs if r["outcome"] != "completed"]
        if failed:
            L.append("Runs that did not complete:")
            L.append("")
            for r in failed:
                L.append(f"- {r['method']} kappa {fnum(r['kappa']):g} resolution {r['resolution']}: {r['outcome']}"
                         f" at t = {fmt(r['fail_time'])} ({r['message']})")
            L.append("")
        ords = [(k, p) for (s, k), p in orders.items() if s == scene and p is not None]
        if ords:
            L.append("Fitted convergence order (slope of log error against log Delta x, over the asymptotic range: from the finest run towards coarser ones while the error keeps its sign and grows; at least 3 runs): " +
                     "; ".join(f"{label(k)} {p:.2f}" for k, p in sorted(ords)))
            L.append("")
        riemann = scene in RIEMANN
        L.append("| method | kappa | res | particles | steps | pair evals | CPU s | wall s | outcome | fail t | accuracy |"
                 + (" phase-speed err |" if scene == "wave"
                    else " L1(u) | overshoot | undershoot |" if riemann else " period | bond stretch |"))
        L.append("|---|---|---|---|---|---|---|---|---|---|---|" + ("---|" if scene == "wave" else "---|---|---|" if riemann else "---|---|"))
        for r in sorted(rs, key=lambda r: (r["method"], fnum(r["kappa"]), int(r["resolution"]))):
            extra = (f" {fmt(r['phase_speed_error'])} |" if scene == "wave"
                     else f" {fmt(r.get('l1_u'))} | {fmt(r.get('overshoot'))} | {fmt(r.get('undershoot'))} |" if riemann
                     else f" {fmt(r['period'], '.4g')} | {fmt(r['bond_stretch'])} |")
            L.append(f"| {r['method']} | {fnum(r['kappa']):g} | {r['resolution']} | {r['particles']} | {r['steps']} | "
                     f"{int(float(r['pair_evaluations'])):.3e} | {fmt(r['cpu_s'])} | {fmt(r['wall_s'])} | {r['outcome']} | "
                     f"{fmt(r['fail_time'])} | {fmt(accuracy(r)) if math.isfinite(accuracy(r)) else '–'} |" + extra)
        L.append("")
    if threads:
        L += ["## OpenMP scaling of the largest case", ""]
        t1 = [r for r in threads if r["threads"] == "1"]
        t2 = [r for r in threads if r["threads"] == "2"]
        for r in threads:
            L.append(f"- {r['scene']} {r['method']} resolution {r['resolution']} ({r['particles']} particles, "
                     f"{r['steps']} steps), {r['threads']} thread(s): wall {fnum(r['wall_s']):.3g} s, "
                     f"CPU {fnum(r['cpu_s']):.3g} s")
        # Wall seconds of the time loop: wall_s less the set-up (its CPU seconds; the first run of
        # the process builds the stability table of auto). Medians over the repeats.
        loop = lambda r: fnum(r["wall_s"]) - fnum(r["setup_cpu_s"])
        if t1 and t2 and np.median([loop(r) for r in t2]) > 0:
            w1, w2 = np.median([loop(r) for r in t1]), np.median([loop(r) for r in t2])
            L.append(f"- speed-up (median wall of the time loop over {len(t1)} and {len(t2)} runs, 1 -> 2 threads): "
                     f"{w1:.3g} s / {w2:.3g} s = {w1 / w2:.2f}")
        L.append("")
    p = os.path.join(out, "summary.md")
    with open(p, "w") as f:
        f.write("\n".join(L) + "\n")
    return p


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--csv", required=True, nargs="+", help="runs.csv of one or more gsph_study invocations")
    ap.add_argument("--out", required=True)
    ap.add_argument("--growth", help="JSON of `gsph-stability confirm` (measured and predicted growth rates)")
    ap.add_argument("--check", action="store_true", help="fail unless every chart and the summary were written")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows, threads = [], []
    for c in a.csv:
        rows += load(c)
        tpath = os.path.join(os.path.dirname(c), "threads.csv")
        threads += load(tpath) if os.path.exists(tpath) else []
    charts, orders = [], {}
    for scene in SCENES:
        rs = [r for r in rows if r["scene"] == scene]
        if not rs:
            continue
        charts.append(chart_cpu(scene, rs, a.out))
        p, o = chart_resolution(scene, rs, a.out)
        charts.append(p)
        for k, v in o.items():
            orders[(scene, k)] = v
    note = None
    if a.growth and os.path.exists(a.growth):
        charts.append(chart_growth(a.growth, a.out))
    else:
        note = ("The measured-versus-predicted growth-rate chart is not drawn: no output of the stability "
                "analyser's confirmation runs was given (--growth).")
    s = summary(rows, threads, orders, charts, note, a.out)
    print("wrote", s, "and", len(charts), "charts")
    if a.check:
        missing = [c for c in charts + [s] if not (os.path.exists(c) and os.path.getsize(c) > 0)]
        if missing or not rows:
            print("missing:", missing, file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
