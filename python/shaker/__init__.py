"""shaker: vibrated granular gases (soft-disk DEM and event-driven hard disks) from Python.

A ``Simulation`` is a run of ``shaker-box`` or of a phase scene (bubble, coarsening,
dense-nucleation, tilted), made from the same parameters (as keywords or as the command's
flags), advanced in memory with the engine's threads, sampled and checkpointed as the
command does: the same parameters and seed give the same state digest from Python as
from the command. ``shaker.scenes`` runs a scene to its end, ``shaker.eos.sweep`` the
equation of state and ``shaker.normal_form.solve`` the paper's Eq. 4, in this process;
``shaker.open`` reads any file shaker wrote.

    import shaker
    sim = shaker.Simulation(engine="ed", lx=200, ly=20, n0=0.1, q=0.02, t_end=100, seed=3)
    sim.run()
    print(sim.summary()["state digest"], sim.summary()["mean temperature"])

docs/python.md has the whole interface.
"""
from ._shaker import BoxRun as _BoxRun  # noqa: F401  (the compiled core)
from .files import RunFile, open, write_state
from . import eos, normal_form, scenes
from .simulation import SCENES, Simulation, flags_of

__all__ = ["Simulation", "SCENES", "RunFile", "open", "write_state", "flags_of", "scenes", "eos", "normal_form"]
