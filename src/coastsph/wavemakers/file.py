"""A paddle signal read from a file of time (s) and displacement (m): ``wave = "file"``."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import model_validator

from ..config.fields import param
from .base import WAVE_DESCRIPTION, PaddleSite, WaveMaker, WaveMakerConfig


def read_signal(path) -> np.ndarray:
    """The paddle file's rows (time s, displacement m, ...; '#' comments) as a 2-D array."""
    return np.loadtxt(path, comments="#", ndmin=2)


class FileConfig(WaveMakerConfig):
    """``[wavemaker]`` with ``wave = "file"``: the paddle follows a measured or designed signal."""

    wave: Literal["file"] = param("file", "-", WAVE_DESCRIPTION)
    file: str | None = param(None, "-", "paddle signal: two columns, time (s) and displacement (m, at "
                             "the still-water level for a flap), relative to the case file")

    @model_validator(mode="after")
    def _needs(self):
        if not self.file:
            raise ValueError("file: wave = 'file' needs a file")
        return self

    def check(self, depth: float, g: float) -> None:
        if not Path(self.file).is_file():
            raise ValueError(f"wavemaker.file = {self.file!r}: no such file")
        try:
            d = read_signal(self.file)
        except ValueError as e:
            raise ValueError(f"wavemaker.file = {self.file!r}: not two columns of numbers ({e})") from None
        if d.shape[1] < 2 or d.shape[0] < 2 or not np.all(np.isfinite(d[:, :2])) \
                or not np.all(np.diff(d[:, 0]) > 0):
            raise ValueError(f"wavemaker.file = {self.file!r}: needs two finite columns, time increasing")


@dataclass
class FilePaddle(WaveMaker):
    """Displacement X(t) (m) interpolated linearly in a table of (time s, X m); velocity from
    the table's slopes; at rest (X(t0)) before the first time and held after the last."""

    times: np.ndarray
    values: np.ndarray

    config = FileConfig

    @classmethod
    def from_config(cls, cfg: FileConfig, site: PaddleSite) -> "FilePaddle":
        d = read_signal(cfg.file)
        return cls(d[:, 0] + cfg.start_time, d[:, 1], **site.rest(cfg.type))

    def __post_init__(self):
        self.slopes = np.diff(self.values) / np.diff(self.times)

    def motion(self, t):
        ts = self.times
        if t <= ts[0] or t >= ts[-1]:
            return float(np.interp(t, ts, self.values)) - float(self.values[0]), 0.0
        i = int(np.searchsorted(ts, t, side="right")) - 1
        return float(np.interp(t, ts, self.values)) - float(self.values[0]), float(self.slopes[i])

    @property
    def max_excursion(self) -> float:
        return float(np.max(np.abs(self.values - self.values[0])))
