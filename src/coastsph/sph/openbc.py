"""Open boundaries: a buffer zone of particles beyond a flume end whose velocity comes from
wave theory, so that waves enter (an inlet) or leave (an outlet) without a paddle or a beach.

The buffer is ``layers`` spacings wide (at least the kernel's 2h, so that the fluid next to
the face has full support), outside the face at ``x_face``; ``inward`` is +1 for the seaward
end (the domain at x > x_face) and -1 for the landward end.  Its particles (kind ``BUFFER``)
are neighbours of the fluid like wall particles: the fluid sees their pressure and their
velocity (continuity, viscosity), they take no force themselves.  After every stage of a step
each buffer particle is moved with its own velocity and given:

- the velocity u = u_I(x, z, t) - inward e(s, t) f(z), w = w_I(x, z, t): the incident
  wave's (:mod:`coastsph.waves.incident`; zero at an outlet without one) plus a correction that
  lets the waves coming from the domain out.  e is the elevation of the waves leaving through
  the face where the particle is, and f(z) the linear velocity profile of a wave of elevation 1
  at the peak frequency, w cosh k(z + d) / sinh kd (or the shallow-water sqrt(g/d) without a
  frequency): the leaving wave's own velocity, so that it passes the face as if the flume went
  on (the absorbing condition of Schaffer & Klopman 2000 applied at an open face, as
  Verbrugghe et al. 2019 do in DualSPHysics, there with the shallow-water form);
- the density of the hydrostatic pressure under the surface there, level + eta_I + e,
  rho0 (1 + rho0 g (level + eta_I + e - z) / B)^(1/gamma) (Tait inverted).

e comes from the measured surface: e_m = eta_m - <eta_I>, the measured elevation less the
incident wave's averaged over the same window, is the leaving waves' elevation at the window's
centre s_c; a leaving wave reaches the point at s (< s_c) (s_c - s)/c later, so
e(s, t) = e_m(t) - (s_c - s) / c de_m/dt with c the peak wave's celerity (sqrt(g d) without
one).  Taking the incident elevation at the face instead of over the window, or e_m itself at
the buffer, puts the correction k s_c out of phase (0.28 rad for kd = 1 at 0.02 m spacing) and
sends back about a tenth of the wave.

Mass crosses the face at the exchanges (:meth:`OpenBoundary.exchange`), every
``EXCHANGE_EVERY`` steps, each followed by a cell sort: a buffer particle that crossed into the
domain becomes fluid, fluid that crossed out becomes buffer, buffer particles beyond the
buffer's far end or a quarter spacing above the measured surface are removed, and a particle
is created at each point of the buffer's lattice (the initial lattice: ``layers`` columns, rows
from the bed up to a quarter spacing below the measured surface) that has no particle within
0.85 spacing.  The exchange is serial and in a fixed order, so a run does not depend on the
thread count, and a resumed run makes the same exchanges at the same steps.

The surface eta_m is measured after each step as the volume of the fluid within 4h of the
face, weighted by sin^2(pi s / 4h) of the distance s from the face, over the weight's
integral, less the still depth: smooth in time as particles move (a column's top particle
would jump by a spacing), so that its rate of change is smooth too.

Buffer particles stand for water outside the flume: they are not counted as fluid by probes,
outputs or the mass balance; what crosses the face is counted in ``volume_in`` and
``volume_out`` (m^3 per metre width).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .particles import BUFFER, FLUID, Particles

#: steps between two exchanges of particles across the open faces
EXCHANGE_EVERY = 10
#: a lattice point of the buffer gets a new particle when none is nearer than this (spacings)
FILL_DISTANCE = 0.85


@dataclass
class OpenBoundary:
    """One open face (see the module).  ``x_face`` (m); ``inward`` +1 or -1; ``layers`` the
    buffer's width in spacings; ``spacing``, ``z_bed`` (the bed under the buffer) and
    ``level`` (the still-water level the particles represent) in m; ``wave`` the incident
    wave (:class:`coastsph.waves.incident.IncidentWave`) or None; ``absorb``: apply the
    correction; ``omega_k``: (w, k) of the correction's profile, or None for the shallow-water
    form; ``rho0`` (kg/m^3), ``B`` (Pa), ``gamma``, ``g`` (m/s^2) of the equation of state."""

    name: str
    x_face: float
    inward: int
    layers: int
    spacing: float
    z_bed: float
    level: float
    rho0: float
    B: float
    gamma: float
    g: float
    wave: object = None
    absorb: bool = True
    omega_k: tuple | None = None
    reach: float = 0.0          # m, the measuring window: 4h (set by the model)
    eta_m: float = 0.0          # m, the measured elevation (window mean)
    e_m: float = 0.0            # m, of it the waves leaving (the incident's window mean less)
    de_dt: float = 0.0          # m/s, its rate of change
    t_m: float = -1.0           # s, when it was measured (< 0: not yet)
    volume_in: float = 0.0
    volume_out: float = 0.0
    created: int = 0
    removed: int = 0

    def __post_init__(self):
        dx = self.spacing
        self.depth = self.level - self.z_bed
        self.width = self.layers * dx
        self.mass = self.rho0 * dx * dx
        # the buffer lattice's points: s (the signed distance into the domain, < 0) and z
        self._s = -(np.arange(self.layers) + 0.5) * dx
        top = self.level + 0.5 * self.depth + 2.0 * dx     # rows up to well above any crest
        self._rows = self.z_bed + (np.arange(max(1, int(math.ceil((top - self.z_bed) / dx))))
                                   + 0.5) * dx

    # -------------------------------------------------------------- geometry
    def s_of(self, x: np.ndarray) -> np.ndarray:
        """Signed distance (m) into the domain from the face."""
        return self.inward * (np.asarray(x, float) - self.x_face)

    def initial_particles(self) -> Particles:
        """The buffer at rest: its lattice below the still-water level, hydrostatic."""
        S = self.level
        s, z = np.meshgrid(self._s, self._rows[self._rows < S])
        x = self.x_face + self.inward * s.ravel()
        p = Particles.new(x, z.ravel(), BUFFER, group=0, mass=self.mass)
        p.rho[:] = self._density(p.z, S)
        return p

    def _density(self, z, surface: float) -> np.ndarray:
        pr = self.rho0 * self.g * np.maximum(surface - np.asarray(z, float), 0.0)
        return self.rho0 * (1.0 + pr / self.B) ** (1.0 / self.gamma)

    def near(self, x: np.ndarray) -> np.ndarray:
        """Mask of positions ``x`` (m) within this boundary's reach: from twice the buffer's
        width outside the face to one width inside it."""
        s = self.s_of(x)
        return (s > -2.0 * self.width) & (s < self.width)

    # -------------------------------------------------------------- the imposed state
    def profile(self, zr: np.ndarray) -> np.ndarray:
        """The correction's velocity (m/s) per metre of elevation error at heights ``zr`` (m)
        above the still-water level."""
        zz = np.clip(zr, -self.depth, 0.0) + self.depth
        if self.omega_k is None:
            return np.full(zz.shape, math.sqrt(self.g / self.depth))
        om, k = self.omega_k
        return om * np.cosh(k * zz) / math.sinh(k * self.depth)

    @property
    def celerity(self) -> float:
        """c (m/s) of the leaving waves: the peak wave's, or sqrt(g d)."""
        if self.omega_k is None:
            return math.sqrt(self.g * self.depth)
        return self.omega_k[0] / self.omega_k[1]

    def leaving(self, x) -> np.ndarray:
        """e (m): the elevation of the waves leaving through the face, at positions ``x``."""
        if not self.absorb:
            return np.zeros(np.shape(x))
        s = self.s_of(x)
        return self.e_m - (0.5 * self.reach - s) / self.celerity * self.de_dt

    def surface(self, t: float, x) -> np.ndarray:
        """The water surface z (m) at positions ``x`` in the buffer at time ``t``."""
        x = np.asarray(x, float)
        inc = self.wave.elevations(t, x) if self.wave is not None else 0.0
        return self.level + inc + self.leaving(x)

    def velocity(self, t: float, x: np.ndarray, z: np.ndarray):
        """(u, w) (m/s) imposed at positions ``x, z`` at time ``t``."""
        zr = z - self.level
        if self.wave is not None:
            u, w = self.wave.velocity(t, x, zr)
        else:
            u, w = np.zeros(x.shape), np.zeros(x.shape)
        if self.absorb:
            u = u - self.inward * self.leaving(x) * self.profile(zr)
        return u, w

    def impose(self, s0, vel, s, dt: float, t: float) -> None:
        """State ``s`` of the buffer particles after a stage of ``dt`` (s) ending at ``t``:
        positions of ``s0`` moved by the velocities of ``vel`` (states, sorted alike; any may be
        the same), then the imposed velocity and density at the new positions."""
        idx = np.nonzero(s0.kind == BUFFER)[0]
        idx = idx[self.near(s0.x[idx])]
        if idx.size == 0:
            return
        x = s0.x[idx] + dt * vel.u[idx]
        z = s0.z[idx] + dt * vel.w[idx]
        u, w = self.velocity(t, x, z)
        s.x[idx] = x
        s.z[idx] = z
        s.u[idx] = u
        s.w[idx] = w
        s.rho[idx] = self._density(z, self.surface(t, x))

    # -------------------------------------------------------------- measuring
    #: points of the window's quadrature (the incident wave's window mean)
    QUADRATURE = 16

    def window_incident(self, t: float) -> float:
        """The incident elevation (m) averaged over the measuring window with its weight."""
        if self.wave is None:
            return 0.0
        n = self.QUADRATURE
        s = (np.arange(n) + 0.5) / n * self.reach
        wgt = np.sin(math.pi * s / self.reach) ** 2
        eta = self.wave.elevations(t, self.x_face + self.inward * s)
        return float(np.dot(wgt, eta) / wgt.sum())

    def measure(self, p, t: float) -> None:
        """eta_m, e_m and its rate from the fluid within ``reach`` (4h) of the face at time
        ``t`` (s) (see the module)."""
        reach = self.reach
        s = self.s_of(p.x)
        sel = np.nonzero((p.kind == FLUID) & (s > 0.0) & (s < reach))[0]
        if sel.size == 0:
            return
        wgt = np.sin(math.pi * s[sel] / reach) ** 2
        vol = float(np.dot(p.mass[sel] / p.rho[sel], wgt))
        self.eta_m = vol / (0.5 * reach) - self.depth
        e = self.eta_m - self.window_incident(t)
        if 0.0 <= self.t_m < t:
            self.de_dt = (e - self.e_m) / (t - self.t_m)
        self.e_m = e
        self.t_m = t

    # -------------------------------------------------------------- the exchange
    def exchange(self, p, keep: np.ndarray, time: float) -> Particles | None:
        """Convert, mark for removal (``keep`` set False) and create buffer particles of
        state ``p`` at ``time`` (s) (see the module); returns the new particles, or None."""
        dx = self.spacing
        s = self.s_of(p.x)
        buf = p.kind == BUFFER
        near = self.near(p.x)
        # buffer that crossed into the domain: fluid from now on
        into = np.nonzero(buf & near & (s >= 0.0))[0]
        if into.size:
            p.kind[into] = FLUID
            self.volume_in += float(np.sum(p.mass[into] / p.rho[into]))
        # fluid that crossed out: buffer from now on
        out = np.nonzero((p.kind == FLUID) & (s < 0.0) & (s > -self.width - 2.0 * dx))[0]
        if out.size:
            self.volume_out += float(np.sum(p.mass[out] / p.rho[out]))
            p.kind[out] = BUFFER
            p.gx[out] = 0.0
            p.gz[out] = 0.0
        surface = float(self.surface(time, self.x_face))
        mine = np.nonzero((p.kind == BUFFER) & near & keep)[0]
        gone = (s[mine] < -self.width) | (p.z[mine] > surface + 0.25 * dx)
        if gone.any():
            keep[mine[gone]] = False
            self.removed += int(gone.sum())
        stay = mine[~gone]
        # lattice points with no particle within FILL_DISTANCE spacings (buffer or fluid near
        # the face)
        rows = self._rows[self._rows <= surface - 0.25 * dx]
        if rows.size == 0:
            return None
        S, Z = np.meshgrid(self._s, rows)
        S, Z = S.ravel(), Z.ravel()
        fl = np.nonzero((p.kind == FLUID) & (s >= 0.0) & (s < 2.0 * dx))[0]
        others = np.concatenate([stay, fl])
        if others.size:
            ds = S[:, None] - s[others][None, :]
            dz = Z[:, None] - p.z[others][None, :]
            free = np.min(ds * ds + dz * dz, axis=1) >= (FILL_DISTANCE * dx) ** 2
        else:
            free = np.ones(S.shape, bool)
        if not free.any():
            return None
        # one new particle per free point, in lattice order; two free points are a spacing apart
        x = self.x_face + self.inward * S[free]
        z = Z[free]
        new = Particles.new(x, z, BUFFER, group=0, mass=self.mass)
        new.rho[:] = self._density(z, surface)
        new.u[:], new.w[:] = self.velocity(time, x, z)
        self.created += int(free.sum())
        return new

    # -------------------------------------------------------------- checkpoints
    def get_state(self) -> dict:
        return {"eta_m": self.eta_m, "e_m": self.e_m, "de_dt": self.de_dt, "t_m": self.t_m,
                "volume_in": self.volume_in, "volume_out": self.volume_out,
                "created": self.created, "removed": self.removed}

    def set_state(self, st: dict) -> None:
        self.eta_m = float(st["eta_m"])
        self.e_m = float(st.get("e_m", 0.0))
        self.de_dt = float(st.get("de_dt", 0.0))
        self.t_m = float(st.get("t_m", -1.0))
        self.volume_in = float(st["volume_in"])
        self.volume_out = float(st["volume_out"])
        self.created = int(st["created"])
        self.removed = int(st["removed"])
