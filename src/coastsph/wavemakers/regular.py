"""Regular waves of height H and period T, piston or flap (``wave = "regular"``, the default):
first-order wave-maker theory (Biesel transfer function from the linear dispersion relation), a
smooth ramp over ``ramp_periods``, and optionally the second-order correction of Madsen (1971)
that suppresses the spurious free second harmonic (piston only)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar, Literal

from pydantic import model_validator

from ..config.fields import param
from ..waves.theory import flap_transfer, piston_transfer, wavelength, wavenumber
from .base import (G, HEIGHT_DESCRIPTION, WAVE_DESCRIPTION, PaddleSite, WaveMaker, WaveMakerConfig,
                   check_height, ramp)


class RegularConfig(WaveMakerConfig):
    """``[wavemaker]`` with ``wave = "regular"`` (or no ``wave``): regular waves H, T."""

    wave: Literal["regular"] = param("regular", "-", WAVE_DESCRIPTION)
    height: float | None = param(None, "m", HEIGHT_DESCRIPTION, gt=0)
    period: float | None = param(None, "s", "wave period T (regular waves)", gt=0)
    ramp_periods: float = param(2.0, "periods", "smooth start over this many periods (regular waves)", ge=0)
    order: Literal[1, 2] = param(1, "-", "2 adds Madsen's (1971) second-order correction (piston, regular)")

    absorbable: ClassVar[bool] = True

    @model_validator(mode="after")
    def _needs(self):
        if self.height is None:
            raise ValueError("height: a regular wave needs a height")
        if self.period is None:
            raise ValueError("period: a regular wave needs a period")
        return self

    def check(self, depth: float, g: float) -> None:
        check_height(self.height, depth)
        L = wavelength(self.period, depth, g)
        if self.height / L > 0.142 * math.tanh(2 * math.pi * depth / L):
            raise ValueError(f"wavemaker.height = {self.height} m: steeper than the Miche limit "
                             f"for T = {self.period} s in h = {depth:.4g} m (H/L = {self.height / L:.3f})")


@dataclass
class RegularPaddle(WaveMaker):
    """X(t) = r(t) [S/2 sin(w t) + S2/2 sin(2 w t)], S = H / (H/S)(kh) (piston or flap transfer
    function), r the ramp over ``ramp_periods``; with ``order = 2`` (piston) Madsen's (1971)
    second-order stroke S2/2 = H^2/(32 h) (3 cosh kh / sinh^3 kh - 2 / m1), m1 = H/S, as used by
    DualSPHysics (Altomare et al. 2017)."""

    height: float
    period: float
    depth: float
    ramp_periods: float = 2.0
    order: int = 1
    start: float = 0.0
    g: float = G

    config = RegularConfig

    @classmethod
    def from_config(cls, cfg: RegularConfig, site: PaddleSite) -> "RegularPaddle":
        return cls(cfg.height, cfg.period, site.depth, cfg.ramp_periods, cfg.order,
                   start=cfg.start_time, g=site.g, **site.rest(cfg.type))

    def __post_init__(self):
        if self.arm is None:
            self.arm = self.depth
        self.omega = 2.0 * math.pi / self.period
        self.k = wavenumber(self.omega, self.depth, self.g)
        kh = self.k * self.depth
        self.transfer = piston_transfer(kh) if self.kind == "piston" else flap_transfer(kh)
        self.stroke = self.height / self.transfer
        self.a2 = 0.0
        if self.order == 2:
            self.a2 = self.height ** 2 / (32.0 * self.depth) * (
                3.0 * math.cosh(kh) / math.sinh(kh) ** 3 - 2.0 / self.transfer)

    def motion(self, t):
        tt = t - self.start
        if tt <= 0:
            return 0.0, 0.0
        r, dr = ramp(tt, self.ramp_periods * self.period)
        w = self.omega
        a1 = 0.5 * self.stroke
        f = a1 * math.sin(w * tt) + self.a2 * math.sin(2 * w * tt)
        df = a1 * w * math.cos(w * tt) + 2 * w * self.a2 * math.cos(2 * w * tt)
        return r * f, dr * f + r * df

    def target_elevation(self, t: float) -> float:
        """First-order surface elevation the paddle makes at its face (m)."""
        tt = t - self.start
        if tt <= 0:
            return 0.0
        return ramp(tt, self.ramp_periods * self.period)[0] * 0.5 * self.height * math.cos(self.omega * tt)

    @property
    def max_excursion(self) -> float:
        return 0.5 * self.stroke + abs(self.a2)
