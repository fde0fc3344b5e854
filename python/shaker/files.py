"""Reading the files shaker writes: runs, ensembles, sweeps and normal-form runs."""
from __future__ import annotations

import os

import h5py
import numpy as np



class RunFile:
    """A file shaker wrote, read into arrays and dicts.

    ``summary``: the summary the program printed (the same dict as
    ``Simulation.summary()``); ``attributes``: the root's (program, config, version,
    git commit, run id); ``datasets``: the paths of its arrays; ``file[path]`` reads one
    as a numpy array (``file["timeseries/temperature"]``), ``series(name)`` one of
    ``/timeseries``. Units are the model's (docs/output.md)."""

    def __init__(self, path: str | os.PathLike) -> None:
        self.path = os.fspath(path)
        if not os.path.isfile(self.path):
            raise ValueError(f"{self.path} is not a file")
        try:
            self._file = h5py.File(self.path, "r")
        except OSError:
            raise ValueError(f"{self.path} is not an HDF5 file") from None
        if "run_id" not in self._file.attrs:
            self._file.close()
            raise ValueError(f"{self.path} is not a file shaker wrote (its root has no run_id)")
        self.attributes = self.attributes_of("/")
        self.summary = self.attributes_of("summary") if "summary" in self._file else {}
        self.datasets = []
        self._file.visititems(lambda name, obj: self.datasets.append(name) if isinstance(obj, h5py.Dataset) else None)

    @property
    def program(self) -> str | None:
        """The program that wrote the file (None for a sweep's, which records none)."""
        return self.attributes.get("program")

    def __getitem__(self, path: str) -> np.ndarray:
        return self._file[path][()]

    def attributes_of(self, path: str) -> dict:
        """The attributes of the group or dataset at ``path``, as Python values (text as
        str, numbers as float or int)."""
        return {k: _value(v) for k, v in self._file[path].attrs.items()}

    def groups(self, path: str) -> list[str]:
        """The names of the groups in the group at ``path`` (none where there is no such
        group)."""
        if path not in self._file:
            return []
        return [k for k, v in self._file[path].items() if isinstance(v, h5py.Group)]

    def ndim(self, path: str) -> int:
        """The number of dimensions of the dataset at ``path``."""
        return self._file[path].ndim

    def series(self, name: str) -> np.ndarray:
        """``/timeseries/<name>`` as an array."""
        return self[f"timeseries/{name}"]

    def close(self) -> None:
        """Closes the file (a ``with`` block does it)."""
        self._file.close()

    def __enter__(self) -> "RunFile":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"<shaker.RunFile {self.program or 'sweep'}: {self.path}, {len(self.datasets)} datasets>"


def _value(v):
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.generic):
        return v.item()
    return v


def write_state(path: str | os.PathLike, state) -> str:
    """Writes the disks of ``state`` to a new HDF5 file ``path``, for a run to start from
    (``Simulation(initial_state=path)``, or ``--initial-state path`` on any scene's
    command): ``state`` is a dict of ``x``, ``y`` (positions, in diameters), ``vx``, ``vy``
    (velocities, in the wall's thermal speed) and optionally ``id`` (each disk's id, 0 to
    N - 1; the arrays' order otherwise), as ``Simulation.state()`` returns; or a
    Simulation, whose state now is written. Refuses an existing file. Returns the path."""
    if hasattr(state, "state") and callable(state.state):
        state = state.state()
    try:
        columns = {k: np.ascontiguousarray(state[k], dtype=np.float64) for k in ("x", "y", "vx", "vy")}
    except KeyError as missing:
        raise ValueError(f"a state needs x, y, vx and vy; {missing} is missing") from None
    lengths = {k: v.shape for k, v in columns.items()}
    if any(len(s) != 1 for s in lengths.values()) or len(set(lengths.values())) != 1:
        raise ValueError(f"a state's x, y, vx and vy must be 1D arrays of one length, not of shapes {lengths}")
    path = os.fspath(path)
    with h5py.File(path, "x") as f:
        for k, v in columns.items():
            f[k] = v
        if "id" in state:
            ids = np.asarray(state["id"])
            if ids.shape != columns["x"].shape or (ids.size and (ids.min() < 0 or ids.max() >= ids.size)):
                raise ValueError("a state's id must hold each disk's id, 0 to N - 1, one per disk")
            f["id"] = ids.astype(np.uint32)
    return path


def open(path: str | os.PathLike) -> RunFile:  # noqa: A001  (shaker.open, as h5py.File or numpy.load)
    """Reads a file shaker wrote; ValueError, in one line, for any other."""
    return RunFile(path)
