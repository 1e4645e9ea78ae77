#!/usr/bin/python3
"""Where a step's time goes, per pass: `perf record` of `gsphd run SPEC` (one thread) and the
samples grouped by pass from the symbol names (current and earlier engine layouts).

  profile_passes.py BUILD SPEC.json [--label NAME]

Prints one line per pass with its share of the samples; perf must be installed (linux-perf)."""
import argparse
import collections
import os
import re
import subprocess
import sys
import tempfile

# (pass, pattern on the demangled symbol), first match wins.
PASSES = [
    ("pair state (P*, V2, F; fluids and solids)", r"computeSolidPairState|fillPairCache|godunovSolidScalars|"
     r"computeFluidPairScalars|godunovPairScalar|godunovPairAcceleration|godunovPairState|standardPair|"
     r"interfacePressure|riemannLogDensity|shockCurve|V2Cubic|V2Quintic"),
    ("solid rates (L, dS/dt, drho/dt)", r"computeSolidRates|jaumannStressRate|CorrectedGradient|FullPivLU|triangular_solve|rcond_|partial_lu|inverse"),
    ("solid accelerations", r"computeSolidAccelerations|computeSolidForces|shearDampingAcceleration|godunovSolidPairTerm"),
    ("clamp ghosts", r"ClampGhost|bilinearInterpolationWeights|updateGhostStencils|setGhostVelocities"),
    ("fluid gather", r"gatherFluidAccelerations|gatherAccelerations|computeGodunov|computeStandard"),
    ("density and derivatives", r"densityAt|computeDensity"),
    ("neighbour lists", r"NeighborList|__introsort|__insertion_sort|forEachCandidate"),
    ("stability probe at start", r"evaluateTargets|dispersion|Dispersion|stabilityTable|StabilityTable"),
    ("exp / log (libm)", r"__ieee754_exp|__ieee754_log|^exp|^log|expm1|__expm1"),
    ("memory (malloc, page faults, memset)", r"malloc|free|memset|memcpy|memmove|page_fault|clear_page|pvm_irq"),
    ("time step loop", r"Simulation<.>::advance|diagnostics|firstNonFinite"),
    ("HDF5 output", r"H5|hdf5"),
]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("spec")
    ap.add_argument("--label", default="")
    o = ap.parse_args()
    with tempfile.TemporaryDirectory() as work:
        data = os.path.join(work, "perf.data")
        subprocess.run(["perf", "record", "-q", "-o", data, os.path.join(o.build, "server", "gsphd"), "run", o.spec,
                        "-o", os.path.join(work, "out"), "--threads", "1"], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        rep = subprocess.run(["perf", "report", "-i", data, "--no-children", "--sort", "symbol", "--stdio"],
                             capture_output=True, text=True).stdout
    shares = collections.Counter()
    for line in rep.splitlines():
        m = re.match(r"\s*([\d.]+)%\s+\[[.k]\]\s+(.*)", line)
        if not m:
            continue
        share, sym = float(m.group(1)), m.group(2).strip()
        # The pass a generic pair loop runs for is its template argument; elsewhere the function
        # name (before its parameter list) decides.
        if re.match(r"gsph::(forEachPairOf|fillPairEntries)", sym):
            inner = re.search(r"compute\w+", sym)
            sym = inner.group(0) if inner else sym
        else:
            sym = sym.split("(")[0]
        for name, pat in PASSES:
            if re.search(pat, sym):
                shares[name] += share
                break
        else:
            shares["other"] += share
    print(f"# {o.label or o.build}: {o.spec}")
    for name, _ in PASSES + [("other", "")]:
        if shares[name] >= 0.05:
            print(f"  {name:40s} {shares[name]:6.1f} %")


if __name__ == "__main__":
    sys.exit(main())
