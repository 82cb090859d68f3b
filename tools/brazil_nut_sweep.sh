#!/usr/bin/env bash
# Brazil-nut rise speeds over boundaries, friction and seeds (thesis Sec. 2.4.1-2.4.2,
# Fig. 2.3-2.4): each of scenarios/brazil_nut_walls.toml and brazil_nut_periodic.toml for every
# mu_s in MU_S, mu_r in MU_R and bed seed in SEEDS (each its own bed, settled with that
# friction, saved in out/beds/bn_*), JOBS runs side by side on one thread each, then
# tools/brazil_nut.py on each run and a table of the rise speeds (mean and standard deviation
# over the seeds) in out/brazil_nut_sweep/summary.txt (all runs in the folder so far).
#   MU_S="0.8 1.3" MU_R="0.2" SEEDS="1 2 3" DURATION=10 GRAVITY=1 JOBS=2 \
#     BOUNDARIES="walls periodic" tools/brazil_nut_sweep.sh
# Defaults as shown: 12 runs of ~4 minutes on one core each (1000 grains, 150 oscillations).
# GRAVITY: factors f of 1 g (thesis Sec. 2.4.3: 1e-4 g). At f the floor's angular frequency is
# 93.9 sqrt(f) rad/s, so Gamma = A omega^2 / g stays 9 with A = 1 cm, and k_n and dt follow the
# thesis' Eq. 2.1 with v_max = A omega: k_n = 5e5 f N/m, dt = 4e-6 / sqrt(f) s; every time
# (duration, settling, output intervals) scales by 1 / sqrt(f). The runs at f are then the 1 g
# runs in units of the oscillation period, the same number of steps; names gain _gF.
set -euo pipefail
regolith=${REGOLITH:-build/regolith}
cd "$(dirname "$0")/.."
mu_s=${MU_S:-0.8 1.3}; mu_r=${MU_R:-0.2}; seeds=${SEEDS:-1 2 3}; duration=${DURATION:-10}; jobs=${JOBS:-2}
gravity=${GRAVITY:-1}
out=out/brazil_nut_sweep; mkdir -p "$out" out/beds
list=()
for b in ${BOUNDARIES:-walls periodic}; do
  for m in $mu_s; do
    for r in $mu_r; do
      for s in $seeds; do for g in $gravity; do list+=("$b $m $r $s $g"); done; done
    done
  done
done
run_one() {
  set -eu
  b=$1; m=$2; r=$3; s=$4; g=$5; name="bn_${b}_mu${m}_mur${r}_seed${s}"
  scaled=()
  if [ "$g" != 1 ]; then
    name="${name}_g$g"
    read -r gz w kn dt dur vmax snap row ck settle <<<"$(/usr/bin/python3 -c "
import math, sys
f = float(sys.argv[1]); q = 1 / math.sqrt(f)
T = 2 * math.pi / 93.9
print(-9.81 * f, 93.9 / q, 5e5 * f, T / 16736 * q, float(sys.argv[2]) * q, 0.939 / q,
      T / 8 * q, T / 32 * q, 1.0 * q, 1.0 * q)" "$g" "$duration")"
    nw=1; [ "$b" = walls ] && nw=5  # the walled box shakes all five walls
    scaled=(--set "simulation.gravity=[0.0, 0.0, $gz]")
    for ((k = 0; k < nw; k++)); do scaled+=(--set walls.$k.motion.angular_frequency="$w"); done
    scaled+=(
            --set contact.k_n="$kn" --set timestep.dt="$dt" --set timestep.v_max="$vmax"
            --set output.snapshot_interval="$snap" --set output.timeseries_interval="$row"
            --set output.checkpoint_interval="$ck" --set grains.bed.settle.time_max="$settle")
    duration_g=$dur
  else
    duration_g=$duration
  fi
  "$regolith" run "scenarios/brazil_nut_$b.toml" --out "$out/$name" --threads 1 \
    --set simulation.name="$name" --set simulation.duration="$duration_g" "${scaled[@]}" \
    --set grains.bed.seed="$s" --set grains.bed.save="out/beds/$name.h5" \
    --set materials.moderate.friction_static="$m" \
    --set materials.moderate.friction_rolling="$r" > "$out/$name.log" 2>&1 ||
    { echo "brazil_nut_sweep.sh: $name failed (log: $out/$name.log)" >&2; return 1; }
  /usr/bin/python3 tools/brazil_nut.py "$out/$name/$name.h5" > "$out/$name.txt"
  echo "$b $m $r $s $g $(sed -n 's/.*rise speed \([0-9.e+-]*\) cm\/oscillation.*/\1/p' "$out/$name.txt")"
}
export -f run_one
export regolith out duration
printf '%s\n' "${list[@]}" | xargs -P "$jobs" -L 1 bash -c 'run_one $0 $1 $2 $3 $4' >> "$out/speeds.txt"
/usr/bin/python3 - "$out/speeds.txt" > "$out/summary.txt" <<'PY'
import sys
import statistics as st
groups = {}
for line in open(sys.argv[1]):
    w = line.split()
    if len(w) == 5:  # rows written before the gravity column: 1 g
        w = w[:4] + ["1"] + w[4:]
    if len(w) != 6:
        continue
    b, m, r, s, g, v = w
    groups.setdefault((b, float(m), float(r), float(g)), {})[s] = float(v)  # a rerun: the last
print("| boundaries | mu_s | mu_r | g (1 g) | rise speed, cm/oscillation: mean | std. dev. | "
      "runs (seed: speed) |")
print("|---|---:|---:|---:|---:|---:|---|")
for (b, m, r, g), runs in sorted(groups.items()):
    v = list(runs.values())
    seeds = ", ".join(f"{s}: {x:.3f}" for s, x in sorted(runs.items()))
    sd = st.stdev(v) if len(v) > 1 else float("nan")
    print(f"| {b} | {m:g} | {r:g} | {g:g} | {st.mean(v):.3f} | {sd:.3f} | {seeds} |")
PY
cat "$out/summary.txt"
