#!/usr/bin/env bash
# A bed settles around a grain placed before it, and grains below a height can be fixed
# (tests/cli/intruder_bed.toml: a 6 mm intruder on the floor, 800 grains of 2 mm around it).
# 1. with_bed: at t = 0 the intruder is still at the bottom (centre within 0.1 mm of its
#    radius above the floor: the bed fell on it, not under it), bed grains lie above its top in
#    its column, and the run found no initial overlap; its probe's bed surface leaves it out.
# 2. grains.fixed_below = 2.5 mm: every grain whose centre starts below it (the bottom layer,
#    resting on the floor at z = r = 2 mm) keeps its position bit for bit and a zero velocity in
#    every snapshot; the grains above move.
set -eu
bin=$1; toml=$2; out=$3
rm -rf "$out" "$out.fixed"
"$bin" run "$toml" --out "$out" --set 'probes=[{type="penetration", grain="intruder"}]' \
  > "$out.log" 2>&1 || { cat "$out.log"; echo "intruder_bed.sh: the run failed"; exit 1; }
"$bin" run "$toml" --out "$out.fixed" --set grains.fixed_below=0.0025 --set simulation.name=fixed \
  > "$out.fixed.log" 2>&1 || { cat "$out.fixed.log"; echo "intruder_bed.sh: the fixed run failed"; exit 1; }
/usr/bin/python3 - "$out/intruder_bed.h5" "$out.fixed/fixed.h5" <<'PY'
import sys
import h5py
import numpy as np
with h5py.File(sys.argv[1], "r") as f:
    z = f["timeseries/probe_position/intruder"][0, 2]
    assert abs(z - 0.006) < 1e-4, f"intruder centre at z = {z} m at t = 0, not on the floor"
    ids = f["grains/id"][:]
    x = f["snapshots/position"][0]
    me = int(np.where(ids == 0)[0][0])  # the first grain placed: the intruder
    assert abs(x[me, 2] - z) < 1e-12, (x[me, 2], z)
    d = x[:, :2] - x[me, :2]
    d -= 0.04 * np.round(d / 0.04)
    above = np.count_nonzero((np.hypot(d[:, 0], d[:, 1]) < 0.006) & (x[:, 2] > 0.012))
    assert above >= 3, f"only {above} bed grains above the intruder"
    depth = f["timeseries/penetration_depth/intruder"][0]
    assert depth > 0.004, f"depth {depth} m: the surface must be the bed's top, above the intruder"
with h5py.File(sys.argv[2], "r") as f:
    x = f["snapshots/position"][:]
    v = f["snapshots/velocity"][:]
    low = x[0, :, 2] < 0.0025
    n = int(np.count_nonzero(low))
    assert n >= 20, f"{n} grains below 2.5 mm"
    assert np.array_equal(x[:, low], np.broadcast_to(x[0, low], x[:, low].shape)), "a fixed grain moved"
    assert not np.any(v[:, low]), "a fixed grain has a velocity"
    moved = np.max(np.linalg.norm(x[-1, ~low] - x[0, ~low], axis=1))
    assert moved > 0, "nothing moved"
print(f"ok: intruder at z = {z:.5f} m under {above} grains, depth {depth:.4f} m; {n} grains fixed")
PY
