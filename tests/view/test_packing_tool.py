"""tools/packing.py on run files of known packing (not runs of the simulator: the tool's
geometry is under test): spheres of radius 5 mm on a simple cubic lattice of spacing 1 cm
(phi = pi/6 = 0.5236) and of spacing 1.5 cm (pi/6 / 1.5^3 = 0.1551), in a periodic box of
6 x 6 cm, 20 layers on a floor at z = 0. The slab (2 diameters clear of the floor and of the top)
then spans a whole number of layers in both (16 and 17), so the exact zone volumes the tool sums
give the lattice's packing exactly. The tool must print these to 4 decimals, and the bulk density
phi x 2700 kg/m^3.
Usage: test_packing_tool.py SOURCE_DIR WORK_DIR
"""
import math
import os
import re
import subprocess
import sys

import h5py
import numpy as np

src, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
for spacing in (0.01, 0.015):
    n = int(round(0.06 / spacing))
    g = (np.arange(n) + 0.5) * spacing - 0.03
    zs = 0.005 + spacing * np.arange(20)
    X, Y, Z = np.meshgrid(g, g, zs, indexing="ij")
    x = np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])
    path = os.path.join(work, f"lattice_{spacing}.h5")
    with h5py.File(path, "w") as f:
        f["scenario"] = np.bytes_("""
[materials.grain]
density = 2700.0
[periodic]
x = [-0.03, 0.03]
y = [-0.03, 0.03]
[[walls]]
name = "floor"
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
""")
        f["snapshots/position"] = x[None, :, :]
        f["grains/radius"] = np.full(len(x), 0.005)
    out = subprocess.run(["/usr/bin/python3", os.path.join(src, "tools/packing.py"), path],
                         capture_output=True, text=True)
    print(out.stdout, out.stderr)
    assert out.returncode == 0, out.returncode
    phi = float(re.search(r"packing fraction ([0-9.]+)", out.stdout)[1])
    rho = float(re.search(r"bulk density ([0-9.]+) kg", out.stdout)[1])
    want = math.pi / 6 * (0.01 / spacing) ** 3
    assert abs(phi - want) < 6e-5, (phi, want)
    assert abs(rho - want * 2700) < 1, (rho, want * 2700)
print("ok: pi/6 and pi/6 / 1.5^3")
