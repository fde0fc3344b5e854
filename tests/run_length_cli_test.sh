#!/usr/bin/env bash
# Every accepted --t-end ends: the time-stepped engine at the first step at or after it
# (the summary's simulated time, less than one step late), the event-driven one at t_end.
# Before, a t_end far from a multiple of dt (or below half a step) never finished.
set -u
box=$1
source "$(dirname "$0")/support/checks.sh"
check() {  # check ENGINE TC STEPS_PER_CONTACT T_END [flags...] (t_equil 0 unless given)
  local engine=$1 tc=$2 spc=$3 t_end=$4; shift 4
  local equil=(--t-equil 0); [[ " $* " == *" --t-equil "* ]] && equil=()
  timeout 120 "$box" --engine "$engine" --lx 12 --ly 12 --n 30 "${equil[@]}" --tc "$tc" --steps-per-contact "$spc" \
    --t-end "$t_end" "$@" --quiet --out "$dir/run.h5" --overwrite >"$dir/stdout" 2>"$dir/stderr"
  local rc=$?
  local t; t=$(sed -n 's/^simulated time: //p' "$dir/stdout")
  if [[ $rc -eq 0 ]] && /usr/bin/python3 -c "
import sys
t, t_end, dt, engine = float(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]) / float(sys.argv[4]), sys.argv[5]
ok = t == t_end if engine == 'ed' else t_end - 1e-6 * dt <= t < t_end + dt * (1 + 1e-9)
sys.exit(0 if ok else 1)" "$t" "$t_end" "$tc" "$spc" "$engine"; then
    ok "$engine t_c $tc / $spc, --t-end $t_end $* -> simulated time $t"
  else
    fail "$engine t_c $tc / $spc, --t-end $t_end $* -> rc $rc, simulated time '$t': $(cat "$dir/stderr")"
  fi
}
for t_end in 2 1.0004 3.3333 1e-7 0.0007 0.0123; do
  for tc in 0.03 0.02 0.017; do check dem "$tc" 20 "$t_end"; done
  check dem 0.02 7.3 "$t_end"
  check ed 0.02 20 "$t_end"
done
check dem 0.03 20 2 --sample-every 0.0016 --rho-every 0.0031
check dem 0.02 20 5 --sample-every 0.37 --rho-every 1.1 --t-equil 1.2
finish
