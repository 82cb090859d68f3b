#!/usr/bin/python3
"""Brazil-nut diagnostics of thesis Ch. 2 (Sec. 2.4, Fig. 2.5 and 2.9) from regolith run files.

Usage:
  /usr/bin/python3 tools/brazil_nut.py RUN.h5 [RUN.h5 ...] [--intruder NAME] [--out DIR]

For each run of a shaken bed (scenarios/brazil_nut_walls.toml, brazil_nut_periodic.toml) with a
named intruder and a floor wall named "floor" in oscillation:

- The intruder's height above the floor, h = z - z_floor(t), at the thesis' zero phase of each
  oscillation (the floor at mid-stroke moving up: omega t + phase = 2 pi k), from the time series
  probe_position/NAME or grain_position/NAME (unwrapped). Rows must fall on those times (the
  bundled scenarios sample at T/32).
- Its rise speed in cm per oscillation, the thesis' measure: 90% of its rise (from the start to
  its final height, the median over the last fifth of the run) divided by the oscillations it
  took to get there (interpolated between zero phases; heights smoothed by a running median over 9 oscillations, since a lofted
  bed throws the intruder far up for an oscillation or two); a run whose intruder rose less than
  its own radius is reported as "no rise" with the slope of a least-squares line through all
  zero-phase heights instead.
- The standard deviation of the bed grains' heights above the floor at each snapshot (Fig. 2.9,
  the dotted curve: spikes are dilations that open voids).
- The convection map of Fig. 2.5: a cross-section five grain diameters thick through the middle
  of the bed along y, cells one diameter wide in x-z; in each cell the mean displacement over one
  period of the grains that start the period in it, from snapshots at the same phase (every
  snapshot at a zero phase; unwrapped across periodic faces with /snapshots/image).

Writes NAME_brazil_nut.png (height and spread against time), NAME_convection.png and
NAME_brazil_nut.csv (zero-phase heights) beside the run file (or in --out), and prints one line a
run. SI units in the files; the rise speed is also printed in cm per oscillation.
"""
import argparse
import math
import os
import sys
import tomllib

import h5py
import numpy as np


def fail(msg):
    print("brazil_nut.py: " + msg, file=sys.stderr)
    sys.exit(2)


def scenario_of(f):
    raw = f["scenario"][()]
    return tomllib.loads(raw.decode() if isinstance(raw, bytes) else raw)


def floor_of(scenario, path):
    for w in scenario.get("walls", []):
        if w.get("name") == "floor":
            m = w.get("motion", {})
            if m.get("type") != "oscillation":
                fail(f"{path}: the wall 'floor' does not oscillate")
            return (w["point"][2], m["amplitude"] * m["direction"][2], m["angular_frequency"],
                    m.get("phase", 0.0))
    fail(f"{path}: no wall named 'floor'")


def analyse(path, intruder, out_dir):
    with h5py.File(path, "r") as f:
        sc = scenario_of(f)
        z0, amp, omega, phase = floor_of(sc, path)
        period = 2 * math.pi / omega
        box = sc.get("periodic", {})
        ts = f["timeseries"]
        key = None
        for group in ("probe_position", "grain_position"):
            if group in ts and intruder in ts[group]:
                key = f"{group}/{intruder}"
        if key is None:
            fail(f"{path}: no time series probe_position/{intruder} or grain_position/{intruder}")
        t = ts["time"][:]
        zi = ts[key][:, 2]
        radius_i = None
        ids = f["grains/id"][:]
        radii = f["grains/radius"][:]
        # zero phase: omega t + phase = 2 pi k, k >= 0 with t >= 0
        k0 = math.ceil((phase + 1e-12) / (2 * math.pi))
        times = [(2 * math.pi * k - phase) / omega for k in range(k0, k0 + 100000)]
        times = [x for x in times if x <= t[-1] + 1e-9 and x >= 0]
        dt = float(sc["timestep"]["dt"])  # rows and snapshots fall on whole steps
        rows = []
        for x in times:
            j = int(np.argmin(np.abs(t - x)))
            if abs(t[j] - x) <= 0.51 * dt:
                rows.append(j)
        if len(rows) < 2:
            fail(f"{path}: fewer than two time-series rows at the zero phase; sample at T/32")
        tr = t[rows]
        h = zi[rows] - (z0 + amp * np.sin(omega * tr + phase))  # above the floor at that step
        n_osc = np.arange(len(rows))
        # the intruder's radius: the grain whose trajectory this is (largest radius, as a check)
        radius_i = float(radii.max())
        # heights smoothed by a running median over 9 oscillations (a lofted bed throws the
        # intruder far above its resting height for an oscillation or two); its final height:
        # the median of the last fifth of the run
        hs = np.array([np.median(h[max(0, k - 4):k + 5]) for k in range(len(h))])
        top = float(np.median(hs[-max(1, len(hs) // 5):]))
        rise = top - h[0]
        if rise >= radius_i:
            thr = h[0] + 0.9 * rise
            k = int(np.argmax(hs >= thr))  # the first zero phase at 90%; the crossing between
            k90 = k if k == 0 else k - 1 + (thr - hs[k - 1]) / (hs[k] - hs[k - 1])  # linear
            speed = 0.9 * rise / max(k90, 1e-9)
            how = f"rose {rise * 100:.1f} cm; 90% of it in {k90:.1f} oscillations"
        else:
            speed = float(np.polyfit(n_osc, h, 1)[0])
            k90 = -1
            how = f"no rise (at most {rise * 100:.2f} cm): least-squares slope"

        # height spread at each snapshot
        st = f["snapshots/time"][:]
        pos = f["snapshots/position"]
        big = radii > 2 * np.median(radii)
        spread = np.empty(len(st))
        for s in range(len(st)):
            floor = z0 + amp * math.sin(omega * st[s] + phase)
            spread[s] = np.std(pos[s, ~big, 2] - floor)

        # convection map from same-phase snapshots
        same = [s for s in range(len(st))
                if abs(math.remainder(omega * st[s] + phase, 2 * math.pi)) <= 0.51 * omega * dt]
        d = 2 * float(np.median(radii))
        image = f["snapshots/image"] if "image" in f["snapshots"] else None
        lengths = np.zeros(3)
        for a, name in enumerate("xyz"):
            if name in box:
                lengths[a] = box[name][1] - box[name][0]
        cells = {}
        for s0, s1 in zip(same[:-1], same[1:]):
            x0 = pos[s0]
            x1 = pos[s1]
            if image is not None:
                u0 = x0 + image[s0] * lengths
                u1 = x1 + image[s1] * lengths
            else:
                u0, u1 = x0, x1
            y_mid = np.median(x0[:, 1])
            sel = (~big) & (np.abs(x0[:, 1] - y_mid) < 2.5 * d)
            disp = u1[sel] - u0[sel]
            floor = z0 + amp * math.sin(omega * st[s0] + phase)
            cx = np.floor(x0[sel, 0] / d).astype(int)
            cz = np.floor((x0[sel, 2] - floor) / d).astype(int)
            for a, b, v in zip(cx, cz, disp):
                c = cells.setdefault((a, b), [np.zeros(3), 0])
                c[0] += v
                c[1] += 1

    stem = os.path.splitext(os.path.basename(path))[0]
    out_dir = out_dir or os.path.dirname(os.path.abspath(path))
    with open(os.path.join(out_dir, stem + "_brazil_nut.csv"), "w") as c:
        c.write("oscillation,time [s],intruder height above the floor [m]\n")
        for k, j in enumerate(rows):
            c.write(f"{k},{t[j]:.9g},{h[k]:.9g}\n")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(t[rows], h * 100, "-", lw=1.2, label="intruder height above the floor (zero phase)")
    ax.plot(t[rows], hs * 100, "-", lw=2, color="k", alpha=0.5, label="running median, 9 osc.")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("intruder height [cm]")
    ax2 = ax.twinx()
    ax2.plot(st, spread * 100, ":", color="tab:red", lw=1, label="std. dev. of grain heights")
    ax2.set_ylabel("std. dev. of grain heights [cm]", color="tab:red")
    ax.set_title(f"{stem}: {speed * 100:.3f} cm/oscillation ({how})", fontsize=9)
    ax.legend(loc="upper left", fontsize=8)
    ax2.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, stem + "_brazil_nut.png"), dpi=120)
    plt.close(fig)

    cells = {k: c for k, c in cells.items() if c[1] >= 20}  # cells visited often enough
    if cells:
        keys = sorted(cells)
        X = np.array([(a + 0.5) * d for a, _ in keys])
        Z = np.array([(b + 0.5) * d for _, b in keys])
        V = np.array([cells[k][0] / cells[k][1] for k in keys])
        fig, ax = plt.subplots(figsize=(6, 6))
        # arrows drawn to a common scale: the longest 0.9 of a cell
        vmax = max(float(np.max(np.hypot(V[:, 0], V[:, 2]))), 1e-12)
        scale = vmax / (0.9 * d)  # m of displacement per m of drawing
        q = ax.quiver(X * 100, Z * 100, V[:, 0] * 100, V[:, 2] * 100, angles="xy",
                      scale_units="xy", scale=scale, width=0.004)
        del q
        ax.set_xlabel("x [cm]")
        ax.set_ylabel("height above the floor [cm]")
        ax.set_aspect("equal")
        ax.set_title(f"{stem}: mean displacement per period at the zero phase\n"
                     f"({len(same) - 1} periods, slice {5 * d * 100:.1f} cm thick; longest arrow "
                     f"{vmax * 1000:.1f} mm)", fontsize=9)
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, stem + "_convection.png"), dpi=120)
        plt.close(fig)
    print(f"{stem}: rise speed {speed * 100:.5f} cm/oscillation ({how}); start {h[0] * 100:.2f} "
          f"cm, final {top * 100:.2f} cm above the floor; {len(rows) - 1} oscillations; "
          f"grain-height spread mean {spread.mean() * 100:.2f} cm, max {spread.max() * 100:.2f} cm")
    return speed, k90


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--intruder", default="intruder")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    for r in a.runs:
        if not os.path.exists(r):
            fail(f"{r}: no such file")
        analyse(r, a.intruder, a.out)


if __name__ == "__main__":
    main()
