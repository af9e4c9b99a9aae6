#!/usr/bin/env python3
"""Checks that h5py reads a granjam packing file (docs/file-format.md).

Usage: test_h5py_reads.py PACKING.h5

The file is the one written by the C++ test packing_sample.write_for_h5py (a 3D packing with
contacts and the metadata mu = inf, seed, protocol, ...); see run_h5py_check.sh. Prints
"N passed, M failed" and exits with 1 when a check fails.
"""
import math
import sys

import h5py
import numpy as np

from check_tally import Tally

TALLY = Tally()
check = TALLY.check


def compare_values(f, values_path):
    grains, contacts, box = {}, [], None
    with open(values_path) as text:
        for line in text:
            kind, *fields = line.split()
            if kind == "box":
                box = np.array([float(v) for v in fields])
            elif kind == "grain":
                grains[int(fields[0])] = np.array([float(v) for v in fields[1:]])
            elif kind == "contact":
                contacts.append([float(v) for v in fields])
    check(box is not None and np.array_equal(f["box/lengths"][()], box), "box/lengths equal the writer's")
    ids = f["particles/id"][()]
    check(sorted(grains) == list(ids), "the file holds every grain of the writer, in id order")
    if sorted(grains) != list(ids):
        return
    ref = np.array([grains[int(i)] for i in ids])
    for name, cols in (("particles/position", slice(0, 3)), ("particles/radius", 3), ("particles/mass", 4),
                       ("particles/velocity", slice(5, 8)), ("particles/angular_velocity", slice(8, 11))):
        check(np.array_equal(f[name][()], ref[:, cols]), f"{name} equals the writer's values bit for bit")
    c = np.array(contacts)
    check(c.shape[0] == f["contacts/normal_force"].shape[0], "as many contacts as the writer's")
    if c.shape[0] != f["contacts/normal_force"].shape[0]:
        return
    check(np.array_equal(f["contacts/pairs"][()], c[:, 0:2].astype(np.uint32)), "contacts/pairs equal the writer's")
    check(np.array_equal(f["contacts/normal_force"][()], c[:, 2]), "contacts/normal_force equals the writer's")
    check(np.array_equal(f["contacts/tangential_force"][()], c[:, 3:6]), "contacts/tangential_force equals the writer's")
    check(np.array_equal(f["contacts/sliding"][()], c[:, 6].astype(np.uint8)), "contacts/sliding equals the writer's")
    check(np.any(c[:, 3:6] != 0.0) and np.any(ref[:, 5:11] != 0.0), "the compared forces and velocities are not all zero")


def main(path):
    with h5py.File(path, "r") as f:
        dim = f.attrs["dim"]
        check(isinstance(dim, (int, np.integer)) and int(dim) == 3, f"dim is an integer 3 (got {dim!r})")
        d = int(dim)
        n = f["particles/radius"].shape[0]
        check(n > 0, "there are grains")
        check(f["box/lengths"].shape == (d,), "box/lengths has shape (D,)")
        check(f["particles/position"].shape == (n, d), "particles/position has shape (N, D)")
        check(f["particles/velocity"].shape == (n, d), "particles/velocity has shape (N, D)")
        spin_shape = (n, 3) if d == 3 else (n,)
        check(f["particles/angular_velocity"].shape == spin_shape, "particles/angular_velocity shape")
        check(f["particles/mass"].shape == (n,), "particles/mass has shape (N,)")
        check(f["particles/id"].dtype == np.uint32, "particles/id is uint32")
        ids = f["particles/id"][()]
        check(np.all(np.diff(ids.astype(np.int64)) > 0), "ids strictly increasing")
        check(f["particles/position"].dtype == np.float64, "positions are float64")

        m = f["contacts/normal_force"].shape[0]
        check(m > 0, "there are contacts")
        pairs = f["contacts/pairs"][()]
        check(pairs.shape == (m, 2) and pairs.dtype == np.uint32, "contacts/pairs is (M, 2) uint32")
        check(np.all(pairs[:, 0] < pairs[:, 1]), "pairs have i < j")
        keys = pairs[:, 0].astype(np.int64) * (n + 1) + pairs[:, 1]
        check(np.all(np.diff(keys) > 0), "pairs sorted by (i, j)")
        check(f["contacts/tangential_force"].shape == (m, d), "contacts/tangential_force has shape (M, D)")
        sliding = f["contacts/sliding"]
        check(sliding.shape == (m,) and sliding.dtype == np.uint8, "contacts/sliding is (M,) uint8")

        # Contacts overlap according to the file's own positions and radii.
        x = f["particles/position"][()]
        r = f["particles/radius"][()]
        box = f["box/lengths"][()]
        dx = x[pairs[:, 1]] - x[pairs[:, 0]]
        dx -= box * np.round(dx / box)
        overlap = r[pairs[:, 0]] + r[pairs[:, 1]] - np.linalg.norm(dx, axis=1)
        check(np.all(overlap > 0), "every listed contact overlaps")
        fn = f["contacts/normal_force"][()]
        ft = np.linalg.norm(f["contacts/tangential_force"][()], axis=1)
        check(np.all(ft <= 0.3 * fn * (1 + 1e-9)), "Coulomb: |F_t| <= 0.3 F_n")

        # Every value, bit for bit, against the writer's own text dump (C++ %.17g, in the engine's
        # grain order with ids): the file order is the id order, the contacts are in file rows.
        compare_values(f, path + ".values.txt")

        mu = f.attrs["mu"]
        check(isinstance(mu, (float, np.floating)) and math.isinf(mu) and mu > 0, f"mu reads as float inf ({mu!r})")
        seed = f.attrs["seed"]
        check(isinstance(seed, (int, np.integer)) and int(seed) == 12345678901234, f"seed is an integer ({seed!r})")
        protocol = f.attrs["protocol"]
        check(isinstance(protocol, str) and protocol == "compress then relax", f"protocol is a str ({protocol!r})")
        unicode = f.attrs["unicode"]
        check(isinstance(unicode, str) and unicode == "µ = ∞, grains", f"unicode is a str ({unicode!r})")
        empty = f.attrs["empty"]
        check(isinstance(empty, str) and empty == "", f"empty is an empty str ({empty!r})")

    return TALLY.summary()


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print("usage: test_h5py_reads.py PACKING.h5", file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
