#!/usr/bin/env bash
# Penetration depth against impact speed for the three impactor densities of thesis Sec. 3.4.2
# (steel 7.6, aluminium 2.7, nylon 1.15 g/cm^3) into the bed of scenarios/impact.toml, at
# 1-4 m/s. Writes out/impact_sweep/depths.csv and depth_vs_speed.png. Each run takes about a
# minute on 2 cores once the bed is settled (the first run settles and caches it). k_n and dt
# stay those of the scenario (v_max = 2.5 m/s, 2% overlap): at 4 m/s overlaps reach ~3%.
#   tools/impact_sweep.sh [scenario] [speeds...]
set -euo pipefail
cd "$(dirname "$0")/.."
scenario=${1:-scenarios/impact.toml}; shift || true
speeds=${*:-1 2 3 4}
out=out/impact_sweep; mkdir -p "$out"
echo "material,speed_m_per_s,final_depth_m" > "$out/depths.csv"
for m in steel aluminium nylon; do
  for v in $speeds; do
    run="$out/${m}_${v}"
    build/regolith run "$scenario" --out "$run" --set "grains.list.0.material=\"$m\"" \
      --set "grains.list.0.velocity=[0.0,0.0,-$v]" \
      2> "$run.log" > /dev/null
    depth=$(sed -n "s/.*final penetration depth of 'impactor' = \([-0-9.e]*\) m/\1/p" "$run.log")
    echo "$m,$v,$depth" | tee -a "$out/depths.csv"
  done
done
/usr/bin/python3 - "$out" <<'PY'
import csv, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
out = sys.argv[1]
rows = list(csv.DictReader(open(f"{out}/depths.csv")))
for m, c in (("steel", "k"), ("aluminium", "b"), ("nylon", "r")):
    r = [x for x in rows if x["material"] == m]
    plt.plot([float(x["speed_m_per_s"]) for x in r], [100 * float(x["final_depth_m"]) for x in r], c + "x-", label=m)
plt.xlabel("impact speed [m/s]"); plt.ylabel("final penetration depth [cm]"); plt.legend(); plt.grid(alpha=0.3)
plt.title("2.54 cm sphere into dry sand (regolith, cf. thesis Fig. 3.6)")
plt.savefig(f"{out}/depth_vs_speed.png", dpi=120)
print(f"wrote {out}/depth_vs_speed.png")
PY
