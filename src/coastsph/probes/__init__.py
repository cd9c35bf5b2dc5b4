"""Probes: gauges sampled on a schedule and written to NetCDF and CSV.

To add a probe: write a class (subclass of :class:`~coastsph.probes.base.Probe`) in a module
here, give it a config model in :mod:`coastsph.params` (``type = "..."``, added to the ``Probe``
union), and name it in ``REGISTRY`` below.
"""

from .base import Probe, ProbeContext, Variable
from .gauges import FrontGauge, InundationGauge, SurfaceGauge, surface_elevation
from .points import PressureProbe, VelocityProbe
from .recorder import ProbeRecorder
from .structures import OvertoppingSection, StructureForce

REGISTRY = {
    "surface": SurfaceGauge,
    "inundation": InundationGauge,
    "pressure": PressureProbe,
    "velocity": VelocityProbe,
    "overtopping": OvertoppingSection,
    "force": StructureForce,
    "front": FrontGauge,
}


def make_probes(built) -> list[Probe]:
    """One probe object per ``[[probes]]`` entry of the case."""
    return [REGISTRY[c.type](c, built) for c in built.case.probes]


__all__ = ["Probe", "ProbeContext", "Variable", "REGISTRY", "make_probes", "ProbeRecorder",
           "surface_elevation"]
