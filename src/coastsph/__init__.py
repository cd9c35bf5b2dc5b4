"""coastsph: WCSPH-LES simulation of water waves over coastal structures (2-D).

Data path: case file (TOML) -> :class:`Case` -> geometry -> Particles -> Model (state + step)
-> Simulation (time loop, schedules, callbacks, blow-up check) -> probes and writers.

The layers, bottom to top (each imports only from those below it): :mod:`.config` (parameter
fields, errors, the bed) - :mod:`.sph` (the SPH core) and :mod:`.waves` (wave theory) -
:mod:`.simulation` (the time loop) and :mod:`.design` (design formulas) - :mod:`.wavemakers`
and :mod:`.probes` - :mod:`.case` (schema, loading, geometry, building) - :mod:`.output`
(writers, checkpoints, plots) - :mod:`.app` (runner, validate, report, sweeps, command line).
This module is the public API on top of them all.
"""

from ._version import __version__
from .sph import threads as _threads

_threads.prepare()   # before Numba starts its thread pool (coastsph.sph.threads)

from .case.build import Built, build  # noqa: E402
from .case.load import load_case  # noqa: E402
from .case.schema import Case  # noqa: E402
from .simulation.loop import Simulation  # noqa: E402
from .simulation.schedules import IterationInterval, SpecifiedTimes, TimeInterval  # noqa: E402
from .sph.model import Domain, Model  # noqa: E402
from .sph.particles import Particles  # noqa: E402
from .sph.settings import PhysicsParams, TimeParams  # noqa: E402

__all__ = ["Built", "build", "load_case", "run_case", "Domain", "Model", "Case",
           "PhysicsParams", "TimeParams", "Particles", "IterationInterval", "SpecifiedTimes",
           "TimeInterval", "Simulation", "__version__"]


def __getattr__(name):
    # run_case pulls in the output layer (matplotlib, VTK): imported on first use
    if name == "run_case":
        from .app.runner import run_case
        return run_case
    raise AttributeError(f"module 'coastsph' has no attribute {name!r}")
