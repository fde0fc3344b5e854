#!/usr/bin/env bash
# shaker-eos end to end at toy sizes: an elastic gas (q = 0) has a monotonic p_xx(n0), the
# sweep file holds every point and the analysis, --jobs does not change the results,
# --report analyses a file again without changing it, a stopped sweep continues with
# --resume, a point of inelastic collapse is flagged and left out instead of running on,
# a signal stops a sweep within seconds even in the middle of a long point, and bad
# sweeps are refused in one line.
set -euo pipefail
eos=$1
source "$(dirname "$0")/support/wait_for_files.sh"
source "$(dirname "$0")/support/checks.sh"  # each failure here exits at once
sweep=(--engine ed --lx 20 --ly 30 --q 0 --n0 0.05 0.1 0.15 0.2 0.25 0.3 0.35 0.4 --seeds 2 --transient 50
       --collisions 300 --block 100 --pxx-error 0 --quiet)
"$eos" "${sweep[@]}" --jobs 2 --out "$dir/two.h5" >"$dir/two.txt"
"$eos" "${sweep[@]}" --jobs 1 --out "$dir/one.h5" >"$dir/one.txt"
grep -q "^q 0: loop no" "$dir/two.txt" || { echo "FAIL: q = 0 should have no loop"; cat "$dir/two.txt"; exit 1; }
grep -q "^points: 16$" "$dir/two.txt" || { echo "FAIL: 16 points expected"; cat "$dir/two.txt"; exit 1; }
ok "$(grep '^q 0:' "$dir/two.txt")"
/usr/bin/python3 - "$dir/two.h5" "$dir/one.h5" <<'PY'
import sys
import h5py
import numpy as np
a, b = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
rows = len(a["points/pxx"])
assert rows == 16, rows
assert a["points/density_profile"].shape == (16, 30), a["points/density_profile"].shape
assert a["analysis/q0"].attrs["loop"] == 0
# Rows arrive in completion order: compare point by point.
def table(f):
    keys = list(zip(f["points/q"][:], f["points/n0"][:], f["points/seed"][:]))
    return {k: (f["points/pxx"][i], f["points/temperature"][i]) for i, k in enumerate(keys)}
ta, tb = table(a), table(b)
assert ta.keys() == tb.keys()
bad = [k for k in ta if ta[k] != tb[k]]
assert not bad, bad
pxx = np.array([np.mean([ta[k][0] for k in ta if k[1] == n]) for n in sorted({k[1] for k in ta})])
assert np.all(np.diff(pxx) > 0), pxx
print("ok: 16 points, the same bits with 1 and 2 jobs, p_xx rising:", np.round(pxx, 4))
PY
passed=$((passed + 1))  # the block above exits non-zero on a failed check
# --report analyses a finished file again, to the same report, and leaves it as it was.
sum_before=$(md5sum <"$dir/two.h5")
"$eos" --report "$dir/two.h5" >"$dir/report.txt"
diff <(grep -v '^output:' "$dir/two.txt") "$dir/report.txt" || { echo "FAIL: --report differs from the sweep's report"; exit 1; }
[[ $(md5sum <"$dir/two.h5") == "$sum_before" ]] || { echo "FAIL: --report changed the file"; exit 1; }
ok "--report gives the sweep's own report and leaves the file as it was"
# --fit-range fits the densities inside it only: 0.1 to 0.3 holds 5 of the 8, and a
# degree-5 fit needs 7 of them, which the report says in its line for q = 0.
"$eos" --report "$dir/two.h5" --fit-range 0.1 0.3 --degree 2 >"$dir/range.txt"
grep -q "^q 0: fitted over n0 from 0.1 to 0.3: 5 of its 8 densities$" "$dir/range.txt" &&
  grep -q "^q 0: loop no" "$dir/range.txt" || { echo "FAIL: --fit-range"; cat "$dir/range.txt"; exit 1; }
"$eos" --report "$dir/two.h5" --fit-range 0.1 0.3 >"$dir/range.txt"
grep -q "^q 0: not analysed: .*7 points, not 5" "$dir/range.txt" ||
  { echo "FAIL: a range too narrow for the degree"; cat "$dir/range.txt"; exit 1; }
ok "--fit-range 0.1 0.3: $(grep -c . "$dir/range.txt") lines, the too-narrow degree said"
# A sweep stopped after 5 points and resumed is the uninterrupted sweep, point for point.
rc=0
"$eos" "${sweep[@]}" --jobs 2 --max-points 5 --out "$dir/resumed.h5" 2>"$dir/stop.err" || rc=$?
[[ $rc -eq 130 && -e $dir/resumed.h5.checkpoint ]] || { echo "FAIL: not stopped (rc $rc)"; cat "$dir/stop.err"; exit 1; }
rc=0
"$eos" "${sweep[@]}" --out "$dir/resumed.h5" --max-points 3 --resume 2>"$dir/stop.err" || rc=$?
[[ $rc -eq 130 && -e $dir/resumed.h5.checkpoint ]] || { echo "FAIL: resumed, not stopped again (rc $rc)"; cat "$dir/stop.err"; exit 1; }
# The stop's hint is a command that continues the sweep, lists and all.
hint=$(sed -n 's/.*continue with: shaker-eos //p' "$dir/stop.err")
[[ $hint == *--resume* && $hint != *--max-points* ]] || { echo "FAIL: hint: $(cat "$dir/stop.err")"; exit 1; }
# A .partial left unreadable by a kill in the middle of a write (here cut in half): the
# sweep continues from the copy of its rows kept with the checkpoint.
truncate -s $(( $(stat -c %s "$dir/resumed.h5.partial") / 2 )) "$dir/resumed.h5.partial"
eval "\"\$eos\" $hint" >"$dir/resumed.txt"
[[ ! -e $dir/resumed.h5.checkpoint && ! -e $dir/resumed.h5.checkpoint.output ]] ||
  { echo "FAIL: checkpoint left after the sweep completed"; exit 1; }
if "$eos" "${sweep[@]}" --out "$dir/two.h5" --resume 2>/dev/null; then
  echo "FAIL: resumed a completed sweep"; exit 1
fi
/usr/bin/python3 - "$dir/two.h5" "$dir/resumed.h5" <<'PY'
import sys
import h5py
a, b = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
def table(f):
    return {k: v for k, v in zip(zip(f["points/q"][:], f["points/n0"][:], f["points/seed"][:]), f["points/pxx"][:])}
assert table(a) == table(b), "resumed sweep differs"
assert len(b["points/pxx"]) == 16
print("ok: stopped twice and resumed, the same 16 points as the uninterrupted sweep")
PY
passed=$((passed + 1))  # the block above exits non-zero on a failed check

# The precision target: a point measures past --collisions until the standard error of
# its p_xx over its blocks is within --pxx-error of p_xx, or stops at --max-collisions
# short of it, flagged and counted.
"$eos" --engine ed --lx 20 --ly 30 --q 0.02 --n0 0.1 0.2 0.3 --seeds 2 --transient 50 --collisions 300 --block 100 \
  --pxx-error 0.02 --max-collisions 3000 --jobs 2 --quiet --out "$dir/precise.h5" >"$dir/precise.txt" ||
  { echo "FAIL: the sweep with a precision target failed"; exit 1; }
/usr/bin/python3 - "$dir/precise.h5" <<'PY'
import sys
import h5py
import numpy as np
with h5py.File(sys.argv[1]) as f:
    p = f["points"]
    rel = p["pxx_block_error"][:] / p["pxx"][:]
    reached = p["pxx_error_reached"][:].astype(bool)
    done = p["collisions_per_disk"][:]
    assert (done >= 300).all(), done
    assert ((reached & (rel <= 0.02)) | (~reached & (done >= 3000))).all(), list(zip(rel, reached, done))
    assert (done > 450).any(), f"no point measured past --collisions: {done}"
    assert int(f["summary"].attrs["points short of the precision target"]) == (~reached).sum()
    print(f"ok: precision target 2%: {reached.sum()} of {len(reached)} points reached it "
          f"(relative errors {rel[reached].min():.3f} to {rel[reached].max():.3f}, "
          f"{done.min():.0f} to {done.max():.0f} collisions per disk), the rest stopped at the cap")
PY
passed=$((passed + 1))  # the block above exits non-zero on a failed check

# The hard case: q = 0.02 at n0 = 0.3 in the paper's Ly = 100 box collapses (the TC model
# makes most collisions elastic, the simulated time crawls). Before the collapse flag, a
# point of it ran for hours (ctest's timeout would end such a run).
"$eos" --engine ed --lx 20 --ly 100 --q 0.02 --n0 0.3 --seeds 2 --transient 500 --collisions 10000 \
  --block 2000 --pxx-error 0 --jobs 2 --quiet --out "$dir/collapse.h5" >"$dir/collapse.txt" ||
  { echo "FAIL: the collapsing sweep failed"; exit 1; }
/usr/bin/python3 - "$dir/collapse.h5" <<'PY'
import sys
import h5py
with h5py.File(sys.argv[1]) as f:
    p = f["points"]
    collapsed = p["collapsed"][:].astype(bool)
    share = p["share_made_elastic"][:]
    assert collapsed.any(), "no point of n0 = 0.3 at q = 0.02 collapsed"
    assert (share[collapsed] > 0.01).all(), share
    assert int(f["summary"].attrs["points collapsed"]) == collapsed.sum()
    print(f"ok: {collapsed.sum()} of {len(collapsed)} points collapsed (share made elastic "
          f"{share[collapsed].min():.2f} to {share[collapsed].max():.2f}) and left out of the fits")
PY
passed=$((passed + 1))  # the block above exits non-zero on a failed check
# A long point in flight is given up on SIGINT (a resumed sweep runs it again).
"$eos" --engine ed --lx 20 --ly 100 --q 0.007 --n0 0.15 0.2 --seeds 2 --collisions 1e6 --jobs 2 --quiet \
  --out "$dir/long.h5" 2>"$dir/long.err" &
pid=$!
# Once the sweep has its output its points are in flight.
wait_for_files $pid "$dir/long.h5.partial" || true  # an early end fails the checks below
kill -INT $pid
rc=0
wait $pid || rc=$?
# Each of these points takes hours: a stop that waited for them would not be here yet, and
# one that let any finish would have run it to the end. None did.
[[ $rc -eq 130 ]] && grep -q "stopped with 0 of 4" "$dir/long.err" ||
  { echo "FAIL: the stop in the middle of long points: rc $rc"; cat "$dir/long.err"; exit 1; }
ok "a sweep in the middle of long points stopped, none of them run to its end: $(grep -o 'stopped with [0-9]* of [0-9]*' "$dir/long.err")"

program=$eos
source "$(dirname "$0")/support/refuse.sh"
refuse "--seeds 1" --q 0 --n0 0.1 0.2 --seeds 1
refuse "give --n0 and --q" --q 0.01
refuse "n0 -0.1" --q 0.01 --n0 -0.1 0.2
refuse "--collisions nan" --q 0.01 --n0 0.1 --collisions nan
refuse "not a preset" --preset huge
refuse "first-seed: -1 is not a non-negative integer" --q 0.01 --n0 0.1 0.2 --first-seed -1
# Identical points would count one state's runs as independent seeds.
refuse "--q 0.03 is given twice: its points" --q 0.03 0.03 --n0 0.1 0.2
refuse "--q 0.03 is given twice (as printed)" --q 0.03 0.030000000001 --n0 0.1 0.2
refuse "--n0 0.05 is given twice" --q 0.01 --n0 0.05 0.1 0.05
# The analysis and the plan, before any point runs.
for bad in "--degree 0" "--degree -1" "--degree 100"; do refuse "$bad must be from 1 to 20" --q 0.01 --n0 0.1 0.2 $bad; done
for bad in "--significance -1" "--significance 0" "--significance nan"; do
  refuse "$bad must be a positive number" --q 0.01 --n0 0.1 0.2 $bad
done
for bad in "0.3 0.1" "-0.1 0.2" "0.1 nan"; do
  refuse "--fit-range $bad must be two densities" --q 0.01 --n0 0.1 0.2 --fit-range $bad
done
refuse "--block 1e+300 is longer than a point's measurement" --q 0.01 --n0 0.1 0.2 --block 1e300
refuse "--block 1e-09 is shorter than the sampling interval" --q 0.01 --n0 0.1 0.2 --block 1e-9
refuse "--collisions 0 must be finite and positive" --q 0.01 --n0 0.1 0.2 --collisions 0
refuse "--pxx-error 1 must be a share of p_xx in \[0, 1)" --q 0.01 --n0 0.1 0.2 --pxx-error 1
refuse "--max-collisions 100 is below --collisions 300" --q 0.01 --n0 0.1 0.2 --collisions 300 --max-collisions 100
refuse "--first-seed 9007199254740991 with --seeds 4 passes 2^53" --q 0.01 --n0 0.1 0.2 --first-seed 9007199254740991
refuse "--seeds 1000000000 makes 2e+09 points" --q 0.01 --n0 0.1 0.2 --seeds 1000000000
if "$eos" --report "$dir/missing.h5" 2>"$dir/err"; then echo "FAIL: reported a missing file"; exit 1; fi
[[ $(wc -l <"$dir/err") -eq 1 ]] || { echo "FAIL: --report of a missing file:"; cat "$dir/err"; exit 1; }
ok "$(cat "$dir/err")"
finish
