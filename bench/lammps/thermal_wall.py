"""The stochastic thermal bottom wall for LAMMPS, run by `fix python/invoke K end_of_step`.

The rule (Argentina, Clerc & Soto, PRL 89, 044301, 2002): a disk that hits the wall keeps
v_x and leaves with v_y = sqrt(-2 T ln U), U uniform in (0, 1] (the flux-weighted
Maxwellian). This LAMMPS has no stochastic wall fix, so the rule is built from two parts:

- `fix wall/reflect` at the contact line y = y_wall mirrors the position and velocity of
  every disk that crosses it, as a hard disk leaving the wall at the moment of impact with
  its incoming speed would be;
- this callback, every K steps, finds the disks reflected since its last call: moving up,
  and flying straight back they would reach the line less than K dt ago. It gives each a
  thermal v_y and puts it where it would be had it left the wall with that speed at the
  moment of impact: y = y_wall + v_y * (time since impact).

Up to K - 1 steps late, this is the rule shaker applies in the step of the impact. The
result differs only for a disk that touched another within those K dt after leaving the
wall (its straight-line time since impact is then off), rare where the gas is hottest
and most dilute.

Parameters come from equal-style variables of the input: thermal_wall_y,
thermal_wall_temperature, thermal_wall_window (K dt) and thermal_wall_seed. Each MPI rank
treats its own disks with its own random stream.
"""
import numpy as np
from lammps import lammps

_lmp = None     # built once: constructing the interface costs milliseconds
_rng = None
_wall = None    # (y_wall, temperature, window)


def _setup(ptr):
    global _lmp, _rng, _wall
    _lmp = lammps(ptr=ptr)
    var = lambda name: _lmp.extract_variable(name, None, 0)  # 0: equal-style
    _wall = (var("thermal_wall_y"), var("thermal_wall_temperature"), var("thermal_wall_window"))
    rank = _lmp.extract_setting("world_rank")
    _rng = np.random.default_rng([int(var("thermal_wall_seed")), rank])


def thermal_wall(ptr):
    if _lmp is None:
        _setup(ptr)
    y_wall, temperature, window = _wall
    # Views of this rank's disks, fetched each call: LAMMPS reallocates them as disks migrate.
    x = _lmp.numpy.extract_atom("x")
    v = _lmp.numpy.extract_atom("v")
    height = x[:, 1] - y_wall
    vy = v[:, 1]
    hit = np.flatnonzero((vy > 0) & (height < window * vy))
    if hit.size == 0:
        return
    since_impact = height[hit] / vy[hit]
    # 1 - r with r uniform in [0, 1) is U in (0, 1].
    out = np.sqrt(-2 * temperature * np.log1p(-_rng.random(hit.size)))
    v[hit, 1] = out
    x[hit, 1] = y_wall + out * since_impact
