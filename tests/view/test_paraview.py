#!/usr/bin/python3
"""ParaView on a run's XDMF file (only where pvpython and xvfb-run are installed, e.g. by
tools/setup_paraview.sh; otherwise exit 77, which ctest reports as skipped):

- the XDMF file is well-formed XML, and ParaView's XDMF Reader reads every snapshot of it
  without printing an error or a warning;
- it gives the grains and each wall as separate blocks ("grains", "mesh floor", "mesh sampler
  head": a wall name with a space, in a run named "sampler run", a file name with a space), the
  grains with their radius, at the run file's positions;
- tools/paraview_render.py draws the run headless (under xvfb-run), exits 0 without errors and
  writes a PNG of the size asked in which the grains appear;
- the pvpython recipe of docs/output.md runs as written on a run named as the main job's.

    test_paraview.py REGOLITH SOURCE_DIR WORK_DIR
"""

import os
import re
import shutil
import subprocess
import time
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tiny_run  # noqa: E402
from png_read import read_png  # noqa: E402

SKIP = 77
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def noisy_lines(stderr):
    return [line for line in stderr.splitlines()
            if any(w in line for w in ("ERR", "Error", "error", "WARN", "Warning", "warning"))]


def main():
    regolith, source, work = sys.argv[1:4]
    pvpython, xvfb = shutil.which("pvpython"), shutil.which("xvfb-run")
    if not pvpython or not xvfb:
        print("skip: pvpython or xvfb-run not found (tools/setup_paraview.sh installs them)")
        return SKIP
    h5, _ = tiny_run.make(regolith, source, work, name="sampler run")  # a file name with a space
    xdmf = os.path.splitext(h5)[0] + ".xdmf"
    try:
        ET.parse(xdmf)
        check(True, "the XDMF file is well-formed XML")
    except ET.ParseError as e:
        check(False, f"the XDMF file is well-formed XML: {e}")

    here = os.path.dirname(os.path.abspath(__file__))
    r = subprocess.run([pvpython, os.path.join(here, "pv_read.py"), xdmf], capture_output=True,
                       text=True, timeout=300)
    check(r.returncode == 0, f"pvpython reads the XDMF file (exit {r.returncode})")
    noise = noisy_lines(r.stderr)
    check(not noise, "the XDMF Reader prints no error or warning" +
          ("".join("\n     " + line for line in noise[:5]) if noise else ""))
    blocks = [line.split("|")[1:] for line in r.stdout.splitlines() if line.startswith("BLOCK|")]
    labels = sorted({b[1] for b in blocks})
    check(labels == ["grains", "mesh floor", "mesh sampler head"],
          f"grains and each wall are separate blocks: {labels}")
    times = sorted({float(b[0]) for b in blocks})
    check(len(times) == 3, f"3 snapshots: {times}")
    for t, label, points, cells, arrays, first in blocks:
        if label == "grains":
            check(points == "2" and "radius" in arrays.split(","),
                  f"t = {t}: 2 grains with a radius array ({points} points, {arrays})")
        elif label == "mesh sampler head":
            check((points, cells, arrays) == ("8", "12", ""),
                  f"t = {t}: the cube, 8 vertices and 12 triangles, no grain arrays")
        elif label == "mesh floor":
            check((points, cells) == ("4", "2"), f"t = {t}: the floor, a square of 2 triangles")
    try:
        import h5py
        with h5py.File(h5, "r") as f:
            last = f["snapshots/position"][-1][0]
        pv_last = [b for b in blocks if b[1] == "grains" and float(b[0]) == times[-1]][0]
        got = [float(v) for v in pv_last[5].split(",")]
        check(max(abs(a - b) for a, b in zip(got, last)) < 1e-15,
              f"ParaView's first grain at the last snapshot is the run file's: {got}")
    except ImportError:
        print("skip: position cross-check (no h5py)")

    png = os.path.join(work, "paraview.png")
    for attempt in range(5):
        r = subprocess.run([xvfb, "-a", pvpython,
                            os.path.join(source, "tools", "paraview_render.py"), xdmf, "--time",
                            "0.0005", "--out", png, "--width", "400", "--height", "300"],
                           capture_output=True, text=True, timeout=300)
        # xvfb-run -a can hand over a display before its server answers (seen once in ten on a
        # busy machine): that is the X server's start, not ParaView, so try again
        if "bad X server connection" not in r.stderr:
            break
        print(f"note: Xvfb was not ready (attempt {attempt + 1}), trying again")
        time.sleep(2 * (attempt + 1))
    check(r.returncode == 0, f"tools/paraview_render.py exits 0 ({r.returncode}: {r.stdout})")
    noise = noisy_lines(r.stderr)
    check(not noise, "tools/paraview_render.py prints no error or warning" +
          ("".join("\n     " + line for line in noise[:5]) if noise else ""))
    if os.path.exists(png):
        w, h, rows = read_png(png)
        check((w, h) == (400, 300), f"the picture is 400 x 300: {w} x {h}")
        # the lower grain in viridis' dark purple, the higher in its yellow (coloured by speed,
        # they differ: one rests, one falls): both hues must be somewhere in the picture
        purple = sum(1 for row in rows for p in row if p[2] > 60 and p[1] < 0.3 * p[2]
                     and p[0] < 1.2 * p[2])
        yellow = sum(1 for row in rows for p in row if p[0] > 150 and p[1] > 120 and p[2] < 80)
        check(purple > 20 and yellow > 20, f"both grains appear ({purple}, {yellow} pixels)")
    else:
        check(False, "tools/paraview_render.py wrote the picture")

    # the pvpython recipe of docs/output.md, as written, on a run named as the main job's
    text = open(os.path.join(source, "docs", "output.md")).read()
    recipe = re.search(r"The same in `pvpython`.*?```python\n(.*?)```", text, re.S).group(1)
    docs_dir = os.path.join(work, "docs_recipe")
    tiny_run.make(regolith, source, docs_dir, name="impact",
                  out=os.path.join(docs_dir, "out", "impact"))
    with open(os.path.join(docs_dir, "recipe.py"), "w") as f:
        f.write(recipe)
    for attempt in range(5):
        r = subprocess.run([xvfb, "-a", pvpython, "recipe.py"], cwd=docs_dir, capture_output=True,
                           text=True, timeout=300)
        if "bad X server connection" not in r.stderr:
            break
        # three attempts in a row failed once on a machine running four simulations beside the
        # suite (CI of 2026-12-18): the X server's start, again; wait a little longer each time
        print(f"note: Xvfb was not ready for the recipe (attempt {attempt + 1}), trying again")
        time.sleep(2 * (attempt + 1))
    # ParaView 5.11 under Xvfb fails to release its GLX context when it exits (docs/output.md):
    # that message, after the picture is saved, is the only one allowed
    noise = [line for line in noisy_lines(r.stderr) if "GLXBadContext" not in line
             and "X Error of failed request" not in line]
    check(not noise, "the docs' pvpython recipe runs without reader or script errors" +
          ("".join("\n     " + line for line in noise[:5]) if noise else ""))
    shot = os.path.join(docs_dir, "impact_paraview.png")
    check(os.path.exists(shot) and read_png(shot)[:2] == (1280, 960),
          "the recipe saves impact_paraview.png, 1280 x 960")

    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
