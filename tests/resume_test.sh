#!/usr/bin/env bash
# A run stopped mid-way (by --stop-at, which takes the path of a signal) and continued with
# --resume ends bitwise where the same run uninterrupted ends: same state digest, same time
# series, same window averages, even when its .partial was damaged after the checkpoint.
# The stopped run takes its seed from a config file, which a resume may name again or
# leave out.
# Usage: resume_test.sh SHAKER_BOX [dem | ed | ed-gravity] (ed-gravity: the event-driven
# engine under a tilted gravity).
set -euo pipefail
box=$1
engine=${2:-dem}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
if [[ $engine == dem ]]; then
  args=(--engine dem --lx 40 --t-end 600 --t-equil 50 --snapshot-every 100 --quiet)
elif [[ $engine == ed-gravity ]]; then  # the falling engine: parabolic flights, tilted
  args=(--engine ed --lx 600 --t-end 300 --t-equil 50 --snapshot-every 100 --rho-every 20 --gravity 0.002 -0.01
        --quiet)
else
  args=(--engine ed --lx 600 --t-end 300 --t-equil 50 --snapshot-every 100 --rho-every 20 --quiet)
fi
printf 'seed = 5\n' >"$dir/run.toml"

"$box" "${args[@]}" --seed 5 --out "$dir/straight.h5" >"$dir/straight.txt"

# --stop-at takes the path a signal takes, at a simulated time between samples.
rc=0
"$box" "${args[@]}" --config "$dir/run.toml" --out "$dir/stopped.h5" --stop-at 123.4567 >/dev/null 2>"$dir/stop.err" || rc=$?
if [[ $rc -ne 130 || ! -e $dir/stopped.h5.checkpoint || -e $dir/stopped.h5 ]]; then
  echo "FAIL: the run was not stopped mid-way (rc $rc)"; cat "$dir/stop.err"; exit 1
fi
echo "ok: stopped -> $(cat "$dir/stop.err")"

# Changing the physics on resume is refused.
if "$box" --out "$dir/stopped.h5" --resume --q 0.03 2>"$dir/refused.err"; then
  echo "FAIL: --resume accepted a different --q"; exit 1
fi
echo "ok: $(cat "$dir/refused.err")"
printf 'q = 0.03\n' >"$dir/other.toml"
if "$box" --out "$dir/stopped.h5" --resume --config "$dir/other.toml" 2>"$dir/refused.err"; then
  echo "FAIL: --resume accepted a config file with a different q"; exit 1
fi
echo "ok: $(cat "$dir/refused.err")"

# A second stop due a hair before a sample (within a step of it) comes right after that
# sample, so the resumed run neither repeats nor skips it.
rc=0
# The same --out spelt otherwise (./, then relative to another directory) is the same run.
"$box" --out "$dir/./stopped.h5" --resume --config "$dir/run.toml" --quiet --stop-at 199.9999 >/dev/null 2>"$dir/stop2.err" || rc=$?
[[ $rc -eq 130 ]] || { echo "FAIL: the second stop did not happen (rc $rc)"; cat "$dir/stop2.err"; exit 1; }
echo "ok: stopped again -> $(cat "$dir/stop2.err")"
# A run killed in the middle of a write can leave .partial unreadable (HDF5 rewrites the
# file in place): here it is cut to half its length, which HDF5 cannot open. The resume
# starts from the copy kept with the checkpoint, and must end where the straight run does.
[[ -e $dir/stopped.h5.checkpoint.output ]] || { echo "FAIL: no copy of the output beside the checkpoint"; exit 1; }
truncate -s $(( $(stat -c %s "$dir/stopped.h5.partial") / 2 )) "$dir/stopped.h5.partial"
(cd "$dir" && "$box" --out stopped.h5 --resume --quiet --threads 1) >"$dir/resumed.txt"
echo "ok: resumed ($engine), from a .partial cut in half"
for leftover in "$dir"/stopped.h5.*; do
  [[ ! -e $leftover ]] || { echo "FAIL: $leftover left after the resumed run completed"; exit 1; }
done

/usr/bin/python3 - "$dir/straight.h5" "$dir/stopped.h5" <<'PY'
import sys
import h5py
import numpy as np
a, b = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
timing = {"wall seconds", "particle-steps/s", "collisions/s", "wall seconds per time unit", "events/s",
          "memory bytes per particle"}
bad = [k for k in a["summary"].attrs if not k.startswith("seconds") and k not in timing
       and a["summary"].attrs[k] != b["summary"].attrs[k]]
def datasets(f):
    out = []
    f.visititems(lambda name, obj: out.append(name) if isinstance(obj, h5py.Dataset) else None)
    return sorted(out)
if datasets(a) != datasets(b):
    bad.append("dataset lists differ")
bad += [n for n in datasets(a) if n in b and not np.array_equal(a[n][:], b[n][:])]
print("state digest", a["summary"].attrs["state digest"], b["summary"].attrs["state digest"])
if bad:
    print("FAIL: differ:", bad)
    sys.exit(1)
print("ok: resumed run equals the uninterrupted one in every dataset and summary value")
PY
if [[ $engine == dem ]]; then
  # A checkpoint whose flags predate --adapt-skin (the key absent) ran with a fixed skin, and
  # continues with it although the skin is adapted by default now: the flag's line is taken
  # out of a stopped run's checkpoint, which is sealed again, and the run resumed.
  fixed=(--engine dem --lx 40 --t-end 120 --t-equil 10 --seed 5 --quiet --no-adapt-skin)
  "$box" "${fixed[@]}" --out "$dir/fixed.h5" >"$dir/fixed.txt"
  rc=0
  "$box" "${fixed[@]}" --out "$dir/legacy.h5" --stop-at 60 >/dev/null 2>&1 || rc=$?
  [[ $rc -eq 130 ]] || { echo "FAIL: the legacy run was not stopped (rc $rc)"; exit 1; }
  /usr/bin/python3 - "$dir/legacy.h5.checkpoint" <<'PY'
import ctypes, re, sys
import h5py
path = sys.argv[1]
with h5py.File(path, "r+") as f:
    config = f.attrs["config"]
    config = config.decode() if isinstance(config, bytes) else config
    assert "adapt-skin=false\n" in config, config
    f.attrs.modify("config", config.replace("adapt-skin=false\n", ""))
data = bytearray(open(path, "rb").read())
header = 512
fmt = re.search(rb"format (\d+)\n", data[:header]).group(1).decode()
xxh64 = ctypes.CDLL("libxxhash.so.0").XXH64
xxh64.restype, xxh64.argtypes = ctypes.c_uint64, [ctypes.c_char_p, ctypes.c_size_t, ctypes.c_uint64]
body = bytes(data[header:])
text = f"shaker checkpoint\nformat {fmt}\nbytes {len(data)}\nxxh64 {xxh64(body, len(body), 0):016x}\n".encode()
data[:header] = text + bytes(header - len(text))
open(path, "wb").write(data)
PY
  # Checkpoints written before they kept a copy of the output continue from .partial.
  rm "$dir/legacy.h5.checkpoint.output"
  "$box" --out "$dir/legacy.h5" --resume --quiet >"$dir/legacy.txt"
  want=$(grep '^state digest' "$dir/fixed.txt"); got=$(grep '^state digest' "$dir/legacy.txt")
  [[ -n $want && $want == "$got" ]] || { echo "FAIL: the legacy run resumed to '$got', the fixed-skin run ends at '$want'"; exit 1; }
  echo "ok: a checkpoint without the adapt-skin flag (nor a copy of the output) continued from .partial with its fixed skin ($got)"
fi
echo "passed"
