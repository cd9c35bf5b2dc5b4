"""Bichromatic wave groups (``wave = "bichromatic"``): two regular components of heights H1, H2
and periods T1, T2 superposed at first order, each with its own Biesel transfer function (piston
or flap), and one smooth ramp.  The surface envelope beats with the group period
T_g = T1 T2 / |T1 - T2|; laboratories use such groups to study the long waves and the wave-group
loads that a single regular wave does not show (e.g. Baldock et al. 2000).  At first order
(``order = 1``) the group comes with a spurious free long wave and free second harmonics
beside the bound ones; ``order = 2`` (piston) adds the second-order paddle motion of
:mod:`coastsph.waves.second_order` that makes only the bound waves (the component paddle of
:mod:`.components` does the work)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar, Literal

import numpy as np

from ..config.fields import param
from ..waves.theory import flap_transfer, piston_transfer, wavelength, wavenumber
from .base import G, WAVE_DESCRIPTION, PaddleSite, WaveMaker, WaveMakerConfig, ramp
from .components import ComponentPaddle


class BichromaticConfig(WaveMakerConfig):
    """``[wavemaker]`` with ``wave = "bichromatic"``: two components (H1, T1) and (H2, T2)."""

    wave: Literal["bichromatic"] = param("bichromatic", "-", WAVE_DESCRIPTION)
    heights: tuple[float, float] = param(..., "m", "heights [H1, H2] of the two components "
                                         "(bichromatic)")
    periods: tuple[float, float] = param(..., "s", "periods [T1, T2] of the two components "
                                         "(bichromatic)")
    ramp_periods: float = param(2.0, "periods", "smooth start over this many of the longer "
                                "component period (bichromatic)", ge=0)
    order: Literal[1, 2] = param(1, "-", "2 adds the second-order paddle motion that makes the "
                                 "group's bound long wave and bound harmonics without spurious "
                                 "free waves (Schaffer 1996, with the evanescent modes; piston; "
                                 "bichromatic)")

    absorbable: ClassVar[bool] = True

    def check(self, depth: float, g: float) -> None:
        for name, vals in (("heights", self.heights), ("periods", self.periods)):
            if not all(v > 0 for v in vals):
                raise ValueError(f"wavemaker.{name} = {list(vals)}: both must be positive")
        if sum(self.heights) >= depth:
            raise ValueError(f"wavemaker.heights = {list(self.heights)}: H1 + H2 is not smaller "
                             f"than the water depth at the paddle, {depth:.4g} m")
        for H, T in zip(self.heights, self.periods):
            L = wavelength(T, depth, g)
            if H / L > 0.142 * math.tanh(2 * math.pi * depth / L):
                raise ValueError(f"wavemaker.heights = {list(self.heights)}: the component "
                                 f"H = {H} m, T = {T} s is steeper than the Miche limit in "
                                 f"h = {depth:.4g} m")


@dataclass
class BichromaticPaddle(WaveMaker):
    """X(t) = r(t) sum_i S_i/2 sin(w_i t), S_i = H_i / (H/S)(k_i h) (piston or flap transfer
    function of each component), r the ramp over ``ramp_periods`` x the longer period."""

    heights: tuple
    periods: tuple
    depth: float
    ramp_periods: float = 2.0
    start: float = 0.0
    g: float = G
    order: int = 1

    config = BichromaticConfig

    @classmethod
    def from_config(cls, cfg: BichromaticConfig, site: PaddleSite) -> "BichromaticPaddle":
        return cls(tuple(cfg.heights), tuple(cfg.periods), site.depth, cfg.ramp_periods,
                   start=cfg.start_time, g=site.g, order=cfg.order, **site.rest(cfg.type))

    def __post_init__(self):
        if self.arm is None:
            self.arm = self.depth
        self.omegas = [2.0 * math.pi / T for T in self.periods]
        tf = piston_transfer if self.kind == "piston" else flap_transfer
        self.strokes = [H / tf(wavenumber(w, self.depth, self.g) * self.depth)
                        for H, w in zip(self.heights, self.omegas)]
        self.ramp_time = self.ramp_periods * max(self.periods)
        self.second = None
        if self.order == 2:
            # the same two components, phase 0 (eta = H/2 cos w t, X = S/2 sin w t), with the
            # second-order motion added
            self.second = ComponentPaddle(
                depth=self.depth, ramp_time=self.ramp_time, start=self.start, g=self.g,
                freqs=np.array([1.0 / T for T in self.periods]),
                amps=0.5 * np.array(self.heights, float), phases=np.zeros(2), order=2,
                kind=self.kind, x_face=self.x_face, z_hinge=self.z_hinge, arm=self.arm)
            self.second._setup()

    def motion(self, t):
        if self.second is not None:
            return self.second.motion(t)
        tt = t - self.start
        if tt <= 0:
            return 0.0, 0.0
        r, dr = ramp(tt, self.ramp_time)
        f = sum(0.5 * s * math.sin(w * tt) for s, w in zip(self.strokes, self.omegas))
        df = sum(0.5 * s * w * math.cos(w * tt) for s, w in zip(self.strokes, self.omegas))
        return r * f, dr * f + r * df

    def target_elevation(self, t: float) -> float:
        """Surface elevation the paddle makes at its face (m): first order, plus the bound
        second-order waves with ``order = 2``."""
        if self.second is not None:
            return self.second.target_elevation(t)
        tt = t - self.start
        if tt <= 0:
            return 0.0
        r = ramp(tt, self.ramp_time)[0]
        return r * sum(0.5 * H * math.cos(w * tt) for H, w in zip(self.heights, self.omegas))

    @property
    def max_excursion(self) -> float:
        if self.second is not None:
            return self.second.max_excursion
        return 0.5 * sum(self.strokes)

    @property
    def max_backward_excursion(self) -> float:
        if self.second is not None:
            return self.second.max_backward_excursion
        return self.max_excursion
