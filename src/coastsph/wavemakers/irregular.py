"""Irregular waves of a design sea state (``wave = "irregular"``): a JONSWAP or
Pierson-Moskowitz spectrum of Hm0 and Tp cut into components of deterministic amplitude
sqrt(2 S df) and random phases drawn from ``seed`` (the same seed, the same sea), each made at
first order by its own transfer function (:mod:`.components`), with one ramp."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar, Literal

import numpy as np
from pydantic import model_validator

from ..config.fields import param
from ..waves.spectra import components
from ..waves.theory import wavelength
from .base import WAVE_DESCRIPTION, PaddleSite, WaveMakerConfig, check_height
from .components import ComponentPaddle


class SeaStateConfig(WaveMakerConfig):
    """The keys of a spectral sea state, shared by the irregular and focused makers."""

    spectrum: Literal["jonswap", "pierson-moskowitz"] = param(
        "jonswap", "-", "the sea state's spectrum (irregular, focused): JONSWAP or "
        "Pierson-Moskowitz (JONSWAP with gamma = 1)")
    hm0: float | None = param(None, "m", "significant wave height Hm0 = 4 sqrt(m0) of the sea "
                              "state (irregular, focused)", gt=0)
    tp: float | None = param(None, "s", "spectral peak period Tp (irregular, focused)", gt=0)
    gamma: float = param(3.3, "-", "JONSWAP peak enhancement factor (irregular, focused)", ge=1,
                         le=20)
    f_min: float = param(0.5, "fp", "lowest component frequency, in units of the peak frequency "
                         "1/Tp (irregular, focused)", gt=0)
    f_max: float = param(3.0, "fp", "highest component frequency, in units of 1/Tp (irregular, "
                         "focused)", gt=0)
    components: int = param(200, "-", "number of wave components (irregular, focused); the "
                            "signal repeats after components / ((f_max - f_min) / Tp) s",
                            ge=1, le=5000)
    ramp_periods: float = param(2.0, "Tp", "smooth start over this many peak periods "
                                "(irregular, focused)", ge=0)
    correction: list[tuple[float, float]] = param(
        [], "Hz, -", "the paddle's amplitude correction (irregular, focused): [f, factor] pairs "
        "interpolated onto the components (constant beyond the ends), each component asked for "
        "factor times its amplitude; from 'coastsph calibrate' on an empty-flume run")
    order: Literal[1, 2] = param(
        1, "-", "2 adds the second-order paddle motion that makes the bound waves of every "
        "pair of components without spurious free waves (Schaffer 1996, with the "
        "evanescent modes; piston only; irregular, focused)")
    subharmonic_cutoff: float = param(
        0.05, "fp", "with order = 2, difference interactions slower than this (in units of "
        "1/Tp) are left out: they are a slow paddle drift of tens of centimetres that makes "
        "almost no elevation (irregular, focused)", ge=0, lt=1)

    absorbable: ClassVar[bool] = True

    @model_validator(mode="after")
    def _needs_sea(self):
        if self.hm0 is None:
            raise ValueError(f"hm0: {self.wave} waves need the significant height Hm0")
        if self.tp is None:
            raise ValueError(f"tp: {self.wave} waves need the peak period Tp")
        if self.f_max <= self.f_min:
            raise ValueError(f"f_max = {self.f_max}: must exceed f_min = {self.f_min}")
        fs = [c[0] for c in self.correction]
        if any(b <= a for a, b in zip(fs, fs[1:])) or any(f <= 0 for f in fs):
            raise ValueError(f"correction: the frequencies {fs} must be positive and increasing")
        if any(not 0.2 <= c[1] <= 5.0 for c in self.correction):
            raise ValueError(f"correction: the factors {[c[1] for c in self.correction]} must "
                             "lie in 0.2-5")
        return self

    def check(self, depth: float, g: float) -> None:
        check_height(self.hm0, depth, "hm0")
        L = wavelength(self.tp, depth, g)
        if self.hm0 / L > 0.142 * math.tanh(2 * math.pi * depth / L):
            raise ValueError(f"wavemaker.hm0 = {self.hm0} m: steeper than the Miche limit for "
                             f"Tp = {self.tp} s in h = {depth:.4g} m")


class IrregularConfig(SeaStateConfig):
    """``[wavemaker]`` with ``wave = "irregular"``: a random sea of the spectrum."""

    wave: Literal["irregular"] = param("irregular", "-", WAVE_DESCRIPTION)
    seed: int = param(1, "-", "seed of the random phases (irregular): the same seed makes the "
                      "same sea", ge=0)


@dataclass(kw_only=True)
class SpectralPaddle(ComponentPaddle):
    """The spectrum's keys of a sea-state maker (irregular, focused)."""

    spectrum: str = "jonswap"
    tp: float = 1.0
    gamma: float = 3.3
    f_min: float = 0.5      # in units of 1/Tp
    f_max: float = 3.0
    n_components: int = 200

    @staticmethod
    def sea_kwargs(cfg: SeaStateConfig, site: PaddleSite) -> dict:
        """The constructor arguments every sea-state maker takes from its table and site."""
        return dict(spectrum=cfg.spectrum, tp=cfg.tp, gamma=cfg.gamma, f_min=cfg.f_min,
                    f_max=cfg.f_max, n_components=cfg.components, depth=site.depth,
                    ramp_time=cfg.ramp_periods * cfg.tp, start=cfg.start_time, g=site.g,
                    correction=[tuple(c) for c in cfg.correction], order=cfg.order,
                    min_difference=cfg.subharmonic_cutoff / cfg.tp,
                    **site.rest(cfg.type))

    @property
    def band(self) -> tuple[float, float]:
        """The component band (Hz)."""
        return self.f_min / self.tp, self.f_max / self.tp


@dataclass(kw_only=True)
class IrregularPaddle(SpectralPaddle):
    """Random-phase synthesis of the spectrum (:func:`coastsph.waves.spectra.components`):
    phases uniform on [0, 2 pi) from ``numpy.random.default_rng(seed)``."""

    hm0: float = 0.1
    seed: int = 1

    config = IrregularConfig

    @classmethod
    def from_config(cls, cfg: IrregularConfig, site: PaddleSite) -> "IrregularPaddle":
        return cls(hm0=cfg.hm0, seed=cfg.seed, **cls.sea_kwargs(cfg, site))

    def __post_init__(self):
        self.freqs, self.amps, self.df = components(self.spectrum, self.hm0, self.tp, self.gamma,
                                                    *self.band, self.n_components)
        self.phases = np.random.default_rng(self.seed).uniform(0.0, 2.0 * math.pi,
                                                               self.n_components)
        self._setup()

    @property
    def repeat_period(self) -> float:
        """The signal repeats after 1/df (s)."""
        return 1.0 / self.df
