#!/usr/bin/env bash
# The README's main job: set up, build, run the bundled default scenario (the impact of a
# 2.54 cm aluminium sphere into a settled sand bed) and plot penetration depth against time.
# Output in out/impact/: impact.h5 (+ .xdmf for ParaView), impact_timeseries.csv,
# penetration_depth.png. A second run reuses the settled bed in out/beds/.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
scenario=${1:-scenarios/impact.toml}
name=$(basename "$scenario" .toml)
./build/regolith run "$scenario" --out "out/$name" --profile
/usr/bin/python3 tools/plot_timeseries.py "out/$name/$name.h5" penetration_depth/impactor \
  --out "out/$name/penetration_depth.png"
echo "main job: done; see out/$name/"
