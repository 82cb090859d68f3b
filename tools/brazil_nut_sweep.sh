#!/usr/bin/env bash
# Brazil-nut rise speeds over boundaries, friction and seeds (thesis Sec. 2.4.1-2.4.2,
# Fig. 2.3-2.4): each of scenarios/brazil_nut_walls.toml and brazil_nut_periodic.toml for every
# mu_s in MU_S, mu_r in MU_R and bed seed in SEEDS (each its own bed, settled with that
# friction, saved in out/beds/bn_*), JOBS runs side by side on one thread each, then
# tools/brazil_nut.py on each run and a table of the rise speeds (mean and standard deviation
# over the seeds) in out/brazil_nut_sweep/summary.txt (all runs in the folder so far).
#   MU_S="0.8 1.3" MU_R="0.2" SEEDS="1 2 3" DURATION=10 JOBS=2 tools/brazil_nut_sweep.sh
# Defaults as shown: 12 runs of ~4 minutes on one core each (1000 grains, 150 oscillations).
set -euo pipefail
regolith=${REGOLITH:-build/regolith}
cd "$(dirname "$0")/.."
mu_s=${MU_S:-0.8 1.3}; mu_r=${MU_R:-0.2}; seeds=${SEEDS:-1 2 3}; duration=${DURATION:-10}; jobs=${JOBS:-2}
out=out/brazil_nut_sweep; mkdir -p "$out" out/beds
list=()
for b in walls periodic; do
  for m in $mu_s; do
    for r in $mu_r; do
      for s in $seeds; do list+=("$b $m $r $s"); done
    done
  done
done
run_one() {
  set -eu
  b=$1; m=$2; r=$3; s=$4; name="bn_${b}_mu${m}_mur${r}_seed${s}"
  "$regolith" run "scenarios/brazil_nut_$b.toml" --out "$out/$name" --threads 1 \
    --set simulation.name="$name" --set simulation.duration="$duration" \
    --set grains.bed.seed="$s" --set grains.bed.save="out/beds/$name.h5" \
    --set materials.moderate.friction_static="$m" \
    --set materials.moderate.friction_rolling="$r" > "$out/$name.log" 2>&1 ||
    { echo "brazil_nut_sweep.sh: $name failed (log: $out/$name.log)" >&2; return 1; }
  /usr/bin/python3 tools/brazil_nut.py "$out/$name/$name.h5" > "$out/$name.txt"
  echo "$b $m $r $s $(sed -n 's/.*rise speed \([0-9.e+-]*\) cm\/oscillation.*/\1/p' "$out/$name.txt")"
}
export -f run_one
export regolith out duration
printf '%s\n' "${list[@]}" | xargs -P "$jobs" -L 1 bash -c 'run_one $0 $1 $2 $3' >> "$out/speeds.txt"
/usr/bin/python3 - "$out/speeds.txt" > "$out/summary.txt" <<'PY'
import sys
import statistics as st
rows = [l.split() for l in open(sys.argv[1]) if len(l.split()) == 5]
groups = {}
for b, m, r, s, v in rows:
    groups.setdefault((b, float(m), float(r)), {})[s] = float(v)  # (a seed run again: the last)
print("| boundaries | mu_s | mu_r | rise speed, cm/oscillation: mean | std. dev. | runs (seed: speed) |")
print("|---|---:|---:|---:|---:|---|")
for (b, m, r), runs in sorted(groups.items()):
    v = list(runs.values())
    seeds = ", ".join(f"{s}: {x:.3f}" for s, x in sorted(runs.items()))
    sd = st.stdev(v) if len(v) > 1 else float("nan")
    print(f"| {b} | {m:g} | {r:g} | {st.mean(v):.3f} | {sd:.3f} | {seeds} |")
PY
cat "$out/summary.txt"
