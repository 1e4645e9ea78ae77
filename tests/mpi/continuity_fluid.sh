#!/usr/bin/env bash
# A Godunov fluid with a continuity density (the initial_conditions scene, docs/initial_conditions.md):
# a perturbed, periodic 2-D lattice in tension with random velocities, written by h5py, then
# tests/mpi/bit_identity.sh on R ranks (the rhoEvolved of the halo comes from its owners between
# the step's two evaluations; docs/scaling.md).
#   tests/mpi/continuity_fluid.sh BUILD MPIEXEC RANKS [bit_identity.sh options...]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="$1" mpiexec="$2" ranks="$3"; shift 3
dir="$build/tests/mpi/continuity_fluid_input"
mkdir -p "$dir"
/usr/bin/python3 - "$dir/lattice.h5" <<'PY'
import sys
import h5py, numpy as np
n, dx = 40, 0.025
rng = np.random.default_rng(7)
g = np.stack(np.meshgrid(np.arange(n), np.arange(n), indexing="ij"), -1).reshape(-1, 2)
x = (g + 0.5 + rng.uniform(-0.05, 0.05, g.shape)) * dx
with h5py.File(sys.argv[1], "w") as f:
    f.attrs["dimension"] = 2
    f["position"] = x
    f["mass"] = np.full(len(x), dx * dx)
    f["velocity"] = rng.uniform(-0.2, 0.2, x.shape)
    f["density"] = np.full(len(x), 0.9)  # P = Cs^2 (rho - rho0_eos) < 0
    f.attrs.update(h=dx, cs=1.0, rho0_eos=1.0, dx=dx, continuity_density=1,
                   box_lower=[0.0, 0.0], box_length=[n * dx, n * dx], box_periodic=[1, 1])
PY
spec="{\"scene\":\"initial_conditions\",\"inputFile\":\"$dir/lattice.h5\",\"scheme\":{\"method\":\"godunov\",\"interpolation\":\"auto\"},\"tEnd\":1.0}"
exec bash "$here/bit_identity.sh" "$build" "$mpiexec" "continuity_fluid_$ranks${NAME_SUFFIX:-}" "$spec" "$ranks" "$@"
