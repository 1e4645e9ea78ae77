#!/usr/bin/python3
"""Pull-apart into tension (docs/riemann_study.md): runs the riemann_problem scene with
u_L = -u_R = -0.5 Cs, P0 = 0, position noise 1e-3 of the spacing, through `gsphd run` for
Godunov SPH `auto` (first- and second-order states) and standard SPH with and without Monaghan
viscosity, to t = 100 dx/Cs, and plots the short-wavelength noise against time and the density
at the end against the exact solution.

Noise (computed here from the snapshots, independently of the engine's riemannPlateauNoise):
RMS of (x_{q+1} - 2 x_q + x_{q-1}) / (x_{q+1} - x_{q-1}) over the particles in the uniform middle
state at least 3 h from the fans' tails (x = 1/2 -+ Cs t, u* = 0), over the same measure of the
whole initial lattice.

  bench/study/plot_pullapart.py BUILD OUTDIR [--n 400] [--u 0.5] [--eta 1] [--width W]

--width W smooths the velocity jumps by a tanh of width W dx (the scene's velocity_width).
"""
import argparse, json, math, os, subprocess, sys, tempfile
import h5py
import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

METHODS = [
    ("godunov_auto_first", {"method": "godunov", "interpolation": "auto", "interfacePressure": "riemann", "reconstruction": "first"}, "Godunov auto, first order"),
    ("godunov_auto_second", {"method": "godunov", "interpolation": "auto", "interfacePressure": "riemann", "reconstruction": "second"}, "Godunov auto, second order"),
    ("standard_visc", {"method": "standard", "artificialViscosity": True}, "standard SPH + viscosity"),
    ("standard", {"method": "standard"}, "standard SPH, no viscosity"),
]


def spacing_noise(x):
    x = np.sort(x)
    if len(x) < 3:
        return 0.0
    r = (x[2:] - 2 * x[1:-1] + x[:-2]) / (x[2:] - x[:-2])
    return float(np.sqrt(np.mean(r * r)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("out")
    ap.add_argument("--n", type=int, default=400)
    ap.add_argument("--samples", type=int, default=80)
    ap.add_argument("--u", type=float, default=0.5, help="u_R = -u_L in Cs")
    ap.add_argument("--eta", type=float, default=1.0, help="the scene's eta (h over the middle state's spacing)")
    ap.add_argument("--width", type=float, default=0.0, help="the scene's velocity_width (tanh profile, in dx; 0: sharp)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    tend = 100.0 / a.n
    rho_star = math.exp(-a.u)
    tag = f"n{a.n}_u{a.u:g}_eta{a.eta:g}" + (f"_w{a.width:g}" if a.width > 0 else "")
    series, finals, lines = {}, {}, []
    work = tempfile.mkdtemp(prefix="gsph-pullapart-")  # snapshots; only the figure and summary stay
    for name, scheme, label in METHODS:
        spec = {"scene": "riemann_problem", "dimension": 1,
                "sceneParameters": {"n": a.n, "rho_l": 1, "rho_r": 1, "u_l": -a.u, "u_r": a.u, "p0": 0, "noise": 1e-3,
                                    "eta": a.eta, "velocity_width": a.width},
                "scheme": scheme, "tEnd": tend, "outputInterval": tend / a.samples}
        path = os.path.join(work, f"{tag}_{name}.json")
        with open(path, "w") as f:
            json.dump(spec, f)
        run_dir = os.path.join(work, f"{tag}_{name}")
        subprocess.run([os.path.join(a.build, "server", "gsphd"), "run", path, "-o", run_dir], check=True,
                       stdout=subprocess.DEVNULL)
        files = sorted(f for f in os.listdir(run_dir) if f.endswith(".h5"))
        ts, noise, gaps = [], [], []
        noise0 = None
        for fn in files:
            with h5py.File(os.path.join(run_dir, fn)) as f:
                t = float(f.attrs["time"]); x = f["position"][:, 0]; rho = f["density"][:]
                ids = f["ids"][:]
                h = float(f["run"].attrs["h"])
            if noise0 is None:
                noise0 = spacing_noise(x)
            by_id = x[np.argsort(ids)]
            c = a.n // 2  # the first particle of the right half; its left neighbour is c - 1
            gaps.append((t * a.n, (by_id[c] - by_id[c - 1]) * a.n * rho_star))  # in middle-state spacings
            inside = np.abs(x - 0.5) < t - 3 * h
            if inside.sum() >= 16:
                ts.append(t * a.n); noise.append(spacing_noise(x[inside]) / noise0)
            finals[name] = (x, rho, t, h)
        series[name] = (np.array(ts), np.array(noise), np.array(gaps))
        lines.append(f"{tag} {name:22s} plateau noise/initial: max {max(noise):.3g}, at t_end {noise[-1]:.3g}; "
                     f"central gap at t_end {gaps[-1][1]:.3g} middle-state spacings")
        print(lines[-1])
    fig, ax = plt.subplots(1, 3, figsize=(17, 4.5))
    for name, _, label in METHODS:
        t, v, g = series[name]
        ax[0].semilogy(t, v, label=label)
        ax[2].semilogy(g[:, 0], g[:, 1], label=label)
    ax[2].set_xlabel("t Cs / dx"); ax[2].set_ylabel("gap of the two central particles / middle-state spacing")
    ax[2].set_title("central gap (1: no fracture)"); ax[2].legend(fontsize=8)
    ax[0].axhline(10, color="k", ls=":", lw=1)
    ax[0].set_xlabel("t Cs / dx"); ax[0].set_ylabel("plateau spacing noise / initial")
    ax[0].set_title(f"u = -+{a.u:g} Cs, n = {a.n}, eta = {a.eta:g}: middle-state noise", fontsize=10)
    ax[0].legend(fontsize=8)
    for name, _, label in METHODS:
        x, rho, t, h = finals[name]
        o = np.argsort(x)
        ax[1].plot(x[o], rho[o], lw=0.8, label=label)
    xs = np.linspace(0, 1, 2001)
    # exact centre problem (isothermal, u* = 0): fans from |xi| = 1 + u (head) to 1 (tail),
    # rho = exp(-(1 + u - |xi|)) in them, rho* = exp(-u) between
    xi = (xs - 0.5) / t
    ex = np.where(np.abs(xi) <= 1.0, rho_star, np.where(np.abs(xi) <= 1 + a.u, np.exp(-(1 + a.u - np.abs(xi))), 1.0))
    ax[1].plot(xs, ex, "k--", lw=1, label="exact (centre problem)")
    ax[1].set_xlim(0.5 - (1.5 + a.u) * t, 0.5 + (1.5 + a.u) * t)
    ax[1].set_xlabel("x"); ax[1].set_ylabel("rho"); ax[1].set_title(f"density at t = {t * a.n:.0f} dx/Cs")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    png = os.path.join(a.out, f"pullapart_{tag}.png")
    fig.savefig(png, dpi=100)
    with open(os.path.join(a.out, f"pullapart_{tag}.txt"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("wrote", png, "(snapshots in", work + ")")


if __name__ == "__main__":
    main()
