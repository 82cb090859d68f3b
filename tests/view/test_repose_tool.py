"""tools/repose.py on run files of known slope (not runs of the simulator: the tool's geometry is
under test): grains of radius 5 mm stacked on a square lattice of 1 cm under a surface
h(x) = h0 - x tan(theta) (a wedge of angle theta, crest at x = 0, toe on a glued layer at
z = 5 mm), for theta = 20, 30 and 38 deg, in a strip 4 cm wide periodic in y, over 10 snapshots.
The highest grain top per 1 cm bin then follows the wedge's line within one lattice step, so
the fitted angle must come out within 1.5 deg (the staircase of the lattice), with no change
over the run.
Usage: test_repose_tool.py SOURCE_DIR WORK_DIR
"""
import json
import math
import os
import subprocess
import sys

import h5py
import numpy as np

src, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
r = 0.005
for theta in (20.0, 30.0, 38.0):
    t = math.tan(math.radians(theta))
    h0 = 0.15
    pts = [[x, y, r] for x in np.arange(0.005, 0.5, 0.01) for y in np.arange(-0.015, 0.02, 0.01)]
    glued = len(pts)
    for x in np.arange(0.005, 0.5, 0.01):
        top = h0 - x * t
        for y in np.arange(-0.015, 0.02, 0.01):
            z = 0.015
            while z + r <= top:
                pts.append([x, y, z])
                z += 0.01
    x = np.array(pts)
    path = os.path.join(work, f"wedge_{theta:.0f}.h5")
    with h5py.File(path, "w") as f:
        f["scenario"] = np.bytes_("""
[simulation]
gravity = [0.0, 0.0, -9.81]
[periodic]
y = [-0.02, 0.02]
[grains]
fixed_below = 0.0075
""")
        f["snapshots/position"] = np.repeat(x[None, :, :], 10, axis=0)
        f["snapshots/time"] = np.linspace(0.0, 1.0, 10)
        f["grains/radius"] = np.full(len(x), r)
    fit = os.path.join(work, f"wedge_{theta:.0f}.json")
    out = subprocess.run(["/usr/bin/python3", os.path.join(src, "tools/repose.py"), path, "--json",
                          fit, "--plot", os.path.join(work, f"wedge_{theta:.0f}.png")],
                         capture_output=True, text=True)
    print(out.stdout, out.stderr)
    assert out.returncode == 0, out.returncode
    res = json.load(open(fit))
    assert abs(res["angle_deg"] - theta) < 1.5, (res["angle_deg"], theta)
    assert res["angle_change_last_quarter_deg"] == 0.0, res["angle_change_last_quarter_deg"]
print("ok: 20, 30 and 38 deg wedges")
