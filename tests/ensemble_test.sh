#!/usr/bin/env bash
# A scene's ensemble of seeds (--ensemble): each member is the same run as the single
# run of its seed (same state digest); an ensemble stopped by a signal continues when
# the same command runs again, to the same members (one whose .partial was lost among
# them); its file holds the members' figures; an existing ensemble result is kept
# without --overwrite; --resume is refused in one line.
set -u
bin=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
source "$here/support/ensemble_files.sh"
source "$here/support/wait_for_files.sh"
source "$here/support/checks.sh"
cd "$dir"
program="$bin/shaker-bubble"
run=(--engine ed --lx 400 --t-equil 0 --t-end 5000 --quiet)

for s in 4 5 6; do "$program" "${run[@]}" --seed $s --out single-$s.h5 >/dev/null || fail "single run seed $s"; done

"$program" "${run[@]}" --seed 4 --ensemble 3 --jobs 2 --out ens.h5 >first.txt 2>first.err &
pid=$!
# Stop once both running members have their output (their stop handlers come before it),
# whatever the machine's speed: a member runs for seconds, the wait polls every 0.05 s.
wait_for_files $pid ens-seed4.h5.partial ens-seed5.h5.partial
kill -INT $pid
wait $pid
rc=$?
[[ $rc -eq 130 ]] && ok "stopped ensemble exits 130" || fail "stopped ensemble exited $rc: $(cat first.err)"
grep -q "run the same command again to continue" first.err && ok "$(tail -1 first.err)" || fail "$(cat first.err)"
[[ ! -e ens.h5 ]] || fail "a stopped ensemble wrote its result"
# A member whose .partial is lost (a kill in the middle of a write can leave it
# unreadable) continues from the copy of its output kept with its checkpoint.
[[ -e ens-seed4.h5.checkpoint.output ]] && rm ens-seed4.h5.partial || fail "member seed 4 kept no copy of its output"

"$program" "${run[@]}" --seed 4 --ensemble 3 --jobs 2 --out ens.h5 >second.txt 2>second.err || fail "continue: $(cat second.err)"
for s in 4 5 6; do
  [[ $(digest ens-seed$s.h5) == "$(digest single-$s.h5)" ]] && ok "member seed $s is the single run" ||
    fail "member seed $s differs from the single run"
done
grep -q "^members: 3$" second.txt && ok "members: 3" || fail "no 'members: 3' in $(cat second.txt)"
/usr/bin/python3 - <<'PY' || fail "ensemble file"
import h5py, numpy as np
with h5py.File("ens.h5") as f:
    assert list(f["/members/seed"][:]) == [4, 5, 6], f["/members/seed"][:]
    times = []
    for s in (4, 5, 6):
        with h5py.File(f"single-{s}.h5") as m:
            v = m["/summary"].attrs["nucleation time"]
            times.append(float(v) if not isinstance(v, (bytes, str)) else np.nan)
    assert np.allclose(f["/members/nucleation_time"][:], times, equal_nan=True), (f["/members/nucleation_time"][:], times)
print("ok: /members holds each seed's nucleation time")
PY

source "$here/support/refuse.sh"
refuse "--resume: an ensemble continues" "${run[@]}" --ensemble 2 --resume
# A name that fits, whose members' working files would not: refused before any member runs.
long=$(printf 'e%.0s' $(seq 229)).h5
if "$program" "${run[@]}" --ensemble 2 --out "$long" >/dev/null 2>err; then fail "ran an ensemble on a 232-byte --out"
elif [[ $(wc -l <err) -eq 1 ]] && grep -q "names of up to 260 bytes" err && ! ls "$long"* >/dev/null 2>&1; then
  ok "$(cut -c 1-60 err)...$(cut -c 300- err)"
else fail "232-byte --out: $(cat err)"; fi
if "$program" "${run[@]}" --seed 4 --ensemble 3 --out ens.h5 >/dev/null 2>err; then fail "replaced an existing ensemble"; fi
grep -q "overwrite" err && ok "$(cat err)" || fail "$(cat err)"

# A file in a member's place that is not that member is refused before any member runs:
# another q, another program's file, not HDF5, another seed, another length of run.
short=(--engine ed --lx 400 --t-equil 0 --t-end 200 --quiet)
member_refused() {  # member_refused WHAT PATTERN ENSEMBLE-OUT: the ensemble of 2 on it is refused
  local what=$1 pattern=$2 out=$3
  if "$program" "${short[@]}" --ensemble 2 --q 0.04 --out "$out" >/dev/null 2>err; then
    fail "$what: accepted"
  elif [[ $(wc -l <err) -eq 1 ]] && grep -q -- "$pattern" err && [[ ! -e ${out%.h5}-seed2.h5.partial && ! -e $out ]]; then
    ok "$what: $(cat err)"
  else
    fail "$what: $(cat err)"
  fi
}
"$program" "${short[@]}" --q 0.05 --seed 1 --out U-seed1.h5 >/dev/null || fail "member-to-be U-seed1"
member_refused "a member of another q" "has --q 0.05, not the ensemble's 0.04" U.h5
"$bin/shaker-box" --engine ed --lx 200 --ly 30 --t-equil 0 --t-end 10 --quiet --out V-seed1.h5 >/dev/null ||
  fail "shaker-box run"
member_refused "a shaker-box file" "written by shaker-box, not shaker-bubble" V.h5
echo "not a run" >G-seed1.h5
member_refused "a text file" "is not a readable shaker result" G.h5
"$program" "${short[@]}" --q 0.04 --seed 7 --out W-seed7.h5 >/dev/null && mv W-seed7.h5 W-seed1.h5
member_refused "a member of another seed" "has --seed 7, not 1" W.h5
"$program" "${short[@]/200/100}" --q 0.04 --seed 1 --out X-seed1.h5 >/dev/null || fail "X-seed1"
member_refused "a member of another --t-end" "ran to another --t-end" X.h5
# The member it would have run is accepted, and counted.
"$program" "${short[@]}" --q 0.04 --seed 1 --out Y-seed1.h5 >/dev/null || fail "Y-seed1"
"$program" "${short[@]}" --ensemble 2 --q 0.04 --out Y.h5 >y.txt 2>y.err && grep -q "^members: 2$" y.txt &&
  ok "the matching member kept, the ensemble completed" || fail "matching member: $(cat y.err)"

finish
