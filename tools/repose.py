#!/usr/bin/python3
"""Angle of repose of a collapsed column, from a run of scenarios/calibration/repose.toml.

Usage: /usr/bin/python3 tools/repose.py RUN.h5 [--band LO HI] [--plot OUT.png] [--json OUT.json]

In each snapshot the pile's surface h(x) is the highest grain top (z + r) in bins one mean
diameter wide along x, over the whole periodic width; the free grains only (the glued layer
of grains.fixed_below is the floor). The slope is the straight-line fit of h(x) over the bins
of the pile's flank: those past the highest bin whose height above the floor's top lies between
LO and HI of the highest (default 0.2 and 0.8: clear of the rounded crest and of the toe, where
the last grains run out one by one). The angle of repose is atan(-slope) of the last snapshot
(thesis Sec. 2.3.2: the slope "converged to the value of the angle of repose once the
equilibrium state was reached"); the change over the last quarter of the run tells whether it
has.
"""
import argparse
import json
import math
import sys
import tomllib

import h5py
import numpy as np


def profile(x, top, d, x_end):
    edges = np.arange(0.0, x_end + d, d)
    idx = np.digitize(x, edges) - 1
    h = np.full(len(edges) - 1, np.nan)
    for i in range(len(h)):
        m = idx == i
        if np.any(m):
            h[i] = top[m].max()
    return 0.5 * (edges[:-1] + edges[1:]), h


def slope_fit(xc, h, floor_top, band):
    ok = ~np.isnan(h)
    if not np.any(ok):
        return math.nan, None
    above = np.where(ok, h - floor_top, -np.inf)
    crest = int(np.argmax(above))
    peak = above[crest]
    sel = np.zeros(len(h), bool)
    sel[crest:] = (above[crest:] >= band[0] * peak) & (above[crest:] <= band[1] * peak)
    if sel.sum() < 4:
        return math.nan, None
    a, b = np.polyfit(xc[sel], h[sel], 1)
    return math.degrees(math.atan(-a)), (sel, a, b)


def analyse(path, band=(0.2, 0.8)):
    with h5py.File(path, "r") as f:
        raw = f["scenario"][()]
        sc = tomllib.loads(raw.decode() if isinstance(raw, bytes) else raw)
        r = f["grains/radius"][:]
        times = f["snapshots/time"][:]
        pos = f["snapshots/position"]
        x0 = pos[0]
        glued = x0[:, 2] < sc["grains"].get("fixed_below", -np.inf)
        free = ~glued
        d = 2 * float(np.mean(r[free]))
        floor_top = float((x0[glued, 2] + r[glued]).max()) if np.any(glued) else 0.0
        x_end = float(x0[glued, 0].max() + r[glued].max()) if np.any(glued) else float(
            np.max(x0[:, 0]) * 5)
        angles = []
        for k in range(len(times)):
            x = pos[k]
            xc, h = profile(x[free, 0], x[free, 2] + r[free], d, x_end)
            angles.append(slope_fit(xc, h, floor_top, band)[0])
        xc, h = profile(pos[-1][free, 0], pos[-1][free, 2] + r[free], d, x_end)
        angle, fit = slope_fit(xc, h, floor_top, band)
        beyond = int(np.sum(pos[-1][free, 0] > x_end))
    angles = np.array(angles)
    q = times >= times[-1] - 0.25 * (times[-1] - times[0])
    late = angles[q & ~np.isnan(angles)]
    res = {
        "run": str(path),
        "gravity_m_s2": float(np.linalg.norm(sc["simulation"]["gravity"])),
        "angle_deg": angle,
        "angle_change_last_quarter_deg": float(late.max() - late.min()) if len(late) else math.nan,
        "flank_bins": int(fit[0].sum()) if fit else 0,
        "pile_height_m": float(np.nanmax(h) - floor_top),
        "grains_past_rough_floor": beyond,
        "time_s": times.tolist(),
        "angle_series_deg": [None if math.isnan(a) else a for a in angles],
    }
    return res, (xc, h, fit, floor_top, times, angles)


def plot(res, curves, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    xc, h, fit, floor_top, times, angles = curves
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 3.8))
    a1.plot(xc * 100, h * 100, ".", color="0.3", label="surface (highest grain top per bin)")
    if fit:
        sel, a, b = fit
        a1.plot(xc[sel] * 100, (a * xc[sel] + b) * 100, color="tab:red",
                label=f"fit: {res['angle_deg']:.1f} deg")
    a1.axhline(floor_top * 100, color="0.6", lw=0.8)
    a1.set_xlabel("x (cm)")
    a1.set_ylabel("height (cm)")
    a1.set_aspect("equal", adjustable="datalim")
    a1.legend(fontsize=8)
    a2.plot(times, angles, color="tab:red")
    a2.set_xlabel("time (s)")
    a2.set_ylabel("slope angle (deg)")
    a2.set_title(f"g = {res['gravity_m_s2']:g} m/s^2", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run")
    ap.add_argument("--band", nargs=2, type=float, default=[0.2, 0.8], metavar=("LO", "HI"))
    ap.add_argument("--plot")
    ap.add_argument("--json")
    a = ap.parse_args()
    res, curves = analyse(a.run, tuple(a.band))
    if math.isnan(res["angle_deg"]):
        sys.exit(f"repose.py: {a.run}: no flank to fit in the last snapshot")
    print(f"{a.run}: angle of repose {res['angle_deg']:.1f} deg (changed by "
          f"{res['angle_change_last_quarter_deg']:.1f} deg over the last quarter of the run; "
          f"{res['flank_bins']} bins; pile {res['pile_height_m'] * 100:.1f} cm high; "
          f"{res['grains_past_rough_floor']} grains past the rough floor)")
    if a.plot:
        plot(res, curves, a.plot)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=1)


if __name__ == "__main__":
    main()
