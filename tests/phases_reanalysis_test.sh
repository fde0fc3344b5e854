#!/usr/bin/env bash
# shaker-phases finds a finished run's phases again from its stored rho(x, t): with the
# run's own settings it gives back the run's own figures; a changed flag changes the
# analysis and is recorded; the run's file is only read; bad input gets one line and a
# non-zero exit, and an existing result is kept.
set -u
bin=$1
source "$(dirname "$0")/support/checks.sh"
figures="nucleation time|bubbles|dense regions|bubble density|dense density|bubble edge speed|front speed|size oscillation period|size oscillation damping time"

# A short coarsening run (event-driven, 4500 disks): several bubbles within t = 1500.
"$bin/shaker-coarsening" --engine ed --lx 1000 --t-end 1500 --quiet --out "$dir/run.h5" >"$dir/run.txt" ||
  fail "coarsening run"
grep -Eq '^bubbles: [1-9]' "$dir/run.txt" || fail "the run found no bubble: $(grep '^bubbles' "$dir/run.txt")"
before=$(sha256sum "$dir/run.h5")

"$bin/shaker-phases" "$dir/run.h5" --out "$dir/again.h5" --quiet >"$dir/again.txt" || fail "shaker-phases"
# The same figures, to the round-off of summing the stored bins into the observer's.
/usr/bin/python3 - "$dir/run.txt" "$dir/again.txt" "$figures" <<'PY' || fail "figures differ"
import math, re, sys
def figures(path):
    out = {}
    for line in open(path):
        name, _, value = line.rstrip("\n").partition(": ")
        if re.fullmatch(sys.argv[3], name):
            out[name] = value
    return out
run, again = figures(sys.argv[1]), figures(sys.argv[2])
bad = 0
for name in sys.argv[3].split("|"):
    a, b = run.get(name), again.get(name)
    try:
        same = math.isclose(float(a), float(b), rel_tol=1e-9) or (math.isnan(float(a)) and math.isnan(float(b)))
    except (TypeError, ValueError):
        same = a == b
    print(("ok: " if same else "FAIL: ") + f"{name}: run {a}, again {b}")
    bad += not same
sys.exit(bad)
PY
[[ $(sha256sum "$dir/run.h5") == "$before" ]] || fail "the run's file changed"

# Another threshold: used, recorded, and the run's own file still as it was.
"$bin/shaker-phases" "$dir/run.h5" --out "$dir/t.h5" --phase-threshold 0.09 --phase-persistence 200 --quiet \
  >/dev/null || fail "shaker-phases --phase-threshold"
/usr/bin/python3 - "$dir/t.h5" <<'PY' || fail "the changed settings were not used or not recorded"
import sys, h5py, numpy as np
with h5py.File(sys.argv[1]) as f:
    c = f.attrs["config"]
    c = c.decode() if isinstance(c, bytes) else c
    t = f["/phases/threshold"][:]
    ok = "phase-threshold=0.09" in c and "phase-persistence=200" in c and np.all(t[np.isfinite(t)] == 0.09)
    print("ok: threshold 0.09 and persistence 200 used and recorded" if ok else f"config {c!r}, thresholds {t[:5]}")
    sys.exit(0 if ok else 1)
PY

# Bad input: one line naming the offence, a non-zero exit, nothing written.
refuse() {  # refuse WHAT PATTERN ARGS...
  local what=$1 pattern=$2; shift 2
  local err; err=$("$bin/shaker-phases" "$@" 2>&1 >/dev/null)
  local rc=$?
  if [[ $rc -ne 0 && $(printf '%s\n' "$err" | wc -l) -eq 1 && $err =~ $pattern ]]; then
    ok "$what: $err"
  else
    fail "$what: exit $rc, message '$err'"
  fi
}
refuse "a missing run" "nothing\.h5" "$dir/nothing.h5" --out "$dir/n.h5"
refuse "bins that do not sum" "--phase-bin 6" "$dir/run.h5" --out "$dir/b.h5" --phase-bin 6
refuse "a negative persistence" "--phase-persistence -1" "$dir/run.h5" --out "$dir/p.h5" --phase-persistence -1
refuse "--resume" "--resume" "$dir/run.h5" --out "$dir/r.h5" --resume
refuse "a file without rho(x, t)" "rho\(x, t\)" "$dir/again.h5" --out "$dir/x.h5"
kept=$(sha256sum "$dir/again.h5")
refuse "an existing result" "again\.h5 exists" "$dir/run.h5" --out "$dir/again.h5"
[[ $(sha256sum "$dir/again.h5") == "$kept" ]] || fail "an existing result was replaced"
for f in n b p r x; do [[ -e $dir/$f.h5 ]] && fail "a refused analysis left $f.h5"; done
# The run it reads is never replaced, by any name of it; nor a run's working files.
kept=$(sha256sum "$dir/run.h5")
ln -s run.h5 "$dir/link.h5"
refuse "the input as --out" "is the run .* being read" "$dir/run.h5" --out "$dir/run.h5" --overwrite
refuse "the input through ./" "is the run .* being read" "$dir/run.h5" --out "$dir/./run.h5" --overwrite
refuse "the input through a link" "is the run .* being read" "$dir/run.h5" --out "$dir/link.h5" --overwrite
[[ $(sha256sum "$dir/run.h5") == "$kept" ]] && ok "the run read is unchanged" || fail "the input was replaced"
for suffix in partial checkpoint lock failed; do
  refuse "a run's .$suffix" "names a run's .$suffix file" "$dir/run.h5" --out "$dir/live.h5.$suffix" --overwrite
done

finish
