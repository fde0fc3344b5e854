"""shaker.normal_form.solve against shaker-normal-form: the same fields bit for bit and
the same summary; the Lyapunov functional never rises; bad input a ValueError with the
command's message; a sweep's reader refuses a normal-form file."""
import subprocess

import numpy as np
import pytest

import shaker
from conftest import BUILD

SMALL = dict(eps=-0.1, nu=0.5, length=100, points=64, t_end=60, sample_every=2, seed=3)


def test_solve_is_the_command_s(tmp_path):
    run = shaker.normal_form.solve(**SMALL, out=tmp_path / "py.h5")
    done = subprocess.run([str(BUILD / "bin" / "shaker-normal-form"),
                           *shaker.flags_of({**SMALL, "out": tmp_path / "cli.h5"}), "--quiet"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    cli = shaker.normal_form.read(tmp_path / "cli.h5")
    assert run.u.shape == (len(run.time), 64) and run.j.shape == run.u.shape and len(run.x) == 64
    assert run.u.tobytes() == cli.u.tobytes() and run.j.tobytes() == cli.j.tobytes()
    timing = ("wall", "/s")  # figures of the wall clock
    assert {k: v for k, v in run.summary.items() if not any(w in k for w in timing)} == \
        {k: v for k, v in cli.summary.items() if not any(w in k for w in timing)}
    # dH/dt = -nu integral (d_x j)^2 <= 0, and the mean of u is conserved.
    h = run.series["h"]
    assert np.all(np.diff(h) <= 1e-12 * np.abs(h).max())
    assert np.allclose(run.u.mean(axis=1), run.u[0].mean(), atol=1e-12)


@pytest.mark.parametrize("parameters, message", [
    (dict(points=63), "--points"),
    (dict(nu=-1), "--nu"),
    (dict(eps="x"), "--eps"),
])
def test_refused(parameters, message, tmp_path):
    with pytest.raises(ValueError, match=message):
        shaker.normal_form.solve(**{**SMALL, **parameters}, out=tmp_path / "bad.h5")
    assert not (tmp_path / "bad.h5").exists()


def test_readers_refuse_each_other_s_files(tmp_path):
    run = shaker.normal_form.solve(**SMALL, out=tmp_path / "nf.h5")
    with pytest.raises(ValueError, match="holds no sweep's points"):
        shaker.eos.read(run.output)
    sim = shaker.Simulation(engine="ed", lx=20, ly=20, n0=0.1, t_end=20, t_equil=5, out=tmp_path / "run.h5")
    sim.run()
    with pytest.raises(ValueError, match="is not a normal-form run"):
        shaker.normal_form.read(sim.output)
