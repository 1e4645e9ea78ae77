#!/usr/bin/python3
"""PNG figures of the seed's two test problems from the CSV files of gsph_elastic_runs.

  /usr/bin/python3 tools/figures/elastic_figures.py DIR

DIR holds the outputs of tools/figures/run_elastic.sh. Writes into DIR:
  wave_profiles.png  density profiles (rho/rho_bar - 1) at the dumped times, one panel per run
                     (like the seed's Figs. 2 and 3), with the linear acoustic solution
  wave_noise.png     short-wavelength noise amplitude vs time for every wave run
  plate_tip.png      tip displacement and bond stretch (crack indicator) vs time for every plate run
  plate_<tag>.png    particles coloured by pressure at maximum bending (like the seed's Figs. 4, 5)
"""
import csv
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]} if rows else {}


def main(d):
    profiles = sorted(glob.glob(os.path.join(d, "*_profile_t*.csv")))
    tags = sorted({os.path.basename(p).split("_profile_t")[0] for p in profiles})
    if tags:
        fig, axes = plt.subplots(len(tags), 1, figsize=(7, 2.4 * len(tags)), squeeze=False)
        for ax, tag in zip(axes[:, 0], tags):
            for p in sorted(glob.glob(os.path.join(d, tag + "_profile_t*.csv"))):
                t = os.path.basename(p).split("_profile_t")[1][:-4]
                c = read(p)
                o = np.argsort(c["x"])
                ax.plot(c["x"][o], c["delta_rho"][o], ".-", ms=2, lw=0.6, label=f"t = {t}")
                ax.plot(c["x"][o], c["delta_linear"][o], "k:", lw=0.6)
            ax.set_title(tag, fontsize=8)
            ax.set_ylabel(r"$\rho/\bar\rho - 1$")
            ax.legend(fontsize=6)
        axes[-1, 0].set_xlabel("x")
        fig.tight_layout()
        fig.savefig(os.path.join(d, "wave_profiles.png"), dpi=120)
    series = sorted(glob.glob(os.path.join(d, "sound_wave*_series.csv")))
    if series:
        fig, ax = plt.subplots(figsize=(7, 4))
        for s in series:
            c = read(s)
            ax.semilogy(c["t"], c["noise"], label=os.path.basename(s)[:-11])
        ax.set_xlabel("t")
        ax.set_ylabel("noise amplitude (modes with wavelength < 4 dx)")
        ax.legend(fontsize=6)
        fig.tight_layout()
        fig.savefig(os.path.join(d, "wave_noise.png"), dpi=120)
    plates = sorted(glob.glob(os.path.join(d, "plate*_series.csv")))
    if plates:
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
        for s in plates:
            c = read(s)
            name = os.path.basename(s)[:-11]
            a1.plot(c["t"], c["tip"], label=name)
            a2.plot(c["t"], c["bond_stretch"], label=name)
        a1.set_ylabel("tip displacement [m]")
        a2.set_ylabel("max bond length / dx")
        a2.set_xlabel("t [s]")
        a1.legend(fontsize=6)
        fig.tight_layout()
        fig.savefig(os.path.join(d, "plate_tip.png"), dpi=120)
    for p in sorted(glob.glob(os.path.join(d, "plate*_max_bending.csv"))) + sorted(
            glob.glob(os.path.join(d, "plate*_crack.csv"))):
        c = read(p)
        fig, ax = plt.subplots(figsize=(7, 4))
        # In 3-D strips show one layer of the periodic width.
        y = c["y"]
        sel = np.isclose(y, y.min()) if np.ptp(y) > 0 else np.ones_like(y, bool)
        lim = np.percentile(np.abs(c["pressure"][sel]), 99) or 1.0
        sc = ax.scatter(c["x"][sel], c["z"][sel], c=c["pressure"][sel], s=4, cmap="coolwarm", vmin=-lim, vmax=lim)
        fig.colorbar(sc, ax=ax, label="pressure [Pa]")
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("thickness axis [m]")
        ax.set_title(os.path.basename(p)[:-4], fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(d, os.path.basename(p)[:-4] + ".png"), dpi=120)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
