"""The Simulation: a run of shaker-box held in memory and advanced on demand."""
from __future__ import annotations

import os
import sys
import tempfile
import time
from typing import Iterable, Mapping, Sequence

import numpy as np

from ._shaker import BoxRun
from .files import open as open_file, write_state


def flags_of(parameters: Mapping[str, object]) -> list[str]:
    """The command's flags for keyword parameters: ``lx=200`` is ``--lx 200``,
    ``adapt_skin=False`` is ``--adapt-skin false``, ``gravity=(0, -1)`` is
    ``--gravity 0 -1``, ``overwrite=True`` is ``--overwrite``."""
    flags: list[str] = []
    for name, value in parameters.items():
        flag = "--" + name.replace("_", "-")
        if value is None:
            continue
        if value is True and name in _SWITCHES:
            flags.append(flag)
        elif value is False and name in _SWITCHES:
            continue
        elif isinstance(value, bool):
            flags += [flag, "true" if value else "false"]
        elif isinstance(value, (list, tuple, np.ndarray)):
            flags += [flag, *(_text(v) for v in value)]
        else:
            flags += [flag, _text(value)]
    return flags


# The flags that take no value.
_SWITCHES = {"overwrite", "resume", "quiet"}


def _text(value: object) -> str:
    return repr(float(value)) if isinstance(value, float) else str(value)


SCENES = ("box", "bubble", "coarsening", "dense-nucleation", "tilted")


class Simulation:
    """A run of a box scene: ``shaker-box`` (``scene="box"``, the default) or a phase scene
    (``"bubble"``, ``"coarsening"``, ``"dense-nucleation"``, ``"tilted"``, with their presets
    and phase observer): the vibrated box, either engine, any bottom wall rule.

    Parameters are the command's flags as keywords (``lx``, ``ly``, ``n0`` or ``n``,
    ``q``, ``engine`` = ``"dem"`` or ``"ed"``, ``contact_law``, ``bottom_wall``, ``gravity``,
    ``seed``, ``t_end``, ``preset``, ``out``, ...; ``shaker-box --help`` lists them all, the
    dashes written as underscores). ``out`` (the run's HDF5 file) defaults to ``run.h5`` in
    a new temporary directory. A bad value raises ValueError with the command's one-line
    message. The run is quiet (no progress line) unless ``quiet=False`` is given.

    ``observers``: the names of the observers to read (``"temperature"``, ``"pressure"``,
    ``"collisions"``, ``"energy_balance"``, ``"profiles"``, ``"density_field"``,
    ``"snapshots"``, and the phase scenes' ``"phases"``). The run gets the fewest of the
    compiled observer sets that hold them: the scene's own (every one, as the command; the
    default), or, when none of pressure, collisions and energy_balance is asked for, the
    set without them, whose time-stepped engine then accumulates no pair tallies in its
    force loop (its summary lacks their lines; the trajectory and digest are the same).

    ``initial_state``: the disks to start from instead of those drawn from ``seed``: a
    dict of ``x``, ``y``, ``vx``, ``vy`` (and ``id``) arrays, as ``state()`` returns;
    another Simulation (its disks now); or the path of a file that holds them (written by
    ``shaker.write_state``, or a run's file with particle snapshots: its last). N is then
    the state's; the box (``lx``, ``ly``) must hold it. The same as ``--initial-state``.
    """

    def __init__(self, scene: str = "box", initial_state=None, observers: Iterable[str] | None = None,
                 **parameters: object) -> None:
        if initial_state is not None and not isinstance(initial_state, (str, os.PathLike)):
            initial_state = write_state(os.path.join(tempfile.mkdtemp(prefix="shaker-"), "state.h5"), initial_state)
        self._start(scene, flags_of({"quiet": True, "initial_state": initial_state, **parameters}), observers)

    @classmethod
    def from_flags(cls, flags: Sequence[str], scene: str = "box",
                   observers: Iterable[str] | None = None) -> "Simulation":
        """The run the scene's command (``shaker-box FLAGS...``, ``shaker-bubble FLAGS...``)
        would make, from its command line without the program's name; with ``--resume``,
        the stopped run on ``--out``, continued."""
        sim = cls.__new__(cls)
        sim._start(scene, list(flags), observers)
        return sim

    def _start(self, scene: str, flags: list[str], observers: Iterable[str] | None) -> None:
        if scene not in SCENES:
            raise ValueError(f"scene {scene!r} is not one of {', '.join(SCENES)}")
        if isinstance(observers, str):
            observers = [observers]
        if not any(f == "--out" or f.startswith("--out=") for f in flags):
            flags = flags + ["--out", os.path.join(tempfile.mkdtemp(prefix="shaker-"), "run.h5")]
        self.scene = scene
        self.flags = list(flags)
        self._run = BoxRun.start(scene, self.flags, list(observers or []))

    # Running
    def advance_to(self, t: float, progress=None) -> None:
        """Runs on to time ``t``, sampling on the run's grids; before ``t_end`` it stops at
        ``t`` with a checkpoint (the run can be continued from there, in this process or
        with ``shaker-box --out OUT --resume``), at ``t_end`` it completes and writes its
        file. The GIL is released while it runs. Ctrl-C stops it at the next slice with a
        checkpoint and raises KeyboardInterrupt; the simulation can then be advanced again.

        ``progress``: a callable, called with the run's time after the samples on the way
        (at most ten times a wall second), or True for a progress bar of the simulated time
        (tqdm's, a widget in Jupyter, where tqdm is installed; else a line on
        sys.stderr). An exception it raises stops the run, with its checkpoint, and is
        raised from here."""
        bar = _progress_bar(self, float(t)) if progress is True else None
        try:
            self._run.advance_to(float(t), bar or progress)
        finally:
            if bar is not None:
                bar.close(self.time)

    def run(self, t: float | None = None, progress=None) -> dict:
        """Runs to ``t`` (default: ``t_end``) and returns the summary."""
        self.advance_to(self.t_end if t is None else t, progress)
        return self.summary()

    def run_in_steps(self, times: Iterable[float]):
        """Advances to each of ``times`` in turn, yielding the simulation after each (to
        watch a run: update a plot, print the temperature)."""
        for t in times:
            self.advance_to(t)
            yield self

    # What the engine counts
    @property
    def time(self) -> float:
        """The run's simulated time now."""
        return self._run.time

    @property
    def t_end(self) -> float:
        """The time at which the run completes (``t_end``)."""
        return self._run.t_end

    @property
    def steps(self) -> int:
        """Time steps taken (0 for the event-driven engine)."""
        return self._run.steps

    @property
    def events(self) -> int:
        """Events processed (0 for the time-stepped engine)."""
        return self._run.events

    @property
    def collisions(self) -> int:
        """Pair contacts begun."""
        return self._run.collisions

    @property
    def wall_hits(self) -> int:
        """Collisions with the walls, both of them."""
        return self._run.wall_hits

    @property
    def n(self) -> int:
        """The number of disks."""
        return self._run.size

    @property
    def engine(self) -> str:
        """``"dem"`` (soft disks, time-stepped) or ``"ed"`` (hard disks, event-driven)."""
        return self._run.engine

    @property
    def completed(self) -> bool:
        """Whether the run has reached ``t_end`` and written its file."""
        return self._run.completed

    @property
    def output(self) -> str:
        """The run's file: complete once the run has reached ``t_end``."""
        return self._run.output

    @property
    def warnings(self) -> list[str]:
        """The last advance's warnings (the command's ``warning:`` lines)."""
        return list(self._run.warnings)

    @property
    def observers(self) -> list[str]:
        """The names of the run's observers, in the scene's order."""
        return [name for name, _ in self._run.observers()]

    def observe(self, name: str) -> dict[str, np.ndarray]:
        """What the observer ``name`` has written so far, as arrays keyed by dataset: its
        time series with their ``time`` (``observe("temperature")["temperature_x"]``), or
        its group's datasets by their path in the group (``observe("density_field")``:
        ``time``, ``x``, ``rho``; ``observe("phases")``: ``time``, ``bubbles``, ...;
        ``observe("snapshots")``: ``000000/x``, ...). Units as in docs/output.md. An observer
        that writes at the end only (``profiles``) has nothing before the run completes."""
        outputs = dict(self._run.observers())
        if name not in outputs:
            raise ValueError(f"observer {name!r} is not one of this run's: {', '.join(outputs)}")
        paths = self._paths()
        wanted: list[str] = []
        for out in outputs[name]:
            if out.startswith("/timeseries/"):
                wanted += [p for p in ("/timeseries/time", out) if p in paths and p not in wanted]
            else:
                wanted += [p for p in paths if p.startswith(out + "/")]
        arrays = self._read(wanted, rows={p for p in wanted if paths.get(p) == 2})
        return {(p.rsplit("/", 1)[1] if p.startswith("/timeseries/") else p.split("/", 2)[2]): a
                for p, a in zip(wanted, arrays)}

    def _paths(self) -> dict[str, int]:
        """Every dataset the run has written so far: path -> number of dimensions."""
        if self.completed:
            with open_file(self.output) as f:
                return {"/" + d: f.ndim(d) for d in f.datasets}
        return dict(self._run.datasets())

    def summary(self) -> dict:
        """The summary the command prints, keyed exactly as printed (``"state digest"``,
        ``"mean temperature"``, ...), of the run as it is now; numbers as floats."""
        return self._run.summary()

    def series(self, name: str | None = None):
        """What the run has sampled so far: ``/timeseries/<name>`` as an array
        (``"time"``, ``"temperature"``, ``"collisions"``, ...; docs/output.md), or without
        a name every series as a dict. Read from the run's output, so a completed run's
        come from its file."""
        if name is None:
            names = self._names()
            return dict(zip(names, self._read([f"/timeseries/{n}" for n in names])))
        return self._read([f"/timeseries/{name}"])[0]

    def rho_xt(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The density field so far: its row times, bin centres and rho(x, t) (rows x bins),
        every ``rho_every`` in bins of ``rho_bin``."""
        return tuple(self._read(["/rho_xt/time", "/rho_xt/x", "/rho_xt/rho"], rows={"/rho_xt/rho"}))

    def _names(self) -> list[str]:
        if self.completed:
            with open_file(self.output) as f:
                return sorted(d.split("/", 1)[1] for d in f.datasets if d.startswith("timeseries/"))
        return sorted(self._run.series_names())

    def _read(self, paths: list[str], rows: set[str] = frozenset()) -> list[np.ndarray]:
        """The datasets at ``paths`` (those in ``rows`` 2D), from the run's output, or from
        its file (opened once) when it has completed."""
        if self.completed:
            with open_file(self.output) as f:
                return [f[p.lstrip("/")] for p in paths]
        return [self._run.rows(p) if p in rows else self._run.dataset(p) for p in paths]

    def state(self) -> dict[str, np.ndarray]:
        """The disks now, by disk id: ``x``, ``y`` (positions, in disk diameters) and
        ``vx``, ``vy`` (velocities at the positions' time, in units of the wall's thermal
        speed). Copies: changing them does not change the run."""
        x, y, vx, vy = self._run.state()
        return {"x": x, "y": y, "vx": vx, "vy": vy}

    @property
    def positions(self) -> np.ndarray:
        """The disks' positions, shape (n, 2), by disk id."""
        s = self.state()
        return np.column_stack([s["x"], s["y"]])

    @property
    def velocities(self) -> np.ndarray:
        """The disks' velocities, shape (n, 2), by disk id."""
        s = self.state()
        return np.column_stack([s["vx"], s["vy"]])

    def __repr__(self) -> str:
        return (f"<shaker.Simulation {self.scene}, {self.engine}, {self.n} disks, t = {self.time:g} of {self.t_end:g}"
                f"{', completed' if self.completed else ''}: {self.output}>")


def _progress_bar(sim: Simulation, target: float):
    """A progress display of an advance to ``target``: tqdm's where it is installed."""
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return _ProgressLine(sim, target)
    return _TqdmBar(tqdm, sim, target)


class _TqdmBar:
    """The advance's simulated time on a tqdm bar (tqdm.auto: a widget in a notebook)."""

    def __init__(self, tqdm, sim: Simulation, target: float) -> None:
        self.start = sim.time
        self.bar = tqdm(total=target - self.start, unit="t", unit_scale=True, desc=f"{sim.scene} to t = {target:g}")

    def __call__(self, now: float) -> None:
        self.bar.update(now - self.start - self.bar.n)

    def close(self, now: float) -> None:
        """Ends the bar where the run stands."""
        self(now)
        self.bar.close()


class _ProgressLine:
    """The progress of an advance on sys.stderr, redrawn in place: time, share, ETA."""

    def __init__(self, sim: Simulation, target: float) -> None:
        self.start, self.target = sim.time, target
        self.began = time.monotonic()

    def __call__(self, now: float) -> None:
        share = (now - self.start) / max(self.target - self.start, 1e-300)
        elapsed = time.monotonic() - self.began
        eta = elapsed * (1 - share) / share if share > 0 else float("nan")
        bar = "#" * int(30 * share)
        sys.stderr.write(f"\r[{bar:<30}] t = {now:.6g} / {self.target:.6g} ({100 * share:.1f}%)  ETA {eta:.0f} s ")
        sys.stderr.flush()

    def close(self, now: float) -> None:
        """Ends the line where the run stands."""
        self(now)
        sys.stderr.write("\n")
        sys.stderr.flush()
