#!/usr/bin/python3
"""PNGs of the stability analysis (docs/stability.md).

  plot_stability.py omega2  TABLE.json OUT.png   omega^2(k): a panel per dimension x sign, a curve per method
  plot_stability.py table   TABLE.json OUT.png   the stability table as a coloured grid
  plot_stability.py confirm CONFIRM.json OUT.png measured against predicted growth rates
  plot_stability.py solid   SOLID.csv OUT.png    solid table: largest growth rate against P0, a panel per
                                                 dimension x (G, mu), a curve per interpolation

TABLE.json is written by `gsph-stability table --out DIR`, CONFIRM.json by `gsph-stability confirm --out DIR`.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {
    "standard": ("tab:red", "-"),
    "standard_as": ("tab:orange", "-"),
    "godunov_linear": ("tab:blue", "-"),
    "godunov_cubic": ("tab:green", "-"),
    "godunov_quintic": ("tab:purple", "-"),
    "godunov_auto": ("black", "--"),
    "godunov_paper": ("tab:gray", ":"),
}


def load(path):
    with open(path) as f:
        return json.load(f)


def plot_omega2(t, out):
    p = t["parameters"]
    dims = sorted({c["dimension"] for c in t["cells"]})
    fig, axes = plt.subplots(len(dims), 2, figsize=(11, 3.2 * len(dims)), squeeze=False, sharex=True)
    for r, d in enumerate(dims):
        for col, sign in enumerate(["P0>0", "P0<0"]):
            ax = axes[r][col]
            branch = ""
            for c in t["cells"]:
                if c["dimension"] != d or c["sign"] != sign:
                    continue
                color, ls = STYLE.get(c["method"], ("k", "-"))
                # The first (axis, longitudinal) branch, as in the seed's analysis.
                b = c["curves"][0]
                branch = b["branch"]
                label = c["method"] + ("" if c["interpolation"] in ("-",) or not c["method"].endswith(("auto", "paper"))
                                       else " (" + c["interpolation"] + ")")
                ax.plot(b["k"], b["omega2"], color=color, ls=ls, lw=1.4, label=label)
            ax.axhline(0, color="k", lw=0.6)
            ax.set_title(f"{d}-D, {sign}, branch {branch}", fontsize=10)
            ax.set_ylabel(r"$\omega^2$  $[(C_s/\Delta x)^2]$")
            ax.set_ylim(-1.0, 1.0)
            ax.grid(alpha=0.3)
            if r == len(dims) - 1:
                ax.set_xlabel(r"$k\,\Delta x$")
    axes[0][1].legend(fontsize=7, loc="lower left")
    fig.suptitle(f"Dispersion relation from the engine's forces: h/dx = {p['eta']}, kappa = {p['kappa']}, "
                 f"|P0| = {p['p0_abs']} rho Cs^2, P* = {p['pstar']}  (y clipped to [-1, 1])", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def plot_table(t, out):
    p = t["parameters"]
    methods = []
    for c in t["cells"]:
        if c["method"] not in methods:
            methods.append(c["method"])
    cols = [(d, s) for d in sorted({c["dimension"] for c in t["cells"]}) for s in ("P0>0", "P0<0")]
    fig, ax = plt.subplots(figsize=(2.0 * len(cols) + 2, 0.62 * len(methods) + 1.4))
    for i, m in enumerate(methods):
        for j, (d, s) in enumerate(cols):
            c = next(x for x in t["cells"] if x["method"] == m and x["dimension"] == d and x["sign"] == s)
            if c["stable"]:
                color, word = "#9be39b", "stable"
            elif c["transverse_only"] and c["weak"]:
                color, word = "#f7e08a", "weak T only"
            elif c["transverse_only"]:
                color, word = "#f5b971", "T only"
            else:
                color, word = "#f08c8c", "UNSTABLE"
            ax.add_patch(plt.Rectangle((j, len(methods) - 1 - i), 1, 1, color=color, ec="white"))
            interp = "" if c["interpolation"] == "-" else c["interpolation"] + "\n"
            txt = f"{interp}{word}\n{c['min_omega2']:.2g}" + ("" if c["stable"] else f" {c['branch_at_min']}")
            ax.text(j + 0.5, len(methods) - 0.5 - i, txt, ha="center", va="center", fontsize=7)
    ax.set_xlim(0, len(cols))
    ax.set_ylim(0, len(methods))
    ax.set_xticks([j + 0.5 for j in range(len(cols))])
    ax.set_xticklabels([f"{d}-D {s}" for d, s in cols], fontsize=8)
    ax.set_yticks([len(methods) - 0.5 - i for i in range(len(methods))])
    ax.set_yticklabels(methods, fontsize=8)
    ax.set_title(f"Stability table ({p['branches']} branches, {p['nk']} k each): h/dx = {p['eta']}, kappa = {p['kappa']}, "
                 f"|P0| = {p['p0_abs']}; cell: min omega^2 [(Cs/dx)^2]", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def plot_confirm(c, out):
    runs = c["runs"]
    fig, ax = plt.subplots(figsize=(6.4, 5.6))
    top = max(max(r["predicted_rate"], r["measured_rate"]) for r in runs) * 1.1 + 0.02
    ax.plot([0, top], [0, top], "k-", lw=0.8)
    ax.fill_between([0, top], [0, 0.9 * top], [0, 1.1 * top], color="0.85", label="within 10 %")
    ax.axvline(0.05, color="0.5", ls=":", lw=0.8)
    markers = {1: "o", 2: "s", 3: "^"}
    for r in runs:
        color, _ = STYLE.get(r["method"], ("k", "-"))
        face = color if r["pass"] else "none"
        ax.scatter(r["predicted_rate"], r["measured_rate"], marker=markers[r["dimension"]], edgecolors=color,
                   facecolors=face, s=40)
    for m, (color, _) in STYLE.items():
        ax.scatter([], [], color=color, label=m, s=20)
    for d, mk in markers.items():
        ax.scatter([], [], marker=mk, color="k", facecolors="none", label=f"{d}-D")
    ax.set_xlim(-0.02, top)
    ax.set_ylim(-0.02, top)
    ax.set_xlabel(r"predicted $\max\sqrt{-\omega^2}$  $[C_s/\Delta x]$")
    ax.set_ylabel(r"measured growth rate  $[C_s/\Delta x]$")
    npass = sum(r["pass"] for r in runs)
    ax.set_title(f"Perturbed-lattice runs (P* = mean): {npass}/{len(runs)} pass\n"
                 "filled: criterion met; left of dotted line: stable or weak (growth bound instead)", fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def plot_solid(paths, out):
    import csv

    rows = []
    for path in paths.split(","):
        with open(path) as f:
            rows += list(csv.DictReader(f))
    dims = sorted({int(r["dimension"]) for r in rows})
    combos = sorted({(int(r["correction"]), float(r["mu"])) for r in rows})
    fig, axes = plt.subplots(len(dims), len(combos), figsize=(3.6 * len(combos), 2.8 * len(dims)), squeeze=False)
    colour = {"linear": "tab:blue", "cubic": "tab:green", "quintic": "tab:purple"}
    for i, d in enumerate(dims):
        for j, (g, mu) in enumerate(combos):
            ax = axes[i][j]
            for interp, c in colour.items():
                sel = [r for r in rows if int(r["dimension"]) == d and int(r["correction"]) == g
                       and float(r["mu"]) == mu and r["interpolation"] == interp]
                if not sel:
                    continue
                p0 = [float(r["p0"]) for r in sel]
                ax.plot(p0, [max(0.0, float(r["growth"])) for r in sel], color=c, label=interp)
                ax.plot(p0, [max(0.0, float(r["growth_longitudinal"])) for r in sel], color=c, ls=":", lw=1)
            ax.axhline(0.05, color="gray", lw=0.5, ls="--")
            ax.set_title(f"{d}-D, G = {g}, mu/K = {mu:.2f}" + (", alpha_s = 5" if g and mu else ""), fontsize=8)
            ax.set_xlabel("P0 / (rho Cs^2)", fontsize=8)
            ax.set_ylabel("max growth, Cs/dx", fontsize=8)
            ax.tick_params(labelsize=7)
            if i == 0 and j == 0:
                ax.legend(fontsize=7)
    fig.suptitle("solid scheme: largest growth rate (solid: all modes, dotted: longitudinal)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("omega2", "table", "confirm", "solid"):
        sys.exit(__doc__)
    if sys.argv[1] == "solid":
        plot_solid(sys.argv[2], sys.argv[3])
        print("wrote", sys.argv[3])
        return
    data = load(sys.argv[2])
    {"omega2": plot_omega2, "table": plot_table, "confirm": plot_confirm}[sys.argv[1]](data, sys.argv[3])
    print("wrote", sys.argv[3])


if __name__ == "__main__":
    main()
