#!/usr/bin/python3
"""tools/plot_lander.py on run files written here (not runs of the simulator: the tool's reading
and drawing are under test): a body 'lander' falling at g = 2 m/s^2 along -z for 2 s, moving
3 m/s along x and 4 m/s along y (5 m/s sideways), its bounce probe with two contact phases of
chosen eCORs, the second one the run ended in (leave time NaN), and an IMU on it.

Checks: exit 0; the printed table has both phases with the eCORs written (to the four decimals
printed), the units of the file, the NaN phase noted; the three PNGs are written and are PNGs of
the figure's size; the trajectory draws z and the distance from the start (5 m/s x t); the
normal incoming speed is -v_in.z; a file without a bounce probe and an unknown --body exit 2
with a message naming the file.

Usage: test_plot_lander.py SOURCE_DIR WORK_DIR
"""
import os
import re
import shutil
import struct
import subprocess
import sys

import h5py
import numpy as np

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


SCENARIO = """
[simulation]
name = "hop"
gravity = [0.0, 0.0, -2.0]
[[bodies]]
name = "lander"
[[probes]]
type = "bounce"
name = "hops"
body = "lander"
[[sensors]]
name = "nav"
body = "lander"
"""
TIME = np.linspace(0.0, 2.0, 21)  # s
POSITION = np.stack([3.0 * TIME, 4.0 * TIME, 1.0 + 0.5 * TIME - TIME ** 2], axis=1)  # m
PHASES = {  # two contact phases: (touch, leave, duration, velocity_in, velocity_out, eCORs)
    "touch_time": ([0.5, 1.6], "s"),
    "leave_time": ([0.6, np.nan], "s"),
    "duration": ([0.1, np.nan], "s"),
    "velocity_in": ([[3.0, 4.0, -1.5], [3.0, 4.0, -0.8]], "m/s"),
    "velocity_out": ([[1.5, 2.0, 0.9], [np.nan, np.nan, np.nan]], "m/s"),
    "ecor_speed": ([0.4925, np.nan], "1"),
    "ecor_normal": ([0.6, -0.125], "1"),
    "ecor_energy": ([0.5321, 0.875], "1"),
    "penetration": ([0.002, 0.0005], "m"),
    "work_on_ground": ([1.25, 0.5], "J"),
    "grain_energy_gain": ([0.25, 0.0], "J"),
    "ejecta_count": ([12.0, 0.0], "1"),
}


def write_run(path, summary=True, scenario=SCENARIO):
    with h5py.File(path, "w") as f:
        f["scenario"] = np.bytes_(scenario)
        f["timeseries/time"] = TIME
        f["timeseries/body_position/lander"] = POSITION
        f["timeseries/body_floor_overlap/lander"] = -(POSITION[:, 2] - 0.1)
        if summary:
            g = f.create_group("summary/hops")
            g.attrs["probe_type"] = np.bytes_("bounce")
            g.attrs["body"] = np.bytes_("lander")
            for q, (values, unit) in PHASES.items():
                d = g.create_dataset(q, data=np.array(values, dtype=float))
                d.attrs["unit"] = np.bytes_(unit)
                d.attrs["description"] = np.bytes_(q)
            s = f.create_group("sensors/nav")
            s["time"] = TIME[1:]
            s["specific_force"] = np.tile([0.0, 0.0, 1.0], (len(TIME) - 1, 1))
            s["angular_rate"] = np.tile([0.1, 0.0, 0.0], (len(TIME) - 1, 1))


def png_size(path):
    """(width, height) from a PNG's IHDR; None if it is not a PNG."""
    with open(path, "rb") as fh:
        head = fh.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


def main():
    source, work = (os.path.abspath(a) for a in sys.argv[1:3])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    tool = os.path.join(source, "tools", "plot_lander.py")
    run = os.path.join(work, "hop.h5")
    write_run(run)
    figures = os.path.join(work, "figures")
    r = subprocess.run(["/usr/bin/python3", tool, run, "--out", figures],
                       capture_output=True, text=True)
    print(r.stdout)
    check(r.returncode == 0, f"plot_lander.py exits 0 (stderr: {r.stderr.strip()[-300:]})")

    rows = {int(m.group(1)): m.group(2).split()
            for m in re.finditer(r"^\s+(\d+) +(\d.*)$", r.stdout, re.M)}
    check(sorted(rows) == [1, 2], f"one line per phase, 1 and 2 (got {sorted(rows)})")
    for i in (1, 2):
        cells = rows.get(i, [])
        if len(cells) != 11:
            check(False, f"phase {i}: 11 columns, got {cells}")
            continue
        for col, q in [(4, "ecor_speed"), (5, "ecor_normal"), (6, "ecor_energy")]:
            want = PHASES[q][0][i - 1]
            got = float(cells[col])
            same = np.isnan(got) if np.isnan(want) else got == float(f"{want:.4f}")
            check(same, f"phase {i} {q}: printed {cells[col]}, written {want}")
        v_in = np.linalg.norm(PHASES["velocity_in"][0][i - 1])
        check(float(cells[2]) == float(f"{v_in:.4g}"), f"phase {i} |v_in| = {cells[2]} m/s")
        check(float(cells[0]) == PHASES["touch_time"][0][i - 1], f"phase {i} touch {cells[0]} s")
        check(float(cells[10]) == PHASES["ejecta_count"][0][i - 1], f"phase {i} ejecta")
    check(rows.get(2, ["", "x"])[1] == "nan", "phase 2's duration is printed nan")
    check("phase 2: no leave time" in r.stdout, "the phase the run ended in is noted")
    check(re.search(r"\[s\] +\[s\] +\[m/s\] +\[m/s\] +\[1\] +\[1\] +\[1\] +\[m\] +\[J\] +\[J\] "
                    r"+\[1\]", r.stdout) is not None, "the units line gives the file's units")
    for name in ["hop_trajectory", "hop_ecor", "hop_imu_nav"]:
        path = os.path.join(figures, name + ".png")
        size = png_size(path) if os.path.isfile(path) else None
        check(size == (960, 720), f"{name}.png is an 8 x 6 in PNG at 120 dpi: {size}")
        check(f"wrote {path}" in r.stdout, f"the path of {name}.png is printed")

    sys.path.insert(0, os.path.join(source, "tools"))
    import plot_lander
    lander = plot_lander.Run(run)
    check((lander.probe, lander.body) == ("hops", "lander"), "the probe and its body are found")
    top, bottom = plot_lander.figure_trajectory(lander).axes
    check(np.array_equal(top.lines[0].get_ydata(), POSITION[:, 2]),
          "the trajectory's height is the centre of mass' z (gravity along -z)")
    check(np.allclose(bottom.lines[0].get_ydata(), 5.0 * TIME, rtol=1e-12, atol=1e-12),
          "the horizontal distance from the start is 5 m/s x t")
    check(top.get_ylabel() == "height [m]" and bottom.get_ylabel() ==
          "horizontal distance [m]" and bottom.get_xlabel() == "time [s]",
          "the trajectory's axes name their units")
    check(len(top.patches) == 2, f"both contact phases are shaded ({len(top.patches)} spans)")
    top, bottom = plot_lander.figure_ecor(lander).axes
    check(np.array_equal(bottom.lines[0].get_ydata(), [1.5, 0.8]),
          "the normal incoming speed is -v_in.z")
    check(np.array_equal(top.lines[1].get_ydata(), PHASES["ecor_normal"][0]),
          "the eCOR figure draws the normal eCORs written")

    bare = os.path.join(work, "bare.h5")
    write_run(bare, summary=False, scenario='[simulation]\nname = "bare"\n')
    r = subprocess.run(["/usr/bin/python3", tool, bare], capture_output=True, text=True)
    check(r.returncode == 2 and bare in r.stderr and "no bounce probe" in r.stderr,
          f"no bounce probe: exit {r.returncode}, {r.stderr.strip()!r}")
    r = subprocess.run(["/usr/bin/python3", tool, run, "--body", "rover"], capture_output=True,
                       text=True)
    check(r.returncode == 2 and run in r.stderr and "'rover'" in r.stderr,
          f"--body rover: exit {r.returncode}, {r.stderr.strip()!r}")

    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
