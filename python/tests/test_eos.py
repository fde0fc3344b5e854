"""shaker.eos.sweep against shaker-eos: the same points, bit for bit but for their wall
seconds, and the same report; its analysis and curves read back; bad input a ValueError
with the command's message."""
import subprocess

import numpy as np
import pytest

import shaker
from conftest import BUILD

TOY = dict(engine="ed", lx=20, ly=30, q=[0, 0.02], n0=[0.05, 0.15, 0.25, 0.35], seeds=2, transient=50,
           collisions=300, block=100, pxx_error=0, jobs=1)


def test_sweep_is_the_command_s(tmp_path):
    swept = shaker.eos.sweep(**TOY, out=tmp_path / "py.h5")
    done = subprocess.run([str(BUILD / "bin" / "shaker-eos"), *shaker.flags_of({**TOY, "out": tmp_path / "cli.h5"}),
                           "--quiet"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    cli = shaker.eos.read(tmp_path / "cli.h5")
    columns = sorted(c for c in cli.points if c != "wall_seconds")
    assert columns == sorted(c for c in swept.points if c != "wall_seconds")
    for c in columns:
        assert swept.points[c].tobytes() == cli.points[c].tobytes(), c
    assert swept.summary == cli.summary and swept.analysis == cli.analysis
    assert len(swept.points["pxx"]) == 2 * 4 * 2 and [a["q"] for a in swept.analysis] == [0.0, 0.02]
    n0, pxx, error = swept.curve(0.02)
    assert list(n0) == [0.05, 0.15, 0.25, 0.35] and np.all(pxx > 0) and np.all(error > 0)
    # The elastic gas's pressure rises with density: no loop at q = 0.
    assert np.all(np.diff(swept.curve(0)[1]) > 0)


@pytest.mark.parametrize("parameters, message", [
    (dict(seeds=1), "--seeds 1: errors need at least 2"),
    (dict(q=[0.02, 0.02]), "--q 0.02 is given twice"),
    (dict(jobs=-1), "--jobs -1"),
    (dict(preset="slow"), "--preset slow is not a preset"),
])
def test_refused(parameters, message, tmp_path):
    with pytest.raises(ValueError, match=message):
        shaker.eos.sweep(**{**TOY, **parameters}, out=tmp_path / "bad.h5")
    assert not (tmp_path / "bad.h5").exists()


def test_read_refuses_a_run_file(tmp_path):
    sim = shaker.Simulation(engine="ed", lx=20, ly=20, n0=0.1, t_end=20, t_equil=5, out=tmp_path / "run.h5")
    sim.run()
    with pytest.raises(ValueError, match="holds no sweep's points"):
        shaker.eos.read(sim.output)
