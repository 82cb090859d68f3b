#!/usr/bin/env python3
"""How a bed rests: contacts per grain, grains without contact and their gaps, overlaps, speeds.

  /usr/bin/python3 tools/bed_gaps.py out/beds/tagsam_bed.h5 [more checkpoints ...]

Reads a saved bed or a checkpoint (grains/position, radius, velocity, mass; regolith's HDF5
layout, docs/output.md) and counts grain-grain contacts geometrically (centre distance below the
two radii) plus contacts with a floor at z = 0. In a low-gravity bed the overlaps that carry the
weight are tiny (~1e-11 m at 2e-5 m/s^2), so grains touching to within that count as touching
or not by chance: the gaps of the grains without contact say how far they are from the bed.
"""
import sys

import h5py
import numpy as np
from scipy.spatial import cKDTree


def report(path):
    with h5py.File(path, "r") as f:
        g = f["grains"]
        x, r = g["position"][:], g["radius"][:]
        v, m = g["velocity"][:], g["mass"][:]
        t = f["time"][()] if "time" in f else float("nan")
    n = len(r)
    pairs = cKDTree(x).query_pairs(2 * r.max() * 1.01, output_type="ndarray")
    gap = np.linalg.norm(x[pairs[:, 0]] - x[pairs[:, 1]], axis=1) - r[pairs[:, 0]] - r[pairs[:, 1]]
    nearest = np.full(n, np.inf)  # each grain's smallest surface gap (negative: overlap)
    np.minimum.at(nearest, pairs[:, 0], gap)
    np.minimum.at(nearest, pairs[:, 1], gap)
    nearest = np.minimum(nearest, x[:, 2] - r)
    contacts = np.zeros(n, int)
    np.add.at(contacts, pairs[gap < 0, 0], 1)
    np.add.at(contacts, pairs[gap < 0, 1], 1)
    contacts += x[:, 2] - r < 0
    speed = np.linalg.norm(v, axis=1)
    print(f"{path} (t = {t:g} s): {n} grains, {contacts.mean():.2f} contacts per grain, "
          f"{np.mean(contacts == 0):.3f} without contact")
    free = nearest[contacts == 0]
    if len(free):
        print(f"  gaps of grains without contact, m: median {np.median(free):.3g}, "
              f"90% {np.percentile(free, 90):.3g}, max {free.max():.3g}")
    overlap = -gap[gap < 0]
    if len(overlap):
        print(f"  overlaps, m: median {np.median(overlap):.3g}, max {overlap.max():.3g}")
    print(f"  kinetic energy {np.mean(0.5 * m * speed**2):.3g} J per grain (translational), "
          f"largest speed {speed.max():.3g} m/s, mean height {x[:, 2].mean():.7f} m")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for p in sys.argv[1:]:
        report(p)
