"""Observers by name: a run's observers and what each wrote, as arrays; every dataset of a
run's file belongs to one of them; asking only for observers that read no pair tallies
gives the compiled set without those (the same trajectory, to the command's digest, and
a summary without their lines); a run stopped so continues with its own set."""
import subprocess

import numpy as np
import pytest

import shaker
from test_simulation import SHAKER_BOX, cli_summary

FULL = ["temperature", "pressure", "collisions", "energy_balance", "profiles", "density_field", "snapshots"]
LEAN = ["temperature", "profiles", "density_field", "snapshots"]
DEM = dict(engine="dem", lx=30, ly=20, n0=0.1, q=0.02, t_end=10, t_equil=2, seed=7, threads=2, rho_every=2,
           rho_bin=3, snapshot_every=4)


def test_every_dataset_belongs_to_one_observer(tmp_path):
    sim = shaker.Simulation("bubble", preset="fast", engine="ed", lx=400, ly=30, t_end=60, t_equil=10,
                            snapshot_every=20, out=tmp_path / "b.h5")
    assert sim.observers == FULL + ["phases"]
    sim.advance_to(30)
    rho = sim.observe("density_field")
    assert rho["rho"].shape == (len(rho["time"]), len(rho["x"])) and 0 < rho["time"][-1] <= 30
    assert sim.observe("profiles") == {}, "written at the end only"
    sim.run()
    with shaker.open(sim.output) as f:
        datasets = {"/" + d for d in f.datasets}
    groups = {"density_field": "rho_xt", "phases": "phases", "profiles": "profiles", "snapshots": "snapshots"}
    claimed = [f"/{groups[name]}/{key}" if name in groups else f"/timeseries/{key}"
               for name in sim.observers for key in sim.observe(name)]
    assert sorted(set(claimed)) == sorted(datasets)
    # Each once, but /timeseries/time, which comes with every observer's time series.
    assert len(claimed) - claimed.count("/timeseries/time") == len(set(claimed)) - 1
    temperature = sim.observe("temperature")
    assert set(temperature) == {"time", "temperature", "temperature_x", "temperature_y", "momentum_x"}
    assert np.allclose(temperature["temperature"], (temperature["temperature_x"] + temperature["temperature_y"]) / 2)
    phases = sim.observe("phases")
    assert phases["bubbles"].shape == phases["time"].shape and "regions/born" in phases


def test_fewer_observers_give_the_same_trajectory_without_the_tallies(tmp_path):
    lean = shaker.Simulation(**DEM, observers=["temperature", "density_field"], out=tmp_path / "lean.h5")
    assert lean.observers == LEAN
    summary = lean.run()
    cli = cli_summary(shaker.flags_of({**DEM, "out": tmp_path / "cli.h5"}))
    assert summary["state digest"] == cli["state digest"]
    assert set(summary) < set(cli) and "pxx" not in summary and "collisions" not in summary
    assert lean.observe("temperature")["temperature"].shape == lean.series("time").shape
    with pytest.raises(ValueError, match="'pressure' is not one of this run's"):
        lean.observe("pressure")
    # Asking for one that reads a tally gives the scene's own set.
    assert shaker.Simulation(**DEM, observers=["pressure"], out=tmp_path / "p.h5").observers == FULL
    with pytest.raises(ValueError, match="observers: phases is not one of this scene's"):
        shaker.Simulation(**DEM, observers=["phases"], out=tmp_path / "x.h5")


def test_a_run_with_fewer_observers_continues_with_them(tmp_path):
    out = str(tmp_path / "stopped.h5")
    sim = shaker.Simulation(**DEM, observers="temperature", out=out)
    sim.advance_to(4.5)
    del sim
    # The command continues the scene's own set: it refuses, in one line.
    done = subprocess.run([SHAKER_BOX, "--out", out, "--resume", "--quiet"], capture_output=True, text=True)
    assert done.returncode != 0 and done.stderr.count("\n") == 1
    assert "holds no state of the observer pressure" in done.stderr
    with pytest.raises(ValueError, match="made with temperature, profiles, density_field, snapshots only"):
        shaker.Simulation.from_flags(["--out", out, "--resume"], observers=["collisions"])
    resumed = shaker.Simulation.from_flags(["--out", out, "--resume", "--quiet"])
    assert resumed.observers == LEAN and 4 <= resumed.time < 5
    whole = cli_summary(shaker.flags_of({**DEM, "out": tmp_path / "whole.h5"}))
    assert resumed.run()["state digest"] == whole["state digest"]
