#!/usr/bin/env bash
# shaker-normal-form-diagram at the paper's eps and domain (coarser grid): a cell inside
# the spinodal, one in the metastable band and one beyond coexistence come out as the
# mean-field lines say; the file holds every cell; a diagram stopped after one cell
# continues with --resume to the same cells; bad grids are refused in one line.
set -euo pipefail
diagram=$1
source "$(dirname "$0")/support/checks.sh"  # each failure here exits at once
grid=(--eps -6.6e-4 --mean 0.006 0.0185 0.031 --quiet)
"$diagram" "${grid[@]}" --out "$dir/full.h5" >"$dir/full.txt"
grep -q "^as the lines predict: 3$" "$dir/full.txt" || { echo "FAIL: three cells as the lines predict"; cat "$dir/full.txt"; exit 1; }
ok "$(tr '\n' ' ' <"$dir/full.txt")"

rc=0
"$diagram" "${grid[@]}" --jobs 1 --max-cells 1 --out "$dir/resumed.h5" 2>"$dir/stop.err" || rc=$?
[[ $rc -eq 130 && -e $dir/resumed.h5.checkpoint ]] || { echo "FAIL: not stopped (rc $rc)"; cat "$dir/stop.err"; exit 1; }
"$diagram" "${grid[@]}" --resume --out "$dir/resumed.h5" >/dev/null
/usr/bin/python3 - "$dir/full.h5" "$dir/resumed.h5" <<'PY'
import sys
import h5py
def cells(path):
    with h5py.File(path) as f:
        c = f["cells"]
        return {(e, m): (s, p, lo, hi) for e, m, s, p, lo, hi in
                zip(c["eps"][:], c["mean"][:], c["stability"][:], c["predicted"][:], c["u_min_noise"][:], c["u_max_noise"][:])}
a, b = cells(sys.argv[1]), cells(sys.argv[2])
assert len(a) == 3 and a == b, (a, b)
assert sorted(v[0] for v in a.values()) == [0, 1, 2], a
print("ok: stopped after one cell and resumed: the same 3 cells, bit for bit")
PY
passed=$((passed + 1))  # the block above exits non-zero on a failed check

program=$diagram
source "$(dirname "$0")/support/refuse.sh"
refuse "--eps 0 must be finite and not 0" --eps 0 --mean 0.01
refuse "--noise 0 must be positive" --eps -1e-3 --mean 0.01 --noise 0
refuse "--points 511 must be even" --eps -1e-3 --mean 0.01 --points 511
refuse "--mean 1e+06 at --eps -0.001 is stable only with a step of" --eps -1e-3 --mean 1e6
refuse "--dt 1e-05 takes more than 1e9 steps" --eps -1e-3 --mean 0.01 --dt 1e-5
refuse "--mean nan must be finite" --eps -1e-3 --mean nan
refuse "is not a non-negative integer" --eps -1e-3 --mean 0.01 --seed -1
refuse "--nu 1e+300 gives the shortest wave, k = .* whose square overflows" --eps -1e-3 --mean 0.01 --nu 1e300
finish
