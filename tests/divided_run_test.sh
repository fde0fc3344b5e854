#!/usr/bin/env bash
# One soft-disk run divided over MPI ranks (mpirun -np R shaker-box ...), as a user runs
# it: the same summary and the same output datasets as one process; a run stopped under 3
# ranks continues under 2 to the bits of the run that never stopped; the paper's bubble
# box under 4 ranks (oversubscribed) gives the digest of one process; the event-driven
# engine and bad input are refused once, by rank 0, and nothing is written.
set -u
box=$1
bubble=$2
mpirun=$3
source "$(dirname "$0")/support/checks.sh"
source "$(dirname "$0")/support/open_mpi.sh"
cd "$dir" || exit 1
# What a run measured, less what depends on the machine (times, rates) and the output's name.
measured() { grep -v -E "seconds|/s|^output" "$1"; }

run=(--n 6000 --lx 300 --ly 100 --t-end 20 --t-equil 10 --quiet)
"$box" "${run[@]}" --out alone.h5 >alone.txt 2>alone.err || fail "alone: $(cat alone.err)"
grep -q "state digest" alone.txt || fail "alone: no digest"
"$mpirun" -np 3 "$box" "${run[@]}" --out three.h5 >three.txt 2>three.err || fail "3 ranks: $(cat three.err)"
if diff <(measured alone.txt) <(measured three.txt) >/dev/null; then
  ok "3 ranks: the summary of one process"
else
  fail "3 ranks: the summary differs: $(diff <(measured alone.txt) <(measured three.txt) | head -5)"
fi
# Datasets only: the attributes hold the command, the run's id and its timings.
if h5diff alone.h5 three.h5 2>&1 | grep -q "^dataset"; then
  fail "3 ranks: datasets differ from one process's: $(h5diff alone.h5 three.h5 2>&1 | grep '^dataset' | head -3)"
else
  ok "3 ranks: every dataset of one process's output"
fi

h5dump -a /parameters/ranks three.h5 2>/dev/null | grep -q "(0): 3" && ok "the output records its 3 ranks" ||
  fail "the output does not record its 3 ranks"

"$mpirun" -np 3 "$box" "${run[@]}" --out stopped.h5 --stop-at 10 >stop.txt 2>stop.err
code=$?
[ "$code" = 130 ] && [ -f stopped.h5.checkpoint ] && ok "stopped under 3 ranks, with a checkpoint" ||
  fail "stop under 3 ranks: exit $code, $(ls)"
"$mpirun" -np 2 "$box" "${run[@]}" --out stopped.h5 --resume >resumed.txt 2>resumed.err ||
  fail "resume under 2 ranks: $(cat resumed.err)"
[ "$(grep 'state digest' resumed.txt)" = "$(grep 'state digest' alone.txt)" ] &&
  ok "stopped under 3 ranks, continued under 2: the digest of the run that never stopped" ||
  fail "continued under 2 ranks: $(grep 'state digest' resumed.txt) against $(grep 'state digest' alone.txt)"

paper=(--preset paper --engine dem --t-end 12 --t-equil 6 --quiet)
"$bubble" "${paper[@]}" --out paper1.h5 >paper1.txt 2>paper1.err || fail "paper box alone: $(cat paper1.err)"
"$mpirun" -np 4 "$bubble" "${paper[@]}" --out paper4.h5 >paper4.txt 2>paper4.err ||
  fail "paper box, 4 ranks: $(cat paper4.err)"
digest=$(grep 'state digest' paper1.txt)
[ -n "$digest" ] && [ "$(grep 'state digest' paper4.txt)" = "$digest" ] &&
  ok "the paper's bubble box under 4 ranks: $digest" ||
  fail "the paper's bubble box under 4 ranks: $(grep 'state digest' paper4.txt) against $digest"

# Refusals: one line from rank 0 (mpirun adds its own notice of the exit status).
refused() {
  local name=$1 expect=$2
  shift 2
  "$mpirun" -np 2 "$box" "$@" --out refused.h5 >refused.txt 2>refused.err
  local code=$? lines
  lines=$(grep -c "shaker-box: error" refused.err)
  if [ "$code" -ne 0 ] && [ "$lines" = 1 ] && grep -q -- "$expect" refused.err && ! ls refused.h5* >/dev/null 2>&1; then
    ok "$name: refused once"
  else
    fail "$name: exit $code, $lines error lines: $(cat refused.err | head -3)"
  fi
}
refused "the event-driven engine under 2 ranks" "--engine ed" "${run[@]}" --engine ed
refused "a negative disk count" "-5" --n -5
finish
