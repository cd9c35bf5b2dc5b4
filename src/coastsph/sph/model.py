"""The model: particle state plus one ``step(dt)``.

One step of the Monaghan (1989) predictor-corrector, in the form used by SPHysics:

    sort particles by cell if one drifted too far, apply the density filter every N steps
    (or, with ``physics.filter_interval``, at the end of each step that crosses a multiple of
    that many seconds),
    F^n      = forces(state^n)
    state*   = state^n + dt/2 F^n                     (predictor, t + dt/2)
    F*       = forces(state*)
    state^n+1/2 = state^n + dt/2 F*;  state^n+1 = 2 state^n+1/2 - state^n = state^n + dt F*

so each step makes two force evaluations.  With ``time.scheme = "verlet"`` a step makes one:
the Verlet scheme of Gomez-Gesteira et al. (2012) as DualSPHysics has it (:func:`_verlet`),
u and rho leaping over two steps from the step before's values, with the Euler-like step every
``time.verlet_steps`` steps.  Positions move with the XSPH velocity (Eq. 11);
with ``physics.shifting`` the fluid particles are then shifted (:mod:`coastsph.sph.shifting`).
Fixed boundary particles keep their position and evolve density by Eq. 12 (dynamic boundary
particles, Crespo et al. 2007); their density is not allowed below rho0 (as in DualSPHysics,
which keeps walls from attracting fluid).  Moving boundary particles take position and velocity
from their group's motion function at each stage.

The model holds physics only: no file, no schedule, no progress bar (those live in
:mod:`coastsph.simulation`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numba import njit, prange

from .eos import pressures, pressures_and_reciprocals, tait_b
from .filters import density_filter
from .interaction import (CellList, Options, ParticleArrays, PressureArrays, Rates, Stress,
                          build_interaction, physics_params, timestep_limits)
from .neighbours import CELLS_PER_RADIUS, Grid, sort_by_cell
from .settings import PhysicsParams, TimeParams, sound_speed
from .openbc import EXCHANGE_EVERY
from .particles import BUFFER, FIXED, FLUID, MOVING, Particles
from .xsph_density import add_transport_continuity

SKIN = 0.1  # extra cell width, in units of h: one cell sort serves until a particle drifts SKIN h/2


@dataclass
class Domain:
    """Box (m) that particles must stay in; the cell grid covers it."""

    xmin: float
    xmax: float
    zmin: float
    zmax: float


class State(NamedTuple):
    """The fields a step integrates: positions x, z (m), velocities u, w (m/s) and density rho
    (kg/m^3) per particle."""

    x: np.ndarray
    z: np.ndarray
    u: np.ndarray
    w: np.ndarray
    rho: np.ndarray

    @classmethod
    def of(cls, p) -> "State":
        """The arrays of a :class:`coastsph.sph.particles.Particles`."""
        return cls(p.x, p.z, p.u, p.w, p.rho)


def _rates(F) -> Rates:
    """The :class:`Rates` group of the arrays of a :class:`Forces`."""
    return Rates(F.ax, F.az, F.drho, F.vx, F.vz, F.visc_max)


@njit(parallel=True, cache=True)
def _advance(s0, kind, rates, dt, rho_ref, s):
    """state ``s`` = state ``s0`` + dt * F for fluid (:class:`State` both; F from ``rates``,
    :class:`Rates`: the XSPH velocity vx, vz, the accelerations ax, az and drho; ``dt`` in s);
    boundary: density only, clamped at ``rho_ref`` (rho0, kg/m^3).  ``s`` may be ``s0``."""
    # parallel loop: arrays taken from the groups by attribute (see GROUPS_IN_PARALLEL in
    # coastsph.sph.interaction)
    x0 = s0.x
    z0 = s0.z
    u0 = s0.u
    w0 = s0.w
    rho0_ = s0.rho
    vx = rates.vx
    vz = rates.vz
    ax = rates.ax
    az = rates.az
    drho = rates.drho
    x = s.x
    z = s.z
    u = s.u
    w = s.w
    rho = s.rho
    for i in prange(x0.shape[0]):
        if kind[i] == FLUID:
            x[i] = x0[i] + dt * vx[i]
            z[i] = z0[i] + dt * vz[i]
            u[i] = u0[i] + dt * ax[i]
            w[i] = w0[i] + dt * az[i]
            rho[i] = rho0_[i] + dt * drho[i]
        else:
            x[i] = x0[i]
            z[i] = z0[i]
            u[i] = u0[i]
            w[i] = w0[i]
            r = rho0_[i] + dt * drho[i]
            rho[i] = r if r > rho_ref else rho_ref


@njit(cache=True)
def _max_displacement2(x0, z0, x1, z1):
    """Largest squared displacement (m^2).  Serial on purpose: a few tens of microseconds at
    40k particles, less than what a parallel region costs to start and join when the cores are
    shared (coastsph.sph.threads)."""
    m = 0.0
    for i in range(x0.shape[0]):
        dx = x1[i] - x0[i]
        dz = z1[i] - z0[i]
        d = dx * dx + dz * dz
        if d > m:
            m = d
    return m


@njit(parallel=True, cache=True)
def _verlet(s, prev, kind, rates, dt, euler, rho_ref):
    """One Verlet step (Gomez-Gesteira et al. 2012, as DualSPHysics) of state ``s``
    (:class:`State`) with the rates F, D of ``rates`` (:class:`Rates`; ``dt`` in s):
    r^n+1 = r^n + dt v^n + dt^2/2 F^n (v: the XSPH velocity), and
    u^n+1 = u^n-1 + 2 dt F^n, rho^n+1 = rho^n-1 + 2 dt D^n, or with ``euler``
    u^n+1 = u^n + dt F^n, rho^n+1 = rho^n + dt D^n.  ``prev`` (:class:`State`; its u, w, rho
    are used, x and z are not) holds the values of the step before and receives those of this
    one.  Boundary particles: density only, clamped at ``rho_ref`` (rho0, kg/m^3)."""
    # parallel loop: arrays taken from the groups by attribute (see GROUPS_IN_PARALLEL in
    # coastsph.sph.interaction)
    x = s.x
    z = s.z
    u = s.u
    w = s.w
    rho = s.rho
    um = prev.u
    wm = prev.w
    rhom = prev.rho
    vx = rates.vx
    vz = rates.vz
    ax = rates.ax
    az = rates.az
    drho = rates.drho
    hdt2 = 0.5 * dt * dt
    for i in prange(x.shape[0]):
        rn = rho[i]
        if kind[i] == FLUID:
            un = u[i]
            wn = w[i]
            x[i] = x[i] + dt * vx[i] + hdt2 * ax[i]
            z[i] = z[i] + dt * vz[i] + hdt2 * az[i]
            if euler:
                u[i] = un + dt * ax[i]
                w[i] = wn + dt * az[i]
                rho[i] = rn + dt * drho[i]
            else:
                u[i] = um[i] + 2.0 * dt * ax[i]
                w[i] = wm[i] + 2.0 * dt * az[i]
                rho[i] = rhom[i] + 2.0 * dt * drho[i]
            um[i] = un
            wm[i] = wn
        else:
            r = rn + dt * drho[i] if euler else rhom[i] + 2.0 * dt * drho[i]
            rho[i] = r if r > rho_ref else rho_ref
            um[i] = u[i]
            wm[i] = w[i]
        rhom[i] = rn


@dataclass
class Forces:
    ax: np.ndarray
    az: np.ndarray
    drho: np.ndarray
    vx: np.ndarray
    vz: np.ndarray
    visc_max: np.ndarray
    p: np.ndarray
    txx: np.ndarray
    txz: np.ndarray
    tzz: np.ndarray
    nut: np.ndarray
    pr2: np.ndarray
    irho2: np.ndarray

    @classmethod
    def zeros(cls, n: int) -> "Forces":
        return cls(*(np.zeros(n) for _ in range(13)))


@dataclass
class Model:
    """WCSPH-LES state and physics.

    Parameters: ``particles``; ``physics`` (:class:`PhysicsParams`); ``spacing`` (m, the initial
    particle spacing Delta); ``depth`` (m, h0 for the speed of sound); ``domain`` (m);
    ``motions`` maps a moving group id to a :class:`coastsph.sph.motion.Motion` (wave makers:
    :mod:`coastsph.wavemakers`).
    """

    particles: Particles
    physics: PhysicsParams
    spacing: float
    depth: float
    domain: Domain
    motions: dict = field(default_factory=dict)
    time_params: TimeParams = field(default_factory=TimeParams)
    time: float = 0.0
    iteration: int = 0

    def __post_init__(self):
        ph = self.physics
        self.h = ph.h_factor * self.spacing
        self.c0 = sound_speed(ph, self.depth)
        self.B = tait_b(self.c0, ph.rho0, ph.gamma)
        self.prm = physics_params(ph, self.h, self.c0, self.spacing)
        self.options = Options.from_physics(ph)
        self.interaction = build_interaction(self.options)
        self._lagged = self.options.lagged
        d = self.domain
        self.grid = Grid.covering(d.xmin, d.xmax, d.zmin, d.zmax,
                                  (2.0 + SKIN) * self.h / CELLS_PER_RADIUS)
        self.allocate_work_arrays()
        self.dt_limits = (math.inf, math.inf, math.inf)
        self.filter_applications = 0
        self.removed = 0
        self.no_penetration_corrections = 0   # fluid velocities into a wall removed (mDBC)
        self.sorts = 0                   # cell sorts so far (diagnostic)
        self.dampers: list = []          # damping zones (coastsph.sph.damping), applied after each step
        self.removed_x: list = []        # x (m) of removed fluid, one array per removal
        self.removed_volume: list = []   # their volumes per metre width (m^3/m)
        self.density_removals: list = []  # (step, time, count, x, z, rho) per removal of fluid
                                          # for its density (RhopOut)
        self._motion_times: dict = {}
        self.open_boundaries: list = []  # open ends (coastsph.sph.openbc), their buffers in the state
        self.apply_motions(self.particles, self.time)

    # ------------------------------------------------------------------ helpers
    def allocate_work_arrays(self):
        """(Re)allocate the force, work and half-step arrays for the current particle count
        (after particles were removed or a checkpoint restored); the cells are sorted anew."""
        n = len(self.particles)
        self.F = Forces.zeros(n)
        self._tau_next = Stress.zeros(n)      # the lagged SPS pass's output
        self.half = self.particles.copy()
        self._share_static()
        self._rho_tmp = np.zeros(n)
        if self.physics.shifting != "none" and self.physics.shifting_continuity:
            self._transport = (np.zeros(n), np.zeros(n))     # half of each shift, x and z (m)
        if self.physics.boundary == "mdbc":
            self._mdbc_state = np.zeros(n)   # per wall particle: 1 wet (first order when
            # extrapolated), 0.5 Shepard (extrapolated only), 0 dry
            # the velocities the force pass sees under mDBC: continuity's, the viscous terms'
            from .mdbc import WallVelocities
            self._mdbc_vel = WallVelocities(*np.zeros((4, n)))
        if self.physics.shifting != "none":
            from .shifting import ShiftArrays
            self._shift = ShiftArrays(np.zeros(n), np.zeros(n), np.zeros(n))   # sx, sz (m), div r
        self._verlet_euler = True  # Verlet: the next step is the Euler-like one (no step before)
        self.sort_x = None        # positions (m) at the last cell sort; None: sort before use
        self.sort_z = None

    STATIC = ("mass", "kind", "group", "xref", "zref", "gx", "gz")

    def _share_static(self):
        """The half-step state shares the fields a step never changes (mass, kind, group, rest
        positions, ghost offsets) with the state: 45 bytes per particle less."""
        for k in self.STATIC:
            setattr(self.half, k, getattr(self.particles, k))

    @property
    def n(self) -> int:
        return len(self.particles)

    def _sort(self, *extra: Particles, by: Particles | None = None):
        """Sort the state (and ``extra`` states, and the lagged SPS stress) by the cells of
        ``by`` (default: the current state)."""
        p = self.particles
        src = p if by is None else by
        order, cs = sort_by_cell(src.x, src.z, self.grid)
        if not np.all(order[1:] > order[:-1]):
            p.permute(order)
            for e in extra:
                if e is self.half:
                    for k in ("x", "z", "u", "w", "rho"):
                        setattr(e, k, np.ascontiguousarray(getattr(e, k)[order]))
                else:
                    e.permute(order)
            self._share_static()
            if self._lagged:
                F = self.F
                F.txx, F.txz, F.tzz, F.nut = (np.ascontiguousarray(a[order])
                                              for a in (F.txx, F.txz, F.tzz, F.nut))
        self.sort_x = src.x.copy()
        self.sort_z = src.z.copy()
        self.set_cells(cs)
        self.sorts += 1

    def set_cells(self, cell_start: np.ndarray) -> None:
        """The cell lists of the sort just made (``sort_x``, ``sort_z`` and the state's order):
        ``cell_start``, and the force pass's :class:`CellList` with its dry-wall flags."""
        self.cell_start = cell_start
        self.cells = CellList.of(cell_start, self.grid, self.sort_z, self.particles.kind)

    def _stale(self, s: Particles) -> bool:
        """True if a particle of state ``s`` drifted more than SKIN h / 2 from where it was at
        the last sort: then the cell lists may miss a pair (the cells are 2h + SKIN h wide and
        both members of a pair may have drifted)."""
        if self.sort_x is None or self.sort_x.shape[0] != s.x.shape[0]:
            return True
        d = 0.5 * SKIN * self.h
        return _max_displacement2(self.sort_x, self.sort_z, s.x, s.z) > d * d

    def apply_motions(self, p: Particles, t: float):
        """Put the moving boundary particles of state ``p`` where their motions have them at
        time ``t`` (s), with their velocities."""
        self._motion_times[id(p)] = t     # (the wall accelerations' time for this state)
        for gid, motion in self.motions.items():
            sel = np.nonzero((p.kind == MOVING) & (p.group == gid))[0]
            if sel.size == 0:
                continue
            x, z, u, w = motion.state(t, p.xref[sel], p.zref[sel])
            p.x[sel] = x
            p.z[sel] = z
            p.u[sel] = u
            p.w[sel] = w

    def pressure(self, rho: np.ndarray | None = None) -> np.ndarray:
        """Tait pressure (Pa) of the current (or given) densities."""
        rho = self.particles.rho if rho is None else rho
        out = np.empty_like(rho)
        pressures(rho, self.B, self.physics.rho0, self.physics.gamma, out)
        return out

    def compute_forces(self, s: Particles) -> Forces:
        """One force evaluation on state ``s`` (sorted like the cell lists)."""
        F = self.F
        ph = self.physics
        pa = ParticleArrays.of(s)
        if ph.boundary == "mdbc":
            ue, we, uv, wv = self.apply_mdbc(s)
            pa = pa._replace(u=ue, w=we, uv=uv, wv=wv)
        pressures_and_reciprocals(s.rho, self.B, ph.rho0, ph.gamma, F.p, F.pr2, F.irho2)
        pres = PressureArrays(F.p, F.pr2, F.irho2)
        cells = self.cells
        rates = _rates(F)
        tau = Stress(F.txx, F.txz, F.tzz, F.nut)
        if self._lagged:
            # SPS stress from the velocity gradient of the previous force evaluation, the new
            # gradient gathered in the same neighbour walk (one walk per evaluation)
            nt = self._tau_next
            self.interaction.force_pass(pa, pres, tau, cells, self.prm, rates, nt)
            self._tau_next = tau
            F.txx, F.txz, F.tzz, F.nut = nt
            return F
        if ph.sps:
            self.interaction.sps_pass(pa, cells, self.prm, tau)
        self.interaction.force_pass(pa, pres, tau, cells, self.prm, rates, tau)
        return F

    def _add_transport(self, s: Particles, du, dw, out) -> None:
        """out += the share of continuity of the motion (du, dw) continuity did not see
        (:func:`coastsph.sph.xsph_density.add_transport_continuity`)."""
        add_transport_continuity(s.x, s.z, du, dw, s.mass, s.kind, self.cells, self.h, out)

    def apply_density_filter(self):
        p = self.particles
        g = self.grid
        density_filter(p.x, p.z, p.rho, p.mass, p.kind, self.cell_start, g.xmin, g.zmin, g.cell,
                       g.ncx, g.ncz, self.h, self.physics.density_filter == "mls", self._rho_tmp)
        p.rho, self._rho_tmp = self._rho_tmp, p.rho
        self.filter_applications += 1

    def apply_mdbc(self, s: Particles):
        """Boundary densities of state ``s`` from the fluid at their ghost nodes
        (:mod:`coastsph.sph.mdbc`); ``s`` sorted like the cell lists.  Returns the velocities the
        force pass uses in continuity and in the viscous terms, a
        :class:`coastsph.sph.mdbc.WallVelocities` (u, w, uv, wv: the fluid's own; the walls'
        see :mod:`coastsph.sph.mdbc`)."""
        from .mdbc import mdbc_update
        if s is self.particles and self._stale(s):
            self._sort(self.half)
        ph = self.physics
        vel = self._mdbc_vel
        slip = {"no-slip": 0, "free-slip": 1, "wall": 2}[ph.wall_slip]
        if ph.wall_pressure == "carried":
            from .mdbc import WallLoad, carried_update
            ax, az = self.wall_accelerations(s)
            carried_update(ParticleArrays.of(s), s.group, s.gx, s.gz, self.cells, self.h,
                           WallLoad(self.B, ph.rho0, ph.gamma, ph.gravity, ax, az,
                                    self.c0 if ph.wall_riemann else 0.0), slip,
                           self._mdbc_state, vel, ph.wall_continuity == "wall")
            return vel
        mdbc_update(ParticleArrays.of(s), s.gx, s.gz, self.cells, self.h, ph.rho0, slip,
                    self._mdbc_state, vel, ph.wall_continuity == "wall")
        return vel

    WALL_ACC_STEP = 1e-4   # s: the half-interval of the wall acceleration's central difference

    def wall_accelerations(self, s: Particles):
        """Each group's wall acceleration (m/s^2) at the time of state ``s`` (``self.time``,
        or the half step's), as two arrays indexed by group: zero for fixed walls; for a moving
        group the central difference of its motion's velocity over +-WALL_ACC_STEP (motions
        give positions and velocities only)."""
        ng = int(s.group.max()) + 1 if s.group.size else 1
        ax = np.zeros(ng)
        az = np.zeros(ng)
        if not self.motions:
            return ax, az
        t = self._motion_times.get(id(s), self.time)
        e = self.WALL_ACC_STEP
        for gid, motion in self.motions.items():
            if gid >= ng:
                continue
            sel = np.nonzero(s.group == gid)[0][:1]
            if sel.size == 0:
                continue
            _, _, u1, w1 = motion.state(t + e, s.xref[sel], s.zref[sel])
            _, _, u0, w0 = motion.state(max(t - e, 0.0), s.xref[sel], s.zref[sel])
            dt = t + e - max(t - e, 0.0)
            ax[gid] = (u1[0] - u0[0]) / dt
            az[gid] = (w1[0] - w0[0]) / dt
        return ax, az

    def apply_shifting(self, dt: float, prev=None) -> None:
        """Shift the fluid particles (:mod:`coastsph.sph.shifting`) with the velocities of the
        step just taken.  With ``physics.shifting_continuity`` the density change the shift
        makes goes to the Verlet state of the step before (``prev``) too, so that both of the
        leapfrog's interleaved densities carry it."""
        from .shifting import apply_shifts, shifts
        p = self.particles
        if self._stale(p):
            self._sort(self.half)
        ph = self.physics
        sx, sz = self._shift.sx, self._shift.sz
        shifts(ParticleArrays.of(p), self.cells, self.h, self.spacing,
               ph.shifting_coefficient * dt, ph.shifting_surface, self._shift)
        if not ph.shifting_continuity:
            apply_shifts(p.x, p.z, sx, sz)
            return
        # the shift's share of continuity (coastsph.sph.xsph_density), its gradient halfway
        half_x, half_z = self._transport
        np.multiply(sx, 0.5, out=half_x)
        np.multiply(sz, 0.5, out=half_z)
        apply_shifts(p.x, p.z, half_x, half_z)
        d = self._rho_tmp                      # scratch here (the filter's output otherwise)
        d[:] = 0.0
        self._add_transport(p, sx, sz, d)
        p.rho += d
        if prev is not None:
            prev.rho += d
        apply_shifts(p.x, p.z, half_x, half_z)

    def apply_no_penetration(self, prev=None) -> None:
        """Remove the velocity into a wall of fluid that came closer to it than half its rest
        distance (:func:`coastsph.sph.nopenetration.stop_approach`); ``prev``: the Verlet state
        of the step before, whose velocities follow."""
        from .nopenetration import stop_approach
        p = self.particles
        if self._stale(p):
            self._sort(self.half)
        q = p if prev is None else prev
        self.no_penetration_corrections += stop_approach(p.x, p.z, p.u, p.w, p.kind, p.gx, p.gz,
                                                         self.cells, self.spacing, q.u, q.w)

    # ------------------------------------------------------------------ the step
    def step(self, dt: float) -> None:
        """Advance the state by ``dt`` seconds: two force evaluations (predictor-corrector) or
        one (``time.scheme = "verlet"``).  The particles are re-sorted by cell only when one has
        drifted more than SKIN h / 2 since the last sort (every few steps in a moving flow,
        seldom in still water)."""
        if self.open_boundaries and self.iteration % EXCHANGE_EVERY == 0:
            self.exchange_open_boundaries()
        if self.time_params.scheme == "verlet":
            self._step_verlet(dt)
        else:
            self._step_pc(dt)

    def _filter_by_steps(self) -> None:
        ph = self.physics
        if ph.density_filter != "none" and ph.filter_interval is None and ph.filter_every > 0 \
                and self.iteration > 0 and self.iteration % ph.filter_every == 0:
            self.apply_density_filter()

    def _step_pc(self, dt: float) -> None:
        p = self.particles
        half = self.half
        if self._stale(p):
            self._sort(half)
        ph = self.physics
        self._filter_by_steps()
        t0 = self.time
        F = self.compute_forces(p)
        _advance(State.of(p), p.kind, _rates(F), 0.5 * dt, ph.rho0, State.of(half))
        for ob in self.open_boundaries:
            ob.impose(p, p, half, 0.5 * dt, self.time + 0.5 * dt)
        self.apply_motions(half, self.time + 0.5 * dt)
        if self._stale(half):
            # a particle moved too far for the cell lists: re-sort on state*
            self._sort(half, by=half)
        F = self.compute_forces(half)
        s = State.of(p)
        _advance(s, p.kind, _rates(F), dt, ph.rho0, s)
        for ob in self.open_boundaries:
            ob.impose(p, half, p, dt, self.time + dt)
        self._finish_step(t0, dt, F, half.rho, None)

    def _step_verlet(self, dt: float) -> None:
        """Verlet (:func:`_verlet`); ``self.half`` holds the velocities and densities of the
        step before.  The Euler-like step is taken every ``time.verlet_steps`` steps, at the
        first step, and after anything that changed the state outside the leap (a density
        filter, removed particles, a checkpoint from the other scheme)."""
        p = self.particles
        prev = self.half
        if self._stale(p):
            self._sort(prev)
        ph = self.physics
        filters = self.filter_applications
        self._filter_by_steps()
        t0 = self.time
        F = self.compute_forces(p)
        euler = (self._verlet_euler or self.filter_applications != filters
                 or self.iteration % self.time_params.verlet_steps == 0)
        _verlet(State.of(p), State.of(prev), p.kind, _rates(F), dt, euler, ph.rho0)
        for ob in self.open_boundaries:
            ob.impose(p, p, p, dt, self.time + dt)
        self._verlet_euler = False
        self._finish_step(t0, dt, F, p.rho, prev)

    def _finish_step(self, t0: float, dt: float, F, rho_dt, prev) -> None:
        """What follows the integration: time, shifting, damping, motions, the time-step
        limits and the interval density filter.  ``prev``: the Verlet state of the step before
        (its velocities are damped too), or None."""
        p = self.particles
        half = self.half
        ph = self.physics
        self.time += dt
        self.iteration += 1
        if ph.shifting != "none":
            self.apply_shifting(dt, prev)
        for d in self.dampers:
            d.apply(p, dt, prev)
        for mo in self.motions.values():
            mo.after_step(self, dt)
        self.apply_motions(p, self.time)
        if ph.boundary == "mdbc" and ph.no_penetration:
            self.apply_no_penetration(prev)
        for ob in self.open_boundaries:
            ob.measure(p, self.time)
        dtf, dtcv = timestep_limits(F.ax, F.az, F.visc_max, rho_dt, p.kind, self.h, self.c0,
                                    ph.rho0, ph.gamma)
        nut_max = float(F.nut.max()) if ph.sps and self.n else 0.0
        dtv = self.h * self.h / (ph.nu0 + nut_max) if (ph.nu0 + nut_max) > 0 else math.inf
        self.dt_limits = (dtf, dtcv, dtv)
        iv = ph.filter_interval
        if ph.density_filter != "none" and iv is not None \
                and math.floor(self.time / iv + 1e-9) > math.floor(t0 / iv + 1e-9):
            # the step crossed a multiple of the filter interval (s): filter now, at the end of
            # the step, where the step-count rule filters at the start of the next one
            if self._stale(p):
                self._sort(half)
            self.apply_density_filter()
            self._verlet_euler = True

    def stable_dt(self) -> float:
        """Adaptive dt from the last step's forces: cfl * min(dt_f, dt_cv) and 0.125 h^2/nu."""
        tp = self.time_params
        dtf, dtcv, dtv = self.dt_limits
        if not math.isfinite(min(dtf, dtcv)):
            dtcv = self.h / self.c0
        return min(tp.cfl * min(dtf, dtcv), 0.125 * dtv)

    def exchange_open_boundaries(self) -> None:
        """Move mass across the open faces (:meth:`coastsph.sph.openbc.OpenBoundary.exchange`)
        and sort the cells; the per-particle arrays follow the new count."""
        p = self.particles
        keep = np.ones(len(p), bool)
        new = [b for ob in self.open_boundaries
               if (b := ob.exchange(p, keep, self.time)) is not None]
        if new or not keep.all():
            self._resize(keep, new)
        self._sort(self.half)

    def _resize(self, keep: np.ndarray, new: list) -> None:
        """Keep the particles where ``keep`` is true and append the ``new`` ones (a list of
        :class:`Particles`), in that order; the lagged SPS stress and the Verlet state of the
        step before follow (zero and the particles' own values for the new ones)."""
        idx = np.nonzero(keep)[0]
        p = self.particles
        k = sum(len(b) for b in new)
        F = self.F
        tau = [np.concatenate([a[idx], np.zeros(k)]) for a in (F.txx, F.txz, F.tzz, F.nut)]
        half = self.half
        prev = [np.concatenate([getattr(half, f)[idx], *(getattr(b, f) for b in new)])
                for f in ("u", "w", "rho")]
        euler = self._verlet_euler
        grown = Particles(**{f: np.concatenate([v[idx], *(getattr(b, f) for b in new)])
                             for f, v in p.arrays().items()})
        for f, v in grown.arrays().items():
            setattr(p, f, v)       # the same object: whatever holds the state keeps it
        self.allocate_work_arrays()
        self.F.txx, self.F.txz, self.F.tzz, self.F.nut = tau
        self.half.u, self.half.w, self.half.rho = prev
        self._verlet_euler = euler

    def remove_particles(self, mask: np.ndarray) -> int:
        """Remove the particles where ``mask`` is true (fluid that left the domain); returns the
        count.  Work arrays are reallocated; the lagged SPS stress of the survivors is kept."""
        keep = np.nonzero(~mask)[0]
        k = len(self.particles) - keep.size
        if k == 0:
            return 0
        tau = [a[keep] for a in (self.F.txx, self.F.txz, self.F.tzz, self.F.nut)]
        p = self.particles
        gone = mask & (p.kind == FLUID)
        self.removed_x.append(p.x[gone].copy())
        self.removed_volume.append(p.mass[gone] / p.rho[gone])
        self.particles.permute(keep)
        self.allocate_work_arrays()
        self.F.txx, self.F.txz, self.F.tzz, self.F.nut = tau
        self.removed += k
        return k

    # ------------------------------------------------------------------ diagnostics
    @property
    def removed_density(self) -> int:
        """Fluid particles removed so far for their density (part of ``removed``)."""
        return sum(r[2] for r in self.density_removals)

    def fluid_mass(self) -> float:
        p = self.particles
        return float(p.mass[p.kind == FLUID].sum())

    def summary(self) -> dict:
        p = self.particles
        return {
            "fluid": p.count(FLUID), "fixed": p.count(FIXED), "moving": p.count(MOVING),
            "buffer": p.count(BUFFER),
            "h": self.h, "c0": self.c0, "B": self.B,
        }
