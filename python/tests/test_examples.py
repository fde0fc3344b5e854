"""The examples run, at their --quick sizes, and print what they say."""
import os
import pathlib
import subprocess
import sys

import pytest

from conftest import BUILD

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples"


def run_example(name, *args, cwd):
    env = {**os.environ, "PYTHONPATH": str(BUILD / "python")}
    done = subprocess.run([sys.executable, str(EXAMPLES / name), "--quick", *args], capture_output=True, text=True,
                          env=env, cwd=cwd)
    assert done.returncode == 0, done.stderr
    return done.stdout


@pytest.mark.parametrize("scene", ["coarsening", "bubble"])
def test_density_movie(scene, tmp_path):
    out = run_example("density_movie.py", "--scene", scene, "--out", str(tmp_path / "rho.png"), cwd=tmp_path)
    assert "bubbles:" in out and (tmp_path / "rho.png").stat().st_size > 1000


def test_q_loop(tmp_path):
    lines = run_example("q_loop.py", cwd=tmp_path).splitlines()
    rows = [line.split() for line in lines[1:]]
    assert [float(r[0]) for r in rows] == [0.0, 0.01, 0.02, 0.04]
    temperatures = [float(r[1]) for r in rows]
    # More dissipation, a colder gas above the same thermal wall.
    assert temperatures == sorted(temperatures, reverse=True), temperatures


def test_eos_loop(tmp_path):
    out = run_example("eos_loop.py", "--out", str(tmp_path / "eos.png"), cwd=tmp_path)
    assert "q 0:" in out and "critical point:" in out and (tmp_path / "eos.png").stat().st_size > 1000


def test_nucleation_times(tmp_path):
    lines = run_example("nucleation_times.py", cwd=tmp_path).splitlines()
    assert [line.split()[0] for line in lines[1:]] == ["0.040", "0.050", "0.060"]
    # Each row is a time or the scene's own "none (...)": never an error or an empty cell.
    assert all(len(line.split()) >= 4 for line in lines[1:])


def test_heat_pulse(tmp_path):
    out = run_example("heat_pulse.py", "--out", str(tmp_path / "heat.png"), cwd=tmp_path)
    said = {k: v.split()[0] for k, v in (line.split(": ", 1) for line in out.splitlines())}
    pulse_ratio = float(out.split("at the pulse: ")[1].split("(")[1].split()[0])
    late_ratio = float(out.split("late temperature: ")[1].split("(")[1].split()[0])
    # The state started from is the steady run's, its velocities scaled: three times its temperature, exactly.
    assert abs(pulse_ratio - 3) < 1e-3, out
    # The wall brings the gas back to its steady temperature (within the small box's fluctuations).
    assert abs(late_ratio - 1) < 0.15, out
    assert 1 < float(said["relaxation time"]) < 100 and (tmp_path / "heat.png").stat().st_size > 1000
