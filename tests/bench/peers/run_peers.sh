#!/usr/bin/env bash
# regolith peer benchmark: the same settled granular bed in LAMMPS and LIGGGHTS (Debian packages).
#   apt-get install -y lammps liggghts openmpi-bin
#   bash tests/bench/peers/run_peers.sh            # settle what is missing, then time all cases
# Environment knobs:
#   CASES="lammps:20000:1 ..."   code:N:procs list (default: both codes x N=2e4,1e5 x 1,2 procs)
#   SETTLE=1                     re-settle even if the settled beds exist
#   OUT=dir                      outputs (default tests/bench/peers/out, gitignored)
#   LOAD_MAX=0.7 LOAD_TRIES=10   wait (60 s per try) for the 1-min load to drop before a timed run
# Prints one line per case: code N procs steps loop_time particle_steps_per_second ...
# and appends it to $OUT/results.tsv.
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$HERE"
OUT="${OUT:-$HERE/out}"
mkdir -p "$OUT"
LOAD_MAX="${LOAD_MAX:-0.7}"
LOAD_TRIES="${LOAD_TRIES:-10}"
CASES="${CASES:-lammps:20000:1 lammps:20000:2 lammps:100000:1 lammps:100000:2 liggghts:20000:1 liggghts:20000:2 liggghts:100000:1 liggghts:100000:2}"
MPIRUN=(mpirun --allow-run-as-root --bind-to core)

box_of() { case "$1" in 20000) echo 0.20 ;; 100000) echo 0.447 ;; *) echo "unknown N $1" >&2; exit 1 ;; esac; }
steps_of() { case "$1" in 20000) echo 2000 ;; *) echo 1000 ;; esac; }

settle_opts() {  # N=1e5: coarser settling dt and fewer chunks to fit the time budget
  case "$1" in 100000) echo "-var dtA 4.0e-5 -var Amax 8 -var SB 2000" ;; *) echo "" ;; esac; }

settle() {  # N
  local n=$1 l; l=$(box_of "$n")
  [[ -f "$OUT/init_$n.data" ]] || python3 "$HERE/gen_bed.py" "$n" "$l" "$OUT/init_$n.data"
  if [[ "${SETTLE:-0}" == 1 || ! -f "$OUT/lammps_settled_$n.restart" ]]; then
    echo "settling LAMMPS N=$n ..." >&2
    # shellcheck disable=SC2046
    "${MPIRUN[@]}" -np 2 lmp -in lammps_settle.in -var N "$n" -var L "$l" -var out "$OUT" \
      $(settle_opts "$n") -log "$OUT/lammps_settle_$n.log" -screen none
  fi
  if [[ "${SETTLE:-0}" == 1 || ! -f "$OUT/liggghts_settled_$n.data" ]]; then
    echo "settling LIGGGHTS N=$n ..." >&2
    "${MPIRUN[@]}" -np 2 liggghts -in liggghts_settle.in -var N "$n" -var L "$l" -var out "$OUT" \
      -log "$OUT/liggghts_settle_$n.log" -screen none
  fi
}

wait_load() {  # prints the 1-min load seen just before the run
  local load i
  for ((i = 0; i <= LOAD_TRIES; i++)); do
    load=$(cut -d' ' -f1 /proc/loadavg)
    if awk -v a="$load" -v b="$LOAD_MAX" 'BEGIN{exit !(a <= b)}'; then break; fi
    ((i < LOAD_TRIES)) && { echo "load $load > $LOAD_MAX, waiting 60 s ($((i + 1))/$LOAD_TRIES)" >&2; sleep 60; }
  done
  echo "$load"
}

bench() {  # code N procs
  local code=$1 n=$2 p=$3 l s tag log bin load
  l=$(box_of "$n"); s=$(steps_of "$n"); tag="${code}_${n}_np${p}"; log="$OUT/bench_$tag.log"
  case "$code" in lammps) bin=lmp ;; liggghts) bin=liggghts ;; esac
  load=$(wait_load)
  rm -f "$OUT/time_$tag".*
  # /usr/bin/time per MPI rank: max RSS of every rank
  "${MPIRUN[@]}" -np "$p" sh -c 'exec /usr/bin/time -v -o "$0.${OMPI_COMM_WORLD_RANK:-0}" "$@"' \
    "$OUT/time_$tag" "$bin" -in "${code}_bench.in" -var N "$n" -var L "$l" -var S "$s" \
    -var out "$OUT" -log "$log" -screen none
  python3 - "$code" "$n" "$p" "$s" "$load" "$log" "$OUT/time_$tag" <<'EOF' | tee -a "$OUT/results.tsv"
import glob, re, sys
code, n, p, s, load, log, tprefix = sys.argv[1:]
n, p, s = int(n), int(p), int(s)
txt = open(log).read()
loop = [m for m in re.finditer(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps", txt)
        if int(m.group(3)) == s][0]
t = float(loop.group(1))
m = re.search(r"Per MPI rank memory allocation \(min/avg/max\) = \S+ \| (\S+) \| \S+ Mbytes", txt) \
    or re.search(r"Memory usage per processor = (\S+) Mbytes", txt)
mem_code = float(m.group(1)) * p * 2**20 / n          # bytes/grain, code's own estimate
rss = sum(int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", open(f).read()).group(1))
          for f in glob.glob(tprefix + ".*")) * 1024 / n     # bytes/grain, all ranks
cpg = re.search(r"^BENCH .*contacts_per_grain=(\S+)", txt, re.M).group(1)
print(f"{code}\tN={n}\tprocs={p}\tsteps={s}\tloop_time={t:.3f}\tparticle_steps_per_second={n*s/t:.4g}"
      f"\tcontacts_per_grain={float(cpg):.3f}\tmem_code_B_per_grain={mem_code:.0f}"
      f"\tmaxrss_B_per_grain={rss:.0f}\tload1={load}")
EOF
}

for n in $(for c in $CASES; do echo "${c#*:}" | cut -d: -f1; done | sort -un); do settle "$n"; done
for c in $CASES; do IFS=: read -r code n p <<<"$c"; bench "$code" "$n" "$p"; done
