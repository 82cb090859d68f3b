#!/usr/bin/env bash
# usage: interrupt_settling.sh REGOLITH SCENARIO OUT_DIR
# A run sent SIGINT while its bed settles (SCENARIO: a bed, no grains.bed.save of its own) exits
# 130 and says where the settling is saved (beside grains.bed.save, as NAME.settling.h5); the
# same command then resumes it ("resuming the bed's settling"), ends with the saved bed and no
# settling file, and that bed is the one a settling never interrupted gives, bit for bit.
set -um  # job control: the background run gets SIGINT, as a run in a terminal does
bin=$1; scenario=$2; out=$3
py=${PYTHON:-/usr/bin/python3}
rm -rf "$out"; mkdir -p "$out"
save="$out/beds/bed.h5"
settling="$out/beds/bed.settling.h5"
"$bin" run "$scenario" --out "$out/run" --set "grains.bed.save=\"$save\"" >"$out/stdout" 2>"$out/stderr" &
pid=$!
# settling: its progress line is on stderr
for _ in $(seq 300); do grep -q "settling bed" "$out/stderr" && break; sleep 0.05; done
grep -q "settling bed" "$out/stderr" || { echo "the bed did not start settling"; cat "$out/stderr"; kill -KILL $pid; exit 1; }
kill -INT $pid
wait $pid; rc=$?
err=$(tr '\r\n' '  ' <"$out/stderr")
[ $rc -eq 130 ] || { echo "expected exit 130 after SIGINT while settling, got $rc: $err"; exit 1; }
msg="regolith: SIGINT: stopped while the bed settled; its state is saved in $settling and the same command goes on from there"
grep -Fq -- "$msg" <<<"$err" || { echo "exit $rc but the message is not '$msg': $err"; exit 1; }
[ -s "$settling" ] || { echo "no settling file $settling"; exit 1; }
[ ! -e "$save" ] || { echo "a saved bed $save after an interrupted settling"; exit 1; }
"$bin" run "$scenario" --out "$out/run" --set "grains.bed.save=\"$save\"" >"$out/stdout2" 2>"$out/stderr2"
rc=$?
err=$(tr '\r\n' '  ' <"$out/stderr2")
[ $rc -eq 0 ] || { echo "the resumed run exited $rc: $err"; exit 1; }
# (the signal may have found the bed relaxing already, after its settling)
grep -Eq "regolith: resuming the bed's (settling|relaxation) from $settling at t = " <<<"$err" ||
  { echo "the second run did not resume the settling: $err"; exit 1; }
[ -s "$save" ] || { echo "no saved bed $save after the resumed settling"; exit 1; }
[ ! -e "$settling" ] || { echo "the settling file $settling outlives the saved bed"; exit 1; }
"$bin" run "$scenario" --out "$out/whole" --set "grains.bed.save=\"$out/whole/bed.h5\"" \
  >"$out/stdout3" 2>"$out/stderr3" || { echo "the uninterrupted run failed"; cat "$out/stderr3"; exit 1; }
"$py" - "$save" "$out/whole/bed.h5" <<'PY' || exit 1
import sys
import h5py
import numpy as np
a, b = (h5py.File(p, "r") for p in sys.argv[1:3])
pa, pb = a["grains/position"][:], b["grains/position"][:]
if pa.shape != pb.shape or not np.array_equal(pa, pb):
    d = np.abs(pa - pb).max() if pa.shape == pb.shape else float("nan")
    sys.exit(f"the resumed bed differs from the uninterrupted one (max |dx| {d} m)")
print(f"ok: {len(pa)} grains; the resumed bed is the uninterrupted one bit for bit")
PY
