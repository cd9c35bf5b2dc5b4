"""EurOtop (2018) predictions: the equations at hand-computed points, their bands and ranges."""

import math

import numpy as np
import pytest

from coastsph.design import (breaker_parameter, discharge_uncertainty, overtopping_smooth_slope,
                             overtopping_vertical_wall, runup_smooth_slope, vertical_wall_impulsive,
                             wavelength_m10)
from coastsph.waves import spectrum
from coastsph.waves.spectra import components


def test_breaker_parameter_by_hand():
    # Hm0 = 1 m, Tm-1,0 = 5 s: L = 9.81 * 25 / (2 pi) = 39.03 m; slope 1:3 -> xi = 2.0825
    assert wavelength_m10(5.0) == pytest.approx(39.0327, rel=1e-5)
    assert breaker_parameter(1 / 3, 1.0, 5.0) == pytest.approx(2.0825, rel=1e-4)


def test_smooth_slope_overtopping_by_hand_and_its_band():
    p = overtopping_smooth_slope(1.0, 5.0, 2.0, 1 / 3)
    # breaking branch 0.023 / sqrt(1/3) * 2.0825 * exp(-(5.4 / 2.0825)^1.3) = 0.002630;
    # the maximum 0.09 exp(-3^1.3) = 0.001390 is smaller, times sqrt(g) = 0.004354 m^3/s/m
    assert p.value == pytest.approx(0.001390 * math.sqrt(9.81), rel=2e-3)
    assert p.low < p.value < p.high and p.high / p.low > 2.0
    assert p.valid and p.unit == "m^3/s/m"
    # a gentle slope: the breaking branch governs, xi = 0.694
    g = overtopping_smooth_slope(1.0, 5.0, 2.0, 1 / 9)
    xi = breaker_parameter(1 / 9, 1.0, 5.0)
    q_hand = 0.023 / math.sqrt(1 / 9) * xi * math.exp(-(2.7 * 2.0 / xi) ** 1.3) * math.sqrt(9.81)
    assert g.value == pytest.approx(q_hand, rel=1e-12)
    assert not g.valid and "slope 1:9" in g.outside_validity[0]
    # more freeboard, less water; a rough slope (gamma_f < 1), less still
    qs = [overtopping_smooth_slope(1.0, 5.0, rc, 1 / 3).value for rc in (0.5, 1.0, 2.0, 3.0)]
    assert np.all(np.diff(qs) < 0)
    assert overtopping_smooth_slope(1.0, 5.0, 2.0, 1 / 3, gamma_f=0.5).value < p.value
    with pytest.raises(ValueError, match="rc = -0.1"):
        overtopping_smooth_slope(1.0, 5.0, -0.1, 1 / 3)
    with pytest.raises(ValueError, match="hm0 = 0"):
        overtopping_smooth_slope(0.0, 5.0, 1.0, 1 / 3)


def test_vertical_wall_overtopping_by_hand():
    p = overtopping_vertical_wall(1.0, 1.5)
    assert p.value == pytest.approx(0.047 * math.exp(-(2.35 * 1.5) ** 1.3) * math.sqrt(9.81),
                                    rel=1e-12)
    assert p.low < p.value < p.high and p.valid
    # shallow water at the wall: impulsive, flagged
    assert vertical_wall_impulsive(1.0, 5.0, 2.0)            # 4 / 39.03 = 0.10 <= 0.23
    assert not vertical_wall_impulsive(1.0, 5.0, 4.0)        # 16 / 39.03 = 0.41
    q = overtopping_vertical_wall(1.0, 1.5, depth=2.0, tm10=5.0)
    assert not q.valid and "impulsive" in q.outside_validity[0]


def test_runup_by_hand_and_its_cap():
    r = runup_smooth_slope(1.0, 5.0, 1 / 4)
    xi = breaker_parameter(1 / 4, 1.0, 5.0)                  # 1.562
    assert r.value == pytest.approx(1.65 * xi, rel=1e-12)
    assert r.low < r.value < r.high
    steep = runup_smooth_slope(1.0, 8.0, 1 / 1.5)           # xi = 5.4: the surging cap
    xs = breaker_parameter(1 / 1.5, 1.0, 8.0)
    assert steep.value == pytest.approx(4.0 - 1.5 / math.sqrt(xs), rel=1e-12)


def test_discharge_uncertainty_of_a_record():
    assert discharge_uncertainty([0.3, 0.4], 100.0) == pytest.approx(0.005)
    assert discharge_uncertainty([], 50.0) == 0.0
    with pytest.raises(ValueError, match="record_s"):
        discharge_uncertainty([0.1], 0.0)


def test_spectrum_gives_tm10_of_a_synthetic_sea():
    f, a, df = components("jonswap", 0.1, 1.5, 3.3, 0.5 / 1.5, 3.0 / 1.5, 300)
    rng = np.random.default_rng(3)
    ph = rng.uniform(0, 2 * np.pi, f.size)
    t = np.arange(0.0, 1.0 / df, 0.02)
    eta = np.cos(np.outer(t, 2 * np.pi * f) + ph) @ a
    sp = spectrum(t, eta, nperseg=t.size // 8)
    tm10_exact = float(np.sum(a ** 2 / f) / np.sum(a ** 2))
    assert sp.Tm10 == pytest.approx(tm10_exact, rel=0.03)
    assert sp.Hm0 == pytest.approx(0.1, rel=0.03)


def test_goda_pressures_limits_and_integrals():
    from coastsph.design.goda import goda_wall
    from coastsph.waves import wavelength
    # a plain wall on a flat approach: no a2 term, and the base pressure is the bed's
    g = goda_wall(0.1, 1.5, 0.4, 0.2, rho=1000.0)
    assert g.alpha2 == 0.0 and g.p3 == pytest.approx(g.p2)
    L = wavelength(1.5, 0.4)
    assert g.p2 == pytest.approx(g.p1 / math.cosh(2 * math.pi * 0.4 / L))
    assert g.eta_star == pytest.approx(0.15) and g.p4 == 0.0       # the crest is above eta*
    # the force and moment are the integrals of the pressure profile (trapezoids, numerically)
    for crest in (0.05, 0.2):
        w = goda_wall(0.1, 1.5, 0.4, crest, rho=1000.0)
        y = np.linspace(0.0, 0.4 + min(crest, w.eta_star), 200001)   # height above the base
        p = np.interp(y, [0.0, 0.4, 0.4 + min(crest, w.eta_star)], [w.p3, w.p1, w.p4])
        def integral(v):
            return float(np.sum(0.5 * (v[1:] + v[:-1]) * np.diff(y)))
        assert w.force == pytest.approx(integral(p), rel=1e-6)
        assert w.moment == pytest.approx(integral(p * y), rel=1e-6)
    assert goda_wall(0.1, 1.5, 0.4, 0.05).p4 > 0.0 and goda_wall(0.1, 1.5, 0.4, 0.2).p4 == 0.0
    # a1 runs from 1.1 in shallow water to 0.6 in deep water
    assert goda_wall(0.1, 20.0, 0.4, 0.2).alpha1 == pytest.approx(1.1, abs=0.01)
    assert goda_wall(0.1, 0.6, 5.0, 0.2).alpha1 == pytest.approx(0.6, abs=1e-6)
    # a rubble mound (d < h) and a steeper approach (hb > h) add the a2 term: more pressure
    m = goda_wall(0.1, 1.5, 0.4, 0.2, base_depth=0.3, mound_depth=0.25, depth_5h=0.5, rho=1000.0)
    assert m.alpha2 > 0.0 and m.p1 > g.p1 and m.alpha3 > g.alpha3
    with pytest.raises(ValueError, match="mound_depth"):
        goda_wall(0.1, 1.5, 0.4, 0.2, base_depth=0.2, mound_depth=0.3)
    with pytest.raises(ValueError, match="crest = -0.1"):
        goda_wall(0.1, 1.5, 0.4, -0.1)


def test_takahashi_impulsive_coefficient():
    from coastsph.design.goda import goda_wall, takahashi_impulsive
    from coastsph.waves import wavelength
    L = wavelength(1.5, 0.4)
    # a plain wall on the bed: no impulsive pressure, Goda's a2 stands
    g = goda_wall(0.1, 1.5, 0.4, 0.2)
    assert abs(g.alpha_impulsive) < 0.01 and g.alpha_star == g.alpha2
    # the worst berm (BM / L = 0.12, d / h = 0.4): d1 = d2 = 0, aI1 = 1, aI = aI0 = Hmax / d,
    # capped at 2 for Hmax > 2 d
    assert takahashi_impulsive(0.25, L, 0.4, 0.16, 0.12 * L) == pytest.approx(0.25 / 0.16)
    assert takahashi_impulsive(0.4, L, 0.4, 0.16, 0.12 * L) == pytest.approx(2.0)
    # each side of the worst berm the coefficient falls off (cosh d1 in both directions)
    ai = [takahashi_impulsive(0.25, L, 0.4, 0.16, r * L) for r in (0.0, 0.06, 0.12, 0.2, 0.4)]
    assert ai[2] == max(ai) and ai[0] < ai[1] < ai[2] and ai[2] > ai[3] > ai[4]
    # where aI exceeds a2 it drives the pressure at the still-water level
    m = goda_wall(0.25, 1.5, 0.4, 0.2, base_depth=0.2, mound_depth=0.16, depth_5h=0.45,
                  berm_width=0.12 * L, rho=1000.0)
    assert m.alpha_star == pytest.approx(m.alpha_impulsive) and m.alpha_impulsive > m.alpha2
    assert m.p1 == pytest.approx((m.alpha1 + m.alpha_impulsive) * 1000.0 * 9.81 * 0.25)
    with pytest.raises(ValueError, match="berm_width"):
        goda_wall(0.1, 1.5, 0.4, 0.2, berm_width=-1.0)


def test_sea_state_statistics_of_a_synthetic_record():
    from coastsph.waves import sea_state
    f, a, df = components("jonswap", 0.1, 1.5, 3.3, 0.5 / 1.5, 3.0 / 1.5, 300)
    ph = np.random.default_rng(11).uniform(0, 2 * np.pi, f.size)
    t = np.arange(0.0, 1.0 / df, 0.02)
    eta = np.cos(np.outer(t, 2 * np.pi * f) + ph) @ a
    s = sea_state(t, eta, nperseg=t.size // 8)
    assert s.Hm0 == pytest.approx(0.1, rel=0.03) and s.Tp == pytest.approx(1.5, rel=0.05)
    # a narrow JONSWAP sea: H_1/3 a little below Hm0, H_max of ~120 waves about 1.6-2 H_1/3
    assert 0.85 * s.Hm0 < s.H_third < 1.02 * s.Hm0
    assert 1.3 * s.H_third < s.H_max < 2.2 * s.H_third
    assert s.waves == pytest.approx(s.record_s / s.T_mean, abs=2)
    assert s.record_s == pytest.approx(t[-1])
