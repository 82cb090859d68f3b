#!/usr/bin/env bash
# The calibration suite (scenarios/calibration/): for each grain material preset, the packing
# fraction, bulk density and porosity of a bed settled at 1 g in a periodic patch
# (scenarios/calibration/packing.toml, tools/packing.py). Writes out/calibration/PRESET/ and a
# table in out/calibration/summary.md. ~1 minute a preset on one core.
#   PRESETS="glass_beads moderate gravel dry_sand basalt" JOBS=2 tools/calibration.sh
# (The angle of repose of thesis Sec. 2.3.2 and the uniaxial compression of Sec. 3.4.1 are not
# in the suite yet.)
set -euo pipefail
regolith=${REGOLITH:-build/regolith}
cd "$(dirname "$0")/.."
presets=${PRESETS:-glass_beads moderate gravel dry_sand basalt}; jobs=${JOBS:-2}
out=out/calibration; mkdir -p "$out"
one() {
  set -eu
  p=$1
  "$regolith" run scenarios/calibration/packing.toml --out "$out/$p" \
    --set simulation.name="packing_$p" --set materials.grain.preset="$p" > "$out/$p.log" 2>&1 ||
    { echo "calibration.sh: $p failed (log: $out/$p.log)" >&2; return 1; }
  echo "$p $(/usr/bin/python3 tools/packing.py "$out/$p/packing_$p.h5")"
}
export -f one
export regolith out
printf '%s\n' $presets | xargs -P "$jobs" -I{} bash -c 'one {}' > "$out/packing.txt"
{
  echo "| preset | packing fraction | bulk density (kg/m^3) | porosity |"
  echo "|---|---:|---:|---:|"
  sort "$out/packing.txt" | sed -n 's/^\([a-z_]*\) .*packing fraction \([0-9.]*\) .*bulk density \([0-9]*\) kg.*porosity \([0-9.]*\)$/| \1 | \2 | \3 | \4 |/p'
} > "$out/summary.md"
cat "$out/summary.md"
