#!/usr/bin/env bash
# One soft-disk system over 1, 2, 3 and 4 MPI ranks (oversubscribed on a small machine),
# each at 1 and 2 threads: the same state digest and the same ledger, bit for bit, as one
# process. Scenes: the plain law with walls, past several reorders (disks migrate between
# ranks); the matched law, whose contacts keep a history that must travel with the disks,
# with the adapted skin, dense enough that contacts cross the ranks' edges at the reorders;
# a system of two tiles, so that ranks 1 and 3 of four step nothing. A state saved under
# some ranks continues under others.
set -u
check=$1
mpirun=$2
source "$(dirname "$0")/support/checks.sh"
source "$(dirname "$0")/support/open_mpi.sh"

compare() {
  local name=$1
  shift
  local reference
  reference=$("$mpirun" -np 1 "$check" "$@" 1) || { fail "$name: one rank: $reference"; return; }
  echo "$name, 1 rank, 1 thread: $reference"
  for ranks in 2 3 4; do
    for threads in 1 2; do
      local got
      got=$("$mpirun" -np "$ranks" "$check" "$@" "$threads" 2>&1)
      if [ "$got" = "$reference" ]; then
        ok "$name: $ranks ranks x $threads threads"
      else
        fail "$name: $ranks ranks x $threads threads: $got"
      fi
    done
  done
}

compare "plain law, walls, 24000 disks" plain 24000 800 100 2500
compare "matched law, adapted skin, 12000 dense disks" matched 12000 240 100 3000
compare "two tiles, ranks without disks" plain 1000 40 100 1500
# A state saved mid-list (step 1234: the list of an earlier build) under 3 ranks, and
# alone, continues under any other count to the bits of the run that never stopped.
matched=(matched 12000 240 100 3000 1)
reference=$("$mpirun" -np 1 "$check" "${matched[@]}")
for saved_under in 3 1; do
  got=$("$mpirun" -np "$saved_under" "$check" "${matched[@]}" save 1234 "$dir/saved$saved_under.h5" 2>&1)
  [ "$got" = "$reference" ] && ok "saving under $saved_under ranks leaves the run as it was" ||
    fail "saving under $saved_under ranks: $got"
  for resumed_under in 1 2 4; do
    [ "$resumed_under" = "$saved_under" ] && continue
    got=$("$mpirun" -np "$resumed_under" "$check" "${matched[@]}" resume "$dir/saved$saved_under.h5" 2>&1)
    [ "$got" = "$reference" ] && ok "saved under $saved_under ranks, continued under $resumed_under" ||
      fail "saved under $saved_under ranks, continued under $resumed_under: $got"
  done
done
# What 3 ranks saved is what one process saved, dataset for dataset.
h5diff "$dir/saved3.h5" "$dir/saved1.h5" >"$dir/h5diff.txt" 2>&1 && ok "the state saved under 3 ranks is the one saved alone" ||
  fail "the states saved under 3 ranks and alone differ: $(head -5 "$dir/h5diff.txt")"
finish
