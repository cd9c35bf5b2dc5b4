"""Active absorption: a piston that follows another maker's motion and adds a correction that
absorbs the waves coming back to the paddle (``active_absorption = true``)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..sph.particles import FLUID
from .base import G, WaveMaker


@dataclass
class ActiveAbsorption(WaveMaker):
    """Wraps the ``target`` maker: a piston whose motion is the target's plus an absorbing
    correction X_c(t) = int U_c dt, U_c = sqrt(g/h) (eta_target - eta_measured) (the
    shallow-water form of the active absorption of Schaffer & Klopman 2000), so that waves
    reflected back to the paddle are absorbed instead of re-reflected; eta is measured after
    each step as the top of the water within 3 spacings in front of the paddle face.

    Drift control: the loop acts on the error's departure from its running mean over
    ``drift_time`` (s), and the correction is pulled back to the rest position over the same
    time, U_c = sqrt(g/h) (e - <e>) - X_c / drift_time, as laboratory absorption filters out
    the mean.  Without it a steady error - a level a few millimetres off the target's (the
    lattice's represented level, set-down, water lost over a structure) - is integrated into
    a steady forward drift: 2 mm in 0.3 m of water is 1.1 m of travel in 100 s.

    The rest position is the target's; the excursions and ``target_elevation`` are the
    target's (the theory's; the correction is not known in advance)."""

    target: WaveMaker
    depth: float
    level: float
    spacing: float
    g: float = G
    drift_time: float = 20.0
    xc: float = 0.0
    uc: float = 0.0
    em: float = 0.0
    # the rest position is the target's, not a constructor argument
    kind: str = field(init=False, default="piston")
    x_face: float = field(init=False, default=0.0)
    z_hinge: float = field(init=False, default=0.0)
    arm: float | None = field(init=False, default=None)

    def __post_init__(self):
        if self.target.kind != "piston":
            raise ValueError("active_absorption: only for a piston")
        self.x_face, self.z_hinge, self.arm = self.target.x_face, self.target.z_hinge, self.target.arm

    def motion(self, t):
        X, U = self.target.motion(t)
        return X + self.xc, U + self.uc

    @property
    def max_excursion(self) -> float:
        return self.target.max_excursion

    @property
    def max_backward_excursion(self) -> float:
        return self.target.max_backward_excursion

    def target_elevation(self, t: float) -> float:
        return self.target.target_elevation(t)

    def get_state(self) -> dict:
        st = {"xc": self.xc, "uc": self.uc, "em": self.em}
        inner = self.target.get_state()
        if inner:
            st["target"] = inner
        return st

    def set_state(self, st: dict) -> None:
        self.xc, self.uc = float(st["xc"]), float(st["uc"])
        self.em = float(st.get("em", 0.0))
        if "target" in st:
            self.target.set_state(st["target"])

    def after_step(self, model, dt: float) -> None:
        self.target.after_step(model, dt)
        face_x = self.face_x(model.time)
        p = model.particles
        sel = (p.kind == FLUID) & (p.x > face_x) & (p.x < face_x + 3.0 * self.spacing)
        if not np.any(sel):
            return
        eta = float(p.z[sel].max()) + 0.5 * self.spacing - self.level
        err = self.target.target_elevation(model.time) - eta
        uc = math.sqrt(self.g / self.depth) * (err - self.em) - self.xc / self.drift_time
        self.xc += 0.5 * (self.uc + uc) * dt
        self.uc = uc
        self.em += (err - self.em) * min(1.0, dt / self.drift_time)
