#!/usr/bin/env bash
# The minimal scene of ARCHITECTURE.md's recipe (recipe_scene.cpp) runs with each engine,
# prints its observers' summary and writes its file, and takes its own flag.
set -euo pipefail
scene=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
passed=0
fail() { echo "FAIL: $*" >&2; exit 1; }
for engine in dem ed; do
  "$scene" --engine "$engine" --n 100 --lx 20 --ly 20 --t-end 5 --t-equil 1 --out "$dir/$engine.h5" >"$dir/$engine.txt"
  [[ -f $dir/$engine.h5 ]] || fail "$engine: no output file"
  grep -q "^mean temperature: " "$dir/$engine.txt" || fail "$engine: no temperature in the summary"
  grep -q "^collision rate per particle: " "$dir/$engine.txt" || fail "$engine: no collision rate in the summary"
  passed=$((passed + 1))
done
"$scene" --label hello --n 100 --lx 20 --ly 20 --t-end 5 --t-equil 1 --out "$dir/label.h5" >"$dir/label.txt"
grep -q "^label: hello$" "$dir/label.txt" || fail "--label was not printed"
passed=$((passed + 1))
echo "$passed passed, 0 failed"
