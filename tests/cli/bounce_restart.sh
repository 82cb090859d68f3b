#!/usr/bin/env bash
# usage: bounce_restart.sh REGOLITH SCENARIO OUTDIR
# MASCOT on the rigid floor (scenarios/mascot_rigid_floor.toml), 2 s: its first contact phase
# lasts from 0.63 to 0.73 s. A run stopped at 0.7 s, in the middle of that contact, and restarted
# from its checkpoint must write the straight run's bounce table (/summary/bounce), number for
# number: the open phase and the floor contact's history come back from the checkpoint
# (/bounce_probes/bounce, /bodies/mascot/floor_contacts).
set -u
bin=$1; scenario=$2; out=$3
rm -rf "$out"; mkdir -p "$out"
sets=(--set simulation.duration=2.0 --set output.timeseries_interval=0.01)
"$bin" run "$scenario" --out "$out/whole" "${sets[@]}" >"$out/whole.txt" 2>&1 ||
  { cat "$out/whole.txt"; echo "whole run failed"; exit 1; }
"$bin" run "$scenario" --out "$out/part" --set simulation.duration=0.7 \
  --set output.timeseries_interval=0.01 >"$out/first.txt" 2>&1 ||
  { cat "$out/first.txt"; echo "first part failed"; exit 1; }
"$bin" run "$scenario" --out "$out/part" "${sets[@]}" \
  --restart "$out/part/mascot_rigid_floor_checkpoint.h5" >"$out/part.txt" 2>&1 ||
  { cat "$out/part.txt"; echo "restart failed"; exit 1; }
/usr/bin/python3 - "$out/whole/mascot_rigid_floor.h5" "$out/part/mascot_rigid_floor.h5" <<'PY' || exit 1
import sys
import h5py
import numpy as np
with h5py.File(sys.argv[1], "r") as a, h5py.File(sys.argv[2], "r") as b:
    sa, sb = a["summary/bounce"], b["summary/bounce"]
    names = sorted(sa)
    if names != sorted(sb):
        sys.exit(f"quantities differ: {names} vs {sorted(sb)}")
    for n in names:
        if not np.array_equal(sa[n][()], sb[n][()], equal_nan=True):
            sys.exit(f"{n}: straight {sa[n][()]!r}, restarted {sb[n][()]!r}")
    touch, leave = sa["touch_time"][()], sa["leave_time"][()]
    if not (len(touch) >= 1 and touch[0] < 0.7 < leave[0]):
        sys.exit(f"the case does not straddle the restart: first phase {touch[:1]} to {leave[:1]} s")
    print(f"ok: {len(names)} quantities equal over {len(touch)} phase(s); the first, "
          f"{touch[0]:.3f} to {leave[0]:.3f} s (eCOR {sa['ecor_speed'][0]:.4f}), spans the restart")
PY
