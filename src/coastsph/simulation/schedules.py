"""Schedules shared by writers and callbacks (after Oceananigans' ``Utils/schedules.jl``).

A schedule answers two questions: is it due now (``due(model)``), and what is the next simulated
time it wants hit exactly (``next_time(t)``, or ``inf`` for iteration-based schedules).  The
simulation trims dt so that those times are reached exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

EPS_T = 1e-12


@dataclass
class TimeInterval:
    """Every ``interval`` seconds of simulated time, starting at t = 0."""

    interval: float
    _last: int = field(default=-1, repr=False)

    def __post_init__(self):
        if not (self.interval > 0 and math.isfinite(self.interval)):
            raise ValueError(f"TimeInterval interval must be positive, got {self.interval}")

    def _k(self, t: float) -> int:
        return int(math.floor(t / self.interval + 1e-9))

    def due(self, model) -> bool:
        k = self._k(model.time)
        if k > self._last:
            self._last = k
            return True
        return False

    def next_time(self, t: float) -> float:
        return (self._k(t) + 1) * self.interval

    def get_state(self):
        return {"last": self._last}

    def set_state(self, st):
        self._last = int(st["last"])


@dataclass
class IterationInterval:
    """Every ``interval`` steps (iteration 0 included)."""

    interval: int

    def __post_init__(self):
        if self.interval < 1:
            raise ValueError(f"IterationInterval interval must be >= 1, got {self.interval}")

    def due(self, model) -> bool:
        return model.iteration % self.interval == 0

    def next_time(self, t: float) -> float:
        return math.inf

    def get_state(self):
        return {}

    def set_state(self, st):
        pass


@dataclass
class SpecifiedTimes:
    """At each of the given simulated times (s), in any order; a time given twice is one output."""

    times: list[float]
    _done: set = field(default_factory=set, repr=False)

    def __post_init__(self):
        self.times = sorted({float(t) for t in self.times})

    def due(self, model) -> bool:
        for i, t in enumerate(self.times):
            if i not in self._done and model.time >= t - 1e-9:
                self._done.add(i)
                return True
        return False

    def next_time(self, t: float) -> float:
        for i, tt in enumerate(self.times):
            if i not in self._done and tt > t + EPS_T:
                return tt
        return math.inf

    def get_state(self):
        return {"done": sorted(self._done)}

    def set_state(self, st):
        self._done = set(int(i) for i in st["done"])
