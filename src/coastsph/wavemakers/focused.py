"""Focused wave groups (``wave = "focused"``): the NewWave group of Tromans, Anaturk &
Hagemeijer (1991), the expected shape of the largest crest of a sea state, made to come into
focus at ``focus_x`` at ``focus_time``, so that an extreme event takes seconds of simulation
instead of a storm's hours.  Linear focusing: each component's phase at the paddle is
phi_i = k_i (x_f - x_p) - w_i t_f, so all crests meet at (x_f, t_f) in linear theory; in the
flume the group's nonlinearity shifts the focus slightly (a few per cent of the distance for a
steep group, Baldock et al. 1996)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from pydantic import model_validator

from ..config.fields import param
from ..waves.spectra import expected_max_crest, newwave_amplitudes
from ..waves.theory import wavenumber
from .base import WAVE_DESCRIPTION, PaddleSite, check_height
from .irregular import SeaStateConfig, SpectralPaddle


class FocusedConfig(SeaStateConfig):
    """``[wavemaker]`` with ``wave = "focused"``: a NewWave group of the spectrum."""

    wave: Literal["focused"] = param("focused", "-", WAVE_DESCRIPTION)
    focus_x: float | None = param(None, "m", "where the group comes into focus (focused)")
    focus_time: float | None = param(None, "s", "when the group comes into focus (focused)", gt=0)
    crest: float | None = param(None, "m", "linear crest amplitude at the focus (focused); "
                                "omitted: the most probable largest crest of storm_waves waves, "
                                "Hm0 / 4 sqrt(2 ln N)", gt=0)
    storm_waves: float = param(1000.0, "-", "number of waves of the storm whose largest crest "
                               "the group stands for, when crest is omitted (focused)", gt=1)

    @model_validator(mode="after")
    def _needs_focus(self):
        if self.focus_x is None:
            raise ValueError("focus_x: a focused group needs its focus position")
        if self.focus_time is None:
            raise ValueError("focus_time: a focused group needs its focus time")
        return self

    def crest_amplitude(self) -> float:
        return self.crest if self.crest is not None else expected_max_crest(self.hm0,
                                                                            self.storm_waves)

    def check(self, depth: float, g: float) -> None:
        super().check(depth, g)
        check_height(self.crest_amplitude(), depth, "crest")


@dataclass(kw_only=True)
class FocusedPaddle(SpectralPaddle):
    """A NewWave group (:func:`coastsph.waves.spectra.newwave_amplitudes`) focused at
    (``focus_x``, ``focus_time``); ``x_face`` is the paddle's rest position."""

    crest: float = 0.05
    focus_x: float = 1.0
    focus_time: float = 10.0

    config = FocusedConfig

    @classmethod
    def from_config(cls, cfg: FocusedConfig, site: PaddleSite) -> "FocusedPaddle":
        return cls(crest=cfg.crest_amplitude(), focus_x=cfg.focus_x, focus_time=cfg.focus_time,
                   **cls.sea_kwargs(cfg, site))

    def __post_init__(self):
        self.freqs, self.amps, self.df = newwave_amplitudes(self.spectrum, self.crest, self.tp,
                                                            self.gamma, *self.band,
                                                            self.n_components)
        k = np.asarray(wavenumber(2.0 * np.pi * self.freqs, self.depth, self.g))
        t_f = self.focus_time - self.start
        self.phases = k * (self.focus_x - self.x_face) - 2.0 * np.pi * self.freqs * t_f
        self.k = k
        self._setup()

    def linear_elevation(self, x: float, t) -> np.ndarray:
        """The group's linear surface elevation (m) at x (m) at the times ``t`` (s), ramp left
        out: eta = sum a_i cos(k_i (x_f - x) - w_i (t_f - t)) = A at the focus."""
        tt = np.asarray(t, float)
        ph = (self.k * (self.focus_x - x))[None, :] - np.outer(self.focus_time - tt,
                                                               2.0 * np.pi * self.freqs)
        return np.cos(ph) @ self.amps
