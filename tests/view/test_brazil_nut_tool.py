"""tools/brazil_nut.py on a run file whose answers are known by construction (not a run of the
simulator: the tool's arithmetic is under test). An intruder of 1.5 cm radius rises at exactly
0.2 cm per oscillation from 1.5 cm to 11.5 cm above a floor oscillating as in
scenarios/brazil_nut_walls.toml (A = 1 cm, omega = 93.9 rad/s, phase -pi/2), then stays; off
the zero phase it is 3 cm higher, so a tool that misses the phase reads a wrong height. Bed grains
drift by +1 mm along x per period at every height but those in the top half, which drift by
-1 mm (a made-up roll): the convection map must show both. The tool must report 0.2 cm/osc
(to the 5 decimals printed: 90% of the 10 cm rise in 45.0 oscillations), the final height 11.5 cm, and write its
PNGs and CSV.
Usage: test_brazil_nut_tool.py SOURCE_DIR WORK_DIR
"""
import math
import os
import subprocess
import sys

import h5py
import numpy as np

src, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
path = os.path.join(work, "bn_known.h5")
omega, A, phase, z0 = 93.9, 0.01, -math.pi / 2, 0.01
T = 2 * math.pi / omega
steps_per_period = 16736
dt = T / steps_per_period
n_osc = 120
scenario = f"""
[simulation]
name = "bn_known"
[timestep]
dt = {dt!r}
[[walls]]
name = "floor"
type = "plane"
point = [0.0, 0.0, {z0}]
normal = [0.0, 0.0, 1.0]
motion = {{ type = "oscillation", direction = [0.0, 0.0, 1.0], amplitude = {A}, angular_frequency = {omega}, phase = {phase!r} }}
"""
row_steps = 523  # T / 32
t = np.arange(0, n_osc * steps_per_period + 1, row_steps) * dt
k_of = (omega * t + phase + math.pi / 2) / (2 * math.pi)  # periods since t = T/4 minus 1/4
zero_phase = np.abs(np.remainder(omega * t + phase + 1e-9, 2 * math.pi) - 1e-9) < 1e-6
floor = z0 + A * np.sin(omega * t + phase)
k_int = np.floor((omega * t + phase) / (2 * math.pi) + 1e-9)  # oscillations completed
h = np.minimum(0.015 + 0.002 * np.maximum(k_int, 0), 0.115)
zi = floor + h + np.where(zero_phase, 0.0, 0.03)
n = 400
rng = np.random.default_rng(1)
x0 = np.column_stack([rng.uniform(-0.05, 0.05, n), rng.uniform(-0.05, 0.05, n),
                      rng.uniform(0.005, 0.09, n)])
snap_steps = 2092  # T / 8
st = np.arange(0, n_osc * steps_per_period + 1, snap_steps) * dt
with h5py.File(path, "w") as f:
    f["scenario"] = np.bytes_(scenario)
    f["timeseries/time"] = t
    f["timeseries/probe_position/intruder"] = np.column_stack([0 * t, 0 * t, zi])
    f["grains/id"] = np.arange(n + 1)
    f["grains/radius"] = np.r_[np.full(n, 0.005), 0.015]
    f["snapshots/time"] = st
    pos = np.empty((len(st), n + 1, 3))
    for s, ts in enumerate(st):
        periods = (omega * ts + phase + math.pi / 2) / (2 * math.pi)  # drift per whole period
        drift = np.where(x0[:, 2] > 0.045, -0.001, 0.001) * periods
        fl = z0 + A * math.sin(omega * ts + phase)
        pos[s, :n] = x0 + np.column_stack([drift, 0 * drift, 0 * drift + fl])
        pos[s, n] = [0, 0, 0.03]
    f["snapshots/position"] = pos
out = subprocess.run(["/usr/bin/python3", os.path.join(src, "tools/brazil_nut.py"), path],
                     capture_output=True, text=True)
print(out.stdout, out.stderr)
if out.returncode != 0:
    sys.exit(f"brazil_nut.py failed: {out.returncode}")
import re
m = re.search(r"rise speed ([0-9.e+-]+) cm/oscillation \(rose ([0-9.]+) cm; 90% of it in ([0-9.]+) "
              r"oscillations\); start ([0-9.]+) cm, final ([0-9.]+) cm", out.stdout)
if not m:
    sys.exit("no rise line in the output")
speed, rose, k90, start, final = float(m[1]), float(m[2]), float(m[3]), float(m[4]), float(m[5])
assert abs(speed - 0.2) < 1e-5 and k90 == 45.0, (speed, k90)  # (as printed: 5 decimals)
assert abs(start - 1.5) < 1e-9 and abs(final - 11.5) < 1e-9, (start, final)
for suffix in ("_brazil_nut.png", "_convection.png", "_brazil_nut.csv"):
    p = os.path.join(work, "bn_known" + suffix)
    assert os.path.getsize(p) > 1000, p
rows = np.loadtxt(os.path.join(work, "bn_known_brazil_nut.csv"), delimiter=",", skiprows=1)
assert len(rows) == n_osc and abs(rows[10, 2] - 0.035) < 1e-12, rows[10]
print("ok: 0.2 cm/oscillation, 90% of the rise in 45 oscillations, 1.5 -> 11.5 cm")
