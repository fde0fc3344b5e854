#!/usr/bin/env bash
# The readers of shaker's own files on damaged and crafted copies (tests/support/
# damage_files.py): shaker-phases on a run, shaker-eos --report on a sweep, and an
# ensemble on a member's file. Each must either do its work or refuse in one
# "<program>: error:" line with exit status 1: never a crash, a hang past ctest's limit,
# another status or a second line, and never a change to the file it reads.
# Usage: readers_damage_test.sh BIN_DIR [SEED]  (another seed draws other damages)
set -u
bin=$(cd "$1" && pwd)
seed=${2:-1}
here=$(cd "$(dirname "$0")" && pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir"
failures=0 checks=0 refused=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

run=(--engine ed --lx 400 --t-end 300 --t-equil 0 --rho-every 5 --quiet)
"$bin/shaker-coarsening" "${run[@]}" --out run.h5 >/dev/null || { echo "FAIL: the run to damage"; exit 1; }
"$bin/shaker-eos" --engine ed --lx 20 --ly 30 --q 0 --n0 0.05 0.1 0.15 0.2 0.25 0.3 0.35 0.4 --seeds 2 \
  --transient 50 --collisions 200 --block 100 --pxx-error 0 --quiet --out sweep.h5 >/dev/null ||
  { echo "FAIL: the sweep to damage"; exit 1; }
member=(--engine ed --lx 400 --t-end 100 --t-equil 0 --quiet)
"$bin/shaker-bubble" "${member[@]}" --seed 1 --out member.h5 >/dev/null || { echo "FAIL: the member to damage"; exit 1; }

# check PROGRAM WHAT FILE COMMAND...: COMMAND reads FILE (damaged as WHAT).
check() {
  local program=$1 what=$2 file=$3; shift 3
  local before; before=$(md5sum <"$file")
  local rc=0
  timeout 120 "$@" >out.txt 2>err.txt || rc=$?
  checks=$((checks + 1))
  if [[ $rc -eq 1 ]]; then
    refused=$((refused + 1))
    [[ $(wc -l <err.txt) -eq 1 ]] && grep -q "^$program: error: " err.txt ||
      fail "$program on $what: $(wc -l <err.txt) stderr lines: $(head -c 600 err.txt)"
  elif [[ $rc -ne 0 ]]; then
    fail "$program on $what: exit $rc: $(head -c 600 err.txt)"
  fi
  [[ $(md5sum <"$file") == "$before" ]] || fail "$program changed $file ($what)"
}

while IFS=$'\t' read -r file what; do
  rm -f phases.h5
  check shaker-phases "$what" "$file" "$bin/shaker-phases" "$file" --out phases.h5 --quiet
done < <(/usr/bin/python3 "$here/support/damage_files.py" run run.h5 damaged "$seed" 60 20)
while IFS=$'\t' read -r file what; do
  check shaker-eos "$what" "$file" "$bin/shaker-eos" --report "$file"
done < <(/usr/bin/python3 "$here/support/damage_files.py" sweep sweep.h5 damaged "$seed" 60 20)
# A damaged member in an ensemble's place: the ensemble of one checks it before work.
while IFS=$'\t' read -r file what; do
  rm -rf ens && mkdir ens && cp "$file" ens/E-seed1.h5
  check shaker-bubble "$what" ens/E-seed1.h5 "$bin/shaker-bubble" "${member[@]}" --seed 1 --ensemble 1 --out ens/E.h5
done < <(/usr/bin/python3 "$here/support/damage_files.py" member member.h5 damaged "$seed" 40 10)

echo "$((checks - failures)) of $checks readings passed ($refused refused in one line), $failures failed"
[[ $failures -eq 0 ]]
