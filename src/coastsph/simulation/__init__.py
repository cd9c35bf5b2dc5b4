"""The time loop above the model (after Oceananigans' ``Simulations`` and ``Utils/schedules``).

- :mod:`.loop` - :class:`Simulation`: dt choice, stop conditions, writers and callbacks on
  schedules, the blow-up check (:class:`BlowUpError`).
- :mod:`.schedules` - :class:`TimeInterval`, :class:`IterationInterval`, :class:`SpecifiedTimes`.
"""

from .loop import BlowUpError, Callback, Simulation
from .schedules import IterationInterval, SpecifiedTimes, TimeInterval

__all__ = ["BlowUpError", "Callback", "IterationInterval", "Simulation", "SpecifiedTimes",
           "TimeInterval"]
