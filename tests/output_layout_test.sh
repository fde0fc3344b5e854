#!/usr/bin/env bash
# Runs a short scene and checks its HDF5 file against docs/output.md and the physics it
# must respect (mass in rho(x, t) and n(y), conserved P_x), with h5py and h5dump.
set -euo pipefail
box=$1
here=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$box" --n0 0.15 --lx 24 --ly 30 --t-end 20 --t-equil 5 --sample-every 0.5 --rho-every 2 --rho-bin 3 \
  --snapshot-every 10 --seed 3 --quiet --out "$dir/run.h5" >"$dir/stdout"
h5dump -H "$dir/run.h5" >/dev/null
/usr/bin/python3 "$here/check_output.py" "$dir/run.h5" "$dir/stdout"

# The event-driven engine writes the same layout.
"$box" --engine ed --n0 0.15 --lx 24 --ly 30 --t-end 20 --t-equil 5 --sample-every 0.5 --rho-every 2 --rho-bin 3 \
  --snapshot-every 10 --seed 3 --quiet --out "$dir/ed.h5" >"$dir/ed.stdout"
/usr/bin/python3 "$here/check_output.py" "$dir/ed.h5" "$dir/ed.stdout"

# The stored config reproduces the run: same flags from the file, same state digest.
/usr/bin/python3 -c "
import sys, h5py
c = h5py.File(sys.argv[1])['/'].attrs['config']
open(sys.argv[2], 'w').write(c.decode() if isinstance(c, bytes) else c)" "$dir/run.h5" "$dir/run.ini"
"$box" --config "$dir/run.ini" --out "$dir/again.h5" >"$dir/again.txt"
first=$(grep '^state digest' "$dir/stdout")
again=$(grep '^state digest' "$dir/again.txt")
if [[ "$first" != "$again" ]]; then echo "FAIL: config replay gave $again, not $first"; exit 1; fi
echo "ok: the stored config replays the run ($first)"

# A dense, very inelastic event-driven gas leans on the TC model: the summary gives the
# share of collisions it made elastic, and stderr warns above 1e-3.
"$box" --engine ed --n0 0.8 --lx 20 --ly 20 --q 0.3 --tc-model-time 1e-3 --t-end 5 --t-equil 0 --quiet \
  --out "$dir/collapse.h5" >"$dir/collapse.txt" 2>"$dir/collapse.err"
share=$(sed -n 's/^share made elastic: //p' "$dir/collapse.txt")
if ! /usr/bin/python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) > 1e-3 else 1)" "${share:-0}" ||
   ! grep -q "warning: the TC model made" "$dir/collapse.err"; then
  echo "FAIL: no TC-model warning (share made elastic '$share')"; cat "$dir/collapse.err"; exit 1
fi
echo "ok: share made elastic $share -> $(cat "$dir/collapse.err")"
