#!/usr/bin/env bash
# The phase scenes' presets: the default preset's flags are in effect, any flag the user
# gives (on the command line or in a --config file) overrides them, --n overrides a
# preset's --n0, the preset is recorded and a resumed run must keep it, and an unknown
# preset is refused in one line. A short run carries the phase observer's output, and
# tools/plot.py and tools/export_xyz.py read it. A planted nucleus keeps n0 around it.
set -u
bin=$1
source "$(dirname "$0")/support/checks.sh"
# config_value FILE KEY: the value the run recorded for KEY.
config_value() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import sys, h5py
with h5py.File(sys.argv[1]) as f:
    c = f.attrs["config"]
    c = c.decode() if isinstance(c, bytes) else c
    print(next((l.split("=", 1)[1] for l in c.splitlines() if l.split("=", 1)[0] == sys.argv[2]), "(unset)"))
PY
}
expect() {  # expect FILE KEY VALUE
  local got; got=$(config_value "$1" "$2")
  [[ $got == "$3" ]] && ok "$2 = $got" || fail "$(basename "$1"): $2 is $got, expected $3"
}
tiny=(--engine ed --t-end 20 --t-equil 0 --rho-every 5 --quiet)

# The default preset of shaker-coarsening, one flag overridden.
"$bin/shaker-coarsening" "${tiny[@]}" --q 0.04 --out "$dir/a.h5" >/dev/null || fail "coarsening run"
expect "$dir/a.h5" preset '"fast"'
expect "$dir/a.h5" n0 0.15
expect "$dir/a.h5" ly 30
expect "$dir/a.h5" q 0.04
# The paper preset, with --n in place of its --n0 and a --config file under the command line.
printf 'lx = 300\nly = 40\nseed = 7\n' >"$dir/user.ini"
"$bin/shaker-bubble" "${tiny[@]}" --preset paper --n 1000 --config "$dir/user.ini" --seed 9 --out "$dir/b.h5" \
  >/dev/null || fail "bubble run with --n over the preset's --n0"
expect "$dir/b.h5" preset '"paper"'
expect "$dir/b.h5" n 1000
expect "$dir/b.h5" n0 '(unset)'
expect "$dir/b.h5" lx 300
expect "$dir/b.h5" q 0.02
expect "$dir/b.h5" seed 9
expect "$dir/b.h5" phase-persistence 2000
# The phase observer's time series and summary lines.
/usr/bin/python3 - "$dir/a.h5" <<'PY' || fail "phase output"
import sys, h5py
with h5py.File(sys.argv[1]) as f:
    assert len(f["/phases/time"]) == len(f["/rho_xt/time"]) == 5, "a phase row per rho(x, t) row"
    s = f["/summary"].attrs
    for key in ["nucleation time", "bubbles", "dense regions", "bubble density", "dense density"]:
        assert key in s, key
print("ok: /phases and its summary lines")
PY

# The pictures and the viewer export of a scene's run.
tools=$(cd "$(dirname "$0")/../tools" && pwd)
/usr/bin/python3 "$tools/plot.py" "$dir/a.h5" "$dir/a.png" >/dev/null && [[ -s $dir/a.png ]] &&
  ok "tools/plot.py drew the run" || fail "tools/plot.py"
/usr/bin/python3 "$tools/export_xyz.py" "$dir/a.h5" "$dir/a.xyz" >/dev/null || fail "tools/export_xyz.py"
/usr/bin/python3 - "$dir/a.h5" "$dir/a.xyz" <<'PY' || fail "extended XYZ"
import sys, h5py
with h5py.File(sys.argv[1]) as f:
    frames = sorted(f["/snapshots"].keys())
    n = len(f["/snapshots"][frames[0]]["x"])
    lx = f["/parameters"].attrs["lx"]
lines = open(sys.argv[2]).read().splitlines()
assert len(lines) == len(frames) * (n + 2), (len(lines), len(frames), n)
assert int(lines[0]) == n and 'Lattice="' in lines[1] and "Time=" in lines[1], lines[:2]
assert all(0 <= float(l.split()[1]) < lx for l in lines[2:n + 2])
print(f"ok: extended XYZ with {len(frames)} frames of {n} disks")
PY

# The paper's dense nucleation keeps N = 153600 and Ly = 100 as n0 is lowered: the box
# widens to Lx = N / (n0 Ly) at the --n0 and --ly in effect (flag or --config), unless
# --lx is given; a --n is the count held, at the preset's n0.
count_value() {  # count_value FILE: the run's number of disks
  /usr/bin/python3 -c 'import sys, h5py; print(int(h5py.File(sys.argv[1])["/parameters"].attrs["n"]))' "$1"
}
held() {  # held NAME LX N FLAGS...: the run with FLAGS has Lx = LX and N disks
  local name=$1 lx=$2 n=$3; shift 3
  "$bin/shaker-dense-nucleation" --engine ed --t-end 2 --t-equil 0 --rho-every 1 --quiet --preset paper "$@" \
    --out "$dir/$name.h5" >/dev/null || { fail "dense-nucleation paper run $*"; return; }
  expect "$dir/$name.h5" lx "$lx"
  [[ $(count_value "$dir/$name.h5") == "$n" ]] && ok "$name has $n disks" ||
    fail "$name: $(count_value "$dir/$name.h5") disks, expected $n"
}
held held-preset 51200 153600
held held-n0 30720 153600 --n0 0.05
held held-ly 61440 153600 --n0 0.05 --ly 50
printf 'n0 = 0.06\n' >"$dir/dilute.ini"
held held-config 25600 153600 --config "$dir/dilute.ini"
held held-lx 20000 60000 --lx 20000
held held-n 16000 48000 --n 48000
# A box the preset's bins of 10 do not tile: they become the nearest widths that do, and
# shaker-phases reads the run with the run's own settings.
held held-bins 5000.33333333 15001 --n 15001
expect "$dir/held-bins.h5" rho-bin 10.0006666667
expect "$dir/held-bins.h5" phase-bin 10.0006666667
"$bin/shaker-phases" "$dir/held-bins.h5" --out "$dir/held-bins-phases.h5" --quiet >/dev/null 2>"$dir/err" &&
  ok "shaker-phases takes the run's own bins" || fail "shaker-phases on the run's own bins: $(cat "$dir/err")"

# A resumed run keeps its preset; a stopped one continues to the same state.
"$bin/shaker-dense-nucleation" "${tiny[@]}" --out "$dir/c.h5" >"$dir/full.txt" || fail "dense-nucleation run"
"$bin/shaker-dense-nucleation" "${tiny[@]}" --stop-at 8 --out "$dir/d.h5" >/dev/null 2>&1
[[ -e $dir/d.h5.partial ]] || fail "no .partial after --stop-at"
program="$bin/shaker-dense-nucleation"
if "$program" --out "$dir/d.h5" --resume --preset paper 2>"$dir/err"; then fail "resumed under another preset"; fi
grep -q -- '--preset "paper" differs' "$dir/err" && ok "$(cat "$dir/err")" || fail "$(cat "$dir/err")"
"$program" --out "$dir/d.h5" --resume >"$dir/resumed.txt" || fail "resume"
[[ $(grep "state digest" "$dir/full.txt") == $(grep "state digest" "$dir/resumed.txt") ]] &&
  ok "stopped and resumed, same state digest" || fail "resumed run differs from the straight one"

# Another program's stopped run is named as such, not read as unknown flags.
"$bin/shaker-box" --lx 40 --ly 20 --n0 0.1 --t-end 50 --t-equil 0 --stop-at 5 --quiet --out "$dir/box.h5" \
  >/dev/null 2>&1
for other in shaker-bubble shaker-normal-form; do
  if "$bin/$other" --out "$dir/box.h5" --resume 2>"$dir/err" >/dev/null; then fail "$other resumed a shaker-box run"
  elif [[ $(wc -l <"$dir/err") -eq 1 ]] && grep -q "is a stopped shaker-box run, not a $other one" "$dir/err"; then
    ok "$(cat "$dir/err")"
  else fail "$other on a shaker-box run: $(cat "$dir/err")"; fi
done

source "$(dirname "$0")/support/refuse.sh"
program="$bin/shaker-bubble"
refuse "--preset: nope not in {fast,paper}" --preset nope
refuse "--phase-bin 0 must be positive" "${tiny[@]}" --phase-bin 0
refuse "--phase-threshold -1 must be a positive density" "${tiny[@]}" --phase-threshold -1
refuse "--gravity nan is not a finite number" "${tiny[@]}" --gravity nan 0
refuse "--gravity 1e+300 0: its size 1e+300 is beyond 1000" "${tiny[@]}" --gravity 1e300 0
refuse "--phase-bin 0.5 is narrower than a disk diameter" "${tiny[@]}" --phase-bin 0.5
refuse "--phase-smooth-x 1e+09 is wider than --lx" "${tiny[@]}" --phase-smooth-x 1e9
refuse "--phase-threshold 1e+09 must be a positive density below close packing" "${tiny[@]}" --phase-threshold 1e9
# Bins along x given that do not tile the box are refused; a preset's are fitted to it,
# and the run records the width it used.
refuse "--phase-bin 8 does not divide --lx 100 into whole bins (12.5); the nearest widths that do: 8.33333 (12 bins) or 7.69231 (13 bins)" \
  "${tiny[@]}" --lx 100 --phase-bin 8
"$program" "${tiny[@]}" --lx 100 --out "$dir/fitted.h5" >/dev/null || fail "bubble run in a box of 100"
expect "$dir/fitted.h5" phase-bin 7.69230769231
expect "$dir/fitted.h5" rho-bin 4
refuse "--rho-bin 7 does not divide --lx 1800" "${tiny[@]}" --rho-bin 7
refuse "--n0 0.26 around --nucleus 1799.95 of --nucleus-density 0 puts no disk in the box" "${tiny[@]}" \
  --nucleus 1799.95 --nucleus-density 0
# A run killed before its first checkpoint has nothing to continue: the refusal says so.
: >"$dir/refused.h5.partial"
refuse "stopped before its first checkpoint (.*): there is nothing to continue; pass --overwrite" "${tiny[@]}"
rm -f "$dir/refused.h5.partial"

# Exit statuses: 1 for a value or file refused, 2 only for a command line that does not parse.
status() {  # status WANT ARGS...
  local want=$1 rc=0; shift
  "$program" "$@" >/dev/null 2>"$dir/err" || rc=$?
  [[ $rc -eq $want ]] && ok "exit $rc: $(cat "$dir/err")" || fail "exit $rc, not $want: $* -> $(cat "$dir/err")"
}
status 1 "${tiny[@]}" --phase-bin 0 --out "$dir/s.h5"
status 1 --out "$dir/box.h5" --resume
status 1 --out "$dir/none.h5" --resume
status 2 "${tiny[@]}" --frobnicate --out "$dir/s.h5"
status 2 "${tiny[@]}" --config --out "$dir/s.h5"
grep -q "no file named: --out is the next flag" "$dir/err" && ok "--config without its file named" ||
  fail "--config --out: $(cat "$dir/err")"

# The tilted table runs with the event-driven engine too, its gravity recorded.
"$bin/shaker-tilted" "${tiny[@]}" --out "$dir/tilted.h5" >/dev/null || fail "event-driven tilted run"
expect "$dir/tilted.h5" engine '"ed"'
expect "$dir/tilted.h5" gravity '[0, -1e-3]'

# A planted nucleus: n0 stays the density around it, the band holds its share on top, and
# the flags are recorded.
"$bin/shaker-bubble" "${tiny[@]}" --lx 300 --ly 30 --phase-bin 10 --n0 0.2 --nucleus 100 --nucleus-density 0.5 \
  --out "$dir/nucleus.h5" >/dev/null || fail "bubble run with a planted nucleus"
expect "$dir/nucleus.h5" nucleus 100
/usr/bin/python3 - "$dir/nucleus.h5" <<'PY' || fail "the planted nucleus's densities"
import sys, h5py, numpy as np
with h5py.File(sys.argv[1]) as f:
    n = int(f["/parameters"].attrs["n"])
    x = f["/snapshots"][sorted(f["/snapshots"].keys())[0]]["x"][:] % 300
    band = np.abs(x - 150) < 50
    rest, inside = (~band).sum() / (200 * 30), band.sum() / (100 * 30)
    ok = n == round(0.2 * 30 * (300 - 50)) and abs(rest / 0.2 - 1) < 0.03 and abs(inside / rest - 0.5) < 0.05
    print(("ok" if ok else "FAIL") + f": N = {n}, the rest at {rest:.4f}, the band at {inside / rest:.3f} of it")
    sys.exit(0 if ok else 1)
PY

finish
