#!/usr/bin/env bash
# A scene's ensemble of seeds (--ensemble): each member is the same run as the single run
# of its seed (same state digest); an ensemble stopped by a signal continues when the same
# command runs again, to the same members; its file holds the members' figures; an
# existing ensemble result is kept without --overwrite; --resume is refused in one line.
set -u
bin=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
cd "$dir"
program="$bin/shaker-bubble"
run=(--engine ed --lx 400 --t-equil 0 --t-end 5000 --quiet)
digest() { h5dump -a "/summary/state digest" "$1" | sed -n 's/.*(0): "\(.*\)"/\1/p'; }

for s in 4 5 6; do "$program" "${run[@]}" --seed $s --out single-$s.h5 >/dev/null || fail "single run seed $s"; done

"$program" "${run[@]}" --seed 4 --ensemble 3 --jobs 2 --out ens.h5 >first.txt 2>first.err &
pid=$!
# Stop once both running members have their output (their stop handlers come before it),
# whatever the machine's speed: a member runs for seconds, the wait polls every 0.05 s.
for _ in $(seq 400); do [[ -e ens-seed4.h5.partial && -e ens-seed5.h5.partial ]] && break; sleep 0.05; done
kill -INT $pid
wait $pid
rc=$?
[[ $rc -eq 130 ]] && echo "ok: stopped ensemble exits 130" || fail "stopped ensemble exited $rc: $(cat first.err)"
grep -q "run the same command again to continue" first.err && echo "ok: $(tail -1 first.err)" || fail "$(cat first.err)"
[[ ! -e ens.h5 ]] || fail "a stopped ensemble wrote its result"

"$program" "${run[@]}" --seed 4 --ensemble 3 --jobs 2 --out ens.h5 >second.txt 2>second.err || fail "continue: $(cat second.err)"
for s in 4 5 6; do
  [[ $(digest ens-seed$s.h5) == "$(digest single-$s.h5)" ]] && echo "ok: member seed $s is the single run" ||
    fail "member seed $s differs from the single run"
done
grep -q "^members: 3$" second.txt && echo "ok: members: 3" || fail "no 'members: 3' in $(cat second.txt)"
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
if "$program" "${run[@]}" --seed 4 --ensemble 3 --out ens.h5 >/dev/null 2>err; then fail "replaced an existing ensemble"; fi
grep -q "overwrite" err && echo "ok: $(cat err)" || fail "$(cat err)"

[[ $failures -eq 0 ]] || { echo "$failures failures"; exit 1; }
echo "ensemble: all checks passed"
