#!/usr/bin/python3
"""Plot time-series columns of a regolith run file against time.

    plot_timeseries.py RUN.h5 COLUMN [COLUMN ...] [--out FIG.png]

COLUMN is a dataset under /timeseries, e.g. kinetic_energy or wall_force/floor; a vector
column is drawn as its x, y and z components, and NAME_x, NAME_y, NAME_z or NAME_norm picks
one. Columns with the same unit share a panel; each panel's y axis carries the unit.

Works on a run that is still going or was killed: the file is opened in HDF5's SWMR read mode.
Needs Debian's python3-h5py and python3-matplotlib, which are installed for /usr/bin/python3
(not for a pyenv or venv python that may come first on PATH). Schema: docs/output.md.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed: the figure only goes to a file
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

try:
    import h5py  # noqa: E402
except ImportError:
    sys.exit("plot_timeseries.py: h5py is missing; run it with /usr/bin/python3 "
             "(Debian package python3-h5py)")

# Axis and legend labels for columns whose dataset name reads badly.
PRETTY_NAMES = {
    "penetration_depth": "penetration depth",
}
COMPONENTS = {"_x": 0, "_y": 1, "_z": 2}


def text(value):
    """HDF5 fixed-length strings arrive as bytes."""
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray) and value.shape == ():
        return text(value[()])
    return str(value)


def series_columns(timeseries):
    """{name: dataset} for every column under /timeseries, nested groups as 'a/b'."""
    found = {}

    def visit(name, obj):
        if isinstance(obj, h5py.Dataset) and name not in ("time", "step"):
            found[name] = obj

    timeseries.visititems(visit)
    return found


def resolve(request, columns):
    """(dataset name, component or None or 'norm') for a requested column, or None."""
    if request in columns:
        return request, None
    for suffix, index in list(COMPONENTS.items()) + [("_norm", "norm")]:
        if request.endswith(suffix):
            base = request[: -len(suffix)]
            if base in columns and columns[base].ndim == 2:
                return base, index
    return None


def pretty(name):
    return PRETTY_NAMES.get(name, name)


def main(argv=None):
    parser = argparse.ArgumentParser(
        description="Plot time-series columns of a regolith run file (RUN.h5) against time.")
    parser.add_argument("run", metavar="RUN.h5", help="the run's HDF5 file")
    parser.add_argument("columns", metavar="COLUMN", nargs="+",
                        help="columns under /timeseries, e.g. kinetic_energy wall_force/floor")
    parser.add_argument("--out", metavar="FIG.png",
                        help="figure to write (default: RUN_timeseries.png beside RUN.h5)")
    args = parser.parse_args(argv)

    if not os.path.isfile(args.run):
        sys.exit(f"plot_timeseries.py: {args.run}: no such file")
    try:
        # SWMR read: the run may still be writing; libver='latest' matches how it was written.
        f = h5py.File(args.run, "r", libver="latest", swmr=True)
    except OSError as e:
        sys.exit(f"plot_timeseries.py: {args.run}: cannot open as HDF5: {e}")

    with f:
        if "timeseries" not in f or "time" not in f["timeseries"]:
            sys.exit(f"plot_timeseries.py: {args.run}: no /timeseries/time; "
                     "not a regolith run file?")
        ts = f["timeseries"]
        columns = series_columns(ts)
        wanted = []
        missing = [c for c in args.columns if resolve(c, columns) is None]
        if missing:
            available = ", ".join(
                f"{n} [{text(d.attrs.get('unit', ''))}]" + (" (vector)" if d.ndim == 2 else "")
                for n, d in sorted(columns.items())) or "(none)"
            sys.exit(f"plot_timeseries.py: {args.run}: no time-series column "
                     f"{', '.join(repr(m) for m in missing)}\navailable columns: {available}")
        for request in args.columns:
            wanted.append((request,) + resolve(request, columns))

        # The length of /timeseries/time is the number of complete rows: under SWMR a column
        # may already hold a few rows more.
        time_ds = ts["time"]
        time_ds.refresh()
        rows = time_ds.shape[0]
        time = time_ds[:rows]
        time_unit = text(time_ds.attrs.get("unit", "s")) or "s"

        # One panel per unit, in the order the units first appear.
        panels = {}
        for request, name, component in wanted:
            ds = columns[name]
            ds.refresh()
            unit = text(ds.attrs.get("unit", ""))
            data = ds[:rows]
            if data.ndim == 1:
                lines = [(pretty(name), data)]
            elif component is None:
                lines = [(f"{pretty(name)} {axis}", data[:, i]) for i, axis in enumerate("xyz")]
            elif component == "norm":
                lines = [(f"|{pretty(name)}|", np.linalg.norm(data, axis=1))]
            else:
                lines = [(f"{pretty(name)} {'xyz'[component]}", data[:, component])]
            panel = panels.setdefault(unit, {"names": [], "lines": []})
            panel["names"].append(pretty(name))
            panel["lines"].extend(lines)

    fig, axes = plt.subplots(len(panels), 1, sharex=True, squeeze=False,
                             figsize=(8, 2.8 * len(panels) + 0.6))
    for ax, (unit, panel) in zip(axes[:, 0], panels.items()):
        lines = panel["lines"]
        for label, y in lines:
            ax.plot(time, y, label=label)
        unit_text = f" [{unit}]" if unit else ""
        if len(lines) == 1:
            ax.set_ylabel(lines[0][0] + unit_text)
        elif len(set(panel["names"])) == 1:  # the components of one vector column
            ax.set_ylabel(panel["names"][0] + unit_text)
        else:
            ax.set_ylabel(unit_text.strip() or "value")
        if len(lines) > 1:
            ax.legend(loc="best", fontsize="small")
        ax.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel(f"time [{time_unit}]")
    fig.suptitle(os.path.basename(args.run))
    fig.tight_layout()

    out = args.out or os.path.splitext(args.run)[0] + "_timeseries.png"
    fig.savefig(out, dpi=120)
    print(f"wrote {out} ({rows} rows)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
