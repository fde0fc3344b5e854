#!/usr/bin/env bash
# A shaker-eos sweep run as a job array: its parts run alone (--part I, or --part slurm
# with SLURM_ARRAY_TASK_ID), in any order, then --merge, give the file and the report of
# the sweep run in one command: every point's bits, in the sweep's order of rows. A part
# stopped midway continues under the same command; a part run again finds its work done;
# --merge refuses while a part is missing or stopped, and a part of another sweep in a
# part's place; tools/slurm-ensemble submits the array and its merge (to a stand-in
# sbatch). Bad values of --part and --parts are refused in one line.
set -u
eos=$1
here=$(cd "$(dirname "$0")" && pwd)
tools=$(cd "$here/../tools" && pwd)
source "$here/support/checks.sh"
cd "$dir" || exit 1
sweep=(--engine ed --lx 20 --ly 30 --q 0 0.02 --n0 0.05 0.15 0.25 --seeds 2 --transient 50 --collisions 300
       --block 100 --pxx-error 0 --quiet --jobs 1)
# One refused line, and nothing on --out.
one_line_refusal() {  # PATTERN FILE
  [[ $(wc -l <"$2") -eq 1 ]] && grep -q -- "$1" "$2"
}

"$eos" "${sweep[@]}" --out local.h5 >local.txt 2>local.err || fail "the local sweep: $(cat local.err)"
"$eos" "${sweep[@]}" --parts 3 --check --out array.h5 >check.txt 2>&1 &&
  grep -q "12 points in 3 parts, 0 completed, 0 to continue" check.txt && ok "$(cat check.txt)" ||
  fail "--parts 3 --check: $(cat check.txt)"

# Part 2 by its index, part 0 from the array's variable; part 1 stopped after one point.
"$eos" "${sweep[@]}" --parts 3 --part 2 --out array.h5 >part2.txt 2>part2.err || fail "part 2: $(cat part2.err)"
SLURM_ARRAY_TASK_ID=0 "$eos" "${sweep[@]}" --parts 3 --part slurm --out array.h5 >part0.txt 2>part0.err ||
  fail "part 0: $(cat part0.err)"
grep -q "part 0 of 3 completed: 4 points" part0.txt && [[ -e array-part0of3.h5 && ! -e array.h5 ]] &&
  ok "a part's task writes its own file and no sweep's" || fail "part 0: $(cat part0.txt)"
rc=0
SLURM_ARRAY_TASK_ID=1 "$eos" "${sweep[@]}" --parts 3 --part slurm --max-points 1 --out array.h5 >/dev/null 2>stop.err ||
  rc=$?
[[ $rc -eq 130 && -e array-part1of3.h5.checkpoint && ! -e array-part1of3.h5 ]] &&
  ok "a part stopped after one point exits 130 with a checkpoint" || fail "stopped part: rc $rc, $(cat stop.err)"
"$eos" "${sweep[@]}" --parts 3 --merge --out array.h5 >/dev/null 2>merge1.err &&
  fail "--merge with part 1 stopped: accepted"
one_line_refusal "part 1 of 3 (.*array-part1of3.h5) stopped at its checkpoint" merge1.err && [[ ! -e array.h5 ]] &&
  ok "$(cat merge1.err)" || fail "--merge with part 1 stopped: $(cat merge1.err)"
SLURM_ARRAY_TASK_ID=1 "$eos" "${sweep[@]}" --parts 3 --part slurm --out array.h5 >part1.txt 2>part1.err ||
  fail "part 1 continued: $(cat part1.err)"
before=$(stat -c %Y.%s array-part0of3.h5)
"$eos" "${sweep[@]}" --parts 3 --part 0 --out array.h5 >again.txt 2>again.err || fail "part 0 again: $(cat again.err)"
[[ $(stat -c %Y.%s array-part0of3.h5) == "$before" ]] && ok "a part run again leaves its completed file as it was" ||
  fail "part 0 again rewrote its file"

"$eos" "${sweep[@]}" --parts 3 --merge --out array.h5 >merged.txt 2>merge.err || fail "--merge: $(cat merge.err)"
diff <(grep -v '^output:' local.txt) <(grep -v '^output:' merged.txt) >/dev/null &&
  ok "--merge prints the local sweep's report ($(grep -c . merged.txt) lines)" || fail "the reports differ"

# A part of another sweep (other seeds) in a part's place is refused, by its task and by --merge.
other=("${sweep[@]}" --first-seed 5)
"$eos" "${other[@]}" --parts 3 --part 0 --out array.h5 >/dev/null 2>foreign.err &&
  fail "a task over another sweep's part: accepted"
one_line_refusal "array-part0of3.h5 is not part 0 of 3 of this sweep" foreign.err && ok "$(cut -c1-120 foreign.err)..." ||
  fail "a task over another sweep's part: $(cat foreign.err)"
"$eos" "${other[@]}" --parts 3 --merge --out other.h5 >/dev/null 2>missing.err && fail "--merge, no parts: accepted"
one_line_refusal "part 0 of 3 (.*other-part0of3.h5) is missing" missing.err && ok "$(cat missing.err)" ||
  fail "--merge with no parts: $(cat missing.err)"
cp array-part0of3.h5 other-part0of3.h5
"$eos" "${other[@]}" --parts 3 --merge --out other.h5 >/dev/null 2>foreign2.err && fail "--merge, foreign part: accepted"
one_line_refusal "other-part0of3.h5 is not part 0 of 3 of this sweep" foreign2.err && [[ ! -e other.h5 ]] &&
  ok "--merge refuses another sweep's part" || fail "--merge over another sweep's part: $(cat foreign2.err)"

# The submission script, with a stand-in for sbatch on PATH.
mkdir fakebin && cp "$here/support/fake-sbatch" fakebin/sbatch && chmod +x fakebin/sbatch
export FAKE_SBATCH_LOG=$dir/sbatch.log
if PATH=$dir/fakebin:$PATH "$tools/slurm-ensemble" --time=01:00:00 -- "$eos" "${sweep[@]}" --parts 4 --out slurm.h5 \
  >submit.txt 2>submit.err; then
  grep -q "array job 100 (4 parts), merge job 101" submit.txt && ok "$(cat submit.txt)" || fail "submission: $(cat submit.txt)"
else
  fail "slurm-ensemble: $(cat submit.err) $(cat sbatch.log)"
fi

/usr/bin/python3 - local.h5 array.h5 slurm.h5 <<'PY' && passed=$((passed + 1)) || failures=$((failures + 1))
import sys
import h5py
def rows(path):
    with h5py.File(path) as f:
        p = f["points"]
        # wall_seconds differs from run to run; every physical column must be the same bits.
        names = sorted(c for c in p if c != "wall_seconds")
        return [tuple(p[c][i].tobytes() for c in names) for i in range(len(p["n0"]))], names
local, names = rows(sys.argv[1])
assert len(local) == 12 and "density_profile" in names, (len(local), names)
for path in sys.argv[2:]:
    merged, merged_names = rows(path)
    assert merged_names == names, (path, merged_names)
    assert merged == local, f"{path}: its points differ from the local sweep's"
print(f"ok: 12 points, {len(names)} columns, the same bits in the same rows in the merged files as in the local sweep")
PY

source "$here/support/refuse.sh"
program=$eos
refuse "--part 3 is past the sweep's last part, 2 (--parts 3 numbers them from 0)" "${sweep[@]}" --parts 3 --part 3
refuse "--part x is not a part's index" "${sweep[@]}" --parts 3 --part x
unset SLURM_ARRAY_TASK_ID
refuse "--part slurm: SLURM_ARRAY_TASK_ID is not set" "${sweep[@]}" --parts 3 --part slurm
refuse "--parts 0 must be from 1 to the sweep's 12 points" "${sweep[@]}" --parts 0 --part 0
refuse "--parts 13 must be from 1 to the sweep's 12 points" "${sweep[@]}" --parts 13 --merge
refuse "--parts 3 needs --part I" "${sweep[@]}" --parts 3
refuse "--part requires --parts" "${sweep[@]}" --part 0
refuse "excludes" "${sweep[@]}" --parts 3 --part 0 --merge

finish
