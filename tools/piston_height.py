#!/usr/bin/python3
"""Where scenarios/calibration/compression.toml's piston starts for a settled bed: 0.05 mm above
its highest grain top (m), printed for `--set "walls.3.point=[0.0, 0.0, Z]"`.

Usage: /usr/bin/python3 tools/piston_height.py BED.h5
"""
import sys

import h5py

with h5py.File(sys.argv[1], "r") as f:
    top = (f["grains/position"][:, 2] + f["grains/radius"][:]).max()
print(f"{top + 5e-5:.7f}")
