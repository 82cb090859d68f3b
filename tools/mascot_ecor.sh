#!/usr/bin/env bash
# The eCOR table of MASCOT's first bounce on a regolith patch at Ryugu's gravity
# (scenarios/mascot_drop.toml): every attitude of thesis Fig. 6.1 on beds of several seeds, for
# one or more bed frictions. Each seed's bed is settled once (cached in out/beds/) and shared by
# its four attitudes. Prints one line per run and the table (tools/mascot_ecor_table.py: median
# and range over the seeds per attitude and friction); writes out/mascot_ecor/runs.csv and
# table.txt.
#   tools/mascot_ecor.sh [SEEDS] [MU_S:MU_R ...]
# Defaults: seeds "1 2 3" and the scenario's grains (moderate: 0.8:0.2). ~1-2 minutes a run
# on one core (THREADS=1 each; two runs at once with JOBS=2). Further settings for every run in
# SET (e.g. SET="timestep.v_max=1.0": a stiffer spring), then also OUT (the output folder,
# default out/mascot_ecor) and BEDS (a tag for the beds' cache files, so that they do not
# replace the default ones); ATTITUDES to run fewer than the four.
set -euo pipefail
regolith=${REGOLITH:-build/regolith}
cd "$(dirname "$0")/.."
seeds=${1:-1 2 3}; shift || true
frictions=${*:-0.8:0.2}
threads=${THREADS:-1}
jobs=${JOBS:-2}
out=${OUT:-out/mascot_ecor}; mkdir -p "$out"
attitudes=${ATTITUDES:-flat edge_parallel edge_perpendicular corner}
beds=${BEDS:+_$BEDS}
extra=()
for kv in ${SET:-}; do extra+=(--set "$kv"); done
one_seed() {  # friction seed: the four attitudes on one bed, in turn (the first settles it)
  local s=${1%%:*} r=${1##*:} seed=$2
  for att in $attitudes; do
    local run="$out/mu_${s}_${r}/seed_${seed}/$att"
    mkdir -p "$run"
    "$regolith" run scenarios/mascot_drop.toml --out "$run" \
      --set simulation.threads="$threads" --set grains.bed.seed="$seed" \
      --set grains.bed.save="\"out/beds/mascot_bed${beds}_mu_${s}_${r}_seed_${seed}.h5\"" \
      --set materials.regolith.friction_static="$s" --set materials.regolith.friction_rolling="$r" \
      --set bodies.0.attitude="$att" ${extra[@]+"${extra[@]}"} > "$run/run.log" 2>&1 || { echo "failed: $run (see run.log)" >&2; return 1; }
    echo "done: $run"
  done
}
pids=()
for f in $frictions; do
  for seed in $seeds; do
    one_seed "$f" "$seed" &
    pids+=($!)
    while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do sleep 2; done
  done
done
status=0
for p in "${pids[@]}"; do wait "$p" || status=1; done
/usr/bin/python3 tools/mascot_ecor_table.py "$out" || status=1
exit $status
