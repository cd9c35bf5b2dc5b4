"""Free-surface, inundation and front gauges (each a config model and a probe class)."""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from ..config.fields import param
from ..sph.particles import FLUID
from .base import AtXConfig, Probe, ProbeConfig, ProbeContext, Summary, Variable

THRESHOLD = 0.5  # fluid volume fraction that marks the free surface


def surface_elevation(ctx: ProbeContext, x: float, z_ground: float, z_top: float) -> float:
    """Highest z in [z_ground, z_top] at which the fluid volume fraction sum_b V_b W reaches
    0.5, interpolated linearly between samples spaced spacing/4 (DualSPHysics' surface-gauge
    method); ``z_ground`` where no water is found (dry)."""
    dz = 0.25 * ctx.model.spacing
    zs = np.arange(z_ground, z_top + dz, dz)
    c = ctx.interpolate(np.full(zs.shape, x), zs)[:, 0]
    wet = np.nonzero(c >= THRESHOLD)[0]
    if wet.size == 0:
        return float(z_ground)
    k = int(wet[-1])
    if k + 1 >= zs.size:
        return float(zs[k])
    return float(zs[k] + (c[k] - THRESHOLD) / (c[k] - c[k + 1]) * dz)


class SurfaceConfig(AtXConfig):
    """Free-surface elevation z (m) at x: the highest z where the kernel-interpolated fluid
    volume fraction sum_b V_b W reaches 0.5 (as DualSPHysics' surface gauges)."""

    type: Literal["surface"] = "surface"
    x: float = param(..., "m", "x of the gauge")

    def advise(self, built, key):
        """Under the dynamic boundary, a gauge within h of a vertical wall face reads the gap
        the boundary holds in front of it."""
        geo = built.geometry
        dx = built.case.spacing
        h = built.case.physics.h_factor * dx
        lv = built.case.water.level
        if lv is None:
            return []
        # the nearest wall face at the still-water level, along x
        xs = np.linspace(self.x - h, self.x + h, 41)
        above = geo.ground(xs) >= lv
        dist = float(np.min(np.abs(xs[above] - self.x))) if above.any() else math.inf
        return self._dbc_gap(built, key, dist, "the surface it reads next to the wall is low")


def _projected_kernel_table(n: int = 801) -> tuple[np.ndarray, np.ndarray]:
    """f(q) = h * integral over t of the 2-D Wendland kernel W(sqrt(s^2 + t^2)), q = s/h, on
    [0, 2]: the kernel integrated along a vertical line at horizontal distance s (1/m times h).
    Its integral over s is 1, so sum_b V_b f(|x - x_b|/h)/h is the water volume per unit width
    of a column (m)."""
    q = np.linspace(0.0, 2.0, n)
    tg, wg = np.polynomial.legendre.leggauss(64)
    f = np.zeros(n)
    for i, qi in enumerate(q):
        tmax = math.sqrt(max(4.0 - qi * qi, 0.0))
        if tmax == 0.0:
            continue
        t = 0.5 * tmax * (tg + 1.0)
        Q = np.sqrt(qi * qi + t * t)
        W = 7.0 / (4.0 * math.pi) * (1.0 - 0.5 * Q) ** 4 * (2.0 * Q + 1.0)
        f[i] = 2.0 * 0.5 * tmax * np.sum(wg * W)
    return q, f


_PROJ_Q, _PROJ_F = _projected_kernel_table()


def water_column(ctx: ProbeContext, x: float, z_ground: float) -> float:
    """Depth (m) of the water standing on the ground at x, from the particle volumes: the
    integral over z of the fluid volume fraction, sum_b V_b W_1(x - x_b) with W_1 the kernel
    integrated along the vertical (:func:`_projected_kernel_table`), over the fluid particles
    within 2h of x that form one column with the ground (from the lowest, which must be within
    2h of the ground, up to the first vertical gap of 2h; spray above a gap is not counted).
    Unlike the 0.5 volume-fraction surface it does not lose a thin sheet: next to a wall only
    fluid counts in the fraction, so on a deck a sheet one particle thick never reaches 0.5 and
    reads dry by that rule (at h = 2 spacings; 0.74 of it at 1.4), and a sheet thinned and
    torn by the flow drops in and out of 0.5, while its volume is all here."""
    m = ctx.model
    h = m.h
    s = ctx.sorted
    xs = s["x"]
    sel = np.nonzero((s["kind"] == FLUID) & (np.abs(xs - x) < 2.0 * h))[0]
    if sel.size == 0:
        return 0.0
    z = s["z"][sel]
    order = np.argsort(z, kind="stable")
    z = z[order]
    if z[0] - z_ground > 2.0 * h:
        return 0.0
    gaps = np.nonzero(np.diff(z) >= 2.0 * h)[0]
    k = int(gaps[0]) + 1 if gaps.size else z.size
    b = sel[order[:k]]
    v = s["mass"][b] / s["rho"][b]
    f = np.interp(np.abs(xs[b] - x) / h, _PROJ_Q, _PROJ_F)
    return float(np.sum(v * f) / h)


class InundationConfig(AtXConfig):
    """Water depth (m) above the local ground (bed or structure) at x; 0 when dry."""

    type: Literal["inundation"] = "inundation"
    x: float = param(..., "m", "x of the gauge")
    method: Literal["surface", "volume"] = param(
        "surface", "-", "'surface': the 0.5 volume-fraction surface above the ground (as a "
        "surface gauge and DualSPHysics; it counts the gap the dynamic boundary holds under the "
        "water, and reads a one-particle sheet as dry); 'volume': the water volume of the column "
        "standing on the ground (keeps a one-particle sheet, leaves out the gap)")


class FrontConfig(ProbeConfig):
    """Largest x (m) of water within 2.5 spacings of the ground (a dam-break surge front)."""

    type: Literal["front"] = "front"


class SurfaceGauge(Probe):
    """Free-surface elevation at x (see :func:`surface_elevation`)."""

    config_model = SurfaceConfig
    summaries = (Summary("max_elevation", "m", "largest surface elevation (above the still-water "
                         "level where there is one)", "gauge"),
                 Summary("Hm0", "m", "spectral significant wave height of the surface elevation",
                         "gauge"))

    data_variable = "eta"     # measurements are elevations above the still-water level
    result_units = {"max": ("m", "max"), "max_time": ("s", "at"),
                    "H": ("m", "wave height H (mean)"), "H_max": ("m", "largest"),
                    "waves": ("", "waves")}

    def __init__(self, config, built):
        level = built.case.water.level
        vs = [Variable("elevation", "m", "z of the free surface (ground level where dry)")]
        if level is not None:
            vs.append(Variable("eta", "m", f"surface elevation above the still-water level z = {level} m"))
        super().__init__(config, built, "surface_gauge", vs)
        self.ground = float(built.geometry.ground(config.x))
        self.level = level

    @property
    def coords(self):
        return {"x": (self.config.x, "m"), "ground_z": (self.ground, "m")}

    def sample(self, ctx):
        e = surface_elevation(ctx, self.config.x, self.ground, self.built.case.flume.height)
        return (e,) if self.level is None else (e, e - self.level)

    @classmethod
    def summarize(cls, ds):
        if "elevation" not in ds:
            return {}
        from ..waves import spectrum
        t = ds.time.values
        ev = "eta" if "eta" in ds else "elevation"
        top, hm0 = {}, {}
        for j, g in enumerate(ds["surface_gauge"].values):
            e = ds[ev].values[:, j]
            top[str(g)] = float(np.nanmax(e))
            hm0[str(g)] = spectrum(t, e).Hm0 if t.size > 8 else math.nan
        return {"max_elevation": top, "Hm0": hm0}

    @classmethod
    def results(cls, ds, rec):
        """Per gauge: the largest surface elevation (above the still-water level where there is
        one) and when; over the record, the mean and largest zero-up-crossing wave heights and
        the number of waves."""
        if "elevation" not in ds and "eta" not in ds:
            return {}
        from ..waves import zero_crossing
        t = ds.time.values.astype(float)
        w = rec.window(t)
        ev = "eta" if "eta" in ds else "elevation"
        out = {}
        for j, g in enumerate(ds["surface_gauge"].values):
            e = ds[ev].values[:, j].astype(float)
            if not np.isfinite(e).any():
                continue
            k = int(np.nanargmax(e))
            row = {"max": float(e[k]), "max_time": float(t[k])}
            ew = e[w]
            if ew.size > 8 and np.all(np.isfinite(ew)) and np.ptp(ew) > 0:
                z = zero_crossing(t[w], ew)
                row.update({"H": z.H_mean, "H_max": z.H_max, "waves": int(z.heights.size)})
            out[str(g)] = row
        return out


class InundationGauge(Probe):
    """Water depth above the local ground (bed or structure) at x; 0 when dry."""

    config_model = InundationConfig

    def __init__(self, config, built):
        super().__init__(config, built, "inundation_gauge",
                         [Variable("depth", "m", "water depth above the local ground (0 when dry)")])
        self.ground = float(built.geometry.ground(config.x))

    @property
    def coords(self):
        return {"x": (self.config.x, "m"), "ground_z": (self.ground, "m")}

    def sample(self, ctx):
        if self.config.method == "volume":
            return (water_column(ctx, self.config.x, self.ground),)
        e = surface_elevation(ctx, self.config.x, self.ground, self.built.case.flume.height)
        return (max(e - self.ground, 0.0),)


class FrontGauge(Probe):
    """Largest x of fluid within 2.5 spacings of the local ground (the surge front)."""

    config_model = FrontConfig
    summaries = (Summary("max_runup", "m", "largest front position (front probes)"),)
    result_units = {"max": ("m", "furthest x"), "max_time": ("s", "at")}

    def __init__(self, config, built):
        super().__init__(config, built, "front_gauge",
                         [Variable("front", "m", "largest x of water within 2.5 spacings of the ground")])

    def sample(self, ctx):
        m = ctx.model
        p = m.particles
        fl = p.kind == FLUID
        near = fl & (p.z - self.built.geometry.ground(p.x) < 2.5 * m.spacing)
        return (float(p.x[near].max()) if near.any() else float("nan"),)

    @classmethod
    def summarize(cls, ds):
        return {"max_runup": float(np.nanmax(ds["front"].values))} if "front" in ds else {}

    @classmethod
    def results(cls, ds, rec):
        """Per front gauge: the furthest front position and when."""
        return _largest(ds, "front", "front_gauge")


def _largest(ds, var: str, dim: str) -> dict:
    """Per probe of ``dim``: the largest finite value of ``var`` and its time."""
    if var not in ds:
        return {}
    t = ds.time.values.astype(float)
    out = {}
    for j, n in enumerate(ds[dim].values):
        y = ds[var].values[:, j].astype(float)
        if np.isfinite(y).any():
            k = int(np.nanargmax(y))
            out[str(n)] = {"max": float(y[k]), "max_time": float(t[k])}
    return out
