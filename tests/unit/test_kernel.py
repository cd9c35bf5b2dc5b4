"""Wendland C2 kernel (kernels.py): W = alpha (1 - q/2)^4 (2q + 1), alpha = 7/(4 pi h^2), q = r/h."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from coastsph.sph.kernels import kernel_gradient_factors, kernel_values, wendland_alpha

DX = 0.01


def _lattice_sum(h, point, dx=DX):
    """sum_b W(|point - r_b|) dx^2 over a square lattice of spacing dx through the origin."""
    n = int(math.ceil(2.0 * h / dx)) + 3
    k = np.arange(-n, n + 1) * dx
    X, Z = np.meshgrid(k, k)
    r = np.hypot(X.ravel() - point[0], Z.ravel() - point[1])
    return kernel_values(r, h).sum() * dx * dx


def _closed_form(r, h):
    q = r / h
    alpha = 7.0 / (4.0 * math.pi * h * h)
    return np.where(q < 2.0, alpha * (1.0 - 0.5 * q) ** 4 * (2.0 * q + 1.0), 0.0)


def test_alpha_value():
    h = 0.013
    assert wendland_alpha(h) == pytest.approx(7.0 / (4.0 * math.pi * h * h), rel=1e-15)


def test_values_match_closed_form():
    h = 0.013
    r = np.linspace(0.0, 2.5 * h, 501)
    np.testing.assert_allclose(kernel_values(r, h), _closed_form(r, h), rtol=1e-13, atol=0.0)
    # W(0) = alpha
    assert kernel_values(np.array([0.0]), h)[0] == pytest.approx(wendland_alpha(h), rel=1e-15)


@pytest.mark.parametrize("point", [(0.0, 0.0), (0.37 * DX, 0.21 * DX), (0.5 * DX, 0.5 * DX)],
                         ids=["lattice", "off-lattice", "cell-centre"])
def test_lattice_normalisation_h13(point):
    """At h = 1.3 dx the discrete sum is a quadrature of the unit integral.

    Note: with h = 1.3 dx the Wendland C2 lattice sum is *not* 1 within 1e-3: it is 1.0105 at a
    lattice point and 0.9932 at a cell centre (an inherent quadrature error of the kernel at
    this h/dx, not a normalisation bug: the continuous integral is 1 to 1e-14, see
    test_polar_integral).  So we bound it at 1.5e-2 here and test the tight 1e-3 bound where
    the lattice resolves the kernel (h >= 2.5 dx) and through the cell average below.
    """
    s = _lattice_sum(1.3 * DX, point)
    assert abs(s - 1.0) < 1.5e-2


@pytest.mark.parametrize("point", [(0.0, 0.0), (0.37 * DX, 0.21 * DX), (0.5 * DX, 0.5 * DX)],
                         ids=["lattice", "off-lattice", "cell-centre"])
def test_lattice_normalisation_resolved(point):
    s = _lattice_sum(2.5 * DX, point)
    assert abs(s - 1.0) < 1e-3


def test_lattice_normalisation_converges():
    """The lattice-point error shrinks as h/dx grows."""
    errs = [abs(_lattice_sum(f * DX, (0.0, 0.0)) - 1.0) for f in (1.0, 1.3, 2.0, 3.0)]
    assert all(a > b for a, b in zip(errs, errs[1:]))


def test_lattice_sum_cell_average_is_one():
    """Averaged over all positions in a lattice cell, the lattice sum is exactly int W dA = 1;
    a 24x24 midpoint average at h = 1.3 dx must reproduce that within 1e-3 (it would be off by
    the relative error of alpha if the normalisation were wrong)."""
    h = 1.3 * DX
    m = 24
    s = (np.arange(m) + 0.5) / m * DX
    vals = [_lattice_sum(h, (a, b)) for a in s for b in s]
    assert abs(np.mean(vals) - 1.0) < 1e-3


def test_gradient_factor_matches_finite_difference():
    h = 0.013
    r = np.linspace(1e-3 * h, 2.0 * h * (1.0 - 1e-3), 997)
    d = 1e-6 * h
    dwdr_fd = (kernel_values(r + d, h) - kernel_values(r - d, h)) / (2.0 * d)
    dwdr = kernel_gradient_factors(r, h) * r
    scale = np.abs(dwdr_fd).max()
    np.testing.assert_allclose(dwdr, dwdr_fd, rtol=1e-6, atol=1e-8 * scale)
    # dW/dr is negative throughout the open support (monotone decreasing kernel)
    assert np.all(dwdr < 0.0)


def test_gradient_factor_closed_form_and_finite_at_zero():
    h = 0.013
    alpha = wendland_alpha(h)
    r = np.linspace(0.0, 2.0 * h, 301, endpoint=False)
    t = 1.0 - 0.5 * r / h
    np.testing.assert_allclose(kernel_gradient_factors(r, h), -5.0 * alpha * t ** 3 / h ** 2,
                               rtol=1e-13)
    f0 = kernel_gradient_factors(np.array([0.0]), h)[0]
    assert math.isfinite(f0) and f0 == pytest.approx(-5.0 * alpha / h ** 2, rel=1e-14)


def test_zero_outside_support():
    h = 0.013
    r = np.concatenate([[2.0 * h], 2.0 * h * (1.0 + np.logspace(-12, 1, 50))])
    assert np.all(kernel_values(r, h) == 0.0)
    assert np.all(kernel_gradient_factors(r, h) == 0.0)
    # and strictly positive just inside
    r_in = np.array([2.0 * h * (1.0 - 1e-6)])
    assert kernel_values(r_in, h)[0] > 0.0
    assert kernel_gradient_factors(r_in, h)[0] < 0.0


@pytest.mark.parametrize("h", [0.013, 0.5, 2.0])
def test_polar_integral(h):
    """2 pi int_0^{2h} W r dr = 1."""
    val, err = quad(lambda r: 2.0 * math.pi * r * kernel_values(np.array([r]), h)[0], 0.0, 2.0 * h,
                    epsabs=1e-14, epsrel=1e-13)
    assert val == pytest.approx(1.0, abs=1e-10)
    # independent check: fine trapezoid
    r = np.linspace(0.0, 2.0 * h, 200001)
    trap = np.trapezoid(2.0 * math.pi * r * kernel_values(r, h), r)
    assert trap == pytest.approx(1.0, abs=1e-8)


def test_kernel_sum_counts_each_particle_once():
    """An isolated particle's kernel sum is its own m W(0); inside a lattice of spacing dx and
    mass rho0 dx^2 (h = 2 dx) it is rho0 within 1 %."""
    from coastsph.sph.kernels import kernel_sum, wendland_alpha
    dx, h, rho0 = 0.01, 0.02, 1000.0
    one = kernel_sum(np.array([0.0]), np.array([0.0]), np.array([2.0]), h)
    assert one[0] == pytest.approx(2.0 * wendland_alpha(h), rel=1e-12)
    X, Z = np.meshgrid(np.arange(20) * dx, np.arange(20) * dx)
    x, z = X.ravel(), Z.ravel()
    ks = kernel_sum(x, z, np.full(x.size, rho0 * dx * dx), h)
    inner = (np.minimum.reduce([x, z, 19 * dx - x, 19 * dx - z]) > 2 * h)
    assert np.allclose(ks[inner], rho0, rtol=0.01)
    assert ks[~inner].min() < 0.7 * rho0            # truncated at the edges
