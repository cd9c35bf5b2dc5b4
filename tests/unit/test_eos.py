"""Tait equation of state (Eq. 13) and the hydrostatic initial density (Eq. 19)."""

import math

import numpy as np
import pytest

from coastsph.sph.eos import hydrostatic_density, pressures, tait_b, tait_pressure, tait_sound_speed

RHO0 = 1000.0
GAMMA = 7.0
G = 9.81
C0 = 16.0 * math.sqrt(G * 0.3)
B = tait_b(C0, RHO0, GAMMA)


def _p(rho):
    rho = np.ascontiguousarray(rho, dtype=np.float64)
    out = np.empty_like(rho)
    pressures(rho, B, RHO0, GAMMA, out)
    return out


def test_tait_b():
    assert B == pytest.approx(C0 * C0 * RHO0 / GAMMA, rel=1e-15)


def test_pressure_zero_at_rho0():
    assert _p(np.array([RHO0]))[0] == 0.0
    assert tait_pressure(RHO0, B, RHO0, GAMMA) == 0.0


def test_pressure_at_one_percent_compression():
    expected = B * (1.01 ** 7 - 1.0)
    assert _p(np.array([1.01 * RHO0]))[0] == pytest.approx(expected, rel=1e-12)
    assert tait_pressure(1.01 * RHO0, B, RHO0, GAMMA) == pytest.approx(expected, rel=1e-12)


def test_pressure_vectorised_and_sign():
    rho = np.linspace(0.98 * RHO0, 1.02 * RHO0, 41)
    p = _p(rho)
    np.testing.assert_allclose(p, B * ((rho / RHO0) ** GAMMA - 1.0), rtol=1e-13, atol=1e-9)
    assert np.all(np.diff(p) > 0.0)
    assert np.all(p[rho < RHO0] < 0.0) and np.all(p[rho > RHO0] > 0.0)


def test_sound_speed():
    assert tait_sound_speed(RHO0, C0, RHO0, GAMMA) == pytest.approx(C0, rel=1e-15)
    assert tait_sound_speed(1.01 * RHO0, C0, RHO0, GAMMA) == pytest.approx(
        C0 * 1.01 ** 3, rel=1e-13)


def test_hydrostatic_density_roundtrip():
    H = 0.3
    z = np.linspace(0.0, H - 0.02, 57)
    rho = hydrostatic_density(z, H, RHO0, G, B, GAMMA)
    assert np.all(rho > RHO0)
    assert np.all(np.diff(rho) < 0.0)  # denser with depth
    np.testing.assert_allclose(_p(rho), RHO0 * G * (H - z), rtol=1e-12, atol=0.0)


def test_hydrostatic_density_above_surface_is_rho0():
    H = 0.3
    z = np.array([H, H + 1e-3, H + 1.0])
    rho = hydrostatic_density(z, H, RHO0, G, B, GAMMA)
    assert np.all(rho == RHO0)
    assert np.all(_p(rho) == 0.0)
