#!/usr/bin/env bash
# The angle of repose of the calibration suite (thesis Sec. 2.3.2, Table 2.1): settles the rough
# floor once (scenarios/calibration/repose_floor.toml), then for each preset collapses the
# column of repose.toml onto it at 1 g, and for the presets in LOW_G at 1e-3 g too, and fits the
# pile's slope (tools/repose.py), for each bed seed in SEEDS (the column's grains placed anew).
# Writes out/calibration/repose/PRESET_G_sSEED/ (run, fit.json, slope.png) and
# out/calibration/repose.md (mean and standard deviation over the seeds measured so far).
#   PRESETS="glass_beads moderate gravel" LOW_G="moderate" SEEDS="1 2 3" JOBS=2 tools/repose.sh
# At 1 g: ~2 minutes a preset on one core. At 1e-3 g the grains move sqrt(1000) ~ 32 times more
# slowly: the run is 32 times longer in simulated time, on k_n / 100 (overlaps of falling grains
# 1% of a radius instead of 3%) and so a step 10 times longer: ~3 times the 1 g run's steps.
set -euo pipefail
regolith=${REGOLITH:-build/regolith}
cd "$(dirname "$0")/.."
presets=${PRESETS:-glass_beads moderate gravel}; low_g=${LOW_G:-moderate}; jobs=${JOBS:-2}
seeds=${SEEDS:-1 2 3}
out=out/calibration/repose; mkdir -p "$out"
"$regolith" run scenarios/calibration/repose_floor.toml --out "$out/floor" > "$out/floor.log" 2>&1 ||
  { echo "repose.sh: the floor failed (log: $out/floor.log)" >&2; exit 1; }
one() {
  set -eu
  read -r p g s <<<"$1"
  d=$out/${p}_${g}_s$s; mkdir -p "$d"
  set_g=()
  if [ "$g" = "1e-3g" ]; then
    # 1e-3 g: settled at that gravity on the run's spring (a 1 g settling on k_n = 1e3 would
    # overlap its grains by a radius); times x sqrt(1000)
    set_g=(--set "simulation.gravity=[0.0, 0.0, -0.00981]" --set contact.k_n=1e3
           --set timestep.dt=8e-5 --set simulation.duration=47.4 --set output.snapshot_interval=1.58
           --set "grains.bed.settle={time_max = 60.0, stiffness_factor = 1.0}")
  fi
  "$regolith" run scenarios/calibration/repose.toml --out "$d" --set materials.grain.preset="$p" \
    --set simulation.name="repose_${p}_$g" --set grains.bed.seed="$s" "${set_g[@]}" > "$d.log" 2>&1 ||
    { echo "repose.sh: $p at $g, seed $s failed (log: $d.log)" >&2; return 1; }
  /usr/bin/python3 tools/repose.py "$d/repose_${p}_$g.h5" --json "$d/fit.json" --plot "$d/slope.png"
}
export -f one
export regolith out
status=0  # a failed run does not keep the others out of the table
{ for s in $seeds; do
    for p in $presets; do echo "$p 1g $s"; done
    for p in $low_g; do echo "$p 1e-3g $s"; done
  done; } |
  xargs -P "$jobs" -I{} bash -c 'one "{}"' || status=1
/usr/bin/python3 - "$out" <<'PY'
import json, pathlib, statistics as st, sys
out = pathlib.Path(sys.argv[1])
thesis = {"glass_beads": "19.5", "moderate": "27.5", "gravel": "37.0"}
literature = {"glass_beads": "21-25 (Barabasi et al. 1999)", "gravel": "32-40 (Orlova 1962)"}
groups = {}
for f in sorted(out.glob("*_s*/fit.json")):
    r = json.loads(f.read_text())
    name, seed = f.parent.name.rsplit("_s", 1)
    p = name.rsplit("_", 1)[0]
    groups.setdefault((p, r["gravity_m_s2"]), []).append((seed, r["angle_deg"]))
rows = ["| preset | g (m/s^2) | angle of repose (deg): mean | std. dev. | runs (seed: angle) | "
        "thesis Table 2.1 (deg) | literature (deg) |", "|---|---:|---:|---:|---|---:|---|"]
for (p, g), runs in sorted(groups.items()):
    a = [x for _, x in runs]
    sd = f"{st.stdev(a):.1f}" if len(a) > 1 else "-"
    each = ", ".join(f"{s}: {x:.1f}" for s, x in runs)
    rows.append(f"| {p} | {g:g} | {st.mean(a):.1f} | {sd} | {each} | {thesis.get(p, '-')} | "
                f"{literature.get(p, '-')} |")
text = "\n".join(rows) + "\n"
(out.parent / "repose.md").write_text(text)
print(text)
PY
exit $status
