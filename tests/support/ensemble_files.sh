# shellcheck shell=bash
# Sourced by the ensemble tests. digest FILE: a run's state digest. ensemble_text FILE: an
# ensemble file's /members datasets (as bytes) and /summary, as text, so that equal texts
# are equal contents.
digest() { h5dump -a "/summary/state digest" "$1" | sed -n 's/.*(0): "\(.*\)"/\1/p'; }
ensemble_text() {
  /usr/bin/python3 - "$1" <<'PY'
import sys, h5py
with h5py.File(sys.argv[1]) as f:
    for name, d in sorted(f["/members"].items()):
        print(name, d[:].tobytes().hex())
    for key, value in sorted(f["/summary"].attrs.items()):
        print(key, value)
PY
}
