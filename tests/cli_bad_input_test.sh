#!/usr/bin/env bash
# Bad input: one clear line naming the offending value, a non-zero exit, no output file,
# and an existing result left untouched.
set -u
box=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
failures=0

# expect_refusal PATTERN ARGS...: the run must fail, print one stderr line matching PATTERN
# and create no output.
expect_refusal() {
  local pattern=$1; shift
  local out="$dir/refused.h5"
  rm -f "$out" "$out.partial"
  "$box" --out "$out" --quiet "$@" >"$dir/stdout" 2>"$dir/stderr"
  local rc=$?
  local lines; lines=$(wc -l <"$dir/stderr")
  if [[ $rc -eq 0 ]] || [[ $lines -ne 1 ]] || ! grep -q -- "$pattern" "$dir/stderr" || [[ -e $out ]] || [[ -e $out.partial ]]; then
    echo "FAIL: $* -> rc $rc, $lines stderr lines, output exists: $([[ -e $out || -e $out.partial ]] && echo yes || echo no)"
    cat "$dir/stderr"
    failures=$((failures + 1))
  else
    echo "ok: $* -> $(cat "$dir/stderr")"
  fi
}

base=(--lx 20 --ly 20 --t-end 1 --t-equil 0)
expect_refusal "area fraction 1.17"   "${base[@]}" --n0 1.5
expect_refusal "q 0.5"          "${base[@]}" --n0 0.1 --q 0.5
expect_refusal "q -0.1"         "${base[@]}" --n0 0.1 --q -0.1
expect_refusal "lx 0.5"         --n0 0.1 --lx 0.5 --ly 20 --t-end 1
expect_refusal "ly 0.8"         --n0 0.1 --lx 20 --ly 0.8 --t-end 1
expect_refusal "tc -1"          "${base[@]}" --n0 0.1 --tc -1
expect_refusal "t-end 0"        --n0 0.1 --lx 20 --ly 20 --t-end 0
expect_refusal "n0 -0.2"        "${base[@]}" --n0 -0.2
expect_refusal "steps per contact 2" "${base[@]}" --n0 0.1 --steps-per-contact 2
expect_refusal "sample-every -1" "${base[@]}" --n0 0.1 --sample-every -1
expect_refusal "threads -2"     "${base[@]}" --n0 0.1 --threads -2
expect_refusal "--frobnicate"   "${base[@]}" --n0 0.1 --frobnicate 3
expect_refusal "n0"             "${base[@]}" --n0 0.1 --n 40
expect_refusal "neighbor"       "${base[@]}" --n0 0.1 --neighbor octree

# An existing result is never replaced without --overwrite.
existing="$dir/existing.h5"
echo "precious" >"$existing"
"$box" --out "$existing" --quiet "${base[@]}" --n0 0.1 >/dev/null 2>"$dir/stderr"
rc=$?
if [[ $rc -eq 0 ]] || [[ $(cat "$existing") != precious ]] || ! grep -q "exists" "$dir/stderr"; then
  echo "FAIL: an existing output was not protected (rc $rc)"; failures=$((failures + 1))
else
  echo "ok: existing output refused -> $(cat "$dir/stderr")"
fi

# --overwrite replaces it, but only once the run completed.
if ! "$box" --out "$existing" --quiet --overwrite "${base[@]}" --n0 0.1 >/dev/null 2>&1 || [[ $(head -c 4 "$existing" | od -An -c | tr -d ' ') != '211HDF' ]]; then
  echo "FAIL: --overwrite did not produce an HDF5 file"; failures=$((failures + 1))
else
  echo "ok: --overwrite replaced the file with a completed run"
fi

echo "$((15 - failures)) passed, $failures failed"
[[ $failures -eq 0 ]]
