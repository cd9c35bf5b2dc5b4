"""The solitary-wave piston of the paper's Eq. 17-18 (Guizien & Barthelemy 2002): ``wave =
"solitary"``.  The analytic profile is Eq. 14-16 (:func:`coastsph.waves.solitary_profile`)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from pydantic import model_validator

from ..config.fields import param
from ..waves.theory import solitary_celerity, solitary_n
from .base import (G, HEIGHT_DESCRIPTION, WAVE_DESCRIPTION, PaddleSite, WaveMaker, WaveMakerConfig,
                   check_height)


class SolitaryConfig(WaveMakerConfig):
    """``[wavemaker]`` with ``wave = "solitary"``: one solitary wave of height H0."""

    wave: Literal["solitary"] = param("solitary", "-", WAVE_DESCRIPTION)
    height: float | None = param(None, "m", HEIGHT_DESCRIPTION, gt=0)

    @model_validator(mode="after")
    def _needs(self):
        if self.height is None:
            raise ValueError("height: a solitary wave needs a height")
        return self

    def check(self, depth: float, g: float) -> None:
        check_height(self.height, depth)
        if self.height > 0.78 * depth:
            raise ValueError(f"wavemaker.height = {self.height} m: a solitary wave higher than 0.78 h "
                             f"= {0.78 * depth:.4g} m breaks at the paddle")


@dataclass
class SolitaryPiston(WaveMaker):
    """Eq. 17-18: X(t) = (2 H0 / (h0 beta)) h0 tanh(beta C t'/2) / (h0 + H0 (1 - tanh^2(beta C t'/2))),
    beta = 2 sqrt(3 H0 / (4 h0^2 (H0 + h0))), C = sqrt(g (H0 + h0)), shifted so that the paddle
    starts at rest at t = start (t' = t - start - t_half, with tanh(-beta C t_half / 2) = -0.999)
    and moves forward by the stroke S = 4 sqrt(H0 (H0 + h0) / 3)."""

    height: float
    depth: float
    start: float = 0.0
    g: float = G

    config = SolitaryConfig

    @classmethod
    def from_config(cls, cfg: SolitaryConfig, site: PaddleSite) -> "SolitaryPiston":
        return cls(cfg.height, site.depth, start=cfg.start_time, g=site.g, **site.rest(cfg.type))

    def __post_init__(self):
        if self.arm is None:
            self.arm = self.depth
        self.beta = 2.0 * solitary_n(self.height, self.depth)
        self.c = solitary_celerity(self.height, self.depth, self.g)
        self.t_half = 2.0 * math.atanh(0.999) / (self.beta * self.c)
        self.x0 = self._X(-self.t_half)

    def _X(self, tp: float) -> float:
        H, h = self.height, self.depth
        th = math.tanh(0.5 * self.beta * self.c * tp)
        return (2.0 * H / (h * self.beta)) * h * th / (h + H * (1.0 - th * th))

    @property
    def stroke(self) -> float:
        return self._X(1e9) - self.x0

    @property
    def crest_time(self) -> float:
        """Time (s) at which the paddle moves fastest (the crest leaves the paddle)."""
        return self.start + self.t_half

    @property
    def max_excursion(self) -> float:
        return self.stroke

    @property
    def max_backward_excursion(self) -> float:
        return 0.0                       # the piston only moves forward

    def motion(self, t):
        tp = t - self.start - self.t_half
        if t <= self.start:
            return 0.0, 0.0
        d = 1e-6
        X = self._X(tp) - self.x0
        U = (self._X(tp + d) - self._X(tp - d)) / (2 * d)
        return X, U
