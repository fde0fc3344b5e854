#!/usr/bin/env bash
# The paper's claim at its own box (Ly = 100, narrow Lx = 20), with one engine: p_xx(n0)
# is monotonic at q = 0.0032 and has a significant van der Waals loop at q = 0.0070
# (shaker-eos's test: a negative fitted slope beyond 3 standard errors from the seeds).
# Usage: eos_loop_validation_test.sh SHAKER_EOS ENGINE OUT_DIR (the sweep is kept there).
set -euo pipefail
eos=$1
engine=$2
out=$3/eos-loop-$engine.h5
mkdir -p "$3"
rm -f "$out" "$out".*
"$eos" --engine "$engine" --lx 20 --ly 100 --q 0.0032 0.007 \
  --n0 0.05 0.075 0.1 0.125 0.15 0.175 0.2 0.225 0.25 0.3 --seeds 4 \
  --transient 500 --collisions 10000 --block 1000 --pxx-error 0 --quiet --out "$out" | tee "$3/eos-loop-$engine.txt"
grep -q "^q 0.0032: loop no" "$3/eos-loop-$engine.txt" || { echo "FAIL: q = 0.0032 should be monotonic"; exit 1; }
grep -q "^q 0.007: loop yes" "$3/eos-loop-$engine.txt" || { echo "FAIL: q = 0.007 should have a loop"; exit 1; }
echo "ok ($engine): monotonic at q = 0.0032, a loop at q = 0.007"
