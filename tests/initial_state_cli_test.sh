#!/usr/bin/env bash
# --initial-state: a run starts from another run's last snapshot (the disks at t = 0 are
# that snapshot's, by id, to the bit), under either engine and in a phase scene; a stopped
# run continues without the file, to the digest of the run made at once; the flags that
# would set the disks otherwise, and a state the box cannot hold, are refused in one line.
# Usage: initial_state_cli_test.sh BIN_DIR
set -euo pipefail
bin=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir"
box=(--lx 100 --ly 20 --t-equil 5 --quiet)
fail() { echo "FAIL: $*"; exit 1; }

"$bin/shaker-box" --engine ed "${box[@]}" --n0 0.1 --seed 4 --t-end 20 --snapshot-every 10 --out source.h5 >/dev/null
"$bin/shaker-box" --engine ed "${box[@]}" --initial-state source.h5 --t-end 10 --snapshot-every 10 --out ed.h5 >/dev/null
"$bin/shaker-box" --engine dem "${box[@]}" --initial-state source.h5 --t-end 10 --snapshot-every 10 --out dem.h5 >/dev/null
/usr/bin/python3 - <<'PY' || fail "the started runs do not hold the source's last snapshot"
import h5py, numpy as np
with h5py.File("source.h5") as f:
    last = f["snapshots"][sorted(f["snapshots"])[-1]]
    source = {k: last[k][()][np.argsort(last["id"][()])] for k in ("x", "y", "vx", "vy")}
for name in ("ed.h5", "dem.h5"):
    with h5py.File(name) as f:
        assert int(f["parameters"].attrs["n"]) == len(source["x"]), name + ": N is not the state's"
        first = f["snapshots/000000"]
        assert first.attrs["time"] == 0
        order = np.argsort(first["id"][()])
        keys = ("x", "y", "vx", "vy") if name == "ed.h5" else ("x", "y")
        for k in keys:
            assert np.array_equal(first[k][()][order], source[k]), f"{name}: {k} at t = 0 is not the source's"
print("ok: both engines start from the source's last snapshot, bit for bit")
PY

# A stopped run continues from its checkpoint, the state file gone.
cp source.h5 state.h5
run=(--engine ed "${box[@]}" --initial-state state.h5 --t-end 30)
straight=$("$bin/shaker-box" "${run[@]}" --out straight.h5 | grep "state digest")
rc=0
"$bin/shaker-box" "${run[@]}" --out stopped.h5 --stop-at 12.5 >/dev/null 2>&1 || rc=$?
[[ $rc -eq 130 ]] || fail "the run was not stopped (rc $rc)"
rm state.h5
resumed=$("$bin/shaker-box" --out stopped.h5 --resume --quiet | grep "state digest")
[[ $resumed == "$straight" ]] || fail "resumed without the state file: $resumed, straight: $straight"
echo "ok: continued without the state file, to the straight run's $straight"

# A phase scene takes it too (its preset's n0 stands aside).
"$bin/shaker-bubble" --preset fast --engine ed --lx 100 --ly 20 --t-end 10 --t-equil 5 --quiet \
  --initial-state source.h5 --out bubble.h5 >/dev/null || fail "shaker-bubble refused --initial-state"
echo "ok: shaker-bubble starts from the state"

# Refused in one line, naming the value, and nothing left behind.
refuse() {
  local expect=$1; shift
  rc=0
  "$bin/shaker-box" "$@" --out refused.h5 >/dev/null 2>err.txt || rc=$?
  [[ $rc -ne 0 && $(wc -l <err.txt) -eq 1 ]] && grep -q -- "$expect" err.txt ||
    fail "$* gave rc $rc: $(cat err.txt), expected '$expect'"
  [[ -z $(ls refused.h5* 2>/dev/null) ]] || fail "$* left $(ls refused.h5*)"
  echo "ok: $(cat err.txt)"
}
refuse "--n0 cannot be given" --engine ed "${box[@]}" --initial-state source.h5 --n0 0.2
refuse "--n 7 is not the 200 disks" --engine ed "${box[@]}" --initial-state source.h5 --n 7
refuse "--nucleus cannot be given" --engine ed "${box[@]}" --initial-state source.h5 --nucleus 10
refuse "nothere.h5 is not a file" --engine ed "${box[@]}" --initial-state nothere.h5
echo "not hdf5" >text.h5
refuse "text.h5 is not an HDF5 file" --engine ed "${box[@]}" --initial-state text.h5
refuse "holds no state" --engine ed "${box[@]}" --initial-state straight.h5
refuse "the state is of another box (--lx)" --engine ed --lx 50 --ly 20 --initial-state source.h5
refuse "is through a wall" --engine ed --lx 100 --ly 10 --initial-state source.h5
# Soft disks in contact overlap: the hard disks cannot start from them.
"$bin/shaker-box" --engine dem "${box[@]}" --n0 0.4 --t-end 10 --snapshot-every 10 --out dense.h5 >/dev/null
refuse "overlap (centres" --engine ed "${box[@]}" --initial-state dense.h5
refuse "overlap (centres" --engine ed "${box[@]}" --initial-state dense.h5 --check
"$bin/shaker-box" --engine dem "${box[@]}" --initial-state dense.h5 --t-end 10 --out dense_again.h5 >/dev/null ||
  fail "the DEM refused its own state"
echo "ok: the DEM starts from its own state"
