#!/usr/bin/python3
"""Packing fraction, bulk density and porosity of a settled bed in a run file.

Usage: /usr/bin/python3 tools/packing.py RUN.h5 [--skip D]

The packing fraction phi is the grains' volume inside a horizontal slab divided by the slab's
volume: each sphere's share is the exact volume of its cap or zone between the slab's planes,
pi (r^2 h - h^3 / 3) evaluated between them, so no grain is counted whole or not at all. The slab
runs from D grain diameters above the floor (default 2: the first layers are ordered by the
flat floor) to D diameters below the surface (the mean top of the highest 5% of the grains). The
horizontal area is the [periodic] box's (the run must be periodic in x and y: walls would add
their own ordered layers). Prints, for the last snapshot, phi, the bulk density phi rho (kg/m^3,
rho the density of the run's one material) and the porosity 1 - phi.
"""
import argparse
import math
import sys
import tomllib

import h5py
import numpy as np


def zone_volume(r, a, b):
    """Volume of a sphere of radius r (centre at 0) between heights a < b (m^3), vectorised."""
    a = np.clip(a, -r, r)
    b = np.clip(b, -r, r)
    f = lambda z: math.pi * (r * r * z - z ** 3 / 3)
    return f(b) - f(a)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run")
    ap.add_argument("--skip", type=float, default=2.0, help="grain diameters kept clear of the "
                    "floor and the surface (default 2)")
    a = ap.parse_args()
    with h5py.File(a.run, "r") as f:
        raw = f["scenario"][()]
        sc = tomllib.loads(raw.decode() if isinstance(raw, bytes) else raw)
        box = sc.get("periodic", {})
        if "x" not in box or "y" not in box:
            sys.exit("packing.py: the run is not periodic in x and y ([periodic] x, y)")
        area = (box["x"][1] - box["x"][0]) * (box["y"][1] - box["y"][0])
        x = f["snapshots/position"][-1]
        r = f["grains/radius"][:]
        mats = sc["materials"]
        if len(mats) != 1:
            sys.exit("packing.py: one material expected")
        rho = float(next(iter(mats.values()))["density"])
        floor = 0.0
        for w in sc.get("walls", []):
            if w.get("type") == "plane" and w.get("normal") == [0.0, 0.0, 1.0]:
                floor = w["point"][2]
    d = 2 * float(np.median(r))
    tops = np.sort(x[:, 2] + r)[::-1]
    surface = float(np.mean(tops[: max(1, len(tops) // 20)]))
    z1, z2 = floor + a.skip * d, surface - a.skip * d
    if z2 <= z1:
        sys.exit(f"packing.py: the bed ({surface - floor:.4f} m) is too shallow for the slab")
    v = zone_volume(r, z1 - x[:, 2], z2 - x[:, 2]).sum()
    phi = v / (area * (z2 - z1))
    print(f"{a.run}: packing fraction {phi:.4f} in the slab {z1:.4f}-{z2:.4f} m (bed surface "
          f"{surface:.4f} m); bulk density {phi * rho:.0f} kg/m^3 (grains {rho:.0f} kg/m^3); "
          f"porosity {1 - phi:.4f}")


if __name__ == "__main__":
    main()
