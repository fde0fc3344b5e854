#!/usr/bin/env bash
# shaker-eos over 2 MPI ranks on this machine: the same points, bit for bit, and the same
# report as one process with --jobs 2; a sweep stopped under mpirun continues with
# --resume under mpirun; a refused sweep is said once, by the lead, and nothing is written.
# --jobs is shared over the ranks, and left out each rank takes its share of the cores.
set -euo pipefail
eos=$1
mpirun=$2
source "$(dirname "$0")/support/checks.sh"  # each failure here exits at once
source "$(dirname "$0")/support/open_mpi.sh"
ranks=("$mpirun" -np 2)
sweep=(--engine ed --lx 20 --ly 30 --q 0 0.02 --n0 0.05 0.15 0.25 0.35 --seeds 2 --transient 50
       --collisions 300 --block 100 --pxx-error 0 --quiet)
"$eos" "${sweep[@]}" --jobs 2 --out "$dir/jobs.h5" >"$dir/jobs.txt"
"${ranks[@]}" "$eos" "${sweep[@]}" --jobs 2 --out "$dir/ranks.h5" >"$dir/ranks.txt"
# The report must not depend on which process ran which point, or in what order they came.
diff <(grep -v '^output:' "$dir/jobs.txt") <(grep -v '^output:' "$dir/ranks.txt") ||
  { echo "FAIL: the reports differ"; exit 1; }
ok "the same report from 2 ranks as from 2 jobs ($(grep -c . "$dir/ranks.txt") lines)"

rc=0
"${ranks[@]}" "$eos" "${sweep[@]}" --jobs 2 --max-points 5 --out "$dir/resumed.h5" 2>"$dir/stop.err" || rc=$?
[[ $rc -ne 0 && -e $dir/resumed.h5.checkpoint && ! -e $dir/resumed.h5 ]] ||
  { echo "FAIL: not stopped (rc $rc)"; cat "$dir/stop.err"; exit 1; }
grep -q "stopped with" "$dir/stop.err" || { echo "FAIL: no stop message"; cat "$dir/stop.err"; exit 1; }
"${ranks[@]}" "$eos" "${sweep[@]}" --jobs 2 --out "$dir/resumed.h5" --resume >"$dir/resumed.txt"
ok "stopped under mpirun, $(grep -o 'stopped with [0-9]* of [0-9]*' "$dir/stop.err"), resumed"

/usr/bin/python3 - "$dir/jobs.h5" "$dir/ranks.h5" "$dir/resumed.h5" <<'PY'
import sys
import h5py
import numpy as np
files = [h5py.File(p) for p in sys.argv[1:]]
def table(f):
    keys = list(zip(f["points/q"][:], f["points/n0"][:], f["points/seed"][:]))
    assert len(set(keys)) == len(keys), "a point twice"
    columns = [k for k in f["points"] if f["points"][k].ndim == 1]
    return {k: tuple(f["points"][c][i] for c in sorted(columns)) + tuple(f["points/density_profile"][i])
            for i, k in enumerate(keys)}
base = table(files[0])
assert len(base) == 16, len(base)
for f, name in zip(files[1:], ["2 ranks", "2 ranks, stopped and resumed"]):
    t = table(f)
    assert t.keys() == base.keys(), name
    # wall_seconds differs from run to run; every physical column must be the same bits.
    cols = sorted(c for c in f["points"] if f["points"][c].ndim == 1)
    skip = cols.index("wall_seconds")
    bad = [k for k in base if base[k][:skip] + base[k][skip + 1:] != t[k][:skip] + t[k][skip + 1:]]
    assert not bad, (name, bad)
print("ok: 16 points, the same bits from 2 jobs, 2 ranks, and 2 ranks stopped and resumed")
PY
passed=$((passed + 1))  # the block above exits non-zero on a failed check

# A sweep the lead refuses (its result exists) is refused on every rank, said once.
if "${ranks[@]}" "$eos" "${sweep[@]}" --jobs 2 --out "$dir/ranks.h5" 2>"$dir/err" >/dev/null; then
  echo "FAIL: overwrote a result"; exit 1
fi
[[ $(grep -c "shaker-eos: error:" "$dir/err") -eq 1 ]] && grep -q "ranks.h5 exists" "$dir/err" ||
  { echo "FAIL: the refusal should be said once:"; cat "$dir/err"; exit 1; }
ok "$(grep "shaker-eos: error:" "$dir/err")"
# Unbound ranks on one machine split its cores (rank 0 the larger half).
talkative=()
for a in "${sweep[@]}"; do [[ $a == --quiet ]] || talkative+=("$a"); done
OMPI_MCA_hwloc_base_binding_policy=none "${ranks[@]}" "$eos" "${talkative[@]}" --max-points 1 \
  --out "$dir/cores.h5" 2>"$dir/cores.err" >/dev/null || true
want=$((($(nproc) + 1) / 2))
grep -q "16 points (16 to run), $want at a time on rank 0 of 2" "$dir/cores.err" ||
  { echo "FAIL: unbound ranks should split the $(nproc) cores:"; cat "$dir/cores.err"; exit 1; }
ok "2 unbound ranks on $(nproc) cores: $want at a time on rank 0"

# --jobs is shared over the ranks: fewer jobs than ranks would leave a rank nothing to run.
if "${ranks[@]}" "$eos" "${sweep[@]}" --jobs 1 --out "$dir/few.h5" 2>"$dir/err" >/dev/null; then
  echo "FAIL: --jobs 1 over 2 ranks accepted"; exit 1
fi
[[ $(grep -c "shaker-eos: error:" "$dir/err") -eq 1 ]] && grep -q "\-\-jobs 1 is fewer than the 2 ranks" "$dir/err" &&
  [[ ! -e $dir/few.h5 && ! -e $dir/few.h5.partial ]] || { echo "FAIL: --jobs 1 over 2 ranks:"; cat "$dir/err"; exit 1; }
ok "$(grep "shaker-eos: error:" "$dir/err")"
finish
