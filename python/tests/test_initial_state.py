"""Setting a state: a Simulation started from arrays (another run's disks, changed or
not) is the command's run from the same state written to a file (``--initial-state``),
to the digest; the disks at t = 0 are the state's; a state the run cannot start from is
a ValueError naming the disk."""
import numpy as np
import pytest

import shaker
from test_simulation import cli_summary

BOX = dict(engine="ed", lx=40, ly=20, q=0.02, t_end=20, t_equil=5, seed=3)


@pytest.fixture(scope="module")
def source(tmp_path_factory):
    sim = shaker.Simulation(**BOX, n0=0.1, out=tmp_path_factory.mktemp("source") / "source.h5")
    sim.advance_to(15)
    return sim


def test_a_state_from_python_is_the_command_s_from_its_file(source, tmp_path):
    state = source.state()
    state["vx"] = -state["vx"]  # a changed state, not only a copied one
    sim = shaker.Simulation(**BOX, initial_state=state, out=tmp_path / "py.h5")
    assert sim.n == source.n and sim.time == 0
    at_start = sim.state()
    for k in ("x", "y", "vx", "vy"):
        assert np.array_equal(at_start[k], state[k]), k
    summary = sim.run()
    path = shaker.write_state(tmp_path / "state.h5", state)
    cli = cli_summary(shaker.flags_of({**BOX, "initial_state": path, "out": tmp_path / "cli.h5"}))
    assert summary["state digest"] == cli["state digest"]
    # Another Simulation stands for its disks now.
    again = shaker.Simulation(**BOX, initial_state=source, out=tmp_path / "again.h5")
    assert np.array_equal(again.state()["x"], source.state()["x"])


def test_a_run_file_gives_its_last_snapshot(tmp_path):
    run = shaker.Simulation(**BOX, n0=0.1, snapshot_every=10, out=tmp_path / "run.h5")
    run.run()
    with shaker.open(run.output) as f:
        last = sorted(f.groups("snapshots"))[-1]
        ids = f[f"snapshots/{last}/id"]
        x = np.empty_like(f[f"snapshots/{last}/x"])
        x[ids] = f[f"snapshots/{last}/x"]
    sim = shaker.Simulation(**BOX, initial_state=run.output, out=tmp_path / "from_file.h5")
    assert np.array_equal(sim.state()["x"], x)


def test_a_state_it_cannot_start_from_is_a_value_error(source, tmp_path):
    state = source.state()
    state["x"][1], state["y"][1] = state["x"][0] + 0.5, state["y"][0]
    with pytest.raises(ValueError, match="disks 0 and 1 overlap"):
        shaker.Simulation(**BOX, initial_state=state, out=tmp_path / "a.h5")
    with pytest.raises(ValueError, match="vy. is missing"):
        shaker.Simulation(**BOX, initial_state={"x": [1.0], "y": [1.0], "vx": [0.0]}, out=tmp_path / "b.h5")
    with pytest.raises(ValueError, match="one length"):
        shaker.Simulation(**BOX, initial_state={"x": [1.0, 3.0], "y": [1.0], "vx": [0.0], "vy": [0.0]},
                          out=tmp_path / "c.h5")
    with pytest.raises(ValueError, match="--n0 cannot be given with --initial-state"):
        shaker.Simulation(**BOX, n0=0.1, initial_state=source, out=tmp_path / "d.h5")
    assert not list(tmp_path.glob("?.h5*"))
