#!/usr/bin/env python3
"""A user's own body through the service: a 2-D elastic disc built with h5py, uploaded, run,
watched and plotted with matplotlib.

The disc (radius R, square lattice of spacing dx, plane strain) starts in a radial breathing
motion v = v0 r / R: it expands into tension (negative pressure), then swings back. The script
uploads it (gsph upload's RPC), submits an initial_conditions job, prints the progress events,
fetches the snapshots and writes disc.png: the final particles coloured by pressure and the
disc's mean radius and kinetic energy (from the snapshots) against time.

    PYTHONPATH=build/release/clients/python /usr/bin/python3 examples/python/elastic_disc.py \
        --server 127.0.0.1:50051 --out disc-results
"""
import argparse
import glob
import os
import sys

import h5py
import numpy as np


def build_disc(path, radius=0.05, dx=0.005, rho0=1000.0, youngs=2.0e6, poisson=0.3, v0=1.0):
    """Writes the initial_conditions file (docs/initial_conditions.md); returns the particle count."""
    n = int(np.ceil(radius / dx)) + 1
    g = (np.arange(-n, n + 1) + 0.5) * dx
    x = np.stack(np.meshgrid(g, g, indexing="ij"), -1).reshape(-1, 2)
    x = x[np.hypot(x[:, 0], x[:, 1]) < radius]
    bulk = youngs / (3.0 * (1.0 - 2.0 * poisson))
    with h5py.File(path, "w") as f:
        f.attrs["dimension"] = 2
        f["position"] = x
        f["velocity"] = v0 * x / radius  # radial breathing
        f["mass"] = np.full(len(x), rho0 * dx * dx)
        f["stress_deviatoric"] = np.zeros((len(x), 2, 2))  # present: an elastic solid
        f.attrs.update(h=dx, dx=dx, cs=np.sqrt(bulk / rho0), rho0_eos=rho0, rho0=rho0,
                       youngs_modulus=youngs, poisson_ratio=poisson)
    return len(x)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--server", default=os.environ.get("GSPH_SERVER", "127.0.0.1:50051"))
    p.add_argument("--token", default=None, help="bearer token (default $GSPH_TOKEN)")
    p.add_argument("--out", default="disc-results", help="folder for the body, the snapshots and disc.png")
    p.add_argument("--dx", type=float, default=0.005, help="particle spacing (radius 0.05)")
    p.add_argument("--t-end", type=float, default=4e-3, help="simulated seconds")
    args = p.parse_args(argv)

    from gsph_client import Client, job_state_name

    os.makedirs(args.out, exist_ok=True)
    body = os.path.join(args.out, "disc.h5")
    count = build_disc(body, dx=args.dx)
    print(f"built {body}: {count} particles")

    def on_event(ev):
        kind = ev.WhichOneof("event")
        if kind == "progress":
            d = ev.progress.diagnostics
            print(f"  step {ev.progress.step:5d}  t = {ev.progress.t:.3e}  E_kin = {d.kinetic_energy:.4e}")
        elif kind == "job":
            print(f"  {ev.job.id}: {job_state_name(ev.job.state)}")

    with Client(args.server, token=args.token) as c:
        stored = c.upload(body)
        print(f"uploaded as {stored.id} ({stored.particle_count} particles, {stored.dimension}-D)")
        spec = {"scene": "initial_conditions", "dimension": 2, "inputFile": stored.id,
                "scheme": {"method": "godunov", "interpolation": "auto"},
                "tEnd": args.t_end, "outputInterval": args.t_end / 20}
        job, files = c.run(spec, args.out, callback=on_event)
    print(f"{job.id} {job.step} steps to t = {job.t:.3e}; {len(files)} files in {args.out}")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    snaps = sorted(glob.glob(os.path.join(args.out, "snapshot_*.h5")))
    times, radius, kinetic = [], [], []
    for s in snaps:
        with h5py.File(s, "r") as f:
            x, v, m = f["position"][...], f["velocity"][...], f["mass"][...]
            times.append(f.attrs["time"])
            radius.append(np.mean(np.hypot(x[:, 0], x[:, 1])))
            kinetic.append(0.5 * np.sum(m * np.sum(v * v, axis=1)))
    with h5py.File(snaps[-1], "r") as f:
        x, pressure, t_last = f["position"][...], f["pressure"][...], f.attrs["time"]
    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(10, 4.2))
    sc = ax0.scatter(x[:, 0], x[:, 1], c=pressure, s=6, cmap="coolwarm")
    ax0.set_aspect("equal")
    ax0.set_title(f"t = {t_last:.2e} s: pressure")
    fig.colorbar(sc, ax=ax0, label="P [Pa]")
    ax1.plot(np.array(times) * 1e3, np.array(radius) / radius[0], "o-", label="mean radius / initial")
    ax1.set_xlabel("t [ms]")
    ax1.set_ylabel("mean radius / initial")
    ax2 = ax1.twinx()
    ax2.plot(np.array(times) * 1e3, kinetic, "r.-", lw=1, label="kinetic energy")
    ax2.set_ylabel("kinetic energy [J/m]", color="r")
    ax1.set_title("breathing disc")
    fig.tight_layout()
    png = os.path.join(args.out, "disc.png")
    fig.savefig(png, dpi=110)
    print(f"plot: {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
