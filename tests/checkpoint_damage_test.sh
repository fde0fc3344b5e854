#!/usr/bin/env bash
# --resume from a damaged checkpoint fails in one line that says so, never with a crash:
# truncated (inside the header and in the middle), one byte flipped (in the header and in
# the HDF5 part); a missing checkpoint is reported as missing. The pristine copy resumes.
set -euo pipefail
box=$1
source "$(dirname "$0")/support/wait_for_files.sh"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
out=$dir/run.h5
ckpt=$out.checkpoint

# A checkpoint at every sample, so one exists as soon as the run is under way; then a
# stop by signal, which writes the last one and exits with 130.
"$box" --engine dem --lx 20 --ly 30 --t-end 1e6 --t-equil 0 --sample-every 0.05 --checkpoint-every 1e-9 \
  --seed 3 --quiet --out "$out" 2>"$dir/run.err" &
pid=$!
wait_for_files "$pid" "$ckpt" || true  # an early end fails the check below
kill -TERM "$pid" 2>/dev/null || true
rc=0
wait "$pid" || rc=$?
if [[ $rc -ne 130 || ! -e $ckpt ]]; then
  echo "FAIL: no stopped run with a checkpoint (rc $rc)"; cat "$dir/run.err"; exit 1
fi
cp "$ckpt" "$dir/pristine"
size=$(stat -c %s "$dir/pristine")

failed=0
flip() {  # flip <file> <offset>: inverts the bits of one byte
  /usr/bin/python3 -c 'import sys
p, at = sys.argv[1], int(sys.argv[2])
b = bytearray(open(p, "rb").read()); b[at] ^= 0xFF; open(p, "wb").write(b)' "$1" "$2"
}
# expect_refused <what> <text the one stderr line must hold>
expect_refused() {
  local rc=0
  "$box" --out "$out" --resume --quiet >"$dir/resume.out" 2>"$dir/resume.err" || rc=$?
  local lines
  lines=$(wc -l <"$dir/resume.err")
  if [[ $rc -eq 0 || $rc -ge 128 || $lines -ne 1 ]] || ! grep -q "$2" "$dir/resume.err"; then
    echo "FAIL: $1: exit $rc, $lines stderr lines:"; cat "$dir/resume.err"; failed=$((failed + 1))
  else
    echo "ok: $1 -> exit $rc: $(cat "$dir/resume.err")"
  fi
}

for cut in 100 $((size / 2)) $((size - 1)); do
  cp "$dir/pristine" "$ckpt"
  truncate -s "$cut" "$ckpt"
  expect_refused "truncated to $cut of $size bytes" "damaged checkpoint $ckpt: truncated"
done
for at in 30 $((size / 3)) $((size - 10)); do
  cp "$dir/pristine" "$ckpt"
  flip "$ckpt" "$at"
  expect_refused "byte $at flipped" "damaged checkpoint $ckpt: "
done
rm "$ckpt"
expect_refused "no checkpoint" "no checkpoint $ckpt"

# The same file undamaged resumes (to a t_end shortly after the stop).
cp "$dir/pristine" "$ckpt"
stopped_at=$(sed -n 's/.*stopped at t = \([0-9.e+-]*\);.*/\1/p' "$dir/run.err")
t_end=$(/usr/bin/python3 -c "import sys; print(float(sys.argv[1]) + 1)" "$stopped_at")
if ! "$box" --out "$out" --resume --quiet --t-end "$t_end" >/dev/null 2>"$dir/resume.err"; then
  echo "FAIL: the pristine checkpoint did not resume:"; cat "$dir/resume.err"; failed=$((failed + 1))
else
  echo "ok: the pristine checkpoint resumes"
fi

[[ $failed -eq 0 ]] || { echo "$failed failed"; exit 1; }
echo "all passed"
