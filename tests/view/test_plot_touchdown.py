#!/usr/bin/python3
"""tools/plot_touchdown.py on a tiny touchdown run (tests/cli/touchdown.toml, 0.2 s): the PNGs
are written and decode, the printed summary gives the run file's /summary numbers (to the six
digits printed) with their units, and the figures show the file's data in the units their
labels say (compression in cm, speed in cm/s), Fig. 3.17 overlaying two runs labelled by the
bed friction of each (the glass preset's 0.41, and 0.8 set on the command line).

    test_plot_touchdown.py REGOLITH SOURCE_DIR WORK_DIR
"""

import os
import re
import shutil
import subprocess
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from png_read import read_png  # noqa: E402

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def run(regolith, scenario, out, *sets):
    args = [regolith, "run", scenario, "--out", out]
    for s in sets:
        args += ["--set", s]
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"regolith run failed ({r.returncode}):\n{r.stderr}")


def main():
    regolith, source, work = (os.path.abspath(a) for a in sys.argv[1:4])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    scenario = os.path.join(source, "tests", "cli", "touchdown.toml")
    run(regolith, scenario, os.path.join(work, "a"))
    run(regolith, scenario, os.path.join(work, "b"), "simulation.name=touchdown_rough",
        "materials.glass.friction_static=0.8")
    h5a = os.path.join(work, "a", "touchdown.h5")
    h5b = os.path.join(work, "b", "touchdown_rough.h5")
    figures = os.path.join(work, "figures")
    tool = os.path.join(source, "tools", "plot_touchdown.py")
    r = subprocess.run(["/usr/bin/python3", tool, h5a, h5b, "--out-dir", figures],
                       capture_output=True, text=True)
    check(r.returncode == 0, f"plot_touchdown.py exits 0 (stderr: {r.stderr.strip()[-300:]})")

    for name in ["touchdown_spring", "touchdown_ground_force", "touchdown_imu_bus_imu",
                 "touchdown_rough_spring", "touchdown_spacecraft_speed"]:
        path = os.path.join(figures, name + ".png")
        try:
            w, h, _ = read_png(path)
            check(w >= 600 and h >= 300, f"{name}.png decodes, {w} x {h} pixels")
        except (OSError, ValueError) as e:
            check(False, f"{name}.png: {e}")

    # the printed summary of the first run: one line per /summary/tag quantity, its number the
    # file's to six digits, its unit the file's
    block = r.stdout.split(h5b + ":")[0]
    printed = {}
    for m in re.finditer(r"touchdown 'tag': ([a-z ]+) = (\S+)( [^ (]+)? \(", block):
        printed[m.group(1).replace(" ", "_")] = (m.group(2), (m.group(3) or "").strip())
    with h5py.File(h5a, "r") as f:
        g = f["summary/tag"]
        check(sorted(printed) == sorted(g), f"a line for each of the {len(g)} quantities "
              f"(printed: {sorted(printed)})")
        for q in g:
            value = g[q][()].item()
            unit = g[q].attrs["unit"].decode()
            shown, shown_unit = printed.get(q, ("?", "?"))
            ok = shown != "?" and float(shown) == float(f"{value:.6g}")
            check(ok and shown_unit == ("" if unit == "1" else unit),
                  f"{q}: printed {shown} {shown_unit}, file {value!r} {unit}")
        check(g["peak_ground_force"][()] > 67, "the head's peak ground force engages the spring")
        compression = f["timeseries/joint_compression/arm"][:]
        vz = f["timeseries/body_velocity/spacecraft"][:, 2]
        force = f["timeseries/body_contact_force_magnitude/head"][:]

    sys.path.insert(0, os.path.join(source, "tools"))
    import plot_touchdown
    a, b = plot_touchdown.Run(h5a), plot_touchdown.Run(h5b)
    fig = plot_touchdown.figure_spring(a)
    left, right = fig.axes
    check(left.get_ylabel() == "spring compression [cm]" and
          right.get_ylabel() == "spring force [N]" and left.get_xlabel() == "time [s]",
          f"Fig. 3.11 axes: {left.get_ylabel()!r}, {right.get_ylabel()!r}")
    check(np.array_equal(left.lines[0].get_ydata(), 100 * compression),
          "Fig. 3.11 draws the compression in cm")
    fig = plot_touchdown.figure_ground_force(a)
    left, right = fig.axes
    offsets = right.collections[0].get_offsets()
    check(np.array_equal(np.asarray(offsets)[:, 1], force),
          "Fig. 3.12 scatters the ground force magnitude on the right axis")
    check(left.get_ylabel() == "height above the undisturbed bed surface [cm]",
          f"Fig. 3.12 left axis: {left.get_ylabel()!r}")
    fig = plot_touchdown.figure_speed([a, b])
    ax = fig.axes[0]
    labels = ax.get_legend_handles_labels()[1]
    check(labels == ["\u03bc_s = 0.41, \u03bc_r = 0.1", "\u03bc_s = 0.8, \u03bc_r = 0.1"],
          f"Fig. 3.17 labels the runs by friction: {labels}")
    check(np.array_equal(ax.lines[0].get_ydata(), 100 * vz) and
          ax.get_ylabel() == "spacecraft vertical speed [cm/s]",
          "Fig. 3.17 draws the spacecraft's vertical speed in cm/s")
    fig = plot_touchdown.figure_speed([a, b], ["full", "quick"])
    labels = fig.axes[0].get_legend_handles_labels()[1]
    check(labels == ["full: \u03bc_s = 0.41, \u03bc_r = 0.1", "quick: \u03bc_s = 0.8, \u03bc_r = 0.1"],
          f"--label names the runs in Fig. 3.17, before their friction: {labels}")
    r = subprocess.run(["/usr/bin/python3", tool, h5a, h5b, "--label", "one", "--out-dir",
                        figures], capture_output=True, text=True)
    check(r.returncode == 2 and "--label given 1 time(s) for 2 run(s)" in r.stderr,
          f"one --label for two runs is refused (exit {r.returncode}: {r.stderr.strip()[-120:]})")

    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
