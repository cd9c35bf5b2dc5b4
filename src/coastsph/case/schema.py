"""Every numerical and physical parameter of coastsph, with its unit and default, in one place.

Each field carries ``description`` (one line) and ``unit`` (SI); ``coastsph show`` and the
table in docs/parameters.md are generated from these models, so this file is the single source
of truth - except for the probes, each of whose config model sits next to its class in :mod:`coastsph.probes` (the
``Case.probes`` union is built from the registry there).  The shared base pieces
(:class:`StrictModel`, the field helper, :data:`Point`) are in :mod:`coastsph.config`.
Validation errors are turned into one-line messages naming the offending key by
:func:`coastsph.config.errors.format_validation_error`.
"""

from __future__ import annotations

import types
from typing import Annotated, Literal, Union

from pydantic import BaseModel, Field, field_validator, model_validator

from ..config.fields import DefaultTag, Point, StrictModel, param
from .initial_wave import InitialWaveConfig
from .open_boundaries import InletConfig, OutletConfig
from ..probes import PROBE_CONFIG_UNION, probe_types_text
# the probes' config models, re-exported under the names they had when they were defined here
from ..probes.gauges import FrontConfig as FrontProbe  # noqa: F401
from ..probes.gauges import InundationConfig as InundationProbe  # noqa: F401
from ..probes.gauges import SurfaceConfig as SurfaceProbe  # noqa: F401
from ..probes.points import PressureConfig as PressureProbe  # noqa: F401
from ..probes.points import VelocityConfig as VelocityProbe  # noqa: F401
from ..probes.structures import ForceConfig as ForceProbe  # noqa: F401
from ..probes.structures import OvertoppingConfig as OvertoppingProbe  # noqa: F401
from ..sph.presets import DEFAULT as DEFAULT_PRESET
from ..sph.presets import PRESETS, fill
from ..sph.settings import PhysicsParams, TimeParams
from ..wavemakers import WAVEMAKER_CONFIG_UNION, WaveMakerConfig  # noqa: F401 (re-export)

_f = param  # the field helper (coastsph.config.param) under its short local name


class ScheduleConfig(StrictModel):
    """When something happens: give exactly one of ``every`` (s), ``iterations`` (steps) or
    ``times`` (s); an empty table means never."""

    every: float | None = _f(None, "s", "every this many seconds of simulated time, from t = 0", gt=0)
    iterations: int | None = _f(None, "steps", "every this many time steps, from step 0", ge=1)
    times: list[float] | None = _f(None, "s", "at these simulated times")

    @model_validator(mode="after")
    def _one(self):
        given = [k for k in ("every", "iterations", "times") if getattr(self, k) is not None]
        if len(given) > 1:
            raise ValueError(f"give one of every, iterations, times (got {', '.join(given)})")
        if self.times is not None and any(t < 0 for t in self.times):
            raise ValueError(f"times = {self.times}: negative time")
        return self

    @property
    def active(self) -> bool:
        return any(getattr(self, k) is not None for k in ("every", "iterations", "times"))


class FlumeConfig(StrictModel):
    """The flume (tank): x from 0 at the seaward (paddle) end to ``length``, z up."""

    length: float = _f(4.0, "m", "inner length of the flume", gt=0)
    height: float = _f(3.0, "m", "height of the flume walls above z = 0", gt=0)
    left_wall: bool = _f(True, "-", "a wall of boundary particles at x = 0")
    right_wall: bool = _f(True, "-", "a wall of boundary particles at x = length")


class BathymetryConfig(StrictModel):
    """The bed as a polyline of (x, z) points (m), x increasing; flat beyond the end points.
    Omitted: a flat bed at z = 0."""

    points: list[Point] = _f([(0.0, 0.0)], "m", "bed polyline [[x, z], ...], x strictly increasing",
                             min_length=1)

    @field_validator("points")
    @classmethod
    def _increasing(cls, pts):
        for i in range(1, len(pts)):
            if not pts[i][0] > pts[i - 1][0]:
                raise ValueError(f"x must increase strictly, but point {i} has x = {pts[i][0]} "
                                 f"after x = {pts[i - 1][0]}")
        return pts


class _Trapezoid(StrictModel):
    name: str = _f(..., "-", "name of the structure (groups its boundary particles; used by force probes)",
                   min_length=1, max_length=64)
    toe: float = _f(..., "m", "x of the seaward toe, where the seaward face meets the bed")
    crest_width: float = _f(..., "m", "width of the flat crest", ge=0)
    seaward_slope: float = _f(..., "-", "seaward face slope as horizontal run per unit rise "
                              "(cot; 0 = vertical)", ge=0)
    landward_slope: float = _f(..., "-", "landward face slope as horizontal run per unit rise "
                               "(cot; 0 = vertical)", ge=0)


class SeawallConfig(_Trapezoid):
    """A trapezoidal sea wall standing on the bed: seaward face from the toe up to the crest,
    flat crest, landward face down until it meets the bed again."""

    type: Literal["seawall"] = "seawall"
    crest_height: float = _f(..., "m", "crest elevation above the bed at the toe", gt=0)


class BreakwaterConfig(_Trapezoid):
    """A trapezoidal (submerged) breakwater standing on the bed."""

    type: Literal["breakwater"] = "breakwater"
    height: float = _f(..., "m", "crest elevation above the bed at the toe", gt=0)


class PolygonConfig(StrictModel):
    """Any solid as a simple polygon of (x, z) points (m), closed automatically."""

    type: Literal["polygon"] = "polygon"
    name: str = _f(..., "-", "name of the structure", min_length=1, max_length=64)
    points: list[Point] = _f(..., "m", "polygon vertices [[x, z], ...]", min_length=3)


Structure = Annotated[Union[SeawallConfig, BreakwaterConfig, PolygonConfig], Field(discriminator="type")]


class WaterBlock(StrictModel):
    """A rectangle of water (m), e.g. a dam-break column or a reservoir."""

    x0: float = _f(..., "m", "left edge")
    x1: float = _f(..., "m", "right edge")
    z0: float = _f(..., "m", "bottom edge")
    z1: float = _f(..., "m", "top edge (its hydrostatic surface)")

    @model_validator(mode="after")
    def _order(self):
        if not self.x1 > self.x0:
            raise ValueError(f"x1 = {self.x1} must be larger than x0 = {self.x0}")
        if not self.z1 > self.z0:
            raise ValueError(f"z1 = {self.z1} must be larger than z0 = {self.z0}")
        return self


class WaterConfig(StrictModel):
    """Where the water is at t = 0 (at rest, hydrostatic)."""

    level: float | None = _f(None, "m", "still-water level z; omitted: no still water")
    fill: Literal["connected", "all"] = _f(
        "connected", "-", "'connected': only water connected to the seaward end (x = 0) below the "
        "level, so land behind a sea wall stays dry; 'all': every wet point below the level")
    blocks: list[WaterBlock] = _f([], "m", "extra rectangles of water [[water.blocks]]")
    settle_time: float | None = _f(
        None, "s", "damped settling run before t = 0 (coastsph.sph.settle); omitted: 0.3 s when there "
        "is still water and no water block, else 0", ge=0, le=100)


# The wave makers' config models live next to their classes in coastsph.wavemakers; the
# [wavemaker] union of them (discriminated by ``wave``, default "regular") comes from the
# registry there (WAVEMAKER_CONFIG_UNION).  WaveMakerConfig is their base (the common keys).


class DampingZone(StrictModel):
    """A zone where fluid velocities relax towards zero: v *= exp(-rate s^2 dt), s = (x - x0) /
    (x1 - x0) rising smoothly from 0 at x0 to 1 at x1 (a numerical beach)."""

    x0: float = _f(..., "m", "start of the zone (no damping here)")
    x1: float = _f(..., "m", "end of the zone (full damping), x1 > x0")
    rate: float = _f(10.0, "1/s", "largest relaxation rate, reached at x1", gt=0)

    @model_validator(mode="after")
    def _order(self):
        if not self.x1 > self.x0:
            raise ValueError(f"x1 = {self.x1} must be larger than x0 = {self.x0}")
        return self


# The probes' config models live next to their classes in coastsph.probes; the union of them
# (discriminated by ``type``) comes from the registry there.
Probe = PROBE_CONFIG_UNION


class ImagesConfig(ScheduleConfig):
    """PNG snapshots of the particles coloured by a field."""

    field: Literal["pressure", "speed", "u", "w", "density"] = _f(
        "pressure", "-", "colour field: pressure (Pa), speed, u, w (m/s) or density (kg/m^3)")


class CheckpointConfig(ScheduleConfig):
    """Checkpoints (checkpoints/ckpt_*.npz) for ``coastsph run --resume``; also written on
    SIGINT/SIGTERM."""

    keep: int = _f(3, "-", "how many of the newest checkpoints to keep", ge=1, le=1000)


class OutputConfig(StrictModel):
    """What a run writes, and when (each a schedule)."""

    checkpoint: CheckpointConfig = _f(CheckpointConfig(every=1.0), "-",
                                      "checkpoint schedule (and keep = how many)")
    probes: ScheduleConfig = _f(ScheduleConfig(every=0.01), "-",
                                "probe sampling schedule (probes.nc and probes.csv)")
    vtk: ScheduleConfig = _f(ScheduleConfig(every=0.05), "-", "VTK particle snapshots (vtk/*.vtu + .pvd)")
    images: ImagesConfig = _f(ImagesConfig(), "-", "PNG snapshots (images/*.png)")


class ValidationConfig(StrictModel):
    """How ``coastsph validate`` compares a run with measurements (the probes' ``data`` files)."""

    align: Literal["none", "crest", "phase"] = _f(
        "none", "-", "put the data on the run's clock by each probe's data_time_shift ('none'), "
        "by matching the highest crest at align_probe ('crest'), or by the lag of best correlation "
        "there ('phase')")
    align_probe: str | None = _f(None, "-", "the probe whose signal aligns the clocks")
    snapshot_times: list[float] = _f([], "s", "times (on the data clock) of the report's particle "
                                     "snapshots and free-surface profiles")
    window: list[float] | None = _f(None, "s", "[t0, t1] on the data clock compared in the A_r/P_d "
                                    "table (default: the whole overlap)", min_length=2, max_length=2)
    periods: int = _f(6, "-", "regular waves: the wave heights, harmonics, Kr, Kt and overtopping "
                      "per wave are taken over the run's last this many whole periods", ge=2, le=100)
    reference_height: float | None = _f(
        None, "m", "H of the impact table for pressure probes with data: times in t sqrt(g/H), "
        "pressures in rho g H (a dam-break column height); omitted: no impact table", gt=0)


class DesignConfig(StrictModel):
    """The design answers of a report (``coastsph report`` and ``coastsph validate``): the
    record analysed, the gauges giving the incident sea at
    the structure, and the structure they are for (docs/design.md)."""

    start: float | None = _f(
        None, "s", "start of the record analysed (default: the end of the wave maker's ramp plus "
        "the time the peak period's wave group takes from the paddle to the structure's toe)", ge=0)
    end: float | None = _f(None, "s", "end of the record analysed (default: the end of the run)", gt=0)
    separation: list[str] = _f(
        [], "-", "two or three surface gauges on the flat approach that separate the incident "
        "and reflected seas (Goda & Suzuki / Mansard & Funke); empty: the incident sea is the "
        "toe gauge's total record")
    toe_gauge: str | None = _f(
        None, "-", "surface gauge at the structure's toe (default: the surface gauge nearest the "
        "toe on its seaward side)")
    structure: str | None = _f(None, "-", "the structure the answers are for (default: the first)")
    crest: float | None = _f(None, "m", "crest level z of that structure (default: a seawall's "
                             "bed at its toe plus its crest_height)")
    slope: float | None = _f(None, "-", "cot(alpha) of its seaward face, 0 for a vertical wall "
                             "(default: a seawall's seaward_slope)", ge=0)
    storm_waves: int = _f(250, "-", "N of the 1/N maximum of the wave-by-wave forces and "
                          "moments (Goda's 1/250)", ge=2, le=100000)


class Case(StrictModel):
    """A 2-D flume case: geometry, water, physics, time stepping, probes and outputs."""

    name: str = _f("case", "-", "case name (the default output folder is runs/<name>)",
                   min_length=1, max_length=64, pattern=r"^[A-Za-z0-9_.-]+$")
    description: str = _f("", "-", "one line on what the case is", max_length=500)
    source: str = _f("", "-", "where the set-up comes from (paper, experiment)", max_length=1000)
    spacing: float = _f(0.02, "m", "initial particle spacing Delta (dx = dz)", gt=0)
    end_time: float = _f(1.5, "s", "simulated time at which the run stops", gt=0)
    flume: FlumeConfig = Field(default_factory=FlumeConfig)
    bathymetry: BathymetryConfig = Field(default_factory=BathymetryConfig)
    structures: list[Structure] = _f([], "-", "solid structures [[structures]] (type seawall, "
                                     "breakwater or polygon)")
    water: WaterConfig = Field(default_factory=WaterConfig)
    wavemaker: WAVEMAKER_CONFIG_UNION | None = _f(
        None, "-", "[wavemaker]: a paddle at the seaward end (omitted: none)")
    initial_wave: InitialWaveConfig | None = _f(
        None, "-", "[initial_wave]: a wave already in the flume at t = 0 (omitted: none)")
    inlet: InletConfig | None = _f(
        None, "-", "[inlet]: an open end at x = 0 where the [wavemaker]'s waves come in from "
        "theory, in place of the paddle and the left wall (omitted: none)")
    outlet: OutletConfig | None = _f(
        None, "-", "[outlet]: an open end at x = flume.length where waves leave, in place of the "
        "right wall (omitted: none)")
    damping: list[DampingZone] = _f([], "-", "damping zones [[damping]] (numerical beaches)")
    physics: PhysicsParams = Field(default_factory=PhysicsParams)
    time: TimeParams = Field(default_factory=TimeParams)
    probes: list[Probe] = _f([], "-", f"probes [[probes]] (type {probe_types_text()})")
    output: OutputConfig = Field(default_factory=OutputConfig)
    validation: ValidationConfig = Field(default_factory=ValidationConfig)
    design: DesignConfig = Field(default_factory=DesignConfig)

    @model_validator(mode="before")
    @classmethod
    def _preset(cls, data):
        """``physics.preset`` reaches beyond ``[physics]``: its time-step keys fill ``[time]``
        and its solitary-piston motion ``wavemaker.motion``, under the keys the case gives
        itself (:mod:`coastsph.sph.presets`)."""
        if not isinstance(data, dict):
            return data
        phys = data.get("physics")
        name = (phys.get("preset", DEFAULT_PRESET) if isinstance(phys, dict)
                else getattr(phys, "preset", DEFAULT_PRESET))
        if name not in PRESETS:
            return data              # physics.preset's own validation names the choices
        data = dict(data)
        tm = data.get("time")
        if isinstance(tm, dict) or tm is None:
            data["time"] = fill(dict(tm or {}), "time", name)
        wm = data.get("wavemaker")
        if isinstance(wm, dict) and wm.get("wave") == "solitary" and wm.get("motion") is None:
            data["wavemaker"] = {**wm, "motion": PRESETS[name]["solitary_motion"]}
        return data


def _members(ann) -> list:
    """The classes an annotation admits: Optional, Union and Annotated unwrapped, None dropped."""
    import typing
    if typing.get_origin(ann) is typing.Annotated:
        return _members(typing.get_args(ann)[0])
    if typing.get_origin(ann) in (Union, types.UnionType):
        return [m for a in typing.get_args(ann) for m in _members(a)]
    return [ann] if isinstance(ann, type) and ann is not type(None) else []


def _tag_default(item, key: str, fallback):
    """The member an item table without ``key`` becomes: a union's :class:`DefaultTag`, else
    ``fallback`` (the first member's)."""
    import typing
    if typing.get_origin(item) is typing.Annotated:
        for meta in typing.get_args(item)[1:]:
            if isinstance(meta, DefaultTag) and meta.key == key:
                return meta.value
    if typing.get_origin(item) in (Union, types.UnionType):
        for a in typing.get_args(item):
            v = _tag_default(a, key, None)
            if v is not None:
                return v
    return fallback


def _rows(model, prefix: str, note: str = "", only=None, skip=()) -> list[str]:
    import typing
    from pydantic_core import PydanticUndefined
    out = []
    for name, f in model.model_fields.items():
        if (only is not None and name not in only) or name in skip:
            continue
        ann = f.annotation
        sub = ann if isinstance(ann, type) and issubclass(ann, BaseModel) else None
        if sub is not None and not issubclass(sub, ScheduleConfig):
            out += _rows(sub, f"{prefix}{name}.")
            continue
        listed = typing.get_origin(ann) is list
        item = typing.get_args(ann)[0] if listed else ann
        members = _members(item)
        if (listed or sub is None) and members and all(isinstance(m, type) and issubclass(m, BaseModel)
                                                      and not issubclass(m, ScheduleConfig)
                                                      for m in members):
            # a list of tables ([[probes]]) or an optional table ([wavemaker]), one or more types
            head = f"{prefix}{name}[]." if listed else f"{prefix}{name}."
            # the discriminating key: the one whose default differs between every member
            tagkey = next((k for k in ("type", "wave")
                           if all(k in m.model_fields for m in members)
                           and len({m.model_fields[k].default for m in members}) == len(members)),
                          None)
            out.append(f"| `{prefix}{name}` | {'[]' if listed else f.default} | - | {f.description} |")
            common = set.intersection(*(set(m.model_fields) for m in members)) - {tagkey} \
                if len(members) > 1 else set()
            if tagkey and len(members) > 1:
                tf = members[0].model_fields[tagkey]
                kinds = ", ".join(f'"{m.model_fields[tagkey].default}"' for m in members)
                desc = f"one of {kinds}" + (f": {tf.description}" if tf.description else "")
                out.append(f"| `{head}{tagkey}` | {_tag_default(item, tagkey, tf.default)} | - "
                           f"| {desc} |")
            if common:
                out += _rows(members[0], head, f" (every {tagkey})", only=common)
            for m in members:
                t = m.model_fields.get(tagkey) if tagkey else None
                tag = f" ({tagkey} = \"{t.default}\")" if t is not None and len(members) > 1 else ""
                out += _rows(m, head, tag, skip=common)
            continue
        if name in ("type", "wave") and note and "every" not in note:
            continue
        unit = (f.json_schema_extra or {}).get("unit", "")
        if f.default_factory is not None:
            d = f.default_factory()
        elif f.default is PydanticUndefined:
            d = "required"
        else:
            d = f.default
        if isinstance(d, BaseModel):
            d = "{" + ", ".join(f"{k} = {v}" for k, v in d.model_dump(exclude_none=True).items()) + "}"
        desc = (f.description or "") + note
        out.append(f"| `{prefix}{name}` | {d} | {unit} | {desc} |")
    return out


def parameter_table() -> str:
    """Markdown table of every case key: key, default, unit, meaning (docs/parameters.md, ``coastsph params``)."""
    lines = ["| key | default | unit | meaning |", "|---|---|---|---|"]
    return "\n".join(lines + _rows(Case, ""))
