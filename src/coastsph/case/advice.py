"""Warnings before a run: the compromises a case makes that are not errors (the case makes
sense, but an answer will be weaker than it looks), one line each naming the key, printed on
the console and written to ``run.log`` before the run starts.

Each check is a function of the built case (:class:`coastsph.case.build.Built`) returning
warning lines; :data:`CHECKS` names them, and every probe adds its own
(:meth:`coastsph.probes.base.ProbeConfig.advise`).  A check is added by writing one function
and naming it in :data:`CHECKS`.
"""

from __future__ import annotations

import math

import numpy as np

from ..config.bed import bed_z

#: below this many particle spacings per wave height a wave is damped and its crest blurred
MIN_SPACINGS_PER_HEIGHT = 5.0


def wave_height(case) -> tuple[float, str] | None:
    """The wave height the case asks for (m) and the key that sets it: the wave maker's height
    (Hm0 for a sea state, the larger component of a bichromatic pair) or the initial wave's."""
    wm = case.wavemaker
    if wm is not None:
        for key in ("height", "hm0"):
            v = getattr(wm, key, None)
            if v:
                return float(v), f"wavemaker.{key}"
        hs = getattr(wm, "heights", None)
        if hs:
            return float(max(hs)), "wavemaker.heights"
    iw = case.initial_wave
    if iw is not None and getattr(iw, "height", None):
        return float(iw.height), "initial_wave.height"
    return None


def spacings_per_height(built) -> list[str]:
    """Fewer than about five particles per wave height."""
    case = built.case
    hk = wave_height(case)
    if hk is None:
        return []
    H, key = hk
    dx = case.spacing
    n = H / dx
    if n >= MIN_SPACINGS_PER_HEIGHT:
        return []
    return [f"{key} = {H:g} m is {n:.2g} particle spacings (spacing = {dx:g} m): with fewer than "
            f"about {MIN_SPACINGS_PER_HEIGHT:g} per wave height the wave is damped on its way and "
            f"its crest and the loads it brings are blurred; spacing <= "
            f"{H / MIN_SPACINGS_PER_HEIGHT:.3g} m gives {MIN_SPACINGS_PER_HEIGHT:g}"]


def level_spacings(level: float, z0: float, dx: float) -> list[float]:
    """The spacings nearest ``dx`` (one finer, one coarser) whose lattice rows, from the lowest
    ground ``z0``, end exactly at the still-water ``level`` (m)."""
    n = (level - z0) / dx
    out = []
    for k in (math.ceil(n), math.floor(n)):
        if k >= 1 and abs((level - z0) / k - dx) > 1e-12:
            out.append((level - z0) / k)
    return sorted(set(out), key=lambda s: abs(s - dx))


def lattice_level(built) -> list[str]:
    """The still-water level moved by the particle lattice, and what that does to the
    freeboard of each structure with a crest above the water."""
    case = built.case
    geo = built.geometry
    lv, rep = case.water.level, geo.represented_level
    if lv is None or rep is None or abs(rep - lv) < 1e-9:
        return []
    dx = case.spacing
    z0 = float(geo.ground_z.min())
    free = []
    for s in case.structures:
        top = getattr(s, "crest_height", None)
        if top is None and s.type == "polygon":
            top = max(p[1] for p in s.points)
        elif top is not None:
            top = float(bed_z(case, np.array([s.toe]))[0]) + top
        if top is not None and top > lv:
            rc, rc2 = top - lv, top - rep
            free.append(f"the freeboard of {s.name!r} {'grows' if rc2 > rc else 'shrinks'} from "
                        f"{rc:.4g} to {rc2:.4g} m ({100 * (rc2 / rc - 1):+.0f} %)")
    better = level_spacings(lv, z0, dx)
    keep = (" spacing = " + " or ".join(f"{s:.4g} m" for s in better) + " keeps the level"
            if better else "")
    return [f"water.level = {lv:g} m is represented by the particles as {rep:.4g} m (whole rows of "
            f"{dx:g} m from the lowest ground z = {z0:.4g} m), {100 * (rep - lv) / max(lv - z0, 1e-12):+.1f} % "
            f"of the depth" + (": " + "; ".join(free) if free else "") + ";" + keep]


def probe_advice(built) -> list[str]:
    """Each probe's own warnings (:meth:`~coastsph.probes.base.ProbeConfig.advise`)."""
    return [w for i, p in enumerate(built.case.probes) for w in p.advise(built, f"probes.{i}")]


#: the checks made before every run, in the order their warnings are printed
CHECKS = (spacings_per_height, lattice_level, probe_advice)


def advise(built) -> list[str]:
    """Every warning of :data:`CHECKS` for a built case, one line each."""
    return [w for check in CHECKS for w in check(built)]
