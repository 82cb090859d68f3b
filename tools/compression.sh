#!/usr/bin/env bash
# The uniaxial (oedometric) compression of the calibration suite (thesis Sec. 3.4.1): for each
# material preset and bed seed, settles scenarios/calibration/compression_bed.toml, puts the
# piston of compression.toml 0.05 mm above its highest grain, presses, and measures with
# tools/compression.py. Writes out/calibration/compression/PRESET_sSEED/ (runs, fit.json,
# stress_strain.png) and out/calibration/compression.md (mean and standard deviation over the
# seeds). ~2.5 minutes per preset and seed on one core.
#   PRESETS="moderate glass_beads gravel" SEEDS="1 2 3" JOBS=2 SOUND_SPEED=200 tools/compression.sh
# DURATION (s, default: compression.toml's 0.06) for a loose packing whose top layer takes
# longer to pack (gravel: 0.12).
set -euo pipefail
regolith=${REGOLITH:-build/regolith}
cd "$(dirname "$0")/.."
presets=${PRESETS:-moderate glass_beads gravel}; seeds=${SEEDS:-1 2 3}; jobs=${JOBS:-2}
sound=${SOUND_SPEED:-200}
duration=${DURATION:-}
out=out/calibration/compression; mkdir -p "$out"
one() {
  set -eu
  p=${1% *}; s=${1#* }
  d=$out/${p}_s$s; mkdir -p "$d"
  bed=out/beds/compression_${p}_s$s.h5
  mat=(--set materials.grain.preset="$p")
  dur=(); [ -n "$duration" ] && dur=(--set simulation.duration="$duration")
  "$regolith" run scenarios/calibration/compression_bed.toml --out "$d/bed" "${mat[@]}" \
    --set grains.bed.seed="$s" --set "grains.bed.save=\"$bed\"" > "$d/bed.log" 2>&1 ||
    { echo "compression.sh: $p seed $s: settling failed (log: $d/bed.log)" >&2; return 1; }
  top=$(/usr/bin/python3 tools/piston_height.py "$bed")
  # A denser packing (glass beads) reaches the window sooner, and the piston then presses on
  # until the largest overlap reaches simulation.max_overlap_ratio: the run stops there with exit
  # 3 and closed files, past the window, which is all the fits need.
  rc=0
  "$regolith" run scenarios/calibration/compression.toml --out "$d/run" "${mat[@]}" "${dur[@]}" \
    --set "grains.checkpoint=\"$bed\"" --set "walls.3.point=[0.0, 0.0, $top]" > "$d/run.log" 2>&1 || rc=$?
  if [ $rc -eq 3 ] && grep -q "maximum overlap is" "$d/run.log"; then
    echo "compression.sh: $p seed $s: the piston stopped at the overlap bound ($(grep -o 'unstable at t = [0-9.e-]* s' "$d/run.log" | head -1))" >&2
  elif [ $rc -ne 0 ]; then
    echo "compression.sh: $p seed $s: compression failed (log: $d/run.log)" >&2; return 1
  fi
  /usr/bin/python3 tools/compression.py "$d/run/compression.h5" --sound-speed "$sound" \
    --json "$d/fit.json" --plot "$d/stress_strain.png"
}
export -f one
export regolith out sound duration
status=0  # a failed bed does not keep the others out of the table
for p in $presets; do for s in $seeds; do echo "$p $s"; done; done |
  xargs -P "$jobs" -I{} bash -c 'one "{}"' || status=1
# the table: every preset and seed measured in the folder so far
/usr/bin/python3 - "$out" <<'PY'
import json, pathlib, sys
import numpy as np
out = pathlib.Path(sys.argv[1])
presets = sorted({f.parent.name.rsplit("_s", 1)[0] for f in out.glob("*_s*/fit.json")})
rows = ["| preset | seeds | M (MPa) | K0 | nu | E (MPa) | packing | c_p (m/s) | Z | M / Voigt | k_n for "
        "c_p = %s m/s (N/m) |", "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
all_fits = []
for p in presets:
    fits = [json.loads(f.read_text()) for f in sorted(out.glob(f"{p}_s*/fit.json"))]
    all_fits += fits
    if not fits:
        continue
    def ms(key, scale=1.0, fmt="{:.2f}"):
        v = np.array([f[key] for f in fits]) * scale
        return (fmt + " ± " + fmt).format(v.mean(), v.std(ddof=1) if len(v) > 1 else 0.0)
    ratio = np.array([f["constrained_modulus_pa"] / f["voigt_constrained_modulus_pa"] for f in fits])
    rows.append(f"| {p} | {len(fits)} | {ms('constrained_modulus_pa', 1e-6)} | "
                f"{ms('lateral_ratio_k0')} | {ms('poisson_ratio')} | {ms('youngs_modulus_pa', 1e-6)} | "
                f"{ms('packing_fraction', fmt='{:.3f}')} | {ms('p_wave_speed_m_s', fmt='{:.0f}')} | "
                f"{ms('coordination_number')} | {ratio.mean():.2f} | "
                f"{ms('k_n_for_target_n_m', 1.0, '{:.3g}') if 'k_n_for_target_n_m' in fits[0] else '-'} |")
k_n = all_fits[0]["k_n"] if all_fits else 0
text = "\n".join(rows).replace("%s", str(all_fits[0].get("sound_speed_target_m_s", "-")) if all_fits else "-")
text += f"\n\nk_n = {k_n:g} N/m in every run; mean ± standard deviation over the seeds.\n"
(out.parent / "compression.md").write_text(text)
print(text)
PY
exit $status
