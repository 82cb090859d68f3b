#!/usr/bin/python3
"""Plot a touchdown run (a sampler head on a hysteretic-spring arm under a spacecraft, pushed
into a bed; `[[probes]] type = "touchdown"`) as the figures of thesis Sec. 3.5, and print its
summary.

    plot_touchdown.py RUN.h5 [RUN.h5 ...] [--probe NAME] [--out-dir DIR] [--label NAME ...]

For each run file it writes, beside it (or in DIR):
  STEM_spring.png        Fig. 3.11: head-spacecraft displacement (the spring's compression, cm)
                         and the spring force (N) against time, two y axes;
  STEM_ground_force.png  Fig. 3.12: the ground force on the head (N, scatter, right axis) and
                         the heights above the undisturbed bed surface (cm, left axis) of the
                         head's lowest point and of the spacecraft's centre of mass, less its
                         initial height above the head (the curves part by the compression);
  STEM_imu_SENSOR.png    the specific force and angular rate of each /sensors/SENSOR, if any;
and, once for all the runs given, STEM_spacecraft_speed.png (STEM of the first): Fig. 3.17, the
spacecraft's vertical speed (cm/s) against time, one curve per run labelled by the bed's
friction (from the run's /scenario and the material presets in assets/materials).

It prints each run's /summary/NAME (written when the run ended) in words with units. A run
stopped early has no summary: the figures are drawn, heights are then measured from z = 0.

Needs Debian's python3-h5py and python3-matplotlib (tools/setup.sh), installed for
/usr/bin/python3. Schema: docs/output.md; the probe and its summary: docs/scenarios.md.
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
    sys.exit("plot_touchdown.py: h5py is missing; run it with /usr/bin/python3 "
             "(Debian package python3-h5py)")

try:
    import tomllib  # Python >= 3.11
except ImportError:  # the run's scenario is then not read: names come from /summary
    tomllib = None

ASSETS = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "assets")


def text(value):
    """HDF5 fixed-length strings arrive as bytes."""
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray) and value.shape == ():
        return text(value[()])
    return str(value)


def scenario_of(f):
    """The run's resolved scenario as a dict ({} if it cannot be read)."""
    if tomllib is None or "scenario" not in f:
        return {}
    try:
        return tomllib.loads(text(f["scenario"][()]))
    except tomllib.TOMLDecodeError:
        return {}


class Run:
    """What the figures need from one run file: the touchdown probe's bodies and joint, the
    time series, the summary and the sensors."""

    def __init__(self, path, probe=None):
        if not os.path.isfile(path):
            sys.exit(f"plot_touchdown.py: {path}: no such file")
        try:
            f = h5py.File(path, "r", libver="latest", swmr=True)
        except OSError as e:
            sys.exit(f"plot_touchdown.py: {path}: cannot open as HDF5: {e}")
        self.path = path
        with f:
            if "timeseries" not in f or "time" not in f["timeseries"]:
                sys.exit(f"plot_touchdown.py: {path}: no /timeseries/time; "
                         "not a regolith run file?")
            self.scenario = scenario_of(f)
            self.summaries = {}  # {probe: [(quantity, value, unit, description)]}
            self.summary_attrs = {}
            for name, g in f.get("summary", {}).items():
                self.summaries[name] = [
                    (q, d[()].item(), text(d.attrs.get("unit", "")),
                     text(d.attrs.get("description", "")))
                    for q, d in g.items()]
                self.summary_attrs[name] = {k: text(v) for k, v in g.attrs.items()}
            self.probe, self.head, self.spacecraft, self.joint = self.find_probe(probe)
            ts = f["timeseries"]
            time = ts["time"]
            time.refresh()
            rows = time.shape[0]  # complete rows: under SWMR a column may hold a few more
            self.time = time[:rows]

            def column(name):
                if name not in ts:
                    return None
                ts[name].refresh()
                return ts[name][:rows]

            self.compression = column(f"joint_compression/{self.joint}")
            self.spring_force = column(f"joint_force/{self.joint}")
            self.ground_force = column(f"body_contact_force_magnitude/{self.head}")
            self.penetration = column(f"penetration_depth/{self.head}")
            self.head_position = column(f"body_position/{self.head}")
            self.spacecraft_position = column(f"body_position/{self.spacecraft}")
            self.spacecraft_velocity = column(f"body_velocity/{self.spacecraft}")
            for what, data in [("joint_compression", self.compression),
                               ("body_position", self.spacecraft_position),
                               ("body_velocity", self.spacecraft_velocity)]:
                if data is None:
                    sys.exit(f"plot_touchdown.py: {path}: no /timeseries/{what} of the "
                             f"touchdown probe's joint '{self.joint}' or spacecraft "
                             f"'{self.spacecraft}'")
            self.sensors = {}
            for name, g in f.get("sensors", {}).items():
                g["time"].refresh()
                k = g["time"].shape[0]
                self.sensors[name] = {q: g[q][:k] for q in ("time", "specific_force",
                                                            "angular_rate") if q in g}
                self.sensors[name]["body"] = next(
                    (s.get("body") for s in self.scenario.get("sensors", [])
                     if s.get("name") == name), None)

    def find_probe(self, wanted):
        """(probe, head, spacecraft, joint): from /summary/NAME's attributes, else from the
        scenario's [[probes]] type = "touchdown"; the first unless `wanted` names one."""
        probes = {n: (a.get("head"), a.get("spacecraft"), a.get("joint"))
                  for n, a in self.summary_attrs.items() if a.get("probe_type") == "touchdown"}
        for p in self.scenario.get("probes", []):
            if p.get("type") == "touchdown":
                probes.setdefault(p.get("name", "touchdown"),
                                  (p.get("head"), p.get("spacecraft"), p.get("joint")))
        if not probes:
            sys.exit(f"plot_touchdown.py: {self.path}: no touchdown probe (neither /summary "
                     "nor a [[probes]] type = \"touchdown\" entry in /scenario)")
        if wanted is None:
            wanted = next(iter(probes))
        if wanted not in probes:
            sys.exit(f"plot_touchdown.py: {self.path}: no touchdown probe '{wanted}' "
                     f"(there are: {', '.join(probes)})")
        return (wanted,) + probes[wanted]

    def summary_value(self, quantity):
        for q, value, _, _ in self.summaries.get(self.probe, []):
            if q == quantity:
                return value
        return None

    def surface(self):
        """(z of the undisturbed bed surface, its description for axis labels)."""
        z = self.summary_value("bed_surface_height")
        if z is None:
            return 0.0, "z = 0 (no summary: the run did not end)"
        return z, "the undisturbed bed surface"

    def stem(self):
        return os.path.splitext(os.path.basename(self.path))[0]

    def friction(self):
        """The bed's friction in words, 'mu_s = 0.41, mu_r = 0.1', from the scenario and the
        material's preset; None if unknown."""
        grains = self.scenario.get("grains", {})
        name = grains.get("bed", {}).get("material") or grains.get("file_material")
        if not name:  # a bed from a checkpoint: the material most of the run's grains have
            with h5py.File(self.path, "r", swmr=True) as f:
                if "materials" in f and "grains/material" in f:
                    counts = np.bincount(f["grains/material"][()])
                    if counts.size:
                        name = text(f["materials"][int(np.argmax(counts))])
        material = dict(self.scenario.get("materials", {}).get(name, {})) if name else {}
        preset = material.get("preset")
        if preset and tomllib is not None:
            path = os.path.join(ASSETS, "materials", f"{preset}.toml")
            if os.path.isfile(path):
                with open(path, "rb") as fh:
                    material = {**tomllib.load(fh), **material}
        mu_s, mu_r = material.get("friction_static"), material.get("friction_rolling")
        if mu_s is None and mu_r is None:
            return None
        words = [f"\u03bc_s = {mu_s:g}" if mu_s is not None else None,
                 f"\u03bc_r = {mu_r:g}" if mu_r is not None else None]
        return ", ".join(w for w in words if w)

    def title(self):
        name = self.scenario.get("simulation", {}).get("name", self.stem())
        friction = self.friction()
        return f"{name}: head '{self.head}' under spacecraft '{self.spacecraft}'" + (
            f", bed {friction}" if friction else "")


def figure_spring(run):
    """Thesis Fig. 3.11: the displacement between head and spacecraft (the spring's compression)
    and the spring force."""
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(run.time, 100 * run.compression, color="black",
            label="head\u2013spacecraft displacement (spring compression)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("spring compression [cm]")
    ax.grid(True, alpha=0.3)
    handles = ax.get_legend_handles_labels()
    if run.spring_force is not None:
        right = ax.twinx()
        right.plot(run.time, run.spring_force, color="c", label="spring force")
        right.set_ylabel("spring force [N]")
        h, labels = right.get_legend_handles_labels()
        handles = (handles[0] + h, handles[1] + labels)
    ax.legend(*handles, loc="best", fontsize="small")
    ax.set_title(f"Spring compression and force, joint '{run.joint}'\n{run.title()}",
                 fontsize="medium")
    fig.tight_layout()
    return fig


def figure_ground_force(run):
    """Thesis Fig. 3.12: the ground force on the head (scatter, right axis) and the heights of
    the head and of the spacecraft above the undisturbed surface (left axis)."""
    surface, where = run.surface()
    fig, ax = plt.subplots(figsize=(8, 4.5))
    if run.penetration is not None:
        head, head_words = -run.penetration, f"lowest point of head '{run.head}'"
    else:
        head, head_words = run.head_position[:, 2] - surface, f"head '{run.head}' (centre of mass)"
    ax.plot(run.time, 100 * head, color="tab:blue", label=head_words)
    # the spacecraft less its initial height above the head, as in the thesis' figure: the two
    # curves part by the spring's compression
    sc = run.spacecraft_position[:, 2] - surface
    offset = sc[0] - head[0]
    ax.plot(run.time, 100 * (sc - offset), color="purple",
            label=f"spacecraft '{run.spacecraft}', less its initial {100 * offset:.3g} cm "
                  "above the head")
    ax.set_xlabel("time [s]")
    ax.set_ylabel(f"height above {where} [cm]")
    ax.grid(True, alpha=0.3)
    handles = ax.get_legend_handles_labels()
    if run.ground_force is not None:
        right = ax.twinx()
        right.scatter(run.time, run.ground_force, s=6, color="red",
                      label=f"ground force on head '{run.head}'")
        right.set_ylabel("ground force magnitude [N]")
        h, labels = right.get_legend_handles_labels()
        handles = (handles[0] + h, handles[1] + labels)
    ax.legend(*handles, loc="best", fontsize="small")
    ax.set_title(f"Ground force on the head and heights above the bed\n{run.title()}",
                 fontsize="medium")
    fig.tight_layout()
    return fig


def figure_speed(runs, labels=None):
    """Thesis Fig. 3.17: the spacecraft's vertical speed, one curve per run, labelled by the
    bed's friction (and by `labels`, one per run, if given); the summary's sample at
    speed_time marked."""
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for k, run in enumerate(runs):
        label = run.friction() or run.stem()
        if labels:
            label = f"{labels[k]}: {label}" if run.friction() else labels[k]
        line, = ax.plot(run.time, 100 * run.spacecraft_velocity[:, 2], label=label)
        t, v = run.summary_value("spacecraft_vertical_speed_time"), \
            run.summary_value("spacecraft_vertical_speed")
        if t is not None and v is not None and np.isfinite(v):
            ax.plot([t], [100 * v], "o", color=line.get_color())
            ax.annotate(f"{100 * v:.3g} cm/s at {t:.3g} s", (t, 100 * v), xytext=(4, 4),
                        textcoords="offset points", fontsize="small", color=line.get_color())
    ax.set_xlabel("time [s]")
    ax.set_ylabel("spacecraft vertical speed [cm/s]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small", title="bed friction")
    ax.set_title("Vertical speed of the spacecraft (+ up)", fontsize="medium")
    fig.tight_layout()
    return fig


def figure_imu(run, name, sensor):
    """An IMU's trace: specific force and angular rate, sensor axes."""
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    on = f" on '{sensor['body']}'" if sensor.get("body") else ""
    for ax, (quantity, words, unit) in zip(axes, [
            ("specific_force", "specific force", "m/s\u00b2"),
            ("angular_rate", "angular rate", "rad/s")]):
        data = sensor.get(quantity)
        if data is not None:
            for i, axis in enumerate("xyz"):
                ax.plot(sensor["time"], data[:, i], label=f"{words}, {axis}")
            ax.legend(loc="best", fontsize="small")
        ax.set_ylabel(f"{words} [{unit}]")
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(f"IMU '{name}'{on}, sensor axes\n{run.title()}", fontsize="medium")
    fig.tight_layout()
    return fig


def summary_lines(run):
    """The run's summary in words: "touchdown 'tag': peak ground force = 382.933 N (...)"."""
    lines = []
    for probe, values in run.summaries.items():
        for quantity, value, unit, description in values:
            words = quantity.replace("_", " ")
            shown = "not reached" if isinstance(value, float) and not np.isfinite(value) else \
                f"{value:.6g}" + ("" if unit in ("", "1") else f" {unit}")
            lines.append(f"touchdown '{probe}': {words} = {shown} ({description})")
    return lines


def main(argv=None):
    parser = argparse.ArgumentParser(
        description="Plot touchdown runs (thesis Fig. 3.11, 3.12, 3.17 and the IMU trace) and "
                    "print their summaries.")
    parser.add_argument("runs", metavar="RUN.h5", nargs="+", help="run files (HDF5)")
    parser.add_argument("--probe", metavar="NAME",
                        help="the touchdown probe to plot (default: the first)")
    parser.add_argument("--out-dir", metavar="DIR",
                        help="where to write the figures (default: beside each run file)")
    parser.add_argument("--label", metavar="NAME", action="append",
                        help="a run's name in the speed figure's legend, once per run in their "
                             "order (default: the bed friction alone)")
    args = parser.parse_args(argv)
    labels = args.label
    if labels and len(labels) != len(args.runs):
        parser.error(f"--label given {len(labels)} time(s) for {len(args.runs)} run(s)")
    runs = [Run(p, args.probe) for p in args.runs]
    if args.out_dir:
        os.makedirs(args.out_dir, exist_ok=True)

    def save(fig, run, suffix):
        folder = args.out_dir or os.path.dirname(os.path.abspath(run.path))
        out = os.path.join(folder, f"{run.stem()}_{suffix}.png")
        fig.savefig(out, dpi=120)
        plt.close(fig)
        print(f"wrote {out}")

    for run in runs:
        print(f"{run.path}:")
        lines = summary_lines(run)
        for line in lines:
            print("  " + line)
        if not lines:
            print("  no /summary: the run did not end")
        save(figure_spring(run), run, "spring")
        save(figure_ground_force(run), run, "ground_force")
        for name, sensor in run.sensors.items():
            save(figure_imu(run, name, sensor), run, f"imu_{name}")
    save(figure_speed(runs, labels), runs[0], "spacecraft_speed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
