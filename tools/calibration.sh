#!/usr/bin/env bash
# The calibration suite (scenarios/calibration/), one command for all three parts:
# 1. packing: for each grain material preset, the packing fraction, bulk density and porosity of
#    a bed settled at 1 g in a periodic patch (packing.toml, tools/packing.py); ~1 minute a
#    preset on one core;
# 2. angle of repose (thesis Sec. 2.3.2, Table 2.1): a column collapsed onto a rough floor, at
#    1 g and, for LOW_G presets, 1e-3 g (tools/repose.sh); ~2 minutes a preset at 1 g, ~10 at
#    1e-3 g;
# 3. uniaxial compression (thesis Sec. 3.4.1): constrained modulus, K0, Poisson ratio, Young's
#    modulus, P-wave speed and the k_n for a sound speed, over SEEDS beds (tools/compression.sh);
#    ~2.5 minutes a preset and seed.
# Writes out/calibration/summary.md (all three tables) and each part's runs and plots.
#   PRESETS="glass_beads moderate gravel" LOW_G=moderate SEEDS="1 2 3" JOBS=2 tools/calibration.sh
# PACKING_PRESETS (default: those and dry_sand, basalt), PARTS="packing repose compression".
set -euo pipefail
regolith=${REGOLITH:-build/regolith}
cd "$(dirname "$0")/.."
presets=$(printf '%s\n' ${PACKING_PRESETS:-${PRESETS:-glass_beads moderate gravel} dry_sand basalt} | sort -u)
jobs=${JOBS:-2}
parts=${PARTS:-packing repose compression}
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
status=0  # a failed part does not keep the others out of the summary
if [[ " $parts " == *" packing "* ]]; then
  printf '%s\n' $presets | xargs -P "$jobs" -I{} bash -c 'one {}' > "$out/packing.txt" || status=1
  {
    echo "| preset | packing fraction | bulk density (kg/m^3) | porosity |"
    echo "|---|---:|---:|---:|"
    sort "$out/packing.txt" | sed -n 's/^\([a-z_]*\) .*packing fraction \([0-9.]*\) .*bulk density \([0-9]*\) kg.*porosity \([0-9.]*\)$/| \1 | \2 | \3 | \4 |/p'
  } > "$out/packing.md"
fi
if [[ " $parts " == *" repose "* ]]; then tools/repose.sh || status=1; fi
if [[ " $parts " == *" compression "* ]]; then tools/compression.sh || status=1; fi
{
  for part in packing repose compression; do
    [ -f "$out/$part.md" ] && { echo "## $part"; echo; cat "$out/$part.md"; echo; }
  done
} > "$out/summary.md"
cat "$out/summary.md"
exit $status
