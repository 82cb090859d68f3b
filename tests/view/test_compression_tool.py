"""tools/compression.py on a run file of known moduli (not a run of the simulator: the tool's
arithmetic is under test): a piston moving down at 5 cm/s over a 4 cm x 2 cm sample periodic in
y, whose walls report sigma_zz = M eps (eps from first contact at h = 2 cm), sigma_xx =
K0 sigma_zz and a floor carrying sigma_zz plus the weight, with M = 10 MPa and K0 = 0.5. The
tool must return M (as d sigma / d eps with eps from the window's start) and K0 to 1e-6, nu = K0 / (1 + K0) = 1/3, E = M (1 + nu)(1 - 2 nu) / (1 - nu)
= 6.667 MPa, the P-wave speed sqrt(M / (phi rho)), equilibrium ratios of 1, and the k_n that
gives 200 m/s as k_n (200 / c_p)^2.
Usage: test_compression_tool.py SOURCE_DIR WORK_DIR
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
M, K0, k_n, r, rho = 1e7, 0.5, 2e5, 1e-3, 2700.0
lx, ly, h_c, v = 0.04, 0.02, 0.02, 0.05
n = 2000
radius = np.full(n, r)
t = np.arange(0, 0.01, 1e-5)
h = h_c + 1e-4 - v * t                      # the piston 0.1 mm above the sample at t = 0
eps = np.clip((h_c - h) / h_c, 0, None)
s_zz = M * eps
weight = n * rho * 4 / 3 * math.pi * r ** 3 * 9.81
area = lx * ly
path = os.path.join(work, "oedometer.h5")
with h5py.File(path, "w") as f:
    f["scenario"] = np.bytes_(f"""
[simulation]
gravity = [0.0, 0.0, -9.81]
[materials.grain]
density = {rho}
[materials.smooth]
density = {rho}
[contact]
k_n = {k_n}
k_t_over_k_n = 0.2857142857142857
[periodic]
y = [-0.01, 0.01]
[[walls]]
name = "floor"
type = "plane"
point = [0.0, 0.0, 0.0]
[[walls]]
name = "x_lo"
type = "plane"
point = [-0.02, 0.0, 0.0]
[[walls]]
name = "x_hi"
type = "plane"
point = [0.02, 0.0, 0.0]
[[walls]]
name = "piston"
type = "plane"
point = [0.0, 0.0, {h_c + 1e-4}]
motion = {{ type = "constant_velocity", velocity = [0.0, 0.0, {-v}] }}
""")
    ts = f.create_group("timeseries")
    ts["time"] = t
    zero = np.zeros_like(t)
    ts["wall_force/piston"] = np.column_stack([zero, zero, s_zz * area])
    ts["wall_force/floor"] = np.column_stack([zero, zero, -(s_zz * area + weight)])
    lateral = K0 * s_zz * ly * h
    ts["wall_force/x_lo"] = np.column_stack([-lateral, zero, zero])
    ts["wall_force/x_hi"] = np.column_stack([lateral, zero, zero])
    ts["contacts"] = np.full(len(t), 3 * n, dtype=np.int64)  # Z = 6
    f["grains/radius"] = radius
fit = os.path.join(work, "fit.json")
out = subprocess.run(["/usr/bin/python3", os.path.join(src, "tools/compression.py"), path,
                      "--sound-speed", "200", "--json", fit, "--plot",
                      os.path.join(work, "oedometer.png")], capture_output=True, text=True)
print(out.stdout, out.stderr)
assert out.returncode == 0, out.returncode
res = json.load(open(fit))
# the tool's strain is measured from the height h0 at the window's start, this file's from h_c:
# d sigma / d eps_tool = M h0 / h_c
h0 = h_c * (1 - res["window_stress_pa"][0] / M)
m_tool = M * h0 / h_c
assert abs(res["constrained_modulus_pa"] / m_tool - 1) < 1e-6, (res["constrained_modulus_pa"], m_tool)
assert abs(res["lateral_ratio_k0"] - K0) < 1e-6, res["lateral_ratio_k0"]
assert abs(res["poisson_ratio"] - 1 / 3) < 1e-6, res["poisson_ratio"]
assert abs(res["youngs_modulus_pa"] / (m_tool * (4 / 3) * (1 / 3) / (2 / 3)) - 1) < 1e-6
phi = res["packing_fraction"]
assert abs(res["p_wave_speed_m_s"] - math.sqrt(res["constrained_modulus_pa"] / (phi * rho))) < 1e-9
assert abs(res["floor_over_piston"] - 1) < 1e-9 and abs(res["x_walls_ratio"] - 1) < 1e-9
assert abs(res["k_n_for_target_n_m"] / (k_n * (200 / res["p_wave_speed_m_s"]) ** 2) - 1) < 1e-12
assert abs(res["coordination_number"] - 6) < 1e-12
print("ok: M, K0, nu, E, c_p and the k_n for 200 m/s")
