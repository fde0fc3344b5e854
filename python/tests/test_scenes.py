"""The phase scenes from Python: a scene's run, with its preset, is the command's (the same
digest and summary keys), its phase observer's series come back as arrays, and what only
the command does (ensembles) or does not exist is refused in one line."""
import subprocess

import numpy as np
import pytest

import shaker
from conftest import BUILD

SMALL_BUBBLE = dict(preset="fast", engine="ed", lx=300, t_end=400, t_equil=100, seed=4)


def command_summary(program, parameters, out):
    done = subprocess.run([str(BUILD / "bin" / program), *shaker.flags_of({**parameters, "out": out}), "--quiet"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return dict(line.split(": ", 1) for line in done.stdout.splitlines() if ": " in line)


def test_bubble_is_the_command_s(tmp_path):
    result = shaker.scenes.bubble(**SMALL_BUBBLE, out=tmp_path / "py.h5")
    cli = command_summary("shaker-bubble", SMALL_BUBBLE, tmp_path / "cli.h5")
    assert result.summary["state digest"] == cli["state digest"]
    assert [k for k in result.summary] == [k for k in cli if k != "output"]
    assert "nucleation time" in result.summary and "bubbles" in result.summary
    # The phase observer's series, one value per row of rho(x, t).
    times, x, rho = result.rho_xt
    assert rho.shape == (len(times), len(x)) and np.all(rho >= 0)
    assert set(result.phases) >= {"time", "bubbles", "dense_regions"}
    assert len(result.phases["time"]) == len(result.phases["bubbles"]) > 0
    # Mass is conserved in rho(x, t): every row averages to the box's density.
    n = result.summary.get("disks") or round(0.26 * 300 * 30)
    assert np.allclose(rho.mean(axis=1), n / (300 * 30), rtol=1e-9)


def test_scene_simulation_steps_like_the_box(tmp_path):
    sim = shaker.Simulation("coarsening", preset="fast", engine="ed", lx=300, t_end=300, t_equil=100, seed=2,
                            out=tmp_path / "c.h5")
    for s in sim.run_in_steps([100, 250.5, 300]):
        assert s.rho_xt()[2].shape[0] >= 1
    whole = command_summary("shaker-coarsening", dict(preset="fast", engine="ed", lx=300, t_end=300, t_equil=100,
                                                      seed=2), tmp_path / "cli.h5")
    assert sim.summary()["state digest"] == whole["state digest"]


@pytest.mark.parametrize("scene, parameters, message", [
    ("nope", {}, "scene 'nope' is not one of"),
    ("bubble", dict(ensemble=3), "--ensemble 3: an ensemble runs its members as processes"),
    ("bubble", dict(preset="slow"), "--preset"),
    ("tilted", dict(phase_min_width=-1), "--phase-min-width"),
])
def test_refused(scene, parameters, message, tmp_path):
    with pytest.raises(ValueError, match=message):
        shaker.Simulation(scene, **parameters, out=tmp_path / "x.h5")
