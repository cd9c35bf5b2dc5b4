"""Every numerical and physical parameter of coastsph, with its unit and default, in one place.

Each field carries ``description`` (one line) and ``unit`` (SI); ``coastsph show`` and the
table in docs/parameters.md are generated from these models, so this file is the single source
of truth - except for the probes, each of whose config model sits next to its class in :mod:`coastsph.probes` (the
``Case.probes`` union is built from the registry there).  The shared base pieces
(:class:`StrictModel`, the field helper, :data:`Point`) are in :mod:`coastsph.config`.
Validation errors are turned into one-line messages naming the offending key by
:func:`coastsph.errors.format_validation_error`.
"""

from __future__ import annotations

import math
import types
from typing import Annotated, Literal, Union

from pydantic import BaseModel, Field, field_validator, model_validator

from .config import DefaultTag, Point, StrictModel, param
from .initial_wave import InitialWaveConfig
from .probes import PROBE_CONFIG_UNION, probe_types_text
# the probes' config models, re-exported under the names they had when they were defined here
from .probes.gauges import FrontConfig as FrontProbe  # noqa: F401
from .probes.gauges import InundationConfig as InundationProbe  # noqa: F401
from .probes.gauges import SurfaceConfig as SurfaceProbe  # noqa: F401
from .probes.points import PressureConfig as PressureProbe  # noqa: F401
from .probes.points import VelocityConfig as VelocityProbe  # noqa: F401
from .probes.structures import ForceConfig as ForceProbe  # noqa: F401
from .probes.structures import OvertoppingConfig as OvertoppingProbe  # noqa: F401
from .wavemakers import WAVEMAKER_CONFIG_UNION, WaveMakerConfig  # noqa: F401 (re-export)

_f = param  # the field helper (coastsph.config.param) under its short local name


class PhysicsParams(StrictModel):
    """The WCSPH-LES model of Mahmoudi et al. (2014); equation numbers are the paper's."""

    rho0: float = _f(1000.0, "kg/m^3", "reference density of water (Eq. 13)", gt=0)
    gravity: float = _f(9.81, "m/s^2", "gravitational acceleration, acting along -z", ge=0)
    gamma: float = _f(7.0, "-", "Tait exponent gamma (Eq. 13)", gt=1)
    sound_speed_factor: float = _f(
        16.0, "-", "k in c0 = k*sqrt(g*h0); k = 16 gives the paper's B = 256 g h0 rho0/gamma", gt=0)
    h_factor: float = _f(
        2.0, "-", "smoothing length h = h_factor * particle spacing; the paper uses 1.3 (which lets "
        "the fluid row on a floor slide in still water); 2.0 keeps the height of solitary and "
        "regular waves over 40 depths where 1.3-1.4 lose a third of it (docs/validation/"
        "fidelity.md)", gt=0.5, le=3.0)
    viscosity: Literal["laminar", "artificial"] = _f(
        "laminar", "-", "'laminar' = Lo & Shao (Eq. 6); 'artificial' = Monaghan (1992)")
    nu0: float = _f(1.0e-6, "m^2/s", "kinematic viscosity of water for the laminar term (Eq. 6)", ge=0)
    alpha_visc: float = _f(0.01, "-", "Monaghan artificial-viscosity coefficient alpha", ge=0)
    sps: bool = _f(True, "-", "sub-particle-scale (Smagorinsky) turbulence stress (Eq. 7-9)")
    sps_lagged: bool = _f(
        True, "-", "form the SPS stress from the velocity gradient of the previous force "
        "evaluation (one neighbour walk per evaluation, as DualSPHysics) instead of a fresh pass")
    cs_smagorinsky: float = _f(0.12, "-", "Smagorinsky constant Cs (Eq. 7)", ge=0)
    ci_blinn: float = _f(0.00066, "-", "isotropic SPS coefficient C_I of Blinn et al. (Eq. 7)", ge=0)
    xsph_eps: float = _f(0.5, "-", "XSPH coefficient epsilon (Eq. 11); 0 switches XSPH off", ge=0, le=1)
    xsph_continuity: bool = _f(
        False, "-", "continuity (Eq. 12) with the XSPH velocity the particles move with "
        "(coastsph.xsph_density), so that the density keeps following the kernel sum of the "
        "particles' positions; false: the flow velocity, the paper's model")
    density_filter: Literal["mls", "shepard", "none"] = _f(
        "mls", "-", "density filter: MLS (Dilts 1999), Shepard, or none")
    density_diffusion: float = _f(
        0.0, "-", "delta of the density diffusion term (Molteni & Colagrossi 2009, Fourtakas et al. "
        "2019 hydrostatic form; DualSPHysics uses 0.1); 0 = off, the paper's model", ge=0, le=1)
    artificial_pressure: float = _f(
        0.0, "-", "epsilon of Monaghan's (2000) artificial pressure against the tensile "
        "instability (particles clumping where the pressure is negative; 0.2 recommended); "
        "0 = off, the paper's model", ge=0, le=1)
    boundary: Literal["dbc", "mdbc"] = _f(
        "dbc", "-", "solid walls: 'dbc' dynamic boundary particles (Crespo et al. 2007, the "
        "paper's; density by continuity) or 'mdbc' (English et al. 2022: density extrapolated "
        "from the fluid at ghost nodes mirrored across the wall, coastsph.mdbc)")
    boundary_layout: Literal["layers", "stairs"] = _f(
        "layers", "-", "the outline the wall particles follow: 'layers' the true surfaces "
        "(slopes too), in rows from dx/2 behind them, staggered; 'stairs' the surfaces rounded "
        "to the fluid's lattice (the lattice cells whose centres are wet), so that on a slope "
        "fluid and wall rows match as on a flat bed: in still water on a 1:2 face the current "
        "the 'layers' outline drives up the face is 0.19 m/s, on stairs 0.01 m/s "
        "(docs/validation/walls.md)")
    wall_slip: Literal["no-slip", "free-slip", "wall"] = _f(
        "no-slip", "-", "mDBC wall velocity in the viscous terms: 'no-slip' (2 u_wall - "
        "u_ghost) or 'free-slip' (the ghost velocity mirrored in the wall; continuity sees that "
        "mirrored velocity in both), or 'wall': the wall's own velocity in every term, as "
        "DualSPHysics 5.0")
    wall_continuity: Literal["mirrored", "wall"] = _f(
        "mirrored", "-", "mDBC: the wall velocity continuity sees: 'mirrored' the ghost "
        "velocity mirrored in the wall (English et al. 2022; the flow continued into the wall "
        "without divergence), or 'wall' the wall's own (zero, or the paddle's), so that the "
        "fluid's density keeps following the kernel sum of its positions, wall particles "
        "included (docs/validation/packing.md); the viscous terms keep physics.wall_slip's")
    wall_guard: bool = _f(
        True, "-", "mDBC only: after each step put fluid that came within 0.1 dx of a wall "
        "surface (or went through it) back at 0.1 dx and remove its velocity into the wall "
        "(coastsph.mdbc.wall_guard); water of full depth resting on a wall, at dx/2, is not "
        "moved, but the thin water of a sloping shoreline can be held by it every step; the "
        "number of moves is in the run summary")
    shifting: Literal["none", "fickian"] = _f(
        "none", "-", "particle shifting at the end of each step (coastsph.shifting): 'fickian' "
        "(Lind et al. 2012, D = A h |u| dt as Skillen et al. 2013, tangential only at the free "
        "surface); 'none' = off, the paper's model")
    shifting_continuity: bool = _f(
        False, "-", "add to each particle's density what continuity would for the shifts "
        "(coastsph.xsph_density), so that it keeps following the kernel sum of the shifted "
        "positions; false: the fields are not corrected for the shift, as DualSPHysics")
    shifting_coefficient: float = _f(2.0, "-", "A of the shifting coefficient D = A h |u| dt",
                                     gt=0, le=10)
    shifting_surface: float = _f(
        1.5, "-", "position divergence below which a particle is at the free surface and is "
        "shifted along it only (2 inside the fluid in 2-D)", gt=0, lt=2)
    filter_mean_preserving: bool = _f(
        False, "-", "take from the density filter's correction its local mean (each particle's "
        "correction spread over its neighbours in proportion to W; "
        "coastsph.filters.remove_local_mean), so the filter removes the density's noise but "
        "changes no mass-weighted mean: the plain filter lowers the density of crowded "
        "particles a little at each application and the particles crowd further to make it up "
        "(docs/validation/packing.md); false: the plain filter, the paper's")
    filter_every: int = _f(30, "steps", "apply the density filter every N steps (0 = never)", ge=0)
    filter_interval: float | None = _f(
        None, "s", "apply the density filter every this many seconds of simulated time instead "
        "of every filter_every steps, so that a change of spacing or h_factor (which changes dt) "
        "does not change how often it acts; unset: filter_every", gt=0)
    boundary_layers: int | None = _f(
        None, "-", "number of staggered dynamic-boundary particle layers; unset: enough for the "
        "kernel support of the fluid next to a wall, max(3, ceil(2 h_factor - 1))", ge=2, le=6)

    @model_validator(mode="after")
    def _layers(self):
        if self.boundary_layers is None:
            # layer k sits (k + 1/2) spacings behind the wall, (k + 1) from the first fluid row
            self.__dict__["boundary_layers"] = max(3, math.ceil(2.0 * self.h_factor - 1.0 - 1e-9))
        return self


class TimeParams(StrictModel):
    """Time stepping: Monaghan (1989) predictor-corrector or Verlet, fixed or adaptive dt."""

    scheme: Literal["predictor-corrector", "verlet"] = _f(
        "predictor-corrector", "-", "time integrator: 'predictor-corrector' (Monaghan 1989, the "
        "paper's; two force evaluations a step) or 'verlet' (Verlet as in DualSPHysics, "
        "Gomez-Gesteira et al. 2012: one evaluation a step, a leap over two steps with an "
        "Euler-like step every verlet_steps; coastsph.model)")
    verlet_steps: int = _f(40, "steps", "verlet: take the Euler-like step every this many steps "
                           "(DualSPHysics' VerletSteps), which keeps the two interleaved "
                           "leapfrog sequences from drifting apart", ge=1)
    dt_mode: Literal["adaptive", "fixed"] = _f("adaptive", "-", "adaptive (CFL/force/viscous) or fixed dt")
    dt: float = _f(5.0e-5, "s", "time step when dt_mode = 'fixed' (the paper's 5e-5 s)", gt=0)
    cfl: float = _f(0.2, "-", "coefficient of the adaptive time-step conditions (Monaghan 1992)",
                    gt=0, le=1)
    dt_min: float = _f(1.0e-8, "s", "smallest allowed dt; a smaller one is reported as a blow-up", gt=0)
    remove_density_outside: tuple[float, float] | None = _f(
        None, "kg/m^3", "remove (and count) fluid particles whose density leaves this range, as "
        "DualSPHysics' RhopOutMin/RhopOutMax (700, 1300) do; unset: a fluid density outside 0.5-2 "
        "rho0 stops the run as a blow-up")
    remove_density_limit: float = _f(
        0.002, "-", "fraction of the fluid particles that may be removed for their density before "
        "the run stops as a blow-up", gt=0, le=1)

    @model_validator(mode="after")
    def _dt(self):
        if self.dt_mode == "fixed" and self.dt < self.dt_min:
            raise ValueError(f"time.dt = {self.dt} s is below time.dt_min = {self.dt_min} s")
        band = self.remove_density_outside
        if band is not None and not (0 < band[0] < band[1]):
            raise ValueError(f"time.remove_density_outside = {list(band)}: give [low, high] with "
                             f"0 < low < high (kg/m^3)")
        return self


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
        None, "s", "damped settling run before t = 0 (coastsph.settle); omitted: 0.3 s when there "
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
    """The design answers of a sea-state report (``coastsph report``, and ``coastsph validate``
    for irregular and focused waves): the record analysed, the gauges giving the incident sea at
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
                             "crest_height)")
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
    damping: list[DampingZone] = _f([], "-", "damping zones [[damping]] (numerical beaches)")
    physics: PhysicsParams = Field(default_factory=PhysicsParams)
    time: TimeParams = Field(default_factory=TimeParams)
    probes: list[Probe] = _f([], "-", f"probes [[probes]] (type {probe_types_text()})")
    output: OutputConfig = Field(default_factory=OutputConfig)
    validation: ValidationConfig = Field(default_factory=ValidationConfig)
    design: DesignConfig = Field(default_factory=DesignConfig)

    @model_validator(mode="after")
    def _check(self):
        from .geometry import validate_case_geometry
        validate_case_geometry(self)
        return self


def sound_speed(phys: PhysicsParams, depth: float) -> float:
    """c0 = k sqrt(g h0) (m/s); with k = 16, B = c0^2 rho0 / gamma = 256 g h0 rho0 / gamma."""
    return phys.sound_speed_factor * math.sqrt(max(phys.gravity, 1e-12) * depth)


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
