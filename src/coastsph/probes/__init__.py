"""Probes: gauges sampled on a schedule and written to NetCDF and CSV.

A probe type is one config model and one class, registered in one place, ``PROBE_TYPES`` below.
To add a probe:

1. In a module here, write its config model: a subclass of
   :class:`~coastsph.probes.base.ProbeConfig` (or :class:`~coastsph.probes.base.AtXConfig` /
   :class:`~coastsph.probes.base.AtPointConfig` for one at an x / at a point, which check that it
   is inside the flume and say where ``coastsph plot-geometry`` draws it) with
   ``type: Literal["<key>"] = "<key>"`` and its keys (each a :func:`coastsph.config.param` with
   unit and description); override ``check(case, key)`` if it refers to anything else in the case.
2. Next to it, write the class: a subclass of :class:`~coastsph.probes.base.Probe` with
   ``config_model = <the model>``, ``__init__(config, built)`` naming its family and variables,
   and ``sample(ctx)``; optionally ``summaries`` and ``summarize(ds)`` for sweeps.
3. Add the class to ``PROBE_TYPES`` below.

From ``PROBE_TYPES`` come :func:`make_probes`, the ``Case.probes`` union in :mod:`coastsph.case.schema`
(and so the parameter table and the error locations), the geometry checks and the sweep
summaries.
"""

from __future__ import annotations

from typing import Annotated, Union

from pydantic import Field

from .base import AtPointConfig, AtXConfig, Probe, ProbeConfig, ProbeContext, Summary, Variable
from .gauges import FrontGauge, InundationGauge, SurfaceGauge, surface_elevation
from .points import PressureProbe, VelocityProbe
from .recorder import ProbeRecorder
from .runup import RunupGauge
from .structures import OvertoppingSection, StructureForce

# every probe type, in the order of the parameter table and of the sweep's summaries
PROBE_TYPES: tuple[type[Probe], ...] = (
    SurfaceGauge,
    InundationGauge,
    PressureProbe,
    VelocityProbe,
    OvertoppingSection,
    StructureForce,
    FrontGauge,
    RunupGauge,
)

REGISTRY: dict[str, type[Probe]] = {cls.key(): cls for cls in PROBE_TYPES}
if len(REGISTRY) != len(PROBE_TYPES):  # pragma: no cover - a programming error
    raise RuntimeError("two probe types share a key")

# the config models' discriminated union, for Case.probes
PROBE_CONFIG_UNION = Annotated[Union[tuple(cls.config_model for cls in PROBE_TYPES)],
                               Field(discriminator="type")]


def probe_types_text() -> str:
    """The keys of the probe types as a phrase ('surface, inundation, ..., front')."""
    return ", ".join(REGISTRY)


def make_probes(built) -> list[Probe]:
    """One probe object per ``[[probes]]`` entry of the case."""
    return [REGISTRY[c.type](c, built) for c in built.case.probes]


__all__ = ["Probe", "ProbeConfig", "AtXConfig", "AtPointConfig", "ProbeContext", "Variable",
           "Summary", "PROBE_TYPES", "REGISTRY", "PROBE_CONFIG_UNION", "probe_types_text",
           "make_probes", "ProbeRecorder", "surface_elevation"]
