#!/usr/bin/python3
"""Writes seed inputs for fuzz_ic_hdf5 (encoding in fuzz_ic_hdf5.cpp): valid 1-D, 2-D, 3-D and
elastic initial-condition files, so the fuzzer starts from inputs that pass the loader."""
import os
import struct
import sys

NAMES = ["position", "mass", "velocity", "ids", "fixed", "stress_deviatoric", "density",
         "dimension", "h", "cs", "rho0_eos", "dx", "box_lower", "box_length", "box_periodic",
         "continuity_density", "youngs_modulus", "poisson_ratio", "rho0", "run"]


def val(x):
    m = 32 + 16 * x
    if m == int(m) and 0 <= m < 224:
        return bytes([int(m)])
    return bytes([255]) + struct.pack(">d", x)


def item(where, name, dims, values, typ=0):
    out = bytes([where, NAMES.index(name), len(dims)]) + bytes(dims) + bytes([typ])
    return out + b"".join(val(v) for v in values)


def lattice(d, n):
    pts = []
    for i in range(n ** d):
        idx = [(i // n ** k) % n for k in range(d)]
        pts.append([(j + 0.5) / n for j in reversed(idx)])
    return pts


def seed(d, n, elastic=False, periodic=False, flags=2):
    pts = lattice(d, n)
    N = len(pts)
    dx = 1.0 / n
    b = bytes([d, flags])  # flags 2: godunov, linear (0: auto)
    b += item(1, "dimension", [], [d])
    b += item(0, "position", [N, d] if d > 1 else [N], [x for p in pts for x in p])
    b += item(0, "mass", [N], [dx ** d] * N)
    b += item(0, "velocity", [N, d] if d > 1 else [N], [0.0] * (N * d))
    b += item(0, "ids", [N], list(range(N)), typ=3)
    b += item(1, "h", [], [dx])
    b += item(1, "cs", [], [1.0])
    b += item(2, "rho0_eos", [], [1.0])
    if periodic:
        b += item(1, "box_lower", [d], [0.0] * d)
        b += item(1, "box_length", [d], [1.0] * d)
        b += item(1, "box_periodic", [d], [1.0] * d, typ=2)
    if elastic:
        b += item(0, "stress_deviatoric", [N, d, d], [0.0] * (N * d * d))
        b += item(2, "youngs_modulus", [], [2.0])
        b += item(2, "poisson_ratio", [], [0.25])
        b += item(1, "continuity_density", [], [1.0])
        b += item(0, "fixed", [N], [1.0 if i == 0 else 0.0 for i in range(N)], typ=2)
    return b


def main(out):
    os.makedirs(out, exist_ok=True)
    seeds = {"seed_1d": seed(1, 8), "seed_1d_periodic": seed(1, 8, periodic=True), "seed_2d": seed(2, 4),
             "seed_2d_elastic": seed(2, 4, elastic=True), "seed_3d_periodic": seed(3, 3, periodic=True),
             "seed_2d_auto": seed(2, 4, flags=0), "seed_2d_standard": seed(2, 4, flags=8 | 1)}
    for name, data in seeds.items():
        with open(os.path.join(out, name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "corpus", "ic_hdf5"))
