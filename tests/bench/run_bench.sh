#!/usr/bin/env bash
# regolith's side of the throughput benchmark: the dense settled polydisperse bed of
# tests/bench/README.md at 2e4 and 1e5 grains, 1 and 2 threads. The first call for a size
# settles the bed (minutes) and caches it in out/bench/; timed runs then start from the cache.
#   tests/bench/run_bench.sh [build/regolith]
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${1:-build/regolith}
for n in 20000 100000; do
  steps=2000; [ "$n" -eq 100000 ] && steps=1000
  "$bin" bench --grains "$n" --threads 2 --steps 10 > /dev/null  # settles and caches the bed once
  for t in 1 2; do
    echo "== regolith bench --grains $n --threads $t --steps $steps (load $(cut -d' ' -f1 /proc/loadavg))"
    "$bin" bench --grains "$n" --threads "$t" --steps "$steps"
  done
done
