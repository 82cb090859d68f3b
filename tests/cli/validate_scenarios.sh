#!/usr/bin/env bash
# Every bundled scenario must validate (those that start from another scenario's checkpoint
# only once that checkpoint exists).
set -u
bin=$1; dir=$2; fail=0; n=0
for f in "$dir"/*.toml; do
  if grep -q '^checkpoint *=' "$f"; then
    ckpt=$(sed -n 's/^checkpoint *= *"\([^"]*\)".*/\1/p' "$f")
    [ -f "$ckpt" ] || { echo "skip $f (needs $ckpt)"; continue; }
  fi
  n=$((n + 1))
  if out=$("$bin" validate "$f" 2>&1); then echo "ok $f"; else echo "FAIL $f: $out"; fail=1; fi
done
[ $n -gt 0 ] || { echo "no scenario validated"; exit 1; }
exit $fail
