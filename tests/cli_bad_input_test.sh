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
checks=2  # the two cases at the end
expect_refusal() {
  checks=$((checks + 1))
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
expect_refusal "ly 1 leaves the disks no room" --n 5 --lx 20 --ly 1 --t-end 1 --t-equil 0
expect_refusal "ly 1.001 leaves a gap of 0.001" --n 5 --lx 20 --ly 1.001 --t-end 1 --t-equil 0
expect_refusal "tc -1"          "${base[@]}" --n0 0.1 --tc -1
expect_refusal "t-end 0"        --n0 0.1 --lx 20 --ly 20 --t-end 0
expect_refusal "no-adapt-skin is out of range" "${base[@]}" --no-adapt-skin=18446744073709551616
expect_refusal "n0 -0.2"        "${base[@]}" --n0 -0.2
expect_refusal "bottom-wall: wobbly not in {elastic,thermal,vibrating}" "${base[@]}" --n0 0.1 --bottom-wall wobbly
expect_refusal "vibration-speed -1 must not be negative" "${base[@]}" --n0 0.1 --bottom-wall vibrating --vibration-speed -1
expect_refusal "vibration-frequency -2 must not be negative" "${base[@]}" --n0 0.1 --vibration-frequency -2
expect_refusal "vibration-speed nan" "${base[@]}" --n0 0.1 --vibration-speed nan
expect_refusal "steps per contact 2" "${base[@]}" --n0 0.1 --steps-per-contact 2
expect_refusal "sample-every -1" "${base[@]}" --n0 0.1 --sample-every -1
expect_refusal "threads -2"     "${base[@]}" --n0 0.1 --threads -2
expect_refusal "--frobnicate"   "${base[@]}" --n0 0.1 --frobnicate 3
expect_refusal "n0"             "${base[@]}" --n0 0.1 --n 40
expect_refusal "neighbor"       "${base[@]}" --n0 0.1 --neighbor octree
# Non-finite and empty values, on every numeric flag a user types.
for flag in --lx --ly --n0 --q --tc --steps-per-contact --wall-temperature --initial-temperature --t-equil \
            --sample-every --rho-every --rho-bin --profile-bin --skin --checkpoint-every --tc-model-time --stop-at; do
  others=()
  for pair in "--lx 20" "--ly 20" "--n0 0.1" "--t-equil 0"; do [[ $pair == "$flag "* ]] || others+=($pair); done
  expect_refusal "$flag nan is not a finite number" --t-end 1 "${others[@]}" "$flag" nan
  expect_refusal "$flag" --t-end 1 "${others[@]}" "$flag" ''
done
expect_refusal "t-end inf is not a finite number" --n0 0.1 --lx 20 --ly 20 --t-end inf --t-equil 0
expect_refusal "gravity inf"    "${base[@]}" --n0 0.1 --gravity 0 inf
expect_refusal "gravity nan"    "${base[@]}" --n0 0.1 --gravity nan 0
expect_refusal "q has an empty value" "${base[@]}" --n0 0.1 --q ''
expect_refusal "seed.*beyond 2^64" "${base[@]}" --n0 0.1 --seed 18446744073709551616
expect_refusal "seed.*not a non-negative integer" "${base[@]}" --n0 0.1 --seed -3
expect_refusal "n: -1 is not a non-negative integer" "${base[@]}" --n -1
# Physics and machine limits, each naming the flag to change.
expect_refusal "tc 0.5 lets the fastest expected impacts" "${base[@]}" --n0 0.1 --tc 0.5
expect_refusal "lx 3.5 is below 4 cells of 1 + 1e-06 diameters" --engine ed --n0 0.1 --lx 3.5 --ly 20 --t-end 1 --t-equil 0
expect_refusal "lx 4 is below 4 cells of 1 + 1e-06 diameters" --engine ed --n0 0.1 --lx 4 --ly 20 --t-end 1 --t-equil 0
expect_refusal "t-equil 9.5 leaves no sample" --n0 0.1 --lx 20 --ly 20 --t-end 10 --t-equil 9.5
expect_refusal "more than the 32-bit disk ids hold" "${base[@]}" --n 5000000000
expect_refusal "lx 1e+09 --ly 1e+07 needs about" --n 100 --lx 1e9 --ly 1e7 --t-end 1 --t-equil 0
expect_refusal "rho-every 1e-05 is shorter than the time step" "${base[@]}" --n0 0.1 --rho-every 1e-5
expect_refusal "--snapshot-every 3 is not a multiple of --rho-every 5" "${base[@]}" --n0 0.1 --rho-every 5 \
  --snapshot-every 3
# Config files: unknown keys and sections, and files that are not text.
printf 'lx = 20\nfrobnicate = 3\n' >"$dir/unknown.toml"
expect_refusal "unknown key frobnicate" "${base[@]}" --n0 0.1 --config "$dir/unknown.toml"
printf 'lx = 20\n[physics]\nq = 0.1\n' >"$dir/section.toml"
expect_refusal "unknown section \[physics\]" "${base[@]}" --n0 0.1 --config "$dir/section.toml"
head -c 256 "$box" >"$dir/binary.toml"
expect_refusal "is not a text file" "${base[@]}" --n0 0.1 --config "$dir/binary.toml"
expect_refusal "is not a text file (byte 0 on line 1)" "${base[@]}" --n0 0.1 --config /dev/zero
printf '\xef\xbb\xbflx = 20\n' >"$dir/bom.toml"
expect_refusal "starts with a UTF-8 byte-order mark" "${base[@]}" --n0 0.1 --config "$dir/bom.toml"
yes '# a comment line of the config' | head -c 1100000 >"$dir/huge.toml"
expect_refusal "is over 1 MiB" "${base[@]}" --n0 0.1 --config "$dir/huge.toml"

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

echo "$((checks - failures)) passed, $failures failed"
[[ $failures -eq 0 ]]
