#!/usr/bin/env bash
# shaker-normal-form: bad input is refused in one line naming the flag, with no output; a
# tiny run writes its datasets; the same seed gives the same state digest; an existing
# result is kept without --overwrite.
set -u
here=$(cd "$(dirname "$0")" && pwd)
source "$here/support/wait_for_files.sh"
nf=$1
source "$here/support/checks.sh"

tiny=(--length 600 --points 64 --dt 2 --t-end 400 --sample-every 100 --quiet)
# expect_refusal PATTERN ARGS...: ARGS over the tiny run's flags (a flag in ARGS replaces
# the tiny run's own).
expect_refusal() {
  local pattern=$1; shift
  local out="$dir/refused.h5" given=" $* " base=() k
  for ((k = 0; k < ${#tiny[@]}; k++)); do
    if [[ ${tiny[k]} == --* && ${tiny[k]} != --quiet && $given == *" ${tiny[k]} "* ]]; then k=$((k + 1)); continue; fi
    base+=("${tiny[k]}")
  done
  set -- "${base[@]}" "$@"
  rm -f "$out" "$out.partial" "$out.failed"
  "$nf" --out "$out" "$@" >"$dir/stdout" 2>"$dir/stderr"
  local rc=$? lines; lines=$(wc -l <"$dir/stderr")
  if [[ $rc -eq 0 ]] || [[ $lines -ne 1 ]] || ! grep -q -- "$pattern" "$dir/stderr" || ! grep -q "^shaker-normal-form: error: " "$dir/stderr" ||
     [[ -e $out || -e $out.partial || -e $out.failed ]]; then
    fail "$* -> rc $rc, $lines stderr lines: $(cat "$dir/stderr")"
  else
    ok "$* -> $(cat "$dir/stderr")"
  fi
}
expect_refusal "--dt 5000 is beyond the stability limit" --dt 5000 --sample-every 5000 --t-end 1e4
expect_refusal "--dt -1 must be positive" --dt -1
expect_refusal "--nu -2 must not be negative" --nu -2
expect_refusal "--points 63 must be even" --points 63
expect_refusal "points: -2 is not a non-negative integer" --points -2
expect_refusal "--length 0 must be positive" --length 0
expect_refusal "--noise -1 must not be negative" --noise -1
expect_refusal "--perturbation width 0 must be positive" --perturbation 0.01 0
expect_refusal "--perturbation" --perturbation 0.01
expect_refusal "--sample-every 1 is shorter than the time step --dt 2" --sample-every 1
expect_refusal "--t-end 0 must be positive" --t-end 0
expect_refusal "--preset" --preset fig9
expect_refusal "--seed" --seed -3
expect_refusal "--frobnicate" --frobnicate 1
expect_refusal "--mean 1e+200 is beyond 1e100" --mean 1e200
expect_refusal "--noise 1e+200 is beyond 1e100" --noise 1e200
expect_refusal "--perturbation depth 1e+300 is beyond 1e100" --perturbation 1e300 10
expect_refusal "--length 1e-300: the shortest wave, k = .* (--length 1e-300 over --points 64) whose k^4 overflows" \
  --length 1e-300
expect_refusal "--nu 1e+300 gives the shortest wave, k = .* a damping rate nu k^2 = .* whose square overflows" --nu 1e300
expect_refusal "--eps 1e+300 gives the shortest wave, k = .* a rate k^2 eps = .* that overflows" --eps 1e300
expect_refusal "--dt 2: no step down to 2e-30 is stable at --eps 1e+50 .*beyond what the scheme can integrate" --eps 1e50
# Config files as strict as the scenes': devices, control bytes, a byte-order mark.
expect_refusal "is not a text file" --config /dev/urandom
expect_refusal "is not a text file (byte 0 on line 1)" --config /dev/zero
printf 'eps = -0.001\n\0\n' >"$dir/nul.toml"
expect_refusal "is not a text file (byte 0 on line 2)" --config "$dir/nul.toml"
printf '\xef\xbb\xbfeps = -0.001\n' >"$dir/bom.toml"
expect_refusal "starts with a UTF-8 byte-order mark" --config "$dir/bom.toml"
for flag in --eps --nu --length --dt --t-end --mean --noise --sample-every; do
  expect_refusal "$flag nan is not a finite number" "$flag" nan
  expect_refusal "$flag" "$flag" ''
done

# A tiny run: the datasets and their shapes (5 samples: t = 0, 100, ..., 400).
out=$dir/run.h5
if ! "$nf" --out "$out" "${tiny[@]}" --mean 0.005 --noise 1e-3 --perturbation 0.03 50 >"$dir/first" 2>"$dir/stderr"; then
  fail "tiny run: $(cat "$dir/stderr")"
else
  /usr/bin/python3 - "$out" <<'PY' || fail "layout of $out"
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    assert f["/u_xt/u"].shape == (5, 64), f["/u_xt/u"].shape
    assert f["/u_xt/j"].shape == (5, 64)
    assert list(f["/u_xt/time"][:]) == [0, 100, 200, 300, 400], list(f["/u_xt/time"][:])
    assert f["/u_xt/x"].shape == (64,) and f["/u_xt/x"][1] == 600 / 64
    for name in ("time", "h", "dissipation", "bubbles", "u_min", "u_max"):
        assert f["/timeseries/" + name].shape == (5,), name
    h = f["/timeseries/h"][:]
    assert all(h[1:] <= h[:-1]), h
    assert abs(f["/u_xt/u"][-1].mean() - 0.005) < 1e-15
    s = f["/summary"].attrs
    for name in ("bubbles", "u min", "u max", "H start", "H end", "wall seconds", "state digest"):
        assert name in s, name
    assert f["/parameters"].attrs["perturbation_width"] == 50
    assert f.attrs["engine"] == b"normal-form" or f.attrs["engine"] == "normal-form"
print("ok: layout")
PY
  for name in "bubbles" "u min" "u max" "H start" "H end" "wall seconds"; do
    grep -q "^$name: " "$dir/first" || fail "summary line '$name' missing"
  done
  # An existing result is kept without --overwrite, replaced with it; the same seed
  # gives the same digest.
  expect_existing() {
    "$nf" --out "$out" "${tiny[@]}" --mean 0.005 --noise 1e-3 --perturbation 0.03 50 >/dev/null 2>"$dir/stderr"
    [[ $? -ne 0 ]] && grep -q "exists" "$dir/stderr" || fail "an existing result was not refused: $(cat "$dir/stderr")"
  }
  expect_existing
  "$nf" --out "$out" "${tiny[@]}" --mean 0.005 --noise 1e-3 --perturbation 0.03 50 --overwrite >"$dir/second" 2>&1 ||
    fail "--overwrite run"
  [[ $(grep '^state digest' "$dir/first") == $(grep '^state digest' "$dir/second") ]] || fail "same seed, another digest"
  "$nf" --out "$dir/other.h5" "${tiny[@]}" --mean 0.005 --noise 1e-3 --perturbation 0.03 50 --seed 2 >"$dir/third" 2>&1
  [[ $(grep '^state digest' "$dir/first") != $(grep '^state digest' "$dir/third") ]] || fail "another seed, same digest"
  # A preset, overridden by flags given with it.
  "$nf" --out "$dir/preset.h5" --preset paper-bubble --t-end 1000 --quiet >"$dir/preset" 2>&1 || fail "preset run"
  /usr/bin/python3 -c "
import h5py, sys
p = h5py.File(sys.argv[1])['/parameters'].attrs
assert p['t_end'] == 1000 and p['mean'] == 0.014 and p['perturbation_depth'] == 0.04, dict(p)
" "$dir/preset.h5" || fail "preset parameters"
fi

# Stop and resume: --stop-at, then --resume (from a damaged .partial), is bit for bit the
# uninterrupted run (state digest and every dataset); a changed trajectory flag is refused; SIGINT stops with a
# checkpoint that resumes the same way.
run=(--length 1200 --points 256 --t-end 4e4 --sample-every 1000 --mean 0.003 --perturbation 0.03 60 --quiet)
"$nf" --out "$dir/full.h5" "${run[@]}" >"$dir/full" 2>&1 || fail "uninterrupted run"
"$nf" --out "$dir/part.h5" "${run[@]}" --stop-at 15001 >/dev/null 2>"$dir/stderr"
[[ $? -eq 130 && -e $dir/part.h5.checkpoint && -e $dir/part.h5.partial ]] || fail "--stop-at: $(cat "$dir/stderr")"
"$nf" --out "$dir/part.h5" --resume --mean 0.004 >/dev/null 2>"$dir/stderr"
[[ $? -ne 0 ]] && grep -q -- "--mean 0.004 differs" "$dir/stderr" || fail "changed flag on --resume: $(cat "$dir/stderr")"
# A .partial cut in half, as a kill in the middle of a write can leave it: the resume
# starts from the copy kept with the checkpoint.
truncate -s $(( $(stat -c %s "$dir/part.h5.partial") / 2 )) "$dir/part.h5.partial"
"$nf" --out "$dir/part.h5" --resume >"$dir/resumed" 2>&1 || fail "--resume: $(cat "$dir/resumed")"
[[ $(grep '^state digest' "$dir/full") == $(grep '^state digest' "$dir/resumed") ]] || fail "resumed run, another digest"
/usr/bin/python3 - "$dir/full.h5" "$dir/part.h5" <<'PY' || fail "resumed datasets differ"
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
for k in ["/u_xt/u", "/u_xt/j", "/u_xt/time", "/timeseries/h", "/timeseries/bubbles", "/timeseries/u_min"]:
    assert np.array_equal(a[k][:], b[k][:]), k
print("ok: resumed run equals the uninterrupted one")
PY
"$nf" --out "$dir/sig.h5" --length 1200 --points 256 --t-end 4e8 --sample-every 1000 --quiet >/dev/null 2>"$dir/stderr" &
pid=$!
# The stop handlers are in place before the .partial file exists.
wait_for_files $pid "$dir/sig.h5.partial" || fail "SIGINT: the run ended before it wrote sig.h5.partial"
kill -INT $pid
wait $pid
rc=$?
[[ $rc -eq 130 && -e $dir/sig.h5.checkpoint ]] || fail "SIGINT: rc $rc, $(cat "$dir/stderr")"
stopped_at=$(sed -n 's/.*stopped at t = \([0-9.e+]*\);.*/\1/p' "$dir/stderr")
"$nf" --out "$dir/sig.h5" --resume --t-end "$(/usr/bin/python3 -c "print(float('${stopped_at:-0}') + 2000)")" >"$dir/sig" 2>&1 || fail "--resume after SIGINT: $(cat "$dir/sig")"
[[ -e $dir/sig.h5 && ! -e $dir/sig.h5.checkpoint ]] || fail "after SIGINT and --resume: no result"

finish
