"""What every wave maker shares: the ``[wavemaker]`` keys common to all makers, the paddle site,
and the :class:`WaveMaker` base class (piston and flap kinematics, excursions, hooks)."""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import ClassVar, Literal

import numpy as np
from pydantic import model_validator

from ..config.fields import StrictModel, param
from ..sph.motion import Motion

G = 9.81

WAVE_DESCRIPTION = ("solitary (Eq. 17-18), regular (Biesel, first or second order), bichromatic, "
                    "irregular (a JONSWAP or Pierson-Moskowitz sea), focused (a NewWave group) or "
                    "a paddle signal from 'file'")
HEIGHT_DESCRIPTION = "target wave height H (H0 for a solitary wave)"


def ramp(t: float, duration: float) -> tuple[float, float]:
    """Smooth ramp r(t) = (1 - cos(pi t / duration)) / 2 on [0, duration], 1 after; and dr/dt."""
    if duration <= 0 or t >= duration:
        return 1.0, 0.0
    if t <= 0:
        return 0.0, 0.0
    a = math.pi / duration
    return 0.5 * (1.0 - math.cos(a * t)), 0.5 * a * math.sin(a * t)


class WaveMakerConfig(StrictModel):
    """A paddle of moving boundary particles at the seaward end (it replaces the left wall).

    The keys every wave maker has; each maker's config subclasses this with its own
    ``wave: Literal["name"]`` (the tag of the ``[wavemaker]`` union) and keys."""

    type: Literal["piston", "flap"] = param(
        "piston", "-", "piston (rigid, horizontal) or flap (hinged at the bed)")
    wave: str = param("regular", "-", WAVE_DESCRIPTION)
    x: float | None = param(None, "m", "rest position of the paddle face; omitted: the smallest "
                            "multiple of the spacing that keeps the paddle inside the flume", ge=0)
    start_time: float = param(0.0, "s", "the paddle is at rest until this time", ge=0)
    active_absorption: bool = param(False, "-", "absorb waves returning to the paddle (piston; regular, "
                                    "bichromatic, irregular or focused waves): "
                                    "U_c = sqrt(g/h) (eta_target - eta_measured), its mean "
                                    "filtered out (drift control)")
    absorption_drift_periods: float = param(
        10.0, "T", "active absorption's drift control: the time over which the error's mean is "
        "taken and the correction pulled back to the rest position, in wave periods (the period "
        "or Tp; 2 s for other waves)", gt=0)

    #: whether :class:`~coastsph.wavemakers.absorption.ActiveAbsorption` can wrap this maker
    #: (it needs the maker's ``target_elevation``)
    absorbable: ClassVar[bool] = False

    @model_validator(mode="after")
    def _second_order(self):
        # the makers with an ``order`` key (regular, bichromatic, irregular, focused) share it
        if getattr(self, "order", 1) == 2 and self.type != "piston":
            raise ValueError("order = 2: the second-order correction is for a piston")
        return self

    @model_validator(mode="after")
    def _absorption(self):
        if self.active_absorption and not (self.absorbable and self.type == "piston"):
            raise ValueError("active_absorption: only for a piston making regular, bichromatic, "
                             "irregular or focused waves")
        return self

    def check(self, depth: float, g: float) -> None:
        """Checks that need the water depth at the paddle (m), each a ValueError naming its key;
        called by :func:`~coastsph.wavemakers.validate_wavemaker`.  Default: none."""


def check_height(height: float | None, depth: float, key: str = "height") -> None:
    """``wavemaker.<key>`` (a height, m) must be below the water depth at the paddle."""
    if height is not None and height >= depth:
        raise ValueError(f"wavemaker.{key} = {height} m is not smaller than the water depth "
                         f"at the paddle, {depth:.4g} m")


@dataclass(frozen=True)
class PaddleSite:
    """Where a paddle stands: the water depth h at its face (m), the still-water level z (m),
    the particle spacing (m), the rest x of its face (m), the bed z under it (m) and g (m/s^2)."""

    depth: float
    level: float
    spacing: float
    x_face: float = 0.0
    z_bed: float = 0.0
    g: float = G

    def rest(self, kind: str) -> dict:
        """The rest-position arguments of a :class:`WaveMaker` of type ``kind`` at this site."""
        return {"kind": kind, "x_face": self.x_face, "z_hinge": self.z_bed,
                "arm": self.level - self.z_bed}


@dataclass(kw_only=True)
class WaveMaker(Motion, ABC):
    """A paddle: a rigid piston (``kind = 'piston'``) or a flap hinged at (x_face, z_hinge)
    (``kind = 'flap'``) whose still-water-level point, ``arm`` above the hinge, moves by X(t).

    A maker gives :meth:`motion` (X(t) in m and dX/dt in m/s) and :attr:`max_excursion`; the
    base turns X into particle positions and velocities (:meth:`state`).  The rest position
    (``x_face``, ``z_hinge``, ``arm``) is given to the constructor, keyword only.  Makers named
    in the registry (:mod:`coastsph.wavemakers.registry`) also set ``config`` (their
    ``[wavemaker]`` model) and :meth:`from_config`.
    """

    kind: str = "piston"
    x_face: float = 0.0          # rest x of the paddle face (m); a flap's hinge is at this x
    z_hinge: float = 0.0         # z of a flap's hinge: the bed under the paddle (m)
    arm: float | None = None     # still-water level above the hinge (m); None: the maker's depth

    config: ClassVar[type[WaveMakerConfig]] = WaveMakerConfig

    @classmethod
    def from_config(cls, cfg: WaveMakerConfig, site: PaddleSite) -> "WaveMaker":
        """The maker for a validated ``[wavemaker]`` table of this maker's ``config``."""
        raise NotImplementedError(f"{cls.__name__} cannot be built from a [wavemaker] table")

    @abstractmethod
    def motion(self, t: float) -> tuple[float, float]:
        """Paddle (flap: still-water-level point) excursion X(t) (m) from rest and dX/dt (m/s)."""

    @property
    @abstractmethod
    def max_excursion(self) -> float:
        """Largest |X(t)| (m), from the wave-maker theory (sets the room the paddle needs)."""

    @property
    def max_backward_excursion(self) -> float:
        """Largest excursion behind the rest position, -min X(t) >= 0 (m); the paddle's back
        layers need this room inside the flume.  Default: :attr:`max_excursion`."""
        return self.max_excursion

    def displacement(self, t: float) -> float:
        """X(t) (m)."""
        return self.motion(t)[0]

    def face_x(self, t: float) -> float:
        """x of the paddle face (flap: at the still-water level) at time t (m)."""
        return self.x_face + self.displacement(t)

    def target_elevation(self, t: float) -> float:
        """Surface elevation the maker means to make at its face (m); active absorption needs it."""
        raise NotImplementedError(f"{type(self).__name__} has no target elevation")

    def state(self, t, xref, zref):
        X, U = self.motion(t)
        if self.kind == "piston":
            return xref + X, zref.copy(), np.full(xref.shape, U), np.zeros(xref.shape)
        arm = self.arm
        if arm is None:
            raise ValueError(f"{type(self).__name__}: a flap needs its arm (m)")
        # flap: rotate about the hinge by theta = atan(X / arm)
        th = math.atan2(X, arm)
        dth = U * arm / (arm ** 2 + X ** 2)
        rx, rz = xref - self.x_face, zref - self.z_hinge
        c, s = math.cos(th), math.sin(th)
        x = self.x_face + rx * c + rz * s
        z = self.z_hinge - rx * s + rz * c
        return x, z, dth * (z - self.z_hinge), -dth * (x - self.x_face)
