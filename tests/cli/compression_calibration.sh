#!/usr/bin/env bash
# usage: compression_calibration.sh REGOLITH OUT_DIR
# The calibration suite's uniaxial compression (scenarios/calibration/compression*.toml,
# tools/compression.py) on half its sample (2,000 grains, 4 cm x 2 cm periodic in y), at its
# production step and piston speed, for 40 ms (past the window, short of the overlap bound). What a quasi-static oedometric test must show over the fit
# window (tools/compression.py --json):
# - equilibrium: the floor carries the piston's load plus the bed's weight, to 3%; the two x
#   walls carry the same lateral force, to 5% (mean over the window);
# - the measured constrained modulus lies below the uniform-strain (Voigt) estimate at the
#   measured packing and coordination, an upper bound (minimum potential energy);
# - 0 < K0 < 1, so 0 < nu < 0.5: a stable isotropic solid.
set -eu
bin=$1; out=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
py=${PYTHON:-/usr/bin/python3}
rm -rf "$out"; mkdir -p "$out"
bed="$out/bed.h5"
half=(--set "periodic.y=[-0.01, 0.01]")
"$bin" run "$root/scenarios/calibration/compression_bed.toml" --out "$out/bed" "${half[@]}" \
  --set grains.bed.count=2000 --set "grains.bed.save=\"$bed\"" \
  --set "grains.bed.region={type=\"box\", lo=[-0.02, -0.01, 0.0], hi=[0.02, 0.01, 0.05], lattice=\"random\"}" \
  > "$out/bed.log" 2>&1 || { tail -5 "$out/bed.log"; echo "compression_calibration.sh: settling failed"; exit 1; }
top=$("$py" "$root/tools/piston_height.py" "$bed")
"$bin" run "$root/scenarios/calibration/compression.toml" --out "$out/run" "${half[@]}" \
  --set "grains.checkpoint=\"$bed\"" --set "walls.3.point=[0.0, 0.0, $top]" \
  --set simulation.duration=0.04 > "$out/run.log" 2>&1 || {
  # past the window the piston may reach the overlap bound (exit 3, files closed), as in
  # tools/compression.sh
  rc=$?
  if [ $rc -ne 3 ] || ! grep -q "maximum overlap is" "$out/run.log"; then
    tail -5 "$out/run.log"; echo "compression_calibration.sh: the compression failed ($rc)"; exit 1
  fi
}
"$py" "$root/tools/compression.py" "$out/run/compression.h5" --json "$out/fit.json" || exit 1
"$py" - "$out/fit.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
bad = []
if abs(r["floor_over_piston"] - 1) > 0.03:
    bad.append(f"floor over piston (less the weight) {r['floor_over_piston']:.4f}, not 1 to 3%")
if abs(r["x_walls_ratio"] - 1) > 0.05:
    bad.append(f"x_hi over x_lo force {r['x_walls_ratio']:.4f}, not 1 to 5%")
if not r["constrained_modulus_pa"] < r["voigt_constrained_modulus_pa"]:
    bad.append(f"M {r['constrained_modulus_pa']:.4g} Pa above the Voigt bound "
               f"{r['voigt_constrained_modulus_pa']:.4g} Pa")
if not 0 < r["lateral_ratio_k0"] < 1:
    bad.append(f"K0 {r['lateral_ratio_k0']:.3f} outside (0, 1)")
if bad:
    sys.exit("compression_calibration.sh: " + "; ".join(bad))
print(f"ok: M {r['constrained_modulus_pa'] / 1e6:.2f} MPa (Voigt {r['voigt_constrained_modulus_pa'] / 1e6:.2f}), "
      f"K0 {r['lateral_ratio_k0']:.3f}, floor/piston {r['floor_over_piston']:.4f}, "
      f"x walls {r['x_walls_ratio']:.4f}")
PY
