"""The case's open ends: ``[inlet]`` at x = 0 (the waves of ``[wavemaker]`` imposed from theory,
with no paddle) and ``[outlet]`` at x = flume.length (waves leave); their config, checks and
the :class:`coastsph.sph.openbc.OpenBoundary` objects the model runs with.

An inlet replaces the paddle and the left wall: the ``[wavemaker]`` table then only says which
waves come in (its H, T, sea state or focused group, ramp and start time); the waves are those
the paddle would mean to make at its face (its target elevation), imposed at x = 0.  An outlet
replaces the right wall.  The bed goes on under each buffer, flat at its height at the face.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..config.fields import StrictModel, param


class OpenEndConfig(StrictModel):
    """The keys of an open end (``[inlet]``, ``[outlet]``)."""

    absorb: bool = param(True, "-", "let the waves coming from the flume out: the buffer's "
                         "velocity corrected by the measured surface's departure from the "
                         "incident wave's (coastsph.sph.openbc)")
    layers: int | None = param(None, "spacings", "width of the buffer zone; omitted: the kernel "
                               "support 2h plus one spacing", ge=2, le=40)


class InletConfig(OpenEndConfig):
    """``[inlet]``: an open end at x = 0 where the waves of ``[wavemaker]`` (regular, bichromatic,
    irregular or focused; first order, or second-order Stokes for regular waves of
    ``order = 2``) come in from theory, in place of the paddle and the left wall."""

    paddle_distance: float = param(0.0, "m", "where the waves are referred to, seaward of the "
                                   "inlet: the inlet imposes the paddle's target wave as it "
                                   "would be this far from the paddle (each component's phase "
                                   "less k times it), so a flume cut short at its seaward end "
                                   "keeps the full flume's wave sequence at its gauges (the "
                                   "smooth start is not delayed)", ge=0.0, le=1e4)


class OutletConfig(OpenEndConfig):
    """``[outlet]``: an open end at x = flume.length where waves leave, in place of the right
    wall (the still-water level is kept there)."""


def buffer_layers(case, cfg: OpenEndConfig) -> int:
    """The buffer's width in spacings: ``layers``, or ceil(2h / spacing) + 1."""
    if cfg.layers is not None:
        return int(cfg.layers)
    return int(math.ceil(2.0 * case.physics.h_factor - 1e-9)) + 1


def ends(case) -> list[tuple[str, OpenEndConfig, float, int]]:
    """(name, config, x of the face (m), inward) of each open end the case has."""
    out = []
    if case.inlet is not None:
        out.append(("inlet", case.inlet, 0.0, 1))
    if case.outlet is not None:
        out.append(("outlet", case.outlet, float(case.flume.length), -1))
    return out


def reach_outside(case) -> tuple[float, float]:
    """How far (m) the buffers reach beyond x = 0 and beyond x = flume.length."""
    left = right = 0.0
    for name, cfg, _, inward in ends(case):
        w = buffer_layers(case, cfg) * case.spacing
        if inward > 0:
            left = w
        else:
            right = w
    return left, right


def check(case) -> None:
    """ValueError naming the key of an open end the case cannot have."""
    if not ends(case):
        return
    lv = case.water.level
    if lv is None:
        raise ValueError(f"{ends(case)[0][0]}: needs still water (water.level)")
    from ..config.bed import bed_z
    for name, _, x, _ in ends(case):
        if lv - float(bed_z(case, x)) <= 0:
            raise ValueError(f"{name}: the bed at x = {x:g} m is above the still-water level")
    if case.inlet is not None:
        wm = case.wavemaker
        if wm is None:
            raise ValueError("inlet: needs a [wavemaker] table to say which waves come in")
        if wm.wave not in ("regular", "bichromatic", "irregular", "focused"):
            raise ValueError(f"wavemaker.wave = {wm.wave!r}: an inlet imposes regular, "
                             f"bichromatic, irregular or focused waves")
        if wm.active_absorption:
            raise ValueError("wavemaker.active_absorption: the inlet absorbs by itself "
                             "(inlet.absorb); remove it")
        if wm.x is not None:
            raise ValueError("wavemaker.x: with an inlet there is no paddle to place")
        if getattr(wm, "order", 1) == 2 and wm.wave != "regular":
            raise ValueError("wavemaker.order = 2: an inlet imposes the first-order components "
                             "of a sea only; use order = 1")
        wm.check(lv - float(bed_z(case, 0.0)), case.physics.gravity)
    if case.outlet is not None and case.inlet is not None \
            and case.flume.length < 4 * sum(reach_outside(case)):
        raise ValueError(f"flume.length = {case.flume.length} m: too short between the inlet "
                         f"and the outlet")


def make(case, level: float, B: float, h: float) -> list:
    """The :class:`coastsph.sph.openbc.OpenBoundary` of each open end, at the represented
    still-water ``level`` (m), with the Tait ``B`` (Pa) and kernel length ``h`` (m)."""
    from ..config.bed import bed_z
    from ..sph.openbc import OpenBoundary
    ph = case.physics
    out = []
    wave = None
    omega_k = None
    if case.wavemaker is not None:
        from ..wavemakers import PaddleSite, make_wavemaker
        zb = float(bed_z(case, 0.0))
        maker = make_wavemaker(case.wavemaker.model_copy(update={"active_absorption": False}),
                               PaddleSite(level - zb, level, case.spacing, 0.0, zb, ph.gravity))
        try:
            inc = incident_from_maker(maker, level - zb, ph.gravity)
        except ValueError:
            inc = None
        if inc is not None:
            if case.inlet is not None:
                wave = dataclasses.replace(inc, x0=-float(case.inlet.paddle_distance))
            omega_k = inc.peak
    for name, cfg, x, inward in ends(case):
        zb = float(bed_z(case, x))
        ok = omega_k
        if ok is not None and inward < 0:
            # the peak wave's wavenumber in the depth at this end
            from ..waves.theory import wavenumber
            ok = (ok[0], float(wavenumber(ok[0], level - zb, ph.gravity)))
        out.append(OpenBoundary(name, x, inward, buffer_layers(case, cfg), case.spacing, zb,
                                level, ph.rho0, B, ph.gamma, ph.gravity,
                                wave=wave if inward > 0 else None, absorb=cfg.absorb,
                                omega_k=ok, reach=4.0 * h))
    return out


def incident_from_maker(maker, depth: float, g: float) -> IncidentWave:
    """The wave a :mod:`coastsph.wavemakers` maker means to make at its face, as an
    :class:`IncidentWave` at x0 = 0 in water ``depth`` (m): a regular maker's H, T, ramp and
    order; a component maker's (bichromatic, irregular, focused) amplitudes and phases.
    ValueError (naming the key) for a maker whose waves have no such form here (solitary, file)
    or a component sea of order 2."""
    from ..wavemakers.components import ComponentPaddle
    from ..wavemakers.regular import RegularPaddle
    from ..waves.incident import IncidentWave
    if isinstance(maker, RegularPaddle):
        return IncidentWave(np.array([0.5 * maker.height]), np.array([maker.omega]),
                            np.array([0.0]), depth, ramp=maker.ramp_periods * maker.period,
                            start=maker.start, stokes2=maker.height if maker.order == 2 else 0.0,
                            g=g)
    if isinstance(maker, ComponentPaddle):
        if maker.order == 2:
            raise ValueError("wavemaker.order = 2: an inlet imposes the first-order components "
                             "of a sea only (its bound second-order waves are not built); "
                             "use order = 1")
        return IncidentWave(maker.amps, maker.omegas, maker.phases, depth, ramp=maker.ramp_time,
                            start=maker.start, g=g)
    raise ValueError(f"wavemaker.wave: an inlet imposes regular, bichromatic, irregular or "
                     f"focused waves, not those of {type(maker).__name__}")
