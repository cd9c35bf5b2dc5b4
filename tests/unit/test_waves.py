"""Wave theory and analysis against known answers."""

import math

import numpy as np
import pytest

from coastsph.waves import (agreement, flap_transfer, piston_transfer, separate, solitary_celerity,
                            solitary_profile, spectrum, stokes2_elevation, wavelength, wavenumber,
                            zero_crossing)

G = 9.81


L0 = G / (2 * math.pi)   # deep-water wavelength of a 1 s wave (m)


@pytest.mark.parametrize("h_over_L0, h_over_L, tanh_kh", [
    # the classical table of h/L against h/L0 (Wiegel 1954; Dean & Dalrymple, App. C)
    (0.01, 0.04032, 0.2480),     # shallow
    (0.1, 0.1410, 0.7093),       # intermediate
    (1.0, 1.0, 1.0),             # deep: L = L0
])
def test_dispersion_against_tabulated_values(h_over_L0, h_over_L, tanh_kh):
    h = h_over_L0 * L0
    k = wavenumber(2 * math.pi, h)
    assert h * k / (2 * math.pi) == pytest.approx(h_over_L, abs=6e-5)
    assert math.tanh(k * h) == pytest.approx(tanh_kh, abs=6e-5)
    assert (2 * math.pi) ** 2 == pytest.approx(G * k * math.tanh(k * h), rel=1e-12)


def test_dispersion_limits():
    T = 1.0
    assert wavelength(T, 100.0) == pytest.approx(G * T ** 2 / (2 * math.pi), rel=1e-10)
    assert wavelength(200.0, 0.1) == pytest.approx(200.0 * math.sqrt(G * 0.1), rel=1e-4)
    w = np.array([0.5, 1.0, 5.0])
    k = wavenumber(w, 2.0)
    assert np.allclose(w ** 2, G * k * np.tanh(2 * k), rtol=1e-12)


def test_transfer_functions_shallow_and_deep():
    assert piston_transfer(0.01) == pytest.approx(0.01, rel=1e-3)      # H/S -> kh (shallow)
    assert piston_transfer(10.0) == pytest.approx(2.0, rel=1e-6)       # H/S -> 2 (deep)
    assert flap_transfer(0.01) == pytest.approx(0.005, rel=2e-3)       # -> kh/2
    assert flap_transfer(10.0) == pytest.approx(2.0 * (1 - 1 / 10.0), rel=1e-3)


def test_solitary_profile_and_celerity():
    H, h = 0.07, 0.2
    assert solitary_celerity(H, h) == pytest.approx(math.sqrt(G * 0.27))
    x = np.linspace(-2, 2, 4001)
    e = solitary_profile(x, 0.0, H, h)
    assert e.max() == pytest.approx(H) and x[np.argmax(e)] == pytest.approx(0.0, abs=1e-3)
    e1 = solitary_profile(x, 0.5, H, h)
    assert x[np.argmax(e1)] == pytest.approx(0.5 * solitary_celerity(H, h), abs=1e-3)


def test_stokes2_crest_higher_than_trough():
    e = stokes2_elevation(0.0, np.linspace(0, 2, 2001), 0.1, 2.0, 0.5)
    assert e.max() > 0.05 > -e.min() and e.max() - e.min() == pytest.approx(0.1, rel=1e-3)


def test_agreement_statistics():
    t = np.linspace(0, 10, 1001)
    exp = 0.05 * np.sin(2 * np.pi * t / 2.0)
    a = agreement(t, exp, t, exp)
    assert (a.A_r, a.P_d, a.rmse, a.willmott, a.correlation) == pytest.approx((1, 0, 0, 1, 1))
    a = agreement(t, 0.8 * exp, t, exp)
    assert a.A_r == pytest.approx(0.8) and a.P_d == pytest.approx(0.2)
    # a quarter-period phase shift: same amplitude, P_d = sqrt(2)
    a = agreement(t, 0.05 * np.cos(2 * np.pi * t / 2.0), t, exp)
    assert a.A_r == pytest.approx(1.0, rel=1e-2) and a.P_d == pytest.approx(math.sqrt(2), rel=1e-2)
    # resampling: the simulated series on its own clock
    tn = np.linspace(-1, 12, 5001)
    a = agreement(tn, 0.05 * np.sin(2 * np.pi * tn / 2.0), t, exp)
    assert a.P_d < 1e-3 and a.n == 1001


def test_zero_crossing_and_spectrum_of_a_sine():
    t = np.arange(0, 60, 0.01)
    e = 0.5 * 0.08 * np.sin(2 * np.pi * t / 1.5)
    z = zero_crossing(t, e)
    assert z.H_mean == pytest.approx(0.08, rel=1e-3) and z.T_mean == pytest.approx(1.5, rel=1e-3)
    assert z.H_third == pytest.approx(0.08, rel=1e-3) and len(z.heights) == 39
    s = spectrum(t, e)
    assert s.Hm0 == pytest.approx(math.sqrt(2) * 0.08, rel=0.03)   # Hm0 = sqrt(2) H for a sine
    assert s.Tp == pytest.approx(1.5, rel=0.02)


@pytest.mark.parametrize("ngauges", [2, 3])
def test_separation_of_a_known_incident_and_reflected_pair(ngauges):
    h, T, Hi, Kr = 0.4, 1.6, 0.05, 0.3
    w = 2 * np.pi / T
    k = wavenumber(w, h)
    L = 2 * np.pi / k
    t = np.arange(0, 32, 0.02)
    xs = [3.0, 3.0 + 0.27 * L, 3.0 + 0.61 * L][:ngauges]
    etas = [0.5 * Hi * np.cos(k * x - w * t) + 0.5 * Kr * Hi * np.cos(-k * x - w * t + 0.7) for x in xs]
    s = separate(t, etas, xs, h)
    assert s.Kr == pytest.approx(Kr, rel=0.02)
    assert s.H_incident == pytest.approx(Hi, rel=0.02)
    assert s.H_reflected == pytest.approx(Kr * Hi, rel=0.03)
