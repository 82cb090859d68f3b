#!/usr/bin/python3
"""Plot a lander's bounces (a body dropped on a bed or a rigid floor, watched by
`[[probes]] type = "bounce"`) and print its table of contact phases.

    plot_lander.py RUN.h5 [--body NAME] [--probe NAME] [--out DIR]

It writes, beside the run file (or in DIR):
  STEM_trajectory.png   the height of the body's centre of mass (and of its lowest point, where
                        the run has body_floor_overlap) and its horizontal distance from where it
                        started (m) against time (s), the contact phases shaded and each first
                        touch marked;
  STEM_ecor.png         per contact phase, the eCOR three ways (speed ratio, normal, energy) and,
                        below, the normal incoming speed -v_in.n (m/s; a log axis when the speeds
                        span decades, symmetric when some are negative: moving away);
  STEM_imu_SENSOR.png   the specific force (m/s^2) and angular rate (rad/s) of each
                        /sensors/SENSOR on the body, if any (else a note is printed);
and prints the bounce table, one line per phase: touch time, duration, |v_in|, |v_out|, the
three eCORs, penetration, work on the ground, the grains' energy gain, the ejecta, in the
file's units. n points against gravity (+z without gravity), as the probe's ecor_normal.
A phase the run ended in has no leave time (NaN, printed "nan"). A run stopped early has no
/summary: the trajectory is drawn, the table and the eCOR figure are not.

The body is the probe's (--body picks the probe of that body); the probe is the first bounce
probe unless --probe names one. A file with no bounce probe, or without the body, exits 2.

Needs Debian's python3-h5py and python3-matplotlib (tools/setup.sh), installed for
/usr/bin/python3. Schema: docs/output.md; the probe and its table: docs/scenarios.md.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed: the figures only go to files
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

try:
    import h5py  # noqa: E402
except ImportError:
    sys.exit("plot_lander.py: h5py is missing; run it with /usr/bin/python3 "
             "(Debian package python3-h5py)")

# what this tool shares with plot_touchdown.py, beside it in tools/: text attributes, the run's
# scenario, the IMU figure
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_touchdown import figure_imu, scenario_of, text  # noqa: E402

# The table's columns: (heading, quantity in /summary/NAME or a derived one, format).
COLUMNS = [("touch", "touch_time", "{:10.6g}"), ("duration", "duration", "{:9.4g}"),
           ("|v_in|", "speed_in", "{:11.4g}"), ("|v_out|", "speed_out", "{:11.4g}"),
           ("eCOR_v", "ecor_speed", "{:8.4f}"), ("eCOR_n", "ecor_normal", "{:8.4f}"),
           ("eCOR_E", "ecor_energy", "{:8.4f}"), ("penetration", "penetration", "{:11.4g}"),
           ("work", "work_on_ground", "{:11.4g}"), ("grains", "grain_energy_gain", "{:11.4g}"),
           ("ejecta", "ejecta_count", "{:7.0f}")]


def fail(message):
    """Bad input: the message on stderr, exit 2 (the project's code for it)."""
    print(f"plot_lander.py: {message}", file=sys.stderr)
    sys.exit(2)


class Run:
    """What the figures need from one run file: the bounce probe and its body, the body's time
    series, the probe's phases and the body's sensors."""

    def __init__(self, path, probe=None, body=None):
        if not os.path.isfile(path):
            fail(f"{path}: no such file")
        try:
            f = h5py.File(path, "r", libver="latest", swmr=True)
        except OSError as e:
            fail(f"{path}: cannot open as HDF5: {e}")
        self.path = path
        with f:
            if "timeseries" not in f or "time" not in f["timeseries"]:
                fail(f"{path}: no /timeseries/time; not a regolith run file?")
            self.scenario = scenario_of(f)
            self.probe, self.body = self.find_probe(f, probe, body)
            ts = f["timeseries"]
            bodies = list(ts.get("body_position", {}))
            if self.body not in bodies:
                fail(f"{path}: no body '{self.body}' in /timeseries/body_position "
                     f"(there are: {', '.join(bodies) or 'none'})")
            time = ts["time"]
            time.refresh()
            rows = time.shape[0]  # complete rows: under SWMR a column may hold a few more
            self.time = time[:rows]

            def column(name):
                if name not in ts:
                    return None
                ts[name].refresh()
                return ts[name][:rows]

            self.position = column(f"body_position/{self.body}")
            self.floor_overlap = column(f"body_floor_overlap/{self.body}")
            # the phases: {quantity: (values, unit)}; None when the run did not end
            self.phases = None
            g = f.get(f"summary/{self.probe}")
            if g is not None:
                self.phases = {q: (d[()], text(d.attrs.get("unit", ""))) for q, d in g.items()}
            self.sensors = {}
            for name, s in f.get("sensors", {}).items():
                on = next((e.get("body") for e in self.scenario.get("sensors", [])
                           if e.get("name") == name), None)
                if on not in (None, self.body) or "time" not in s:
                    continue
                s["time"].refresh()
                k = s["time"].shape[0]
                self.sensors[name] = {q: s[q][:k] for q in ("time", "specific_force",
                                                            "angular_rate") if q in s}
                self.sensors[name]["body"] = on

    def find_probe(self, f, wanted, body):
        """(probe, body): from /summary/NAME's attributes, else from the scenario's
        [[probes]] type = "bounce"; the first (of `body`, if given) unless `wanted` names
        one."""
        probes = {n: text(g.attrs.get("body", "")) for n, g in f.get("summary", {}).items()
                  if text(g.attrs.get("probe_type", "")) == "bounce"}
        for p in self.scenario.get("probes", []):
            if p.get("type") == "bounce":
                probes.setdefault(p.get("name", "bounce"), p.get("body"))
        if not probes:
            fail(f"{self.path}: no bounce probe (neither /summary/NAME with probe_type = "
                 "\"bounce\" nor a [[probes]] type = \"bounce\" entry in /scenario)")
        if wanted is None:
            of_body = [n for n, b in probes.items() if body is None or b == body]
            if not of_body:
                fail(f"{self.path}: no bounce probe on body '{body}' (the probes watch: "
                     f"{', '.join(sorted(set(probes.values())))})")
            wanted = of_body[0]
        if wanted not in probes:
            fail(f"{self.path}: no bounce probe '{wanted}' (there are: {', '.join(probes)})")
        if body is not None and probes[wanted] != body:
            fail(f"{self.path}: bounce probe '{wanted}' watches body '{probes[wanted]}', "
                 f"not '{body}'")
        return wanted, probes[wanted]

    def up(self):
        """n, the unit vector against gravity (+z without gravity)."""
        g = np.asarray(self.scenario.get("simulation", {}).get("gravity", [0.0, 0.0, 0.0]),
                       dtype=float)
        norm = np.linalg.norm(g)
        return -g / norm if norm > 0 else np.array([0.0, 0.0, 1.0])

    def height(self):
        """The centre of mass along n (its z when gravity is along -z)."""
        return self.position @ self.up()

    def horizontal_distance(self):
        """|x - x(0)| across n: how far the body has moved sideways since the first row."""
        d = self.position - self.position[0]
        n = self.up()
        return np.linalg.norm(d - np.outer(d @ n, n), axis=1)

    def phase(self, quantity):
        """One of the probe's per-phase quantities (derived ones too), or None."""
        if self.phases is None:
            return None
        if quantity in ("speed_in", "speed_out"):
            v = self.phase("velocity_" + quantity[len("speed_"):])
            return None if v is None else np.linalg.norm(np.atleast_2d(v), axis=1)
        if quantity == "normal_speed_in":
            v = self.phase("velocity_in")
            return None if v is None else -(np.atleast_2d(v) @ self.up())
        entry = self.phases.get(quantity)
        return None if entry is None else np.atleast_1d(entry[0])

    def unit(self, quantity):
        if quantity in ("speed_in", "speed_out", "normal_speed_in"):
            quantity = "velocity_in"
        entry = (self.phases or {}).get(quantity)
        return entry[1] if entry else "?"

    def count(self):
        touch = self.phase("touch_time")
        return 0 if touch is None else len(touch)

    def stem(self):
        return os.path.splitext(os.path.basename(self.path))[0]

    def title(self):
        name = self.scenario.get("simulation", {}).get("name", self.stem())
        return f"{name}: body '{self.body}', bounce probe '{self.probe}'"


def shade_phases(ax, run):
    """Each contact phase shaded, touch to leave (to the end of the run if it ended in one)."""
    touch, leave = run.phase("touch_time"), run.phase("leave_time")
    if touch is None:
        return
    end = run.time[-1] if len(run.time) else 0.0
    for i, (t0, t1) in enumerate(zip(touch, leave)):
        if np.isfinite(t0):
            ax.axvspan(t0, t1 if np.isfinite(t1) else end, color="orange", alpha=0.3, lw=0,
                       label="contact phases" if i == 0 else None)


def figure_trajectory(run):
    """The height of the centre of mass and the horizontal distance from the start against
    time, the contact phases shaded, each first touch marked on the height."""
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    height = run.height()
    top.plot(run.time, height, color="black", label=f"centre of mass of '{run.body}'")
    if run.floor_overlap is not None:
        top.plot(run.time, -run.floor_overlap, color="tab:blue", lw=0.8,
                 label="lowest point, above the floor")
    touch = run.phase("touch_time")
    if touch is not None and len(touch) and len(run.time):
        top.plot(touch, np.interp(touch, run.time, height), "v", color="red", ms=4,
                 label="first touch of each phase")
    top.set_ylabel("height [m]")
    bottom.plot(run.time, run.horizontal_distance(), color="purple",
                label="centre of mass, from its start")
    bottom.set_ylabel("horizontal distance [m]")
    bottom.set_xlabel("time [s]")
    for ax in (top, bottom):
        shade_phases(ax, run)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize="small")
    fig.suptitle(f"Trajectory (height along n = -g/|g|)\n{run.title()}", fontsize="medium")
    fig.tight_layout()
    return fig


def figure_ecor(run):
    """The eCOR of each contact phase three ways, and the normal incoming speed below."""
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    number = np.arange(1, run.count() + 1)
    for quantity, words, marker in [("ecor_speed", "speed |v_out| / |v_in|", "o"),
                                    ("ecor_normal", "normal -v_out.n / v_in.n", "s"),
                                    ("ecor_energy", "energy sqrt(E_out / E_in)", "^")]:
        top.plot(number, run.phase(quantity), marker=marker, ms=4, lw=0.8, label=words)
    top.axhline(1.0, color="gray", lw=0.8, ls="--")
    top.axhline(0.0, color="gray", lw=0.8)
    top.set_ylabel("eCOR [1]")
    top.legend(loc="best", fontsize="small")
    speed = run.phase("normal_speed_in")
    bottom.plot(number, speed, "o-", ms=4, lw=0.8, color="black")
    size = np.abs(speed[np.isfinite(speed) & (speed != 0)])
    if size.size and size.max() > 100 * size.min():  # decades apart: a log axis, both signs
        if (speed[np.isfinite(speed)] > 0).all():
            bottom.set_yscale("log")
        else:
            bottom.set_yscale("symlog", linthresh=size.min())
            bottom.axhline(0.0, color="gray", lw=0.8)
    bottom.set_ylabel(f"normal incoming speed -v_in.n [{run.unit('normal_speed_in')}]")
    bottom.set_xlabel("contact phase (bounce number)")
    for ax in (top, bottom):
        ax.grid(True, alpha=0.3)
    bottom.xaxis.get_major_locator().set_params(integer=True)
    fig.suptitle(f"Effective coefficient of restitution per contact phase\n{run.title()}",
                 fontsize="medium")
    fig.tight_layout()
    return fig


def table_lines(run):
    """The bounce table: a heading, the units, one line per phase, and a note for a phase the
    run ended in."""
    n = run.count()
    lines = [f"bounce '{run.probe}' on body '{run.body}': {n} contact phase(s)"]
    widths = [len(fmt.format(0.0)) for _, _, fmt in COLUMNS]
    lines.append("   # " + " ".join(f"{h:>{w}}" for (h, _, _), w in zip(COLUMNS, widths)))
    lines.append("     " + " ".join(f"{'[' + run.unit(q) + ']':>{w}}"
                                    for (_, q, _), w in zip(COLUMNS, widths)))
    columns = [run.phase(q) for _, q, _ in COLUMNS]
    for i in range(n):
        cells = [fmt.format(c[i]) if c is not None else f"{'?':>{w}}"
                 for (_, _, fmt), c, w in zip(COLUMNS, columns, widths)]
        lines.append(f"  {i + 1:2d} " + " ".join(cells))
    leave = run.phase("leave_time")
    for i in range(n):
        if leave is not None and not np.isfinite(leave[i]):
            lines.append(f"  phase {i + 1}: no leave time (nan): the run ended in contact; its "
                         "'out' values are the last known")
    return lines


def main(argv=None):
    parser = argparse.ArgumentParser(
        description="Plot a lander's bounces (trajectory, eCOR per contact phase, IMU trace) "
                    "and print the bounce probe's table.")
    parser.add_argument("run", metavar="RUN.h5", help="run file (HDF5)")
    parser.add_argument("--body", metavar="NAME",
                        help="the body to plot (default: the bounce probe's)")
    parser.add_argument("--probe", metavar="NAME",
                        help="the bounce probe to plot (default: the first, of --body if given)")
    parser.add_argument("--out", "--out-dir", metavar="DIR", dest="out",
                        help="where to write the figures (default: beside the run file)")
    args = parser.parse_args(argv)
    run = Run(args.run, args.probe, args.body)
    folder = args.out or os.path.dirname(os.path.abspath(run.path))
    os.makedirs(folder, exist_ok=True)

    def save(fig, suffix):
        out = os.path.join(folder, f"{run.stem()}_{suffix}.png")
        fig.savefig(out, dpi=120)
        plt.close(fig)
        print(f"wrote {out}")

    print(f"{run.path}:")
    if run.phases is None:
        print(f"  no /summary/{run.probe}: the run did not end; no bounce table, no eCOR figure")
    else:
        for line in table_lines(run):
            print("  " + line)
    save(figure_trajectory(run), "trajectory")
    if run.count() > 0:
        save(figure_ecor(run), "ecor")
    elif run.phases is not None:
        print("  no contact phase: no eCOR figure")
    for name, sensor in run.sensors.items():
        save(figure_imu(run, name, sensor), f"imu_{name}")
    if not run.sensors:
        print(f"  no IMU on '{run.body}' (/sensors): no IMU figure")
    return 0


if __name__ == "__main__":
    sys.exit(main())
