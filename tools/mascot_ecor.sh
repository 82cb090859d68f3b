#!/usr/bin/env bash
# The eCOR table of MASCOT's first bounce on a regolith patch at Ryugu's gravity
# (scenarios/mascot_drop.toml): every attitude of thesis Fig. 6.1 on beds of several seeds, for
# one or more bed frictions. Each seed's bed is settled once (cached in out/beds/) and shared by
# its four attitudes. Prints one line per run and the table (median and range over the seeds
# per attitude and friction); writes out/mascot_ecor/runs.csv and table.txt.
#   tools/mascot_ecor.sh [SEEDS] [MU_S:MU_R ...]
# Defaults: seeds "1 2 3" and the scenario's grains (moderate: 0.8:0.2). ~1-2 minutes a run
# on one core (THREADS=1 each; two runs at once with JOBS=2).
set -euo pipefail
regolith=${REGOLITH:-build/regolith}
cd "$(dirname "$0")/.."
seeds=${1:-1 2 3}; shift || true
frictions=${*:-0.8:0.2}
threads=${THREADS:-1}
jobs=${JOBS:-2}
out=out/mascot_ecor; mkdir -p "$out"
one_seed() {  # friction seed: the four attitudes on one bed, in turn (the first settles it)
  local s=${1%%:*} r=${1##*:} seed=$2
  for att in flat edge_parallel edge_perpendicular corner; do
    local run="$out/mu_${s}_${r}/seed_${seed}/$att"
    mkdir -p "$run"
    "$regolith" run scenarios/mascot_drop.toml --out "$run" \
      --set simulation.threads="$threads" --set grains.bed.seed="$seed" \
      --set grains.bed.save="\"out/beds/mascot_bed_mu_${s}_${r}_seed_${seed}.h5\"" \
      --set materials.regolith.friction_static="$s" --set materials.regolith.friction_rolling="$r" \
      --set bodies.0.attitude="$att" > "$run/run.log" 2>&1 || { echo "failed: $run (see run.log)" >&2; return 1; }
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
/usr/bin/python3 - "$out" <<'PY'
import csv, glob, os, statistics, sys
out = sys.argv[1]
rows = []
for path in sorted(glob.glob(os.path.join(out, "mu_*", "seed_*", "*", "mascot_drop_bounce.csv"))):
    run = os.path.dirname(path)
    att = os.path.basename(run); seed = os.path.basename(os.path.dirname(run))[5:]
    friction = os.path.basename(os.path.dirname(os.path.dirname(run)))[3:].replace("_", ":")
    table = list(csv.DictReader(open(path)))
    if not table:
        continue
    b = table[0]  # the first contact phase
    rows.append(dict(friction=friction, attitude=att, seed=seed,
                     ecor_speed=float(b["ecor_speed [1]"]), ecor_normal=float(b["ecor_normal [1]"]),
                     ecor_energy=float(b["ecor_energy [1]"]), duration=float(b["duration [s]"]),
                     penetration=float(b["penetration [m]"]), ejecta=float(b["ejecta_count [1]"]),
                     ejecta_mass=float(b["ejecta_mass [kg]"]), phases=len(table)))
keys = list(rows[0].keys()) if rows else []
with open(os.path.join(out, "runs.csv"), "w") as f:
    w = csv.DictWriter(f, keys); w.writeheader(); w.writerows(rows)
lines = ["MASCOT first bounce on the patch of scenarios/mascot_drop.toml: median [min, max] over seeds",
         "%-10s %-19s %5s %-22s %-22s %-22s %-20s %-20s" % ("mu_s:mu_r", "attitude", "seeds",
         "eCOR speed [1]", "eCOR normal [1]", "eCOR energy [1]", "duration [s]", "penetration [m]")]
def cell(v):
    return "%.3f [%.3f, %.3f]" % (statistics.median(v), min(v), max(v))
for fr in sorted({r["friction"] for r in rows}):
    for att in ["flat", "edge_parallel", "edge_perpendicular", "corner"]:
        sel = [r for r in rows if r["friction"] == fr and r["attitude"] == att]
        if not sel:
            continue
        lines.append("%-10s %-19s %5d %-22s %-22s %-22s %-20s %-20s" % (fr, att, len(sel),
                     cell([r["ecor_speed"] for r in sel]), cell([r["ecor_normal"] for r in sel]),
                     cell([r["ecor_energy"] for r in sel]), cell([r["duration"] for r in sel]),
                     cell([r["penetration"] for r in sel])))
text = "\n".join(lines) + "\n"
open(os.path.join(out, "table.txt"), "w").write(text)
print(text, end="")
PY
exit $status
