#!/bin/bash
# The aluminium sphere of scenarios/impact.toml as a grain and as a rigid body
# (scenarios/impact_rigid.toml), dropped at a few lateral offsets of 0.1 mm so the comparison is
# against the run-to-run spread of a granular impact, not one chaotic sample.
# Usage: tools/compare_impactors.sh [build_dir]     (about 20 s per run on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build}/regolith"
out=out/compare_impactors
mkdir -p "$out"
printf "%-8s %-10s %s\n" "form" "offset_m" "final_depth_m"
for dx in 0 1e-4 2e-4 3e-4; do
  "$bin" run scenarios/impact.toml --out "$out/grain_$dx" \
    --set "grains.list.0.position=[$dx,0.0,0.085]" 2>&1 |
    sed -n "s/.*final penetration depth of 'impactor' = \(.*\) m/grain    $dx       \1/p"
  "$bin" run scenarios/impact_rigid.toml --out "$out/body_$dx" \
    --set "bodies.0.centre_of_mass=[$dx,0.0,0.085]" --set "walls.2.center=[$dx,0.0,0.085]" 2>&1 |
    sed -n "s/.*final penetration depth of 'impactor' = \(.*\) m/body     $dx       \1/p"
done
