"""coastsph: WCSPH-LES simulation of water waves over coastal structures (2-D).

Data path: case (params) -> geometry builders -> Particles -> Model (state + step) ->
Simulation (time loop, schedules, callbacks, blow-up check) -> writers.
"""

from .cases.dambreak import build_model as build_dambreak
from .cases.dambreak import surge_front
from .model import Domain, Model
from .params import DamBreakCase, PhysicsParams, TimeParams
from .particles import Particles
from .runner import run_dambreak
from .schedules import IterationInterval, SpecifiedTimes, TimeInterval
from .simulation import Simulation

__all__ = ["build_dambreak", "surge_front", "Domain", "Model", "DamBreakCase", "PhysicsParams",
           "TimeParams", "Particles", "run_dambreak", "IterationInterval", "SpecifiedTimes",
           "TimeInterval", "Simulation"]
__version__ = "0.1.0"
