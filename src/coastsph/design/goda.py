"""Goda's (1974; Goda 2000, *Random seas and design of maritime structures*, Sec. 4.2) design
wave pressures on an upright (vertical or composite) breakwater or sea wall, to set beside a
simulated force and overturning moment.

The pressure distribution (normal incidence beta = 0 unless given; pressures in Pa):

    eta*  = 0.75 (1 + cos b) Hmax                      (elevation where the pressure vanishes)
    p1    = 0.5 (1 + cos b) (a1 + a2 cos^2 b) rho g Hmax   (at the still-water level)
    p2    = p1 / cosh(2 pi h / L)                      (at the sea bed)
    p3    = a3 p1                                      (at the base of the upright section)
    p4    = p1 (1 - hc / eta*) if eta* > hc, else 0    (at the crest)
    a1    = 0.6 + 0.5 [(4 pi h / L) / sinh(4 pi h / L)]^2
    a2    = min((hb - d) / (3 hb) (Hmax / d)^2, 2 d / Hmax)
    a3    = 1 - (h' / h) (1 - 1 / cosh(2 pi h / L))

h the water depth at the wall (m), h' the depth of the base of the upright section below the
still-water level, d the depth over the rubble foundation's armour (h = h' = d for a plain wall on
the bed), hb the depth 5 H1/3 seaward of the wall, hc the crest height above still water, L the
wavelength at depth h for the design period (Goda uses T1/3), Hmax the design height (Goda's
1.8 H1/3 outside the surf zone).  The horizontal force per metre and its moment about the base of
the upright section integrate the trapezoids:

    P = (p1 + p3) h' / 2 + (p1 + p4) hc* / 2,          hc* = min(eta*, hc)
    M = (2 p1 + p3) h'^2 / 6 + (p1 + p4) h' hc* / 2 + (p1 + 2 p4) hc*^2 / 6

(the moment of the submerged trapezoid from the base; the part above still water about the
same point).

Takahashi's impulsive-pressure coefficient (Takahashi, Tanimoto & Shimosako 1994; Goda 2000
Sec. 4.2.5) replaces a2 by a* = max(a2, aI) where a rubble mound makes waves break on the wall:

    aI   = aI0 aI1,        aI0 = Hmax / d if Hmax <= 2 d, else 2
    aI1  = cos d2 / cosh d1            if d2 <= 0
         = 1 / (cosh d1 cosh^0.5 d2)   if d2 > 0
    d1   = 20 d11 (d11 <= 0), 15 d11 (d11 > 0);   d2 = 4.9 d22 (d22 <= 0), 3 d22 (d22 > 0)
    d11  = 0.93 (BM / L - 0.12) + 0.36 (0.4 - d / h)
    d22  = -0.36 (BM / L - 0.12) + 0.93 (0.4 - d / h)

BM the berm width of the mound in front of the wall (m).  For a plain wall on the bed (d = h,
BM = 0) aI is about -0.002 aI0: no impulsive pressure, Goda's estimate stands.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..waves.theory import wavelength
from .eurotop import require_positive

G = 9.81


@dataclass(frozen=True)
class GodaLoad:
    """Goda's pressures (Pa) at the still-water level (p1), bed (p2), base of the upright section
    (p3) and crest (p4); eta* (m); the coefficients a1, a2, a3; the horizontal force per metre
    (N/m) and its overturning moment about the base of the upright section (N m/m)."""

    p1: float
    p2: float
    p3: float
    p4: float
    eta_star: float
    alpha1: float
    alpha2: float
    alpha3: float
    force: float
    moment: float
    alpha_impulsive: float = 0.0
    alpha_star: float = 0.0


def goda_wall(hmax: float, period: float, depth: float, crest: float,
              base_depth: float | None = None, mound_depth: float | None = None,
              depth_5h: float | None = None, beta_deg: float = 0.0, rho: float = 1025.0,
              g: float = G, berm_width: float = 0.0) -> GodaLoad:
    """Goda's load for a design wave ``hmax`` (m) of ``period`` (s) on a wall in ``depth`` h (m)
    with crest ``crest`` hc (m above still water); ``base_depth`` h' and ``mound_depth`` d (m)
    default to h (a plain wall on the bed), ``depth_5h`` hb to h (a flat approach);
    ``beta_deg`` the angle of incidence from the wall's normal (deg); ``berm_width`` BM (m) the
    mound's berm in front of the wall, for Takahashi's impulsive coefficient.  ``rho`` (kg/m^3)
    defaults to sea water; pass a run's ``physics.rho0`` (1000) to set it beside a run, as the
    reports do."""
    require_positive(hmax=hmax, period=period, depth=depth)
    if crest < 0:
        raise ValueError(f"crest = {crest}: the crest must be at or above still water")
    hp = depth if base_depth is None else base_depth
    d = depth if mound_depth is None else mound_depth
    hb = depth if depth_5h is None else depth_5h
    if not 0 < d <= hp <= depth:
        raise ValueError(f"mound_depth = {d}, base_depth = {hp}: need 0 < d <= h' <= h = {depth}")
    b = math.radians(beta_deg)
    L = wavelength(period, depth, g)
    kh2 = 4.0 * math.pi * depth / L
    a1 = 0.6 + 0.5 * (kh2 / math.sinh(kh2)) ** 2
    a2 = max(0.0, min((hb - d) / (3.0 * hb) * (hmax / d) ** 2, 2.0 * d / hmax))
    if berm_width < 0:
        raise ValueError(f"berm_width = {berm_width}: must be >= 0")
    ai = takahashi_impulsive(hmax, L, depth, d, berm_width)
    a_star = max(a2, ai)
    ch = math.cosh(2.0 * math.pi * depth / L)
    a3 = 1.0 - hp / depth * (1.0 - 1.0 / ch)
    cb = math.cos(b)
    eta = 0.75 * (1.0 + cb) * hmax
    p1 = 0.5 * (1.0 + cb) * (a1 + a_star * cb * cb) * rho * g * hmax
    p2 = p1 / ch
    p3 = a3 * p1
    p4 = p1 * (1.0 - crest / eta) if eta > crest else 0.0
    hc = min(eta, crest)
    force = 0.5 * (p1 + p3) * hp + 0.5 * (p1 + p4) * hc
    moment = (2.0 * p1 + p3) * hp * hp / 6.0 + 0.5 * (p1 + p4) * hp * hc \
        + (p1 + 2.0 * p4) * hc * hc / 6.0
    return GodaLoad(p1, p2, p3, p4, eta, a1, a2, a3, force, moment, ai, a_star)


def takahashi_impulsive(hmax: float, wavelength_m: float, depth: float, mound_depth: float,
                        berm_width: float) -> float:
    """Takahashi's impulsive-pressure coefficient aI = aI0 aI1 (see the module's text):
    ``hmax`` (m), the wavelength L at the toe depth (m), the toe depth h, the depth d over the
    mound and its berm width BM (m)."""
    d = mound_depth
    ai0 = hmax / d if hmax <= 2.0 * d else 2.0
    x = berm_width / wavelength_m - 0.12
    y = 0.4 - d / depth
    d11 = 0.93 * x + 0.36 * y
    d22 = -0.36 * x + 0.93 * y
    d1 = 20.0 * d11 if d11 <= 0 else 15.0 * d11
    d2 = 4.9 * d22 if d22 <= 0 else 3.0 * d22
    if d2 <= 0:
        ai1 = math.cos(d2) / math.cosh(d1)
    else:
        ai1 = 1.0 / (math.cosh(d1) * math.sqrt(math.cosh(d2)))
    return ai0 * ai1
