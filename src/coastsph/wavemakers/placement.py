"""Where the paddle stands and whether the ``[wavemaker]`` table fits the case: the paddle's rest
position, its largest excursion and the wave-maker checks (called from
:func:`coastsph.case.geometry.validate_case_geometry`)."""

from __future__ import annotations

import math

import numpy as np

from .base import PaddleSite, WaveMaker
from .registry import make_wavemaker


def _theory_maker(case) -> WaveMaker:
    """The case's maker at a face at x = 0 (for its excursions only)."""
    from ..config.bed import bed_z
    wm = case.wavemaker
    lv = case.water.level
    zb = float(bed_z(case, wm.x or 0.0))
    return make_wavemaker(wm, PaddleSite(lv - zb, lv, case.spacing, 0.0, zb, case.physics.gravity))


def paddle_x(case) -> float:
    """Rest position of the paddle face (m): ``wavemaker.x``, or the smallest multiple of the
    spacing that keeps the paddle's back layers inside the flume over its whole stroke."""
    wm = case.wavemaker
    if wm.x is not None:
        return float(wm.x)
    back = _theory_maker(case).max_backward_excursion
    dx = case.spacing
    return math.ceil((back + (case.physics.boundary_layers if back > 0 else 0) * dx) / dx - 1e-9) * dx


def paddle_amplitude(case) -> float:
    """Largest paddle excursion from rest (m), from the wave-maker theory."""
    return _theory_maker(case).max_excursion


def peak_period(wm) -> float | None:
    """The wave maker's peak period Tp, or its period for regular waves (s); None for a maker
    without one (solitary, file) or no maker."""
    return (getattr(wm, "tp", None) or getattr(wm, "period", None)) if wm is not None else None


def arrival_time(case, x: float) -> float | None:
    """When the sea reaches x (s): the maker's start, its ramp, and the travel of the peak
    period's group (linear group velocity over the depth at x = 0) from x = 0 to ``x`` (m).
    None for a maker without a (peak) period (solitary, file)."""
    from ..config.bed import bed_z
    from ..waves import group_velocity
    wm = case.wavemaker
    tp = peak_period(wm)
    if tp is None:
        return None
    depth = case.water.level - float(bed_z(case, np.array([0.0]))[0])
    ramp = float(getattr(wm, "ramp_periods", 0.0) or 0.0) * tp
    return float(wm.start_time) + ramp + x / group_velocity(tp, depth)


def paddle_site(case, level: float | None = None) -> PaddleSite:
    """The paddle's site: face at :func:`paddle_x`, the bed there, still-water ``level`` (default
    ``water.level``; the model uses the level its particles represent)."""
    from ..config.bed import bed_z
    xp = paddle_x(case)
    zb = float(bed_z(case, xp))
    lv = case.water.level if level is None else level
    return PaddleSite(lv - zb, lv, case.spacing, xp, zb, case.physics.gravity)


def validate_wavemaker(case) -> None:
    """Wave-maker checks, each naming its key: still water present, the bed below it at the
    paddle, the maker's own checks (``WaveMakerConfig.check``: wave height below the depth and
    the breaking limits, a readable paddle file), the paddle inside the flume."""
    from ..config.bed import bed_z
    wm = case.wavemaker
    lv = case.water.level
    if lv is None:
        raise ValueError("wavemaker: needs still water (water.level)")
    x = wm.x if wm.x is not None else 0.0
    h = lv - float(bed_z(case, x))
    if h <= 0:
        raise ValueError(f"wavemaker.x = {x} m: the bed there is above the still-water level")
    wm.check(h, case.physics.gravity)
    xp = paddle_x(case)
    amp = paddle_amplitude(case)
    if xp + amp > 0.5 * case.flume.length:
        raise ValueError(f"wavemaker: the paddle (rest x = {xp:.4g} m, stroke "
                         f"{amp:.4g} m) reaches past the middle of the flume")
