#!/usr/bin/env bash
# A phase scene's ensemble over 2 MPI ranks on this machine: the same members, bit for
# bit, and the same ensemble file as one process; an ensemble stopped without mpirun
# continues under it to the same bits; a refused command is said once, by the lead, and
# nothing is written; --merge is refused under mpirun.
set -u
program=$1
mpirun=$2
here=$(cd "$(dirname "$0")" && pwd)
source "$here/support/ensemble_files.sh"
source "$here/support/wait_for_files.sh"
source "$here/support/checks.sh"
source "$here/support/open_mpi.sh"
cd "$dir" || exit 1
ranks=("$mpirun" -np 2)
run=(--engine ed --lx 400 --t-equil 0 --t-end 2000 --quiet --seed 21 --ensemble 3 --jobs 2)

"$program" "${run[@]}" --out local.h5 >local.txt 2>local.err || fail "local ensemble: $(cat local.err)"
"${ranks[@]}" "$program" "${run[@]}" --out ranks.h5 >ranks.txt 2>ranks.err || fail "under mpirun: $(cat ranks.err)"
for s in 21 22 23; do
  [[ -n $(digest ranks-seed$s.h5) && $(digest ranks-seed$s.h5) == "$(digest local-seed$s.h5)" ]] &&
    ok "member seed $s from 2 ranks is the local one" || fail "member seed $s differs"
done
[[ -e ranks.h5 && $(ensemble_text ranks.h5) == "$(ensemble_text local.h5)" ]] &&
  ok "the ensemble file from 2 ranks is the local one" || fail "ensemble file differs: $(cat ranks.err)"
diff <(grep -v '^output:' ranks.txt) <(grep -v '^output:' local.txt) >/dev/null &&
  ok "the same summary, printed once" || fail "summaries differ: $(cat ranks.txt)"

# Stopped without mpirun once its first member is done, continued under mpirun.
rc=0
"$program" "${run[@]}" --out mixed.h5 >/dev/null 2>mixed.err &
pid=$!
wait_for_files $pid mixed-seed21.h5
kill -INT $pid
wait $pid || rc=$?
[[ $rc -eq 130 && -e mixed-seed21.h5 && ! -e mixed.h5 ]] && ok "stopped without mpirun with member 0 done" ||
  fail "local stop: rc $rc, $(cat mixed.err)"
"${ranks[@]}" "$program" "${run[@]}" --out mixed.h5 >/dev/null 2>mixed2.err || fail "continued under mpirun: $(cat mixed2.err)"
[[ -e mixed.h5 && $(ensemble_text mixed.h5) == "$(ensemble_text local.h5)" ]] &&
  ok "continued under mpirun to the same ensemble" || fail "continued ensemble differs: $(cat mixed2.err)"

# A refusal is said once, and leaves nothing.
"${ranks[@]}" "$program" "${run[@]}" --q -1 --out refused.h5 >/dev/null 2>refused.err
[[ $(grep -c "error" refused.err) -eq 1 && ! -e refused.h5 ]] && ok "said once: $(grep error refused.err)" ||
  fail "refusal: $(cat refused.err)"
"$program" --engine ed --lx 400 --t-equil 0 --t-end 2000 --quiet --seed 21 --q 0.04 --out other-seed21.h5 >/dev/null 2>&1
"${ranks[@]}" "$program" "${run[@]}" --out other.h5 >/dev/null 2>other.err
[[ $(grep -c "error" other.err) -eq 1 ]] && grep -q "has --q 0.04, not the ensemble's" other.err && [[ ! -e other.h5 ]] &&
  ok "a foreign member, said once: $(grep error other.err)" || fail "foreign member: $(cat other.err)"
"${ranks[@]}" "$program" "${run[@]}" --merge --out ranks.h5 --overwrite >/dev/null 2>merge.err
[[ $(grep -c "error" merge.err) -eq 1 ]] && grep -q "not under mpirun" merge.err &&
  ok "$(grep error merge.err)" || fail "--merge under mpirun: $(cat merge.err)"

finish
