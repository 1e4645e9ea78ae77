#!/usr/bin/python3
"""Density profile of a sound_wave run: delta rho / rho_bar of the first and last snapshot against
the linear acoustic solution A cos(k (x - Cs t)) (standing: A cos(k x) cos(k Cs t)), k = 2 pi / L.

usage: plot_density.py RESULT_DIR OUT.png
"""
import glob
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def load(path):
    with h5py.File(path, "r") as f:
        x = f["position"][:, 0]
        rho = f["density"][:]
        run = f["run"].attrs
        return {
            "t": float(f.attrs["time"]),
            "x": x,
            "rho": rho,
            "A": float(run["scene_parameters.amplitude"]),
            "cs": float(run["cs"]),
            "L": float(np.atleast_1d(run["box_length"])[0]),
            "standing": float(run["scene_parameters.standing"]) != 0,
            "p0": float(run["scene_parameters.p0"]),
            "method": run["method"].decode() if isinstance(run["method"], bytes) else str(run["method"]),
            "interp": run["interpolation"].decode() if isinstance(run["interpolation"], bytes) else str(run["interpolation"]),
        }


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    files = sorted(glob.glob(os.path.join(sys.argv[1], "snapshot_*.h5")))
    if not files:
        sys.exit("no snapshot_*.h5 in " + sys.argv[1])
    fig, ax = plt.subplots(figsize=(7, 4))
    for path, style in ((files[0], "o"), (files[-1], "s")):
        s = load(path)
        order = np.argsort(s["x"])
        x, rho = s["x"][order], s["rho"][order]
        k = 2 * np.pi / s["L"]
        xs = np.linspace(0, s["L"], 400)
        if s["standing"]:
            exact = s["A"] * np.cos(k * xs) * np.cos(k * s["cs"] * s["t"])
        else:
            exact = s["A"] * np.cos(k * (xs - s["cs"] * s["t"]))
        rel = rho / rho.mean() - 1
        ax.plot(x, rel, style, ms=3, label=f"SPH, t = {s['t']:.3g}")
        ax.plot(xs, exact, "-", lw=1, label=f"linear theory, t = {s['t']:.3g}")
    ax.set_xlabel("x")
    ax.set_ylabel(r"$\delta\rho / \bar\rho$")
    ax.set_title(f"sound wave, P0 = {s['p0']} rho Cs^2, {s['method']} / {s['interp']}")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=120)
    print("wrote", sys.argv[2])


if __name__ == "__main__":
    main()
