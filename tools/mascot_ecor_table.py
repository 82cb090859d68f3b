#!/usr/bin/env python3
"""The eCOR table of tools/mascot_ecor.sh, from its runs' files.

For each run out/mascot_ecor/mu_S_R/seed_N/ATTITUDE/ (scenarios/mascot_drop.toml): the first
contact phase of the bounce probe (mascot_drop_bounce.csv) and the lander's velocity from the
time series (mascot_drop_timeseries.csv). A lander that skims the bed may still be in contact
when the run ends, so besides the probe's eCOR of a phase that ended, every run gets the speed
ratio at a fixed time after first touch, |v(t_touch + LATE)| / |v_in| (LATE = 3 s): the lander
has either left (in flight at Ryugu's gravity its speed changes by g t = 4.5e-4 m/s in 3 s) or
is still sliding, measured alike.

  /usr/bin/python3 tools/mascot_ecor_table.py [OUT_DIR]     (default out/mascot_ecor)

Writes OUT_DIR/runs.csv (one line per run) and OUT_DIR/table.txt (median [min, max] over the
seeds per friction and attitude), and prints the table.
"""
import csv
import glob
import math
import os
import statistics
import sys

LATE = 3.0  # s after first touch
ATTITUDES = ["flat", "edge_parallel", "edge_perpendicular", "corner"]


def speed_at(series, t):
    """|v| (m/s) of the body at the row nearest time t (s) of the time series."""
    best = min(series, key=lambda row: abs(float(row["time [s]"]) - t))
    return math.sqrt(sum(float(best["body_velocity/mascot_%s [m/s]" % a]) ** 2 for a in "xyz")), \
        float(best["time [s]"])


def runs(out):
    rows = []
    for path in sorted(glob.glob(os.path.join(out, "mu_*", "seed_*", "*", "mascot_drop_bounce.csv"))):
        run = os.path.dirname(path)
        att = os.path.basename(run)
        seed = os.path.basename(os.path.dirname(run))[len("seed_"):]
        friction = os.path.basename(os.path.dirname(os.path.dirname(run)))[len("mu_"):].replace("_", ":")
        phases = list(csv.DictReader(open(path)))
        if not phases:
            continue
        b = phases[0]
        v_in = math.sqrt(sum(float(b["velocity_in_%s [m/s]" % a]) ** 2 for a in "xyz"))
        touch = float(b["touch_time [s]"])
        series = list(csv.DictReader(open(os.path.join(run, "mascot_drop_timeseries.csv"))))
        late, t_late = speed_at(series, touch + LATE)
        ended = not math.isnan(float(b["leave_time [s]"]))
        rows.append(dict(friction=friction, attitude=att, seed=seed, touch_time=touch,
                         v_in=v_in, left=int(ended),
                         ecor_speed=float(b["ecor_speed [1]"]), ecor_normal=float(b["ecor_normal [1]"]),
                         ecor_energy=float(b["ecor_energy [1]"]), duration=float(b["duration [s]"]),
                         speed_ratio_late=late / v_in, late_time=t_late,
                         penetration=float(b["penetration [m]"]), ejecta=float(b["ejecta_count [1]"]),
                         ejecta_mass=float(b["ejecta_mass [kg]"])))
    return rows


def cell(values):
    v = [x for x in values if not math.isnan(x)]
    if not v:
        return "-"
    return "%.3f [%.3f, %.3f]" % (statistics.median(v), min(v), max(v))


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "out/mascot_ecor"
    rows = runs(out)
    if not rows:
        sys.exit("mascot_ecor_table.py: no runs in %s" % out)
    with open(os.path.join(out, "runs.csv"), "w") as f:
        w = csv.DictWriter(f, list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    head = ("%-9s %-19s %5s %-22s %5s %-22s %-22s %-20s" %
            ("mu_s:mu_r", "attitude", "seeds", "|v| ratio at +3 s [1]", "left", "eCOR speed [1]",
             "eCOR normal [1]", "penetration [m]"))
    lines = ["MASCOT's first bounce on scenarios/mascot_drop.toml: median [min, max] over bed seeds;",
             "'left': runs whose first contact phase ended within the run (the eCORs are theirs)", head]
    for fr in sorted({r["friction"] for r in rows}):
        for att in ATTITUDES:
            sel = [r for r in rows if r["friction"] == fr and r["attitude"] == att]
            if not sel:
                continue
            done = [r for r in sel if r["left"]]
            lines.append("%-9s %-19s %5d %-22s %5s %-22s %-22s %-20s" % (
                fr, att, len(sel), cell([r["speed_ratio_late"] for r in sel]),
                "%d/%d" % (len(done), len(sel)), cell([r["ecor_speed"] for r in done]),
                cell([r["ecor_normal"] for r in done]), cell([r["penetration"] for r in sel])))
    text = "\n".join(lines) + "\n"
    open(os.path.join(out, "table.txt"), "w").write(text)
    print(text, end="")


if __name__ == "__main__":
    main()
