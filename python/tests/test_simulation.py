"""The Simulation against the command it wraps: the same flags and seed give the same
state digest and the same summary keys; a run advanced in steps, or stopped by SIGINT
and advanced again, ends in the same state; bad input is a ValueError with the command's
message; the state arrays have the documented shapes and lie in the box."""
import math
import re
import os
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import shaker
from conftest import BUILD

SHAKER_BOX = str(BUILD / "bin" / "shaker-box")


def cli_summary(flags, expect=0):
    """The summary shaker-box prints for FLAGS, as a dict of the printed text."""
    done = subprocess.run([SHAKER_BOX, *flags, "--quiet"], capture_output=True, text=True)
    assert done.returncode == expect, done.stderr
    lines = [line.split(": ", 1) for line in done.stdout.splitlines() if ": " in line]
    return {k: v for k, v in lines if k != "output"}


SMALL = {"ed": dict(engine="ed", lx=40, ly=20, n0=0.1, q=0.02, t_end=40, t_equil=10, seed=5),
         "dem": dict(engine="dem", lx=30, ly=20, n0=0.1, q=0.02, t_end=10, t_equil=2, seed=7, threads=2)}


@pytest.mark.parametrize("engine", ["ed", "dem"])
def test_digest_and_summary_are_the_command_s(engine, tmp_path):
    params = SMALL[engine]
    sim = shaker.Simulation(**params, out=tmp_path / "py.h5")
    assert sim.time == 0 and not sim.completed
    summary = sim.run()
    assert sim.completed and os.path.isfile(sim.output)
    cli = cli_summary(shaker.flags_of({**params, "out": tmp_path / "cli.h5"}))
    assert summary["state digest"] == cli["state digest"]
    assert list(summary) == list(cli), "the summary's keys, in the printed order"
    for key in ("simulated time", "mean temperature", "collisions"):
        if key in cli:
            assert math.isclose(summary[key], float(cli[key]), rel_tol=1e-9), key
    # The file is the command's too: shaker.open reads the same summary back.
    with shaker.open(sim.output) as f:
        assert f.program == "shaker-box" and f.summary["state digest"] == cli["state digest"]
        assert f.series("temperature").shape == f.series("time").shape == sim.series("time").shape
        assert f.series("time")[-1] == summary["simulated time"]


@pytest.mark.parametrize("engine", ["ed", "dem"])
def test_steps_end_where_one_run_ends(engine, tmp_path):
    params = SMALL[engine]
    whole = shaker.Simulation(**params, out=tmp_path / "whole.h5")
    whole.run()
    stepped = shaker.Simulation(**params, out=tmp_path / "stepped.h5")
    times = [t for t in np.linspace(0, params["t_end"], 7)[1:]] + [3.3]  # off the grid, and back
    for sim in stepped.run_in_steps(sorted(times)):
        assert sim.time >= 0
    assert stepped.completed
    assert stepped.summary()["state digest"] == whole.summary()["state digest"]
    assert stepped.collisions == whole.collisions > 0
    if engine == "dem":
        assert stepped.steps == whole.steps > 0 and stepped.events == 0
    else:
        assert stepped.events == whole.events > 0 and stepped.steps == 0


def test_state_arrays(tmp_path):
    sim = shaker.Simulation(**SMALL["dem"], out=tmp_path / "s.h5")
    sim.advance_to(1)
    s = sim.state()
    assert set(s) == {"x", "y", "vx", "vy"} and all(a.shape == (sim.n,) for a in s.values())
    assert sim.positions.shape == (sim.n, 2) and sim.velocities.shape == (sim.n, 2)
    assert np.all((s["x"] >= 0) & (s["x"] < 30)) and np.all((s["y"] > 0) & (s["y"] < 20))
    assert sim.n == round(0.1 * 30 * 20)
    # Kinetic temperature from the arrays: the summary's mean temperature is of the
    # samples, so only the order of magnitude is compared.
    assert 0.05 < 0.5 * np.mean(s["vx"] ** 2 + s["vy"] ** 2) < 5


def test_from_flags_and_resume_are_the_command_s(tmp_path):
    out = str(tmp_path / "r.h5")
    flags = ["--engine", "ed", "--lx", "40", "--ly", "20", "--n0", "0.1", "--t-end", "40", "--t-equil", "10", "--seed", "9",
             "--quiet"]
    sim = shaker.Simulation.from_flags(flags + ["--out", out])
    sim.advance_to(17.5)
    assert not sim.completed and os.path.exists(out + ".checkpoint")
    del sim  # its files released: the command continues it
    cli = cli_summary(["--out", out, "--resume"])
    whole = cli_summary(flags + ["--out", str(tmp_path / "w.h5")])
    assert cli["state digest"] == whole["state digest"]
    # And the other way: a run the command stopped, continued from Python.
    subprocess.run([SHAKER_BOX, *flags, "--out", str(tmp_path / "c.h5"), "--stop-at", "12"], capture_output=True)
    resumed = shaker.Simulation.from_flags(["--out", str(tmp_path / "c.h5"), "--resume", "--quiet"])
    assert 12 <= resumed.time < 13
    assert resumed.run()["state digest"] == whole["state digest"]


@pytest.mark.parametrize("parameters, message", [
    (dict(lx=float("nan")), "--lx"),
    (dict(q=-0.1), "--q"),
    (dict(q=""), "--q has an empty value"),
    (dict(engine="md"), "--engine"),
    (dict(n0=0.1, n=10), "--n"),
    (dict(bottom_wall="sticky"), "sticky"),
    (dict(no_such_flag=1), "--no-such-flag"),
    (dict(t_end=-1), "--t-end"),
])
def test_bad_input_is_a_value_error_naming_it(parameters, message, tmp_path):
    with pytest.raises(ValueError, match=message) as error:
        shaker.Simulation(**{"lx": 40, "ly": 20, "engine": "ed", **parameters}, out=tmp_path / "bad.h5")
    assert "\n" not in str(error.value)
    assert not (tmp_path / "bad.h5").exists()


def test_an_existing_result_is_not_overwritten(tmp_path):
    out = tmp_path / "done.h5"
    shaker.Simulation(**SMALL["ed"], out=out).run()
    before = out.stat().st_mtime_ns
    with pytest.raises(ValueError, match="exists"):
        shaker.Simulation(**SMALL["ed"], out=out)
    assert out.stat().st_mtime_ns == before


def test_advancing_past_the_end_or_after_it(tmp_path):
    sim = shaker.Simulation(**SMALL["ed"], out=tmp_path / "e.h5")
    with pytest.raises(ValueError, match="past the run's --t-end"):
        sim.advance_to(1e9)
    with pytest.raises(ValueError, match="t nan is not a finite time"):
        sim.advance_to(float("nan"))
    sim.run()
    with pytest.raises(ValueError, match="completed"):
        sim.advance_to(sim.t_end)


def test_sigint_stops_the_run_which_continues(tmp_path):
    """SIGINT, sent by another Python thread while the engine runs (the GIL released),
    stops the run with a checkpoint and raises KeyboardInterrupt; the simulation then
    advances on to the state the command reaches."""
    params = dict(engine="ed", lx=400, ly=50, n0=0.15, q=0.02, t_end=1e6, seed=2, checkpoint_every=0.01)
    out = tmp_path / "long.h5"
    sim = shaker.Simulation(**params, out=out)
    checkpoint = str(out) + ".checkpoint"

    def interrupt():  # once the run has written a checkpoint, its stop handlers are in place
        while not os.path.exists(checkpoint):
            time.sleep(0.01)
        os.kill(os.getpid(), signal.SIGINT)

    sender = threading.Thread(target=interrupt)
    sender.start()
    with pytest.raises(KeyboardInterrupt):
        sim.advance_to(1e6)
    sender.join()
    stopped_at = sim.time
    assert 0 < stopped_at < 1e6 and not sim.completed
    target = stopped_at + 5.25
    sim.advance_to(target)
    cli = cli_summary(shaker.flags_of({**params, "out": tmp_path / "cli.h5", "stop_at": target}), expect=130)
    assert sim.summary()["state digest"] == cli["state digest"]


def test_progress_true_draws_a_bar(tmp_path, capsys):
    sim = shaker.Simulation(**SMALL["ed"], out=tmp_path / "bar.h5")
    sim.advance_to(20, progress=True)
    err = capsys.readouterr().err
    assert "to t = 20" in err and "100%" in err, err
    assert sim.time == 20


def test_progress_is_called_and_stops_the_run_when_it_raises(tmp_path):
    params = dict(engine="ed", lx=200, ly=30, n0=0.15, q=0.02, t_end=5e4, t_equil=100, seed=6)
    sim = shaker.Simulation(**params, out=tmp_path / "p.h5")
    seen = []

    def progress(now):
        seen.append(now)
        if len(seen) == 3:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        sim.advance_to(5e4, progress=progress)
    assert len(seen) == 3 and seen == sorted(seen) and 0 < seen[0]
    assert seen[-1] <= sim.time < 5e4 and not sim.completed
    assert os.path.exists(str(tmp_path / "p.h5") + ".checkpoint")
    # It goes on, to the command's bits at a stop the command makes too.
    target = sim.time + 3.5
    sim.advance_to(target, progress=lambda now: None)
    cli = cli_summary(shaker.flags_of({**params, "out": tmp_path / "cli.h5", "stop_at": target}), expect=130)
    assert sim.summary()["state digest"] == cli["state digest"]


def test_a_run_advancing_is_not_read_meanwhile(tmp_path):
    """While advance_to runs (the GIL released), the simulation is neither read nor
    advanced from elsewhere: the progress callback, called in the middle of it, is told so."""
    sim = shaker.Simulation(engine="ed", lx=200, ly=30, n0=0.15, t_end=5e4, t_equil=100, seed=8,
                            out=tmp_path / "busy.h5")

    def read_meanwhile(now):
        return sim.time

    with pytest.raises(RuntimeError, match="advancing in another thread"):
        sim.advance_to(1e4, progress=read_meanwhile)
    assert 0 < sim.time < 1e4  # stopped, with its checkpoint, and readable again
    sim.advance_to(sim.time + 1)


def numeric_flags(program):
    """The flags of PROGRAM's --help that take one number (FLOAT, INT or UINT)."""
    import re
    text = subprocess.run([str(BUILD / "bin" / program), "--help"], capture_output=True, text=True).stdout
    return sorted(set(re.findall(r"^\s+(--[a-z0-9-]+) (?:FLOAT|INT|UINT)\b(?! x)", text, re.M)))


@pytest.mark.parametrize("scene, program", [("box", "shaker-box"), ("bubble", "shaker-bubble")])
def test_every_numeric_parameter_refuses_nan_and_empty_as_the_command(scene, program, tmp_path):
    flags = numeric_flags(program)
    assert "--lx" in flags and "--q" in flags and len(flags) > 20
    base = ["--engine", "ed", "--lx", "40", "--ly", "20", "--t-end", "10", "--t-equil", "2"]
    for flag in flags:
        line = base
        if flag in base:
            i = base.index(flag)
            line = base[:i] + base[i + 2:]
        for value in ("nan", ""):
            with pytest.raises(ValueError, match=re.escape(flag)) as error:
                shaker.Simulation.from_flags(line + [flag, value, "--out", str(tmp_path / "bad.h5")], scene=scene)
            assert "\n" not in str(error.value), flag
            done = subprocess.run([str(BUILD / "bin" / program), *line, flag, value, "--out", str(tmp_path / "cli.h5")],
                                  capture_output=True, text=True)
            assert done.returncode != 0 and done.stderr.strip().endswith(str(error.value)), (flag, value, done.stderr)
    assert not list(tmp_path.iterdir())
