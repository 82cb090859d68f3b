#!/usr/bin/env bash
# A grain crossing a periodic face keeps flying in a straight line, and the run file says so:
# base.toml's two grains with the box periodic along x between -5 and 5 mm, the lower grain
# ("ball") launched at 1 m/s along x. In the run's 0.01 s both fall freely (g t^2 / 2 = 0.49 mm
# < the 1 mm gap to the floor; the ball leaves the upper grain behind), so the ball's unwrapped
# x is v t: 1 cm at the end, after one crossing of the face x = 5 mm. The time series carries the
# unwrapped centre (grain_position/ball, 1e-12 m), the last snapshot the wrapped one, x = 0, and
# the image counter (1, 0, 0); a run without [periodic] writes no /snapshots/image. Exported as a
# LAMMPS data file, the periodic axis has the box's bounds (-0.005 0.005 xlo xhi), and regolith
# reads the file back.
set -eu
bin=$1; base=$2; out=$3
rm -rf "$out" "$out.open"
"$bin" run "$base" --out "$out" --set grains.list.0.name=ball \
  --set 'grains.list.0.velocity=[1.0,0.0,0.0]' --set 'periodic.x=[-0.005,0.005]' \
  --set output.snapshot_interval=0.01 > "$out.log" 2>&1 ||
  { cat "$out.log"; echo "periodic_flight.sh: the run failed"; exit 1; }
"$bin" run "$base" --out "$out.open" > "$out.open.log" 2>&1 ||
  { cat "$out.open.log"; echo "periodic_flight.sh: the open run failed"; exit 1; }
/usr/bin/python3 - "$out/base.h5" "$out.open/base.h5" <<'PY'
import sys
import h5py
import numpy as np
with h5py.File(sys.argv[1], "r") as f:
    t = f["timeseries/time"][:]
    x = f["timeseries/grain_position/ball"][:, 0]
    err = np.max(np.abs(x - 1.0 * t))
    assert err < 1e-12, f"unwrapped x differs from v t by {err} m"
    assert abs(t[-1] - 0.01) < 1e-12 and abs(x[-1] - 0.01) < 1e-12, (t[-1], x[-1])
    ids = f["grains/id"][:]
    ball = int(np.where(ids == 0)[0][0])
    image = f["snapshots/image"]
    assert image.dtype == np.int32 and image.attrs["unit"] in ("1", b"1"), (image.dtype, dict(image.attrs))
    assert list(image[-1, ball]) == [1, 0, 0], image[-1, ball]
    xw = f["snapshots/position"][-1, ball, 0]
    assert abs(xw) < 1e-12, f"wrapped x {xw}"
with h5py.File(sys.argv[2], "r") as f:
    assert "image" not in f["snapshots"], "an open run wrote /snapshots/image"
print(f"ok: unwrapped x = v t within {err:.1e} m; wrapped x = {xw:.1e} m, image (1, 0, 0)")
PY
"$bin" export-bed "$base" "$out/bed.data" --set 'periodic.x=[-0.005,0.005]' > /dev/null
grep -q '^-0.0050000000000000001 0.0050000000000000001 xlo xhi$' "$out/bed.data" ||
  { head -12 "$out/bed.data"; echo "periodic_flight.sh: the data file's x bounds are not the box's"; exit 1; }
"$bin" validate "$base" --set 'periodic.x=[-0.005,0.005]' --set grains.list=[] \
  --set grains.file="$out/bed.data" --set grains.file_material=glass > /dev/null ||
  { echo "periodic_flight.sh: the exported file does not read back"; exit 1; }
echo "ok: the data file carries the periodic box"
