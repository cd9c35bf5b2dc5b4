"""What every probe shares: its config model's base (:class:`ProbeConfig`, with
:class:`AtXConfig` and :class:`AtPointConfig` for probes placed at an x or at a point), the
sampling context and the probe interface (:class:`Probe`, whose ``config_model`` names the config
model and whose ``summaries``/``summarize`` give a sweep its per-member numbers)."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import ClassVar

import numpy as np

from ..config.fields import StrictModel, param
from ..sph.interaction import CellList, ParticleArrays
from ..sph.kernels import wendland_alpha
from ..sph.neighbours import sort_by_cell


class ProbeConfig(StrictModel):
    """The keys every ``[[probes]]`` entry has.  A probe type's model subclasses this and adds
    ``type: Literal["<key>"] = "<key>"`` (its key in case files) and its own keys."""

    marker_colour: ClassVar[str] = "k"   # colour of its mark in ``coastsph plot-geometry``

    name: str = param(..., "-", "probe name (a NetCDF coordinate value and a CSV column prefix)",
                      min_length=1, max_length=64, pattern=r"^[A-Za-z0-9_.+-]+$")
    data: str | None = param(None, "-", "file of measurements (two columns: time s, value) to plot "
                             "against, relative to the case file")
    data_scale: float = param(1.0, "-", "factor turning the data file's values into SI (0.01 for cm)")
    data_time_shift: float = param(0.0, "s", "added to the data file's times to put them on the "
                                   "run's clock")

    def position(self) -> tuple[float | None, float | None]:
        """(x, z) where the probe is drawn; None for a coordinate it does not have (an x only:
        a vertical line; neither: not drawn)."""
        return None, None

    def check(self, case, key: str) -> None:
        """Raise ValueError, one line naming ``key`` (e.g. 'probes.3') and the value, if this probe
        does not fit ``case`` (outside the flume, an unknown structure); called by
        :func:`coastsph.case.geometry.validate_case_geometry` after the names are checked unique."""

    def advise(self, built, key: str) -> list[str]:
        """Warnings, one line each naming ``key``, where the probe fits the case but cannot read
        what its name promises there (an overtopping section in the water, a run-up gauge on a
        vertical face, a point the wall treatment keeps dry); printed before a run
        (:func:`coastsph.case.advice.advise`)."""
        return []

    def _wall_distance(self, built, x: float, z: float) -> float:
        """Distance (m) from (x, z) to the nearest wall, bed or structure surface."""
        from shapely.geometry import Point as _P
        return float(built.geometry.wall_surface().distance(_P(x, z)))

    def _dbc_gap(self, built, key: str, dist: float, what: str) -> list[str]:
        """The warning for a point closer than h to a wall under the dynamic boundary."""
        ph = built.case.physics
        h = ph.h_factor * built.case.spacing
        if ph.boundary != "dbc" or dist >= h:
            return []
        return [f"{key} ({self.name!r}, {self.type}) is {dist:.3g} m from a wall, closer than "
                f"h = {h:.3g} m: physics.boundary = 'dbc' holds the water about h off walls, so "
                f"{what}; physics.boundary = 'mdbc' (the coastal preset) lets the water reach "
                f"the wall"]


class AtXConfig(ProbeConfig):
    """A probe at a vertical line x (m), inside the flume."""

    x: float = param(..., "m", "x of the probe")

    def position(self):
        return self.x, None

    def check(self, case, key: str) -> None:
        super().check(case, key)
        L = case.flume.length
        if not 0 <= self.x <= L:
            raise ValueError(f"{key}.x = {self.x} m ({self.name!r}) is outside the flume [0, {L}] m")


class AtPointConfig(AtXConfig):
    """A probe at a point (x, z) (m), inside the flume and not below the lowest bed point."""

    z: float = param(..., "m", "z of the probe")

    def position(self):
        return self.x, self.z

    def check(self, case, key: str) -> None:
        super().check(case, key)
        from ..config.bed import bed_z
        H = case.flume.height
        zb = float(bed_z(case, np.linspace(0, case.flume.length, 2001)).min())
        if not zb <= self.z <= H:
            raise ValueError(f"{key}.z = {self.z} m ({self.name!r}) is outside the flume [{zb}, {H}] m")


def read_measurements(path, scale: float = 1.0, time_shift: float = 0.0) -> np.ndarray:
    """A probe's data file (two columns, time s and value; '#' comments) as (time + time_shift,
    value * scale) columns."""
    d = np.loadtxt(path, comments="#", ndmin=2)
    return np.column_stack([d[:, 0] + time_shift, d[:, 1] * scale])


@dataclass
class ProbeContext:
    """One sampling instant: the model's particles sorted by cell (a private copy, so probes
    never change the model) and their pressures, computed once and shared by all probes."""

    model: object
    geometry: object

    @cached_property
    def sorted(self) -> dict:
        m = self.model
        p = m.particles
        order, cs = sort_by_cell(p.x, p.z, m.grid)
        pres = m.pressure()
        d = {k: np.ascontiguousarray(v[order]) for k, v in
             (("x", p.x), ("z", p.z), ("u", p.u), ("w", p.w), ("rho", p.rho), ("mass", p.mass),
              ("kind", p.kind), ("group", p.group))}
        d["p"] = np.ascontiguousarray(pres[order])
        d["cell_start"] = cs
        return d

    @cached_property
    def particles(self) -> ParticleArrays:
        """The sorted particles' arrays as the probe kernels take them (:mod:`.kernels`)."""
        s = self.sorted
        return ParticleArrays(s["x"], s["z"], s["u"], s["w"], s["rho"], s["mass"], s["kind"],
                              s["u"], s["w"])

    @cached_property
    def cells(self) -> CellList:
        """The cell list of the sorted particles, on the model's grid."""
        s = self.sorted
        return CellList.of(s["cell_start"], self.model.grid, s["z"], s["kind"])

    @property
    def h(self) -> float:
        return self.model.h

    @property
    def alpha(self) -> float:
        return wendland_alpha(self.model.h)

    def interpolate_corrected(self, px, pz, tx=None, tz=None, full_support=0.0) -> np.ndarray:
        """(n, 2): fluid volume fraction at the points and the first-order corrected pressure
        there, or extrapolated from there to the targets (tx, tz) along its gradient (only
        where fluid and walls fill ``full_support`` of the kernel support; else Shepard)."""
        from .kernels import extrapolate_corrected
        s = self.sorted
        px = np.ascontiguousarray(px, dtype=float)
        pz = np.ascontiguousarray(pz, dtype=float)
        tx = px if tx is None else np.ascontiguousarray(tx, dtype=float)
        tz = pz if tz is None else np.ascontiguousarray(tz, dtype=float)
        return extrapolate_corrected(tx, tz, px, pz, self.particles, s["p"], self.cells, self.h,
                                     self.alpha, full_support)

    def carried_pressure(self, px, pz) -> tuple[np.ndarray, np.ndarray]:
        """The fluid volume fraction S and the carried pressure (Pa) at the points: each fluid
        particle's pressure carried to the point along gravity, sum_b V_b W [p_b + rho_b g (z_b
        - z)] / S, as the mDBC wall particles take theirs (0 where S is 0)."""
        s = self.interpolate(px, pz)
        num = s[:, 1] + self.model.physics.gravity * s[:, 4]
        return s[:, 0], num / np.where(s[:, 0] > 0, s[:, 0], 1.0)

    def interpolate(self, px, pz) -> np.ndarray:
        """(n, 5): fluid volume fraction S and S-weighted sums of p, u, w and rho (z_b - z)
        at the points (:func:`coastsph.probes.kernels.interpolate_fluid`)."""
        from .kernels import interpolate_fluid
        s = self.sorted
        return interpolate_fluid(np.ascontiguousarray(px, dtype=float),
                                 np.ascontiguousarray(pz, dtype=float), self.particles, s["p"],
                                 self.cells, self.h, self.alpha)


@dataclass
class Variable:
    name: str
    units: str
    description: str


@dataclass(frozen=True)
class Summary:
    """One number a sweep keeps per member (a variable of ``sweep.nc``): a scalar, or with ``dim``
    one value per probe of the type, on that dimension (its coordinate holds the probe names)."""

    name: str
    units: str
    long_name: str
    dim: str | None = None


@dataclass(frozen=True)
class Record:
    """What the end-of-run summary of the probes reads (:meth:`Probe.results`): the record
    ``t0``-``t1`` (s) the wave statistics and discharges are taken over, the time ``still_end``
    (s) before which the water at the structures is still (the still-water load is the mean
    over it), and ``particle_volume``, one fluid particle's volume per metre width (m^2)."""

    t0: float
    t1: float
    still_end: float
    particle_volume: float

    def window(self, t) -> np.ndarray:
        t = np.asarray(t, float)
        return (t >= self.t0 - 1e-9) & (t <= self.t1 + 1e-9)

    def still(self, t) -> np.ndarray:
        """The samples before ``still_end`` (at least the first one)."""
        t = np.asarray(t, float)
        m = t <= self.still_end + 1e-9
        m[0] = True
        return m


@dataclass
class Probe:
    """A probe: ``config_model`` is its config model (whose ``type`` literal is the probe's key
    in case files), ``family`` names its NetCDF dimension (probes of one type share it),
    ``variables`` what each sample holds, ``coords`` per-probe values stored as coordinates
    (e.g. its x).  ``sample(ctx)`` returns one float per variable.  ``summaries`` declares what
    :meth:`summarize` takes from a finished run's ``probes.nc`` for a sweep."""

    config_model: ClassVar[type[ProbeConfig]] = ProbeConfig
    summaries: ClassVar[tuple[Summary, ...]] = ()
    #: the variable a measurement file is compared with (None: the probe's first variable)
    data_variable: ClassVar[str | None] = None
    #: what :meth:`results` gives per probe: quantity -> (unit, label), in the printed order
    result_units: ClassVar[dict[str, tuple[str, str]]] = {}

    config: object
    built: object
    family: str = "probe"
    variables: list = field(default_factory=list)

    @classmethod
    def key(cls) -> str:
        """The probe's ``type`` in case files (the default of its config model's ``type``)."""
        return cls.config_model.model_fields["type"].default

    @classmethod
    def summarize(cls, ds) -> dict:
        """The ``summaries`` of one run from its probes dataset (xarray): name -> a float, or for
        a summary with ``dim`` a dict probe name -> float; a name left out (no such probe in
        the run) is NaN in the sweep."""
        return {}

    @classmethod
    def results(cls, ds, rec: Record) -> dict:
        """The end-of-run summary of this type's probes (console and ``summary.json``): probe
        name -> {quantity: value} with the quantities of :attr:`result_units`, from the probes
        dataset ``ds`` over the record ``rec``; {} when the run has none of them."""
        return {}

    @property
    def name(self) -> str:
        return self.config.name

    @property
    def coords(self) -> dict:
        return {}

    def sample(self, ctx: ProbeContext) -> tuple:
        raise NotImplementedError

    def get_state(self) -> dict:
        """What a checkpoint must keep for this probe to continue exactly (JSON-able)."""
        return {}

    def set_state(self, st: dict) -> None:
        pass
