"""Overtopping sections and forces on structures."""

from __future__ import annotations

import numpy as np

from ..particles import FLUID
from .base import Probe, Variable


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


class StructureForce(Probe):
    """Force per metre width (N/m) of the water on a structure's boundary particles: the reaction
    to the pressure and laminar viscous pair forces they exert on the fluid (DualSPHysics'
    force gauges sum the same accelerations over the boundary particles)."""

    def __init__(self, config, built):
        super().__init__(config, built, "force_probe",
                         [Variable("fx", "N/m", "horizontal force per metre width"),
                          Variable("fz", "N/m", "vertical force per metre width")])
        self.gid = built.geometry.groups[config.structure]

    def sample(self, ctx):
        from .kernels import boundary_forces
        s = ctx.sorted
        m = ctx.model
        f = boundary_forces(s["x"], s["z"], s["u"], s["w"], s["rho"], s["p"], s["mass"], s["kind"],
                            s["group"], self.gid, s["cell_start"], *ctx.grid_args, ctx.h, ctx.alpha,
                            m.physics.nu0, 0.01 * ctx.h * ctx.h)
        return (float(np.sum(f[:, 0])), float(np.sum(f[:, 1])))
