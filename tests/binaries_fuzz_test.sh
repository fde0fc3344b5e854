#!/usr/bin/env bash
# Every binary's own flags, fuzzed: random command lines drawn from each program's --help
# (tests/support/fuzz_binaries.py), run with --check. Each must be accepted with one
# "checked:" line or refused in one "error:" line with exit status 1 or 2; never a crash,
# a hang or a file in --out's place. Usage: binaries_fuzz_test.sh BIN_DIR [SEED] [COUNT]
set -euo pipefail
bin=$(cd "$1" && pwd)
seed=${2:-1}
count=${3:-60}
here=$(cd "$(dirname "$0")" && pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
# The run shaker-phases is given (its other inputs are a missing file, a device, a directory).
"$bin/shaker-coarsening" --engine ed --lx 400 --t-end 100 --t-equil 0 --rho-every 5 --quiet --out "$dir/run.h5" \
  >/dev/null
/usr/bin/python3 "$here/support/fuzz_binaries.py" "$bin" "$dir" "$seed" "$count"
