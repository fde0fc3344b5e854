#!/usr/bin/env bash
# An ensemble run as a job array: each member run alone (--member I, or --member slurm
# with SLURM_ARRAY_TASK_ID), then --merge, gives bit for bit the ensemble that one
# command runs locally: the same members (state digests) and the same ensemble file. A
# task run again finds its member done; a member stopped by SIGTERM (a time limit)
# continues under the same command to the same bits; --merge refuses an ensemble with a
# member missing; tools/slurm-ensemble submits the array and its merge (to a stand-in
# sbatch here). Bad values of --member are refused in one line.
set -u
bin=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
source "$here/support/ensemble_files.sh"
source "$here/support/wait_for_files.sh"
tools=$(cd "$here/../tools" && pwd)
source "$here/support/checks.sh"
cd "$dir" || exit 1
program="$bin/shaker-bubble"
run=(--engine ed --lx 400 --t-equil 0 --t-end 2000 --quiet --seed 11 --ensemble 3)

"$program" "${run[@]}" --jobs 2 --out local.h5 >local.txt 2>local.err || fail "local ensemble: $(cat local.err)"

# The array's tasks, in an order of their own: one by its index, two from the variable.
"$program" "${run[@]}" --member 2 --out array.h5 >task2.txt 2>task2.err || fail "--member 2: $(cat task2.err)"
SLURM_ARRAY_TASK_ID=0 "$program" "${run[@]}" --member slurm --out array.h5 >task0.txt 2>task0.err || fail "task 0: $(cat task0.err)"
[[ ! -e array.h5 ]] && ok "a member's task writes no ensemble file" || fail "a task wrote array.h5"
if "$program" "${run[@]}" --merge --out array.h5 >merge1.txt 2>merge1.err; then
  fail "--merge with member 1 missing: accepted"
elif [[ $(wc -l <merge1.err) -eq 1 ]] && grep -q "member 1 (seed 12).*is missing (run it with --member 1)" merge1.err &&
  [[ ! -e array.h5 ]]; then
  ok "$(cat merge1.err)"
else
  fail "--merge with member 1 missing: $(cat merge1.err)"
fi

# Member 1 is stopped by SIGTERM once it has its output, then continued by the same task.
SLURM_ARRAY_TASK_ID=1 "$program" "${run[@]/2000/8000}" --member slurm --out long.h5 >stop.txt 2>stop.err &
pid=$!
wait_for_files $pid long-seed12.h5.partial
kill -TERM $pid
wait $pid
rc=$?
[[ $rc -eq 130 && -e long-seed12.h5.checkpoint ]] && ok "a task stopped by SIGTERM exits 130 with a checkpoint" ||
  fail "stopped task: exit $rc, $(cat stop.err)"
SLURM_ARRAY_TASK_ID=1 "$program" "${run[@]/2000/8000}" --member slurm --out long.h5 >cont.txt 2>cont.err ||
  fail "continued task: $(cat cont.err)"
"$program" --engine ed --lx 400 --t-equil 0 --t-end 8000 --quiet --seed 12 --out straight.h5 >/dev/null 2>&1 ||
  fail "straight run of seed 12"
[[ -n $(digest long-seed12.h5) && $(digest long-seed12.h5) == "$(digest straight.h5)" ]] &&
  ok "the stopped and continued member is the straight run" || fail "continued member differs from the straight run"

SLURM_ARRAY_TASK_ID=1 "$program" "${run[@]}" --member slurm --out array.h5 >task1.txt 2>task1.err || fail "task 1: $(cat task1.err)"
before=$(stat -c %Y.%s array-seed11.h5)
"$program" "${run[@]}" --member 0 --out array.h5 >/dev/null 2>again.err || fail "task 0 again: $(cat again.err)"
[[ $(stat -c %Y.%s array-seed11.h5) == "$before" ]] && ok "a task run again leaves its completed member as it was" ||
  fail "task 0 again rewrote its member"
"$program" "${run[@]}" --merge --out array.h5 >merge.txt 2>merge.err || fail "--merge: $(cat merge.err)"
for s in 11 12 13; do
  [[ -n $(digest array-seed$s.h5) && $(digest array-seed$s.h5) == "$(digest local-seed$s.h5)" ]] &&
    ok "member seed $s of the array is the local ensemble's" || fail "member seed $s differs"
done
[[ $(ensemble_text array.h5) == "$(ensemble_text local.h5)" ]] &&
  ok "the merged file's members and summary are the local ensemble's" || fail "merged ensemble differs"
diff <(grep -v '^output:' merge.txt) <(grep -v '^output:' local.txt) >/dev/null &&
  ok "--merge prints the local ensemble's summary" || fail "--merge summary differs"

# The submission script, with a stand-in for sbatch on PATH.
mkdir fakebin && cp "$here/support/fake-sbatch" fakebin/sbatch && chmod +x fakebin/sbatch
export FAKE_SBATCH_LOG=$dir/sbatch.log
if PATH=$dir/fakebin:$PATH "$tools/slurm-ensemble" --time=01:00:00 -- "$program" "${run[@]}" --out slurm.h5 \
  >submit.txt 2>submit.err; then
  grep -q "array job 100 (3 members), merge job 101" submit.txt && ok "$(cat submit.txt)" ||
    fail "submission: $(cat submit.txt)"
  grep -q "job 100: --time=01:00:00 --job-name=shaker-bubble array=0-2 dependency=$" sbatch.log &&
    grep -q "job 101: --time=01:00:00 --job-name=shaker-bubble-merge array= dependency=afterok:100" sbatch.log &&
    ok "an array of 3 tasks and a merge after them, both with the given options" || fail "jobs: $(cat sbatch.log)"
  [[ $(ensemble_text slurm.h5) == "$(ensemble_text local.h5)" ]] &&
    ok "the submitted ensemble is the local one" || fail "submitted ensemble differs: $(cat sbatch.log)"
else
  fail "slurm-ensemble: $(cat submit.err)"
fi
if PATH=$dir/fakebin:$PATH "$tools/slurm-ensemble" -- "$program" --engine ed --lx 400 --out s2.h5 2>err; then
  fail "slurm-ensemble without --ensemble: accepted"
else
  grep -q "needs --ensemble K" err && ok "$(cat err)" || fail "slurm-ensemble without --ensemble: $(cat err)"
fi

source "$here/support/refuse.sh"
refuse "--member 3 is past the ensemble's last member, 2" "${run[@]}" --member 3
refuse "--member x is not a member's index" "${run[@]}" --member x
refuse "--member -1 is not a member's index" "${run[@]}" --member=-1
unset SLURM_ARRAY_TASK_ID
refuse "--member slurm: SLURM_ARRAY_TASK_ID is not set" "${run[@]}" --member slurm
SLURM_ARRAY_TASK_ID=4 refuse "--member slurm: SLURM_ARRAY_TASK_ID 4 is past" "${run[@]}" --member slurm
refuse "--member needs --ensemble K" --engine ed --lx 400 --member 0
refuse "--merge needs --ensemble K" --engine ed --lx 400 --merge
refuse "give one of them" "${run[@]}" --member 0 --merge
# A member of another run in the task's place is refused, as the ensemble refuses it.
"$program" --engine ed --lx 400 --t-equil 0 --t-end 2000 --quiet --seed 11 --q 0.04 --out refused-seed11.h5 >/dev/null 2>&1
refuse "has --q 0.04, not the ensemble's" "${run[@]}" --member 0

finish
