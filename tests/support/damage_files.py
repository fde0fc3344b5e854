"""Damaged and crafted copies of a shaker file, for the readers' damage test.

    damage_files.py KIND SOURCE DIR SEED SINGLES PAIRS

KIND names what SOURCE is: "run" (a scene's output, read by shaker-phases), "sweep" (a
shaker-eos output, read by --report) or "member" (an ensemble member's file, checked
before an ensemble uses it). Writes DIR/<name>.h5 for each damage, and prints the names.

The damages are structural: a dataset or attribute removed, of another type, shape or
length, declared far larger than the file, with values that are not finite or out of
order, a text attribute garbled; and the file cut short. SINGLES of them (every one
when there are fewer) and PAIRS random pairs are drawn with SEED: the same arguments
write the same files.
"""
import os
import random
import shutil
import sys

import h5py
import numpy as np


def datasets(f):
    names = []
    f.visititems(lambda name, obj: names.append(name) if isinstance(obj, h5py.Dataset) else None)
    return sorted(names)


def attributes(f):
    found = []
    def visit(name, obj):
        for a in obj.attrs:
            found.append((name, a))
    for a in f.attrs:
        found.append(("", a))
    f.visititems(visit)
    return sorted(found)


def node(f, name):
    return f if name == "" else f[name]


# Each damage edits an open file in place, given a random generator for its choices.
def drop_dataset(f, rng, name):
    del f[name]


def retype_dataset(f, rng, name):
    shape = f[name].shape
    del f[name]
    f.create_dataset(name, data=np.array([b"not a number"] * max(1, int(np.prod(shape) or 1))))


def reshape_dataset(f, rng, name):
    data = f[name][()]
    del f[name]
    f.create_dataset(name, data=np.ravel(data)[: max(0, np.size(data) - 1)])


def empty_dataset(f, rng, name):
    dtype, shape = f[name].dtype, f[name].shape
    del f[name]
    f.create_dataset(name, shape=(0,) + tuple(shape[1:]), dtype=dtype)


def poison_dataset(f, rng, name):
    d = f[name]
    if d.dtype.kind != "f" or d.size == 0:
        return
    data = d[()]
    flat = data.reshape(-1)
    flat[rng.randrange(flat.size)] = rng.choice([np.nan, np.inf, -np.inf, 1e308, -1e308])
    d[...] = data


def shuffle_dataset(f, rng, name):
    d = f[name]
    if d.size < 2 or d.ndim != 1:
        return
    data = d[()]
    d[...] = data[::-1]


def huge_dataset(f, rng, name):
    # A dataset whose declared size is far past the file's: a reader must not trust it.
    dtype = f[name].dtype if f[name].dtype.kind in "fiu" else np.float64
    del f[name]
    f.create_dataset(name, shape=(1 << 40,), dtype=dtype, chunks=(1024,))


def drop_attribute(f, rng, target):
    name, attr = target
    del node(f, name).attrs[attr]


def retype_attribute(f, rng, target):
    name, attr = target
    value = node(f, name).attrs[attr]
    node(f, name).attrs[attr] = 12345 if isinstance(value, (bytes, str)) else "not a number"


def poison_attribute(f, rng, target):
    name, attr = target
    value = node(f, name).attrs[attr]
    if isinstance(value, (bytes, str)):
        text = value.decode() if isinstance(value, bytes) else value
        node(f, name).attrs[attr] = rng.choice(["", "=\n=\n", text[: len(text) // 2], text.replace("=", "= x"),
                                                "\x00" + text, text * 50])
    else:
        node(f, name).attrs[attr] = rng.choice([np.nan, np.inf, -1.0, 0.0, 1e300, -(2.0 ** 63)])


DATASET_DAMAGES = [drop_dataset, retype_dataset, reshape_dataset, empty_dataset, poison_dataset, shuffle_dataset,
                   huge_dataset]
ATTRIBUTE_DAMAGES = [drop_attribute, retype_attribute, poison_attribute]


def damages(source):
    with h5py.File(source, "r") as f:
        names, attrs = datasets(f), attributes(f)
    listed = [(d, n) for d in DATASET_DAMAGES for n in names]
    listed += [(d, a) for d in ATTRIBUTE_DAMAGES for a in attrs]
    return listed


def label(damage, target):
    what = target if isinstance(target, str) else (target[0] + "@" + target[1])
    return damage.__name__ + ":" + what.replace("/", ".").replace(" ", "_")


def main():
    kind, source, out = sys.argv[1], sys.argv[2], sys.argv[3]
    seed, singles, pairs = int(sys.argv[4]), int(sys.argv[5]), int(sys.argv[6])
    rng = random.Random(seed)
    listed = damages(source)
    plans = [[d] for d in rng.sample(listed, min(singles, len(listed)))]
    plans += [rng.sample(listed, 2) for _ in range(pairs)]
    os.makedirs(out, exist_ok=True)
    size = os.path.getsize(source)
    written = []
    for k, plan in enumerate(plans):
        path = os.path.join(out, f"{kind}-{k:04d}.h5")
        shutil.copyfile(source, path)
        try:
            with h5py.File(path, "r+") as f:
                for damage, target in plan:
                    damage(f, rng, target)
        except (KeyError, OSError, ValueError, TypeError):
            continue  # the second damage met what the first removed
        written.append((path, " + ".join(label(d, t) for d, t in plan)))
    # Cut short, at the head, in the middle and near the end; and a file of no bytes.
    for fraction in (0.0, 0.01, 0.5, 0.99):
        path = os.path.join(out, f"{kind}-cut-{int(fraction * 100):02d}.h5")
        with open(source, "rb") as src, open(path, "wb") as dst:
            dst.write(src.read(int(size * fraction)))
        written.append((path, f"cut at {fraction:.0%}"))
    for path, what in written:
        print(f"{path}\t{what}")


if __name__ == "__main__":
    main()
