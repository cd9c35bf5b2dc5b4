"""Point probes: pressure (Shepard, corrected, or read at the wall along its normal) and velocity
(Shepard), over fluid only (each a config model and a probe class)."""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from ..config.fields import param
from .base import AtPointConfig, Probe, Variable

DRY = 0.1  # below this fluid volume fraction a point counts as dry (Shepard, velocity)
FULL_SUPPORT = 0.9  # 'wall': below this share of the support filled by fluid and walls the node
                    # is at a surface or front, and its Shepard value is used (as mDBC's ghosts)
DRY_CORRECTED = 0.02  # the same for the corrected and carried pressures: a wall point in the gap
                      # the dynamic boundary holds (water 1 h away) has a fraction of about
                      # 0.05-0.1, one under a film one particle deep about 0.25


class PressureConfig(AtPointConfig):
    """Pressure (Pa) at a point (a wall transducer or a point in the water), interpolated from
    the fluid particles; sampled every ``output.probes`` interval."""

    type: Literal["pressure"] = "pressure"
    x: float = param(..., "m", "x of the point")
    z: float = param(..., "m", "z of the point")
    method: Literal["carried", "shepard", "corrected", "wall"] = param(
        "carried", "-", "'carried' (the default): sum V W [p + rho g (z_b - z)] / sum V W over "
        "fluid, each particle's pressure carried to the point along gravity, as the mDBC walls "
        "take theirs (physics.wall_pressure = 'carried'): on a wall it reads the water against "
        "it, a film one particle deep included, and under the dynamic boundary it carries the "
        "pressure across the gap of about h that boundary holds; 'shepard': sum V W p / sum V W "
        "over fluid (reads low, or dry, at a wall: the pressure at the centroid of the "
        "particles around the point); 'corrected': first-order (Liu & Liu 2006) "
        "interpolation, exact for a linear field across that gap but it amplifies particle "
        "noise (Buchner P1: noise 0.33 rho g H against 0.04); 'wall': for a point on or near a "
        "wall, the first-order pressure and gradient at a node wall_distance out along the "
        "wall normal, extrapolated back to the point (as the extrapolated mDBC ghost nodes do)")
    wall_distance: float | None = param(
        None, "m", "method = 'wall': how far from the wall, along its normal, the pressure is "
        "read before it is extrapolated to the point; unset: h under physics.boundary = 'mdbc' "
        "(the water rests against the wall), 2 h under 'dbc' (which holds it 1-2 h off)", gt=0)
    sensor_size: float = param(
        0.0, "m", "diameter of the transducer face: the pressure is averaged over a segment this "
        "long along the nearest wall (5 points); 0 = a point", ge=0)

    def advise(self, built, key):
        dist = self._wall_distance(built, self.x, self.z)
        h = built.case.physics.h_factor * built.case.spacing
        if self.method == "shepard" and dist < h:
            return [f"{key} ({self.name!r}, pressure) is {dist:.3g} m from a wall with method = "
                    f"'shepard', which reads low or dry there (the centroid of the water around "
                    f"the point lies off the wall); the default method 'carried' reads the "
                    f"water against the wall"]
        return []


class VelocityConfig(AtPointConfig):
    """Velocity (u, w) (m/s) at a point, Shepard-normalised over fluid only."""

    type: Literal["velocity"] = "velocity"
    x: float = param(..., "m", "x of the point")
    z: float = param(..., "m", "z of the point")

    def advise(self, built, key):
        return self._dbc_gap(built, key, self._wall_distance(built, self.x, self.z),
                             "the probe reads little or no water")


class PressureProbe(Probe):
    """Gauge pressure at the point (or the mean over the sensor face) from the fluid particles:
    'carried' is sum_b V_b W [p_b + rho_b g (z_b - z)] / sum_b V_b W; 'corrected' solves sum_b V_b [W, W_x, W_z] (p_b - p - r_pb . grad p) = 0 for p (first order,
    Liu & Liu 2006); 'shepard' is sum_b V_b W p_b / sum_b V_b W; 'wall' is the corrected
    pressure and gradient at a node out along the nearest wall's normal (``wall_distance``
    from the wall, or at the point if that is farther), p_n + (r - r_n) . grad p_n, the
    extrapolation the mDBC ghost nodes make for the wall particles' density.  0 Pa where dry
    (fluid fraction sum_b V_b W below 0.1 at the point or node, or 0.02 for 'corrected' and
    'carried', which reach across a gap of about h)."""

    config_model = PressureConfig
    result_units = {"max": ("Pa", "peak pressure"), "max_time": ("s", "at")}

    @classmethod
    def results(cls, ds, rec):
        """Per pressure probe: the peak pressure and when."""
        from .gauges import _largest
        return _largest(ds, "pressure", "pressure_probe")

    def __init__(self, config, built):
        super().__init__(config, built, "pressure_probe",
                         [Variable("pressure", "Pa", f"gauge pressure, {config.method} "
                                   "interpolation over fluid (0 where dry)")])
        self.points = self._sensor_points(config, built)
        if config.method == "wall":
            px, pz = self.points
            surf, nrm, dist = wall_frame(built.geometry, px, pz)
            d = np.maximum(dist, wall_distance(config.wall_distance, built))
            # the read node: out from the nearest wall point along its normal
            self.nodes = (surf[:, 0] + d * nrm[:, 0], surf[:, 1] + d * nrm[:, 1])

    @staticmethod
    def _sensor_points(config, built):
        """The points averaged: the probe point, or 5 points across the sensor face along the
        tangent of the nearest wall surface."""
        if config.sensor_size <= 0:
            return np.array([config.x]), np.array([config.z])
        _, nrm, _ = wall_frame(built.geometry, config.x, config.z)
        t = np.array([-nrm[0, 1], nrm[0, 0]])     # along the wall
        s = np.linspace(-0.5, 0.5, 5) * config.sensor_size
        return config.x + s * t[0], config.z + s * t[1]

    @property
    def coords(self):
        return {"x": (self.config.x, "m"), "z": (self.config.z, "m")}

    def sample(self, ctx):
        px, pz = self.points
        if self.config.method == "carried":
            frac, val = ctx.carried_pressure(px, pz)
            wet = frac >= DRY_CORRECTED
        elif self.config.method == "shepard":
            s = ctx.interpolate(px, pz)
            val = s[:, 1] / np.where(s[:, 0] > 0, s[:, 0], 1.0)
            wet = s[:, 0] >= DRY
        elif self.config.method == "corrected":
            s = ctx.interpolate_corrected(px, pz)
            val = s[:, 1]
            wet = s[:, 0] >= DRY_CORRECTED
        else:
            s = ctx.interpolate_corrected(*self.nodes, px, pz, full_support=FULL_SUPPORT)
            val = s[:, 1]
            wet = s[:, 0] >= DRY
        return (float(np.mean(np.where(wet, val, 0.0))),)


def wall_distance(given: float | None, built) -> float:
    """The distance (m) from a wall at which a 'wall' pressure reading is taken: ``given``, or
    h under mDBC and 2 h under the dynamic boundary (whose gap is 1.1-1.7 h)."""
    if given is not None:
        return given
    m = built.model
    return (1.0 if m.physics.boundary == "mdbc" else 2.0) * m.h


def wall_frame(geometry, px, pz):
    """For points (m) on or near the walls: the nearest points of the wall surface (n, 2), the
    unit normals there pointing into the water (n, 2) and the points' distances from it (n,).
    A point on the surface takes the normal of the wall line it lies on."""
    import shapely
    px = np.atleast_1d(np.asarray(px, dtype=float))
    pz = np.atleast_1d(np.asarray(pz, dtype=float))
    surf_geom = geometry.wall_surface()
    pts = shapely.points(px, pz)
    c = shapely.get_coordinates(shapely.shortest_line(pts, surf_geom)).reshape(-1, 2, 2)
    surf = c[:, 1, :]
    d = c[:, 0, :] - surf
    dist = np.hypot(d[:, 0], d[:, 1])
    nrm = np.zeros_like(surf)
    eps = 1e-7 * max(geometry.case.flume.length, 1.0)
    for i in range(px.size):
        if dist[i] > eps and geometry.wet.contains(shapely.points(*c[i, 0])):
            nrm[i] = d[i] / dist[i]
            continue
        # on the surface (or outside the water): the normal of the nearest wall line
        s0 = surf_geom.project(shapely.points(*surf[i]))
        a = np.asarray(surf_geom.interpolate(max(s0 - 1e-6, 0.0)).coords[0])
        b = np.asarray(surf_geom.interpolate(s0 + 1e-6).coords[0])
        t = (b - a) / max(float(np.hypot(*(b - a))), 1e-300)
        n = np.array([-t[1], t[0]])
        if not geometry.wet.contains(shapely.points(*(surf[i] + 1e3 * eps * n))):
            n = -n
        nrm[i] = n
    return surf, nrm, np.where(dist > eps, dist, 0.0)


class VelocityProbe(Probe):
    """(u, w) = sum_b V_b W v_b / sum_b V_b W over fluid; NaN where dry (fraction < 0.1)."""

    config_model = VelocityConfig

    def __init__(self, config, built):
        super().__init__(config, built, "velocity_probe",
                         [Variable("u", "m/s", "horizontal velocity (NaN where dry)"),
                          Variable("w", "m/s", "vertical velocity (NaN where dry)")])

    @property
    def coords(self):
        return {"x": (self.config.x, "m"), "z": (self.config.z, "m")}

    def sample(self, ctx):
        s = ctx.interpolate([self.config.x], [self.config.z])[0]
        if s[0] < DRY:
            return (math.nan, math.nan)
        return (float(s[2] / s[0]), float(s[3] / s[0]))
