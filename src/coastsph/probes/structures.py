"""Overtopping sections and forces on structures (each a config model and a probe class)."""

from __future__ import annotations

import difflib
from typing import Literal

import numpy as np

from ..config.fields import param
from ..sph.particles import FLUID
from .base import AtXConfig, Probe, ProbeConfig, Summary, Variable


class OvertoppingConfig(AtXConfig):
    """Cumulative volume per metre width (m^3/m) that crossed the vertical section at x
    (landward of a crest), and its rate (m^3/s per m)."""

    marker_colour = "tab:orange"

    type: Literal["overtopping"] = "overtopping"
    x: float = param(..., "m", "x of the section (place it at or landward of the crest)")

    def advise(self, built, key):
        """A section in the still water, or on a sea wall's seaward face, counts the water that
        moves to and fro across it, not what passed the crest; under the dynamic boundary thin
        overtopping sheets are held off the crest."""
        case = built.case
        out = []
        lv = built.geometry.represented_level
        g = float(built.geometry.ground(self.x))
        crest = [(s_.name, s_.toe + s_.seaward_slope * s_.crest_height) for s_ in case.structures
                 if s_.type == "seawall" and s_.toe <= self.x < s_.toe + s_.seaward_slope
                 * s_.crest_height]
        if lv is not None and g < lv:
            out.append(f"{key}.x = {self.x} m ({self.name!r}, overtopping) stands in the still "
                       f"water (ground z = {g:.3g} m below the level {lv:.3g} m): it counts the "
                       f"water moving to and fro across it, not overtopping; place it at or "
                       f"landward of the crest's seaward edge")
        elif crest:
            out.append(f"{key}.x = {self.x} m ({self.name!r}, overtopping) is on the seaward face "
                       f"of {crest[0][0]!r}, seaward of its crest edge x = {crest[0][1]:.4g} m: "
                       f"run-up that falls back counts as overtopping; place it at or landward "
                       f"of x = {crest[0][1]:.4g} m")
        h = case.physics.h_factor * case.spacing
        if case.physics.boundary == "dbc":
            out.append(f"{key} ({self.name!r}, overtopping): physics.boundary = 'dbc' holds the "
                       f"water about h = {h:.3g} m off walls, so sheets thinner than that tear "
                       f"or stop on a crest and the discharge is underestimated; "
                       f"physics.boundary = 'mdbc' (the coastal preset) carries them")
        return out


class ForceConfig(ProbeConfig):
    """Force per metre width (N/m) that the water exerts on a named structure."""

    type: Literal["force"] = "force"
    structure: str = param(..., "-", "name of the structure ('flume' for the flume walls and bed)")
    method: Literal["particles", "pressure"] = param(
        "particles", "-", "'particles': the reaction to the pair forces the structure's boundary "
        "particles exert on the fluid (as DualSPHysics); 'pressure': the wall pressure a pressure probe "
        "on the wall reads with its default method ('carried') integrated over the wetted "
        "outline every half spacing, fixed structures only")
    moment_about: tuple[float, float] | None = param(
        None, "m", "point (x, z) about which the overturning moment is taken; default the "
        "structure's landward heel (its largest x at its lowest z; for 'flume' and 'paddle' the "
        "origin)")

    def check(self, case, key: str) -> None:
        super().check(case, key)
        names = {s.name for s in case.structures} | {"flume"}
        if case.wavemaker is not None:
            names.add("paddle")
        if self.structure not in names:
            near = difflib.get_close_matches(self.structure, sorted(names), n=1)
            hint = f" (did you mean {near[0]!r}?)" if near else ""
            raise ValueError(f"{key}.structure = {self.structure!r}: no such structure{hint}")
        if self.method == "pressure" and self.structure == "paddle":
            raise ValueError(f"{key}.method = 'pressure': the paddle moves; its force needs "
                             "method = 'particles'")


def wetted_outline(built, structure: str):
    """Points every half spacing along the part of a structure's outline that water can touch
    (for 'flume', the flume's walls and bed below its top; the paddle is not supported), with
    the unit normals pointing into the water and the length each point stands for: (points
    (n, 2), normals (n, 2), lengths (n,))."""
    import shapely
    geo = built.geometry
    case = built.case
    solid = geo.container.boundary if structure == "flume" else geo.structures[structure].boundary
    lines = solid.intersection(geo.wall_surface())
    ds = 0.5 * case.spacing
    pts, nrm, lens = [], [], []
    for line in shapely.get_parts(shapely.line_merge(lines) if not lines.is_empty else lines):
        c = np.asarray(line.coords)
        for a, b in zip(c[:-1], c[1:]):
            seg = b - a
            L = float(np.hypot(*seg))
            if L <= 1e-12:
                continue
            k = max(1, int(round(L / ds)))
            t = (np.arange(k) + 0.5) / k
            mid = a + np.outer(t, seg)
            n = np.array([-seg[1], seg[0]]) / L
            probe = mid[k // 2] + 1e-6 * case.spacing * n
            if not geo.wet.contains(shapely.points(*probe)):
                n = -n
            pts.append(mid)
            nrm.append(np.repeat(n[None, :], k, axis=0))
            lens.append(np.full(k, L / k))
    if not pts:
        return np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0)
    return np.concatenate(pts), np.concatenate(nrm), np.concatenate(lens)


def landward_volume(model, x: float) -> float:
    """Water volume per metre width (m^3/m) landward of x, including fluid removed there after
    leaving the domain."""
    p = model.particles
    sel = (p.kind == FLUID) & (p.x > x)
    v = float(np.sum(p.mass[sel] / p.rho[sel]))
    for xr, vr in zip(model.removed_x, model.removed_volume):
        v += float(vr[xr > x].sum())
    return v


class OvertoppingSection(Probe):
    """Cumulative overtopped volume V(t) = (water landward of x now) - (at t = 0), and its rate
    dV/dt between samples; with the section at or landward of a crest, water reaches the far side
    only over the crest."""

    config_model = OvertoppingConfig
    summaries = (Summary("overtopped_volume", "m^3/m", "final overtopped volume, largest section"),)
    result_units = {"volume": ("m^3/m", "overtopped volume (whole run)"),
                    "record_volume": ("m^3/m", "in the record"),
                    "q_l_per_s_per_m": ("l/s per m", "mean discharge q"),
                    "q_resolution_l_per_s_per_m": ("l/s per m", "one particle over the record")}

    def __init__(self, config, built):
        super().__init__(config, built, "overtopping_section",
                         [Variable("overtopped_volume", "m^3/m", "cumulative overtopped volume per metre width"),
                          Variable("overtopping_rate", "m^3/s/m", "overtopping rate per metre width since the "
                                   "previous sample")])
        self.v0 = landward_volume(built.model, config.x)
        self.last = None

    @property
    def coords(self):
        return {"x": (self.config.x, "m")}

    def get_state(self):
        return {"v0": self.v0, "last": self.last}

    def set_state(self, st):
        self.v0 = float(st["v0"])
        self.last = tuple(st["last"]) if st["last"] is not None else None

    def sample(self, ctx):
        m = ctx.model
        v = landward_volume(m, self.config.x) - self.v0
        rate = 0.0
        if self.last is not None and m.time > self.last[0]:
            rate = (v - self.last[1]) / (m.time - self.last[0])
        self.last = (m.time, v)
        return (v, rate)

    @classmethod
    def summarize(cls, ds):
        if "overtopped_volume" not in ds:
            return {}
        return {"overtopped_volume": float(np.nanmax(ds["overtopped_volume"].values[-1]))}

    @classmethod
    def results(cls, ds, rec):
        """Per section: the volume over the whole run and over the record, the mean discharge q
        over the record (l/s per m) and the smallest discharge the run resolves there, one
        particle's volume over the record."""
        if "overtopped_volume" not in ds:
            return {}
        t = ds.time.values.astype(float)
        length = max(min(rec.t1, t[-1]) - rec.t0, 1e-12)
        out = {}
        for j, n in enumerate(ds["overtopping_section"].values):
            v = np.nan_to_num(ds["overtopped_volume"].values[:, j].astype(float))
            vr = float(np.interp(min(rec.t1, t[-1]), t, v) - np.interp(rec.t0, t, v))
            out[str(n)] = {"volume": float(v[-1]), "record_volume": vr,
                           "q_l_per_s_per_m": 1000.0 * vr / length,
                           "q_resolution_l_per_s_per_m": 1000.0 * rec.particle_volume / length}
        return out


def heel(built, structure: str) -> tuple[float, float]:
    """The landward heel (x, z) of a structure (m): its largest x, on the bed there (the
    structure's polygon reaches below the bed), the point it would overturn about under a
    landward push; the origin for 'flume' and 'paddle'."""
    geo = built.geometry.structures.get(structure)
    if geo is None:
        return 0.0, 0.0
    from ..config.bed import bed_z
    _, z0, x1, _ = geo.bounds
    return float(x1), max(float(z0), float(bed_z(built.case, np.array([x1]))[0]))


def overturning_moment(x, z, fx, fz, x0: float, z0: float) -> float:
    """Moment (N m per m) about (x0, z0) of forces (fx, fz) (N/m) acting at (x, z) (m), positive
    for a landward overturning: sum of (z - z0) fx - (x - x0) fz (a landward push above the
    point and an uplift landward of it count positive; a downward load seaward of it, negative)."""
    return float(np.sum((z - z0) * fx) - np.sum((x - x0) * fz))


class StructureForce(Probe):
    """Force per metre width (N/m) of the water on a structure: the reaction to the pressure and
    laminar viscous pair forces its boundary particles exert on the fluid (as DualSPHysics'
    force gauges), or with method = 'pressure' the wall pressure integrated over its wetted
    outline (the pressure a default, 'carried', pressure probe on the wall reads); and the overturning
    moment of that load about the structure's heel (or ``moment_about``)."""

    config_model = ForceConfig
    summaries = (Summary("peak_force", "N/m", "largest |fx| of any force probe"),)
    result_units = {"peak": ("N/m", "peak horizontal force fx"), "peak_time": ("s", "at"),
                    "still": ("N/m", "of which still water"),
                    "peak_above_still": ("N/m", "peak above the still-water load"),
                    "noise": ("N/m", "sample noise")}

    def __init__(self, config, built):
        super().__init__(config, built, "force_probe",
                         [Variable("fx", "N/m", "horizontal force per metre width"),
                          Variable("fz", "N/m", "vertical force per metre width"),
                          Variable("moment", "N m/m", "overturning moment per metre width about "
                                   "the heel (positive landward)")])
        self.about = (tuple(config.moment_about) if config.moment_about is not None
                      else heel(built, config.structure))
        self.gid = built.geometry.groups[config.structure]
        if config.method == "pressure":
            self.points, self.normals, self.lengths = wetted_outline(built, config.structure)

    def sample(self, ctx):
        if self.config.method == "pressure":
            from .points import DRY_CORRECTED
            if self.lengths.size == 0:
                return (0.0, 0.0, 0.0)
            frac, carried = ctx.carried_pressure(self.points[:, 0], self.points[:, 1])
            p = np.where(frac >= DRY_CORRECTED, carried, 0.0) * self.lengths
            # the water pushes against the wall: along minus the normal into the water
            fx, fz = -p * self.normals[:, 0], -p * self.normals[:, 1]
            return (float(np.sum(fx)), float(np.sum(fz)),
                    overturning_moment(self.points[:, 0], self.points[:, 1], fx, fz, *self.about))
        from .kernels import boundary_forces
        s = ctx.sorted
        m = ctx.model
        f = boundary_forces(ctx.particles, s["p"], s["group"], self.gid, ctx.cells, ctx.h,
                            ctx.alpha, m.physics.nu0, 0.01 * ctx.h * ctx.h)
        return (float(np.sum(f[:, 0])), float(np.sum(f[:, 1])),
                overturning_moment(s["x"], s["z"], f[:, 0], f[:, 1], *self.about))

    @classmethod
    def summarize(cls, ds):
        return {"peak_force": float(np.nanmax(np.abs(ds["fx"].values)))} if "fx" in ds else {}

    @classmethod
    def results(cls, ds, rec):
        """Per force probe: the peak horizontal force and when, the still-water load (the mean
        before the waves reach the structures, ``rec.still_end``), the peak above it, and the
        sample noise (standard deviation of the series minus its running mean over 11 samples)."""
        if "fx" not in ds:
            return {}
        t = ds.time.values.astype(float)
        out = {}
        for j, n in enumerate(ds["force_probe"].values):
            f = ds["fx"].values[:, j].astype(float)
            if not np.isfinite(f).any():
                continue
            f0 = float(np.nanmean(f[rec.still(t)]))
            k = int(np.nanargmax(f))
            out[str(n)] = {"peak": float(f[k]), "peak_time": float(t[k]), "still": f0,
                           "peak_above_still": float(f[k] - f0), "noise": series_noise(f)}
        return out


def series_noise(y, width: int = 11) -> float:
    """The sample-to-sample noise of a series: the standard deviation of the series minus its
    running mean over ``width`` samples (NaN samples dropped; NaN if too short)."""
    y = np.asarray(y, float)
    y = y[np.isfinite(y)]
    if y.size < 3 * width:
        return float("nan")
    smooth = np.convolve(y, np.ones(width) / width, mode="same")
    h = width // 2
    return float(np.std((y - smooth)[h:-h]))
