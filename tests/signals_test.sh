#!/usr/bin/env bash
# Signals: a SIGTERM stops a run before its next sample even when that is far away, with
# a checkpoint that continues bitwise; a second signal ends it at once, keeping the last
# checkpoint. Nothing here waits a fixed time: the runs are endless (t_end 1e9) and are
# polled.
set -u
here=$(cd "$(dirname "$0")" && pwd)
source "$here/support/wait_for_files.sh"
box=$1
engine=${2:-dem}
dir=$(mktemp -d)
trap 'kill -9 ${pid:-} 2>/dev/null; rm -rf "$dir"' EXIT
failures=0 passed=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
ok() { echo "ok: $*"; passed=$((passed + 1)); }
args=(--engine "$engine" --lx 40 --ly 40 --n0 0.1 --t-equil 0 --sample-every 1e5 --rho-every 1e5 --seed 4 --quiet)

# wait_for_exit PID: sets rc to the exit status. No wall-clock bound: a run that ignored
# the signal would go on to its next sample, 1e5 time units away, and the stop time checked
# below says whether it stopped before it (ctest's timeout ends such a run).
wait_for_exit() {
  wait "$1"; rc=$?
}

# One SIGTERM: the next sample is 1e5 time units away, yet the run stops promptly.
"$box" "${args[@]}" --t-end 1e9 --out "$dir/one.h5" >/dev/null 2>"$dir/one.err" &
pid=$!
wait_for_files "$pid" "$dir/one.h5.partial" || fail "the run did not start"
kill -TERM "$pid"
wait_for_exit "$pid"
if [[ $rc -eq 130 && -e $dir/one.h5.checkpoint ]]; then ok "SIGTERM -> $(cat "$dir/one.err")"; else fail "SIGTERM -> rc $rc"; fi
stopped_at=$(sed -n 's/.*stopped at t = \([0-9.e+-]*\);.*/\1/p' "$dir/one.err")
# At t = 0 where the signal came before the first slice (a loaded machine): as prompt.
if /usr/bin/python3 -c "import sys; sys.exit(0 if 0 <= float('${stopped_at:--1}') < 1e5 else 1)"; then
  ok "stopped at t = $stopped_at, before the next sample (t = 1e5)"
else
  fail "stopped at t = '${stopped_at}', not before the next sample (t = 1e5)"
fi

# The checkpoint, taken between samples, continues exactly: resumed to a t_end just past
# the stop, the run equals one that never stopped.
t_end=$(/usr/bin/python3 -c "import math; print(math.floor(float('${stopped_at:-0}')) + 3)")
"$box" --out "$dir/one.h5" --resume --t-end "$t_end" --quiet >"$dir/resumed.txt" 2>"$dir/resumed.err"
"$box" "${args[@]}" --t-end "$t_end" --out "$dir/straight.h5" >"$dir/straight.txt" 2>&1
a=$(grep '^state digest' "$dir/resumed.txt"); b=$(grep '^state digest' "$dir/straight.txt")
if [[ -n $a && $a == "$b" ]]; then
  ok "stopped at t = $stopped_at, resumed to $t_end: $a, as the run that never stopped"
else
  fail "resumed '$a' against uninterrupted '$b' (t_end $t_end): $(cat "$dir/resumed.err")"
fi

# Two signals: the process is stopped (SIGSTOP) while SIGINT and SIGTERM arrive, so both
# are handled one after the other when it continues: the second ends it at once.
"$box" "${args[@]}" --t-end 1e9 --out "$dir/two.h5" --checkpoint-every 1e-9 >/dev/null 2>"$dir/two.err" &
pid=$!
wait_for_files "$pid" "$dir/two.h5.checkpoint" || fail "the run wrote no checkpoint"
kill -STOP "$pid"; kill -INT "$pid"; kill -TERM "$pid"; kill -CONT "$pid"
wait_for_exit "$pid"
if [[ $rc -eq 130 ]] && grep -q "stopped at once by a second signal" "$dir/two.err" && [[ -e $dir/two.h5.checkpoint ]]; then
  ok "two signals -> $(tail -1 "$dir/two.err"), checkpoint kept"
else
  fail "two signals -> rc $rc: $(cat "$dir/two.err")"
fi
if "$box" --out "$dir/two.h5" --resume --t-end "$t_end" --quiet >/dev/null 2>"$dir/two-resume.err" ||
   grep -q "not after the stopped run's time" "$dir/two-resume.err"; then
  ok "the checkpoint a second signal left is usable"
else
  fail "resume after two signals: $(cat "$dir/two-resume.err")"
fi

echo "$passed passed, $failures failed"
[[ $failures -eq 0 ]]
