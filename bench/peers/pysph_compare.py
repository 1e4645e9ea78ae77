#!/usr/bin/python3
"""Side-by-side comparison of gsph with PySPH (Debian python3-pysph), measured in one run.

Plate: PySPH's Gray-Monaghan-Swift oscillating plate (pysph.examples.solid_mech.oscillating_plate,
standard SPH with artificial stress, cubic spline, h = 1.3 dx, fixed dt = 1e-5) against gsph's 2-D
plane-strain plate at the same spacing dx = H/10 = 0.002, the same V_f and end time. Both periods
come from the zero crossings of the tip displacement (the same rule as gsph's
periodFromZeroCrossings), the error against the thin-plate value of docs/equations.md §9.

Wave: PySPH's 1-D acoustic wave (pysph.examples.gas_dynamics.acoustic_wave, GSPH scheme, ideal
gas gamma = 1.4, P0 = 1, rho0 = 1.4, c = 1, relative amplitude 1e-6/1.4) against gsph's sound wave
at the same P0/(rho c^2) = 1/1.4 > 0, N, relative amplitude and end time: L2 error of
rho/rho_bar - 1 against the linear travelling wave, over the amplitude.

CPU seconds: time.process_time() of this process around PySPH's solve (all threads; PySPH's
Cython compilation in setup is reported apart), and gsph_study's CLOCK_PROCESS_CPUTIME_ID.
Both codes run single-threaded (PySPH --no-openmp, gsph --threads 1).

Usage: /usr/bin/python3 bench/peers/pysph_compare.py --study build-study/bench/study/gsph_study
           --out bench/peers/results [--plate-tf 0.3] [--vf 0.05] [--wave-n 256] [--wave-tf 5]
           [--gsph-plate-n 4,6,8,10] [--skip-plate] [--skip-wave]
"""
import argparse
import csv
import io
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np


def zero_crossing_period(t, y):
    """T = 2 (t_last - t0) / n over the n zero crossings after t0 (sign from the second sample on)."""
    crossings, last = 0, 0.0
    for i in range(2, len(t)):
        if (y[i - 1] > 0) != (y[i] > 0):
            tc = t[i - 1] + (t[i] - t[i - 1]) * y[i - 1] / (y[i - 1] - y[i])
            crossings += 1
            last = tc
    return 2.0 * (last - t[0]) / crossings if crossings else 0.0


def thin_plate_period(E=2e6, H=0.02, rho0=1000.0, nu=0.3975, L=0.2):
    k = 1.875 / L
    return 2 * math.pi / math.sqrt(E * H * H * k ** 4 / (12 * rho0 * (1 - nu * nu)))


def run_pysph_plate(tf, vf, workdir):
    from pysph.examples.solid_mech.oscillating_plate import OscillatingPlate

    class Plate(OscillatingPlate):
        def initialize(self):
            super().initialize()
            self.Vf = vf
            self.tf = tf
            self.tip_t, self.tip_y = [], []

        def post_step(self, solver):
            pa = self.particles[0]
            self.tip_t.append(solver.t)
            self.tip_y.append(float(pa.y[pa.amplitude_idx[0]]))

    app = Plate(fname="pysph_plate", output_dir=os.path.join(workdir, "pysph_plate"))
    c0 = time.process_time()
    app.setup(["--no-openmp", "--disable-output", "-q", "--tf", str(tf)])
    c1 = time.process_time()
    w1 = time.perf_counter()
    pa = app.particles[0]
    y0 = float(pa.y[pa.amplitude_idx[0]])
    app.solve()
    cpu = time.process_time() - c1
    wall = time.perf_counter() - w1
    t = [0.0] + app.tip_t
    y = [0.0] + [v - y0 for v in app.tip_y]
    steps = len(app.tip_t)
    n = sum(p.get_number_of_particles() for p in app.particles)
    T = zero_crossing_period(t, y)
    Ta = thin_plate_period()
    return {
        "code": "pysph", "scheme": "ElasticSolidsScheme (standard SPH + artificial stress, cubic spline, h=1.3dx)",
        "dx": 0.002, "particles": n, "plate_particles": int(pa.get_number_of_particles()), "steps": steps,
        "t_end": t[-1], "vf": vf, "cpu_s": cpu, "wall_s": wall, "setup_cpu_s": c1 - c0,
        "period": T, "period_analytic": Ta, "period_error": abs(T / Ta - 1) if T > 0 else None,
        "tip_amplitude": float(np.max(np.abs(y))),
        "particle_steps_per_cpu_s": n * steps / cpu,
    }, np.array([t, y]).T


def run_pysph_wave(n, tf, amplitude, workdir):
    from pysph.examples.gas_dynamics.acoustic_wave import AcousticWave

    class Wave(AcousticWave):
        def initialize(self):
            super().initialize()
            self.tf = tf
            self.delta_rho = amplitude * self.rho_0

    app = Wave(fname="pysph_wave", output_dir=os.path.join(workdir, "pysph_wave"))
    c0 = time.process_time()
    app.setup(["--no-openmp", "--disable-output", "-q", "--nparticles", str(n), "--tf", str(tf)])
    c1 = time.process_time()
    w1 = time.perf_counter()
    app.solve()
    cpu = time.process_time() - c1
    wall = time.perf_counter() - w1
    pa = app.particles[0]
    x, rho = np.array(pa.x), np.array(pa.rho)
    t = app.solver.t
    A = app.delta_rho / app.rho_0
    rho_bar = rho.mean()
    # Travelling to +x: delta rho(x, t) = delta_rho sin(k (x - c t)), k = -2 pi / L (the example's sign).
    lin = A * np.sin(app.k * (x - app.c_0 * t))
    l2 = math.sqrt(np.mean((rho / rho_bar - 1 - lin) ** 2)) / A
    steps = app.solver.count
    return {
        "code": "pysph", "scheme": "GSPHScheme (Godunov SPH, rsolver=7, interpolation=1)",
        "particles": n, "steps": int(steps), "t_end": float(t), "relative_amplitude": A,
        "p0_over_rho_c2": app.p_0 / (app.rho_0 * app.c_0 ** 2),
        "cpu_s": cpu, "wall_s": wall, "setup_cpu_s": c1 - c0, "l2_error": l2,
        "particle_steps_per_cpu_s": n * steps / cpu,
    }


def run_gsph(study, args, tip=None):
    cmd = [study, "run", "--threads", "1"] + args
    if tip:
        cmd += ["--tip", tip]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    row = next(csv.DictReader(io.StringIO(out)))
    return row


def gsph_plate_row(row, vf):
    T = float(row["period"])
    Ta = float(row["period_analytic"])
    return {
        "code": "gsph", "method": row["method"], "resolution": int(row["resolution"]), "dx": float(row["dx"]),
        "particles": int(row["particles"]), "steps": int(row["steps"]), "t_end": float(row["t_reached"]),
        "vf": vf, "cpu_s": float(row["cpu_s"]), "wall_s": float(row["wall_s"]), "outcome": row["outcome"],
        "period": T, "period_analytic": Ta, "period_error": abs(T / Ta - 1) if T > 0 else None,
        "tip_amplitude": float(row["tip_amplitude"]), "bond_stretch": float(row["bond_stretch"]),
        "particle_steps_per_cpu_s": float(row["particle_steps_per_cpu_s"]),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--study", required=True, help="path of the gsph_study program")
    ap.add_argument("--out", required=True)
    ap.add_argument("--plate-tf", type=float, default=0.3)
    ap.add_argument("--vf", type=float, default=0.05)
    ap.add_argument("--gsph-plate-n", default="4,6,8,10", help="gsph resolutions (particles across H)")
    ap.add_argument("--gsph-methods", default="godunov_auto_riemann,artificial_stress")
    ap.add_argument("--gsph-gradient-corrections", default="",
                    help="comma-separated plate gradient_correction values to run for each method (default: the scene's)")
    ap.add_argument("--wave-n", type=int, default=256)
    ap.add_argument("--wave-tf", type=float, default=5.0)
    ap.add_argument("--wave-amplitude", type=float, default=1e-6 / 1.4,
                    help="relative amplitude of both waves (PySPH's example: 1e-6/1.4; its GSPH run turns noisy at 1e-4)")
    ap.add_argument("--wave-kappa", type=float, default=5.0,
                    help="gsph truncation (kappa = 3 or 4 with h = dx puts lattice neighbours on the cut-off)")
    ap.add_argument("--wave-methods", default="godunov_auto_mean,godunov_auto_riemann")
    ap.add_argument("--skip-plate", action="store_true")
    ap.add_argument("--skip-wave", action="store_true")
    ap.add_argument("--reuse-pysph-plate", action="store_true",
                    help="take PySPH's plate result from the existing JSON instead of rerunning it (about 4 CPU minutes)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    work = tempfile.mkdtemp(prefix="gsph_peers_")
    path = os.path.join(a.out, "pysph_compare.json")
    res = {}
    if os.path.exists(path):  # a part skipped now keeps its last result
        with open(path) as f:
            res = json.load(f)
    res["python"] = sys.version.split()[0]
    import pysph
    res["pysph_version"] = pysph.__version__

    if not a.skip_wave:
        A = a.wave_amplitude
        pw = run_pysph_wave(a.wave_n, a.wave_tf, A, work)
        gs = []
        for m in a.wave_methods.split(","):
            gw = run_gsph(a.study, ["--scene", "wave", "--method", m, "--n", str(a.wave_n), "--kappa", repr(a.wave_kappa),
                                    "--p0", repr(1 / 1.4), "--amplitude", repr(A), "--noise", "0", "--tend", repr(a.wave_tf)])
            # l2_error_end: at the end time, where PySPH's error is taken.
            g = {"code": "gsph", "method": gw["method"], "kappa": a.wave_kappa, "particles": int(gw["particles"]),
                 "steps": int(gw["steps"]), "t_end": float(gw["t_reached"]), "cpu_s": float(gw["cpu_s"]),
                 "wall_s": float(gw["wall_s"]), "outcome": gw["outcome"], "l2_error": float(gw["l2_error_end"]),
                 "particle_steps_per_cpu_s": float(gw["particle_steps_per_cpu_s"])}
            g["cpu_ratio_gsph_over_pysph"] = g["cpu_s"] / pw["cpu_s"]
            g["particle_steps_per_cpu_s_ratio_gsph_over_pysph"] = g["particle_steps_per_cpu_s"] / pw["particle_steps_per_cpu_s"]
            gs.append(g)
        res["wave"] = {"pysph": pw, "gsph": gs}
        print(json.dumps(res["wave"], indent=1), flush=True)

    if not a.skip_plate:
        if a.reuse_pysph_plate and "plate" in res:
            pp = res["plate"]["pysph"]  # measured by an earlier invocation (noted in the output)
            pp["reused_from_earlier_invocation"] = True
        else:
            pp, tip = run_pysph_plate(a.plate_tf, a.vf, work)
            np.savetxt(os.path.join(a.out, "pysph_plate_tip.csv"), tip, delimiter=",", header="t,tip", comments="")
        print(json.dumps(pp, indent=1), flush=True)
        runs = []
        corrections = [c for c in a.gsph_gradient_corrections.split(",") if c] or [None]
        labels = []
        for m0 in a.gsph_methods.split(","):
            for g in corrections:
                m = m0 if g is None else f"{m0}_g{g}"
                labels.append(m)
                for n in [int(v) for v in a.gsph_plate_n.split(",")]:
                    tip = os.path.join(a.out, f"gsph_plate_tip_{m}_n{n}.csv")
                    args = ["--scene", "plate2d", "--method", m0, "--n", str(n), "--vf", repr(a.vf), "--tend", repr(a.plate_tf)]
                    if g is not None:
                        args += ["--gradient-correction", g]
                    row = gsph_plate_row(run_gsph(a.study, args, tip), a.vf)
                    row["method"] = m
                    row["gradient_correction"] = "scene default" if g is None else int(g)
                    runs.append(row)
                    print(json.dumps(runs[-1]), flush=True)
        same = [r for r in runs if abs(r["dx"] - 0.002) < 1e-12]
        ratios = {}
        for m in labels:
            mine = [r for r in runs if r["method"] == m]
            # Cheapest gsph run whose period error is at most PySPH's.
            ok = [r for r in mine if r["period_error"] is not None and pp["period_error"] is not None
                  and r["period_error"] <= pp["period_error"] and r["outcome"] == "completed"]
            ent = {}
            if ok:
                best = min(ok, key=lambda r: r["cpu_s"])
                ent["cpu_to_reach_pysph_period_error_ratio"] = best["cpu_s"] / pp["cpu_s"]
                ent["cheapest_run_reaching_it"] = {"resolution": best["resolution"], "cpu_s": best["cpu_s"],
                                                   "period_error": best["period_error"]}
            else:
                ent["cpu_to_reach_pysph_period_error_ratio"] = None
            s = [r for r in same if r["method"] == m]
            if s:
                ent["particle_steps_per_cpu_s_ratio_same_dx"] = s[0]["particle_steps_per_cpu_s"] / pp["particle_steps_per_cpu_s"]
                ent["cpu_ratio_same_dx"] = s[0]["cpu_s"] / pp["cpu_s"]
            ratios[m] = ent
        res["plate"] = {"pysph": pp, "gsph": runs, "ratios": ratios}
    with open(path, "w") as f:
        json.dump(res, f, indent=1)
    print("wrote", path)


if __name__ == "__main__":
    main()
