"""The simulation: owns the time loop, stop conditions, dt choice, writers and callbacks.

After Oceananigans' ``Simulation``: the model holds physics only; the simulation decides dt
(fixed, or adaptive from the model's stability limits), trims it so that scheduled output times
are hit exactly, calls writers/callbacks on their schedules, stops at ``stop_time``,
``stop_iteration`` or ``wall_time_limit``, and checks for a numerical blow-up every
``check_every`` steps (on by default).  Each step's dt is logged in ``dt_history``.
"""

from __future__ import annotations

import math
import time as _time
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np
from numba import njit, prange

from ..sph.particles import FLUID, KIND_NAMES


class BlowUpError(RuntimeError):
    """A numerical blow-up, with where and when it happened."""

    def __init__(self, message: str, step: int, time: float, particle: int | None = None):
        super().__init__(message)
        self.step = step
        self.time = time
        self.particle = particle


@dataclass
class Callback:
    """``func(simulation)`` called when ``schedule`` is due (after a step, and at t = 0)."""

    func: Callable[["Simulation"], Any]
    schedule: Any
    name: str = "callback"
    finalize: Callable[["Simulation"], Any] | None = None


@njit(parallel=True, cache=True)
def _first_bad(x, z, u, w, rho, kind, rho_lo, rho_hi, xmin, xmax, zmin, zmax):
    """Index of the first offending particle and a code (0 none, 1 non-finite, 2 density out of
    band, 3 outside the domain); a parallel scan then the smallest index, deterministic."""
    n = x.shape[0]
    codes = np.zeros(n, dtype=np.int8)
    for i in prange(n):
        if not (np.isfinite(x[i]) and np.isfinite(z[i]) and np.isfinite(u[i]) and np.isfinite(w[i])
                and np.isfinite(rho[i])):
            codes[i] = 1
        elif kind[i] == FLUID and (rho[i] < rho_lo or rho[i] > rho_hi):
            codes[i] = 2
        elif x[i] < xmin or x[i] > xmax or z[i] < zmin or z[i] > zmax:
            codes[i] = 3
    for i in range(n):
        if codes[i] != 0:
            return i, codes[i]
    return -1, 0


@dataclass
class Simulation:
    """Time loop around a :class:`~coastsph.sph.model.Model`.

    ``dt``: fixed step (s) or ``None`` for adaptive (the model's ``stable_dt``).
    ``density_band``: fluid densities outside (lo, hi) * rho0 count as a blow-up.
    ``remove_density``: fluid particles whose density (kg/m^3) leaves this (lo, hi) range are
    removed and counted instead (DualSPHysics' RhopOut), each removal logged in
    ``density_removals`` as (step, time, count, x, z, rho of the worst); more than
    ``remove_density_limit`` of them in all is a blow-up.  ``None``: no removal.
    """

    model: Any
    stop_time: float = math.inf
    stop_iteration: int | None = None
    wall_time_limit: float = math.inf
    dt: float | None = None
    check_every: int = 1
    density_band: tuple[float, float] = (0.5, 2.0)
    escape_speed_factor: float = 1.0
    remove_density: tuple[float, float] | None = None
    remove_density_limit: int = 0
    callbacks: list[Callback] = field(default_factory=list)
    progress: bool = False
    dt_history: list[float] = field(default_factory=list)
    stop_reason: str = ""
    wall_time: float = 0.0
    stop_requested: bool = False     # set by a signal handler: stop after the current step
    keep_previous: bool = False      # keep a copy of the state before each step (for blow-ups)
    previous: Any = None
    _run_start: float | None = field(default=None, repr=False)   # perf_counter() while running

    def add_callback(self, func, schedule, name="callback", finalize=None):
        self.callbacks.append(Callback(func, schedule, name, finalize))

    def __repr__(self) -> str:
        m = self.model
        s = m.summary()
        lines = [
            f"Simulation (t = {m.time:.6g} s, iteration {m.iteration})",
            f"├── model: {s['fluid']} fluid, {s['fixed']} fixed, {s['moving']} moving"
            + (f", {s['buffer']} open-end buffer" if s.get("buffer") else "") + " particles;"
            f" h = {s['h']:.4g} m, c0 = {s['c0']:.4g} m/s",
            f"├── dt: {'adaptive, cfl = %g' % m.time_params.cfl if self.dt is None else '%g s' % self.dt}",
            f"├── stop: t = {self.stop_time} s, iteration = {self.stop_iteration},"
            f" wall = {self.wall_time_limit} s",
            f"├── blow-up check: every {self.check_every} steps, density band {self.density_band}"
            + ("" if self.remove_density is None else
               f"; fluid outside {self.remove_density} kg/m^3 removed, at most "
               f"{self.remove_density_limit} particles"),
            "└── callbacks: " + (", ".join(f"{c.name} ({c.schedule})" for c in self.callbacks) or "none"),
        ]
        return "\n".join(lines)

    # ------------------------------------------------------------------
    def check(self) -> None:
        """Raise :class:`BlowUpError` naming the step, time and particle if the state is bad.

        Fluid particles that left the domain box at a finite, physically possible speed (below
        ``escape_speed_factor`` times the speed of sound) are removed and counted in
        ``model.removed`` (overtopping out of the flume, splashes over the walls), as
        DualSPHysics does; anything else outside the box is a blow-up."""
        m = self.model
        p = m.particles
        d = m.domain
        rho0 = m.physics.rho0
        if self.remove_density is not None:
            self._remove_by_density()
            p = m.particles
        args = (self.density_band[0] * rho0, self.density_band[1] * rho0, d.xmin, d.xmax, d.zmin, d.zmax)
        i, code = _first_bad(p.x, p.z, p.u, p.w, p.rho, p.kind, *args)
        if code == 3:
            out = ((p.x < d.xmin) | (p.x > d.xmax) | (p.z < d.zmin) | (p.z > d.zmax))
            speed = np.sqrt(p.u ** 2 + p.w ** 2)
            legit = out & (p.kind == FLUID) & (speed < self.escape_speed_factor * m.c0)
            if np.array_equal(out, legit):
                m.remove_particles(legit)
                p = m.particles
                i, code = _first_bad(p.x, p.z, p.u, p.w, p.rho, p.kind, *args)
        if code == 0:
            return
        what = {1: "non-finite value", 2: "density outside the allowed band",
                3: "particle left the domain"}[int(code)]
        msg = (f"numerical blow-up at step {m.iteration}, t = {m.time:.6g} s: {what} at particle "
               f"{i} ({KIND_NAMES[int(p.kind[i])]}) x = {p.x[i]:.6g} m, z = {p.z[i]:.6g} m, "
               f"u = {p.u[i]:.4g} m/s, w = {p.w[i]:.4g} m/s, rho = {p.rho[i]:.6g} kg/m^3")
        raise BlowUpError(msg, m.iteration, m.time, int(i))

    def elapsed_wall(self) -> float:
        """Wall time (s) of the time loop so far, over this run and the runs it resumes."""
        start = self._run_start
        return self.wall_time + (_time.perf_counter() - start if start is not None else 0.0)

    def _remove_by_density(self) -> None:
        m = self.model
        p = m.particles
        lo, hi = self.remove_density
        bad = (p.kind == FLUID) & np.isfinite(p.rho) & ((p.rho < lo) | (p.rho > hi))
        k = int(bad.sum())
        if k == 0:
            return
        idx = np.nonzero(bad)[0]
        j = idx[np.argmax(np.abs(p.rho[idx] - m.physics.rho0))]
        event = (m.iteration, m.time, k, float(p.x[j]), float(p.z[j]), float(p.rho[j]))
        total = m.removed_density + k
        if total > self.remove_density_limit:
            raise BlowUpError(
                f"numerical blow-up at step {m.iteration}, t = {m.time:.6g} s: {total} fluid particles "
                f"left the density range {lo:g}-{hi:g} kg/m^3, more than time.remove_density_limit "
                f"allows ({self.remove_density_limit}); the last at particle {j} x = {p.x[j]:.6g} m, "
                f"z = {p.z[j]:.6g} m, rho = {p.rho[j]:.6g} kg/m^3", m.iteration, m.time, int(j))
        m.remove_particles(bad)
        m.density_removals.append(event)

    def _remember(self) -> None:
        p = self.model.particles
        q = self.previous
        if q is None or len(q) != len(p):
            self.previous = p.copy()
            self.previous_time = self.model.time
            return
        for k, v in p.arrays().items():
            np.copyto(getattr(q, k), v)
        self.previous_time = self.model.time

    def _next_dt(self) -> float:
        m = self.model
        dt = self.dt if self.dt is not None else m.stable_dt()
        if not (dt > 0 and math.isfinite(dt)) or dt < m.time_params.dt_min:
            raise BlowUpError(f"numerical blow-up at step {m.iteration}, t = {m.time:.6g} s: "
                              f"time step collapsed to {dt:.3g} s (limits {m.dt_limits})",
                              m.iteration, m.time)
        target = self.stop_time
        for c in self.callbacks:
            target = min(target, c.schedule.next_time(m.time))
        remaining = target - m.time
        if remaining <= dt * (1 + 1e-9):
            dt = remaining
        elif remaining < 2 * dt:
            dt = 0.5 * remaining  # two equal steps instead of one full and a sliver
        return dt

    def _fire(self):
        for c in self.callbacks:
            if c.schedule.due(self.model):
                c.func(self)

    def run(self) -> "Simulation":
        m = self.model
        self.check()
        start = _time.perf_counter()
        self._run_start = start
        progress = None
        if self.progress:
            progress = _Progress(m.time, self.stop_time)
        try:
            self._fire()
            while True:
                if m.time >= self.stop_time - 1e-12:
                    self.stop_reason = "stop_time"
                    break
                if self.stop_iteration is not None and m.iteration >= self.stop_iteration:
                    self.stop_reason = "stop_iteration"
                    break
                if _time.perf_counter() - start >= self.wall_time_limit:
                    self.stop_reason = "wall_time_limit"
                    break
                if self.stop_requested:
                    self.stop_reason = "signal"
                    break
                dt = self._next_dt()
                if self.keep_previous:
                    self._remember()
                m.step(dt)
                self.dt_history.append(dt)
                if self.check_every and m.iteration % self.check_every == 0:
                    self.check()
                self._fire()
                if progress is not None:
                    progress.update(m.time, m.iteration)
            self.check()
        finally:
            self.wall_time += _time.perf_counter() - start
            self._run_start = None
            if progress is not None:
                progress.close()
            for c in self.callbacks:
                if c.finalize is not None:
                    c.finalize(self)
        return self


class _Progress:
    """A rich progress bar: simulated time, steps/s and ETA."""

    def __init__(self, t0: float, t1: float):
        from rich.progress import (BarColumn, Progress, TextColumn, TimeElapsedColumn,
                                   TimeRemainingColumn)
        self.p = Progress(TextColumn("t = {task.fields[t]:.4f} / {task.total:.4g} s"), BarColumn(),
                          TextColumn("{task.fields[rate]:.0f} steps/s"), TimeElapsedColumn(),
                          TextColumn("ETA"), TimeRemainingColumn(), transient=False)
        self.p.start()
        self.task = self.p.add_task("run", total=t1, completed=t0, t=t0, rate=0.0)
        self.t_wall = _time.perf_counter()
        self.it0 = None
        self.last = 0.0

    def update(self, t: float, it: int):
        now = _time.perf_counter()
        if self.it0 is None:
            self.it0, self.t_wall = it, now
        if now - self.last < 0.2:
            return
        self.last = now
        rate = (it - self.it0) / max(now - self.t_wall, 1e-9)
        self.p.update(self.task, completed=t, t=t, rate=rate)

    def close(self):
        self.p.stop()
