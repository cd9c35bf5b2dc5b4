"""Density filters (filters.py): MLS reproduces linear fields, Shepard constant fields."""

import numpy as np
import pytest

from coastsph.sph.filters import density_filter
from coastsph.sph.neighbours import Grid, sort_by_cell
from coastsph.sph.particles import FIXED, FLUID

DX = 0.01
H = 1.3 * DX
NX, NZ = 18, 14


def _field(x, z):
    return 1000.0 + 30.0 * x - 20.0 * z


def _setup(field, jitter=0.1, seed=0, wall=True):
    """Jittered fluid block [0, NX dx] x [0, NZ dz] plus (optionally) a row of wall particles
    below it; returns sorted arrays, grid and the interior / edge masks of the fluid."""
    rng = np.random.default_rng(seed)
    xs = (np.arange(NX) + 0.5) * DX
    zs = (np.arange(NZ) + 0.5) * DX
    X, Z = np.meshgrid(xs, zs)
    x = X.ravel() + rng.uniform(-jitter, jitter, X.size) * DX
    z = Z.ravel() + rng.uniform(-jitter, jitter, X.size) * DX
    kind = np.full(x.size, FLUID, dtype=np.int8)
    if wall:
        xw = (np.arange(-2, NX + 2) + 0.25) * DX
        x = np.concatenate([x, xw, xw + 0.5 * DX])
        z = np.concatenate([z, np.full(xw.size, -0.5 * DX), np.full(xw.size, -1.5 * DX)])
        kind = np.concatenate([kind, np.full(2 * xw.size, FIXED, dtype=np.int8)])
    rho = field(x, z)
    if wall:
        # boundary densities deliberately off the field: fluid sums must ignore them, and they
        # must come back unchanged
        rho[kind != FLUID] = 1234.5 + np.arange(np.count_nonzero(kind != FLUID))
    mass = field(x, z) * DX * DX
    grid = Grid.covering(-3 * DX, (NX + 3) * DX, -3 * DX, (NZ + 3) * DX, 2.05 * H)
    order, cs = sort_by_cell(x, z, grid)
    x, z, rho, mass, kind = (np.ascontiguousarray(a[order]) for a in (x, z, rho, mass, kind))
    # distance of each particle's nominal site from the block boundary
    margin = np.minimum.reduce([x, NX * DX - x, z, NZ * DX - z])
    fluid = kind == FLUID
    interior = fluid & (margin > 2.0 * H + 0.5 * DX)
    edge = fluid & (margin < DX)
    assert interior.sum() > 20 and edge.sum() > 20
    return x, z, rho, mass, kind, cs, grid, interior, edge


def _run(x, z, rho, mass, kind, cs, grid, use_mls):
    out = np.full(x.size, np.nan)
    density_filter(x, z, rho, mass, kind, cs, grid.xmin, grid.zmin, grid.cell, grid.ncx,
                   grid.ncz, H, use_mls, out)
    return out


@pytest.mark.parametrize("seed", [0, 1])
def test_mls_reproduces_linear_field_interior(seed):
    x, z, rho, mass, kind, cs, grid, interior, edge = _setup(_field, seed=seed)
    out = _run(x, z, rho, mass, kind, cs, grid, True)
    exact = _field(x, z)
    np.testing.assert_allclose(out[interior], exact[interior], rtol=1e-9, atol=0.0)


@pytest.mark.parametrize("seed", [0, 1])
def test_mls_reproduces_linear_field_at_edges(seed):
    """First-order consistency holds for one-sided supports too (edges and corners)."""
    x, z, rho, mass, kind, cs, grid, interior, edge = _setup(_field, seed=seed)
    out = _run(x, z, rho, mass, kind, cs, grid, True)
    exact = _field(x, z)
    fluid = kind == FLUID
    np.testing.assert_allclose(out[fluid], exact[fluid], rtol=1e-9, atol=0.0)


def test_boundary_particles_keep_density():
    x, z, rho, mass, kind, cs, grid, interior, edge = _setup(_field)
    for use_mls in (True, False):
        out = _run(x, z, rho, mass, kind, cs, grid, use_mls)
        assert np.array_equal(out[kind != FLUID], rho[kind != FLUID])


def test_shepard_reproduces_constant_field():
    const = lambda x, z: np.full_like(x, 1003.7)  # noqa: E731
    x, z, rho, mass, kind, cs, grid, interior, edge = _setup(const)
    fluid = kind == FLUID
    out = _run(x, z, rho, mass, kind, cs, grid, False)
    np.testing.assert_allclose(out[fluid], 1003.7, rtol=1e-12, atol=0.0)
    out = _run(x, z, rho, mass, kind, cs, grid, True)
    np.testing.assert_allclose(out[fluid], 1003.7, rtol=1e-9, atol=0.0)


def test_shepard_does_not_reproduce_linear_field_at_edges():
    x, z, rho, mass, kind, cs, grid, interior, edge = _setup(_field, jitter=0.0)
    out = _run(x, z, rho, mass, kind, cs, grid, False)
    err = np.abs(out - _field(x, z)) / _field(x, z)
    # one-sided support biases the Shepard average by ~ grad rho * h / rho ~ 1e-4
    assert err[edge].max() > 5e-5
    # on an unjittered lattice the interior is symmetric, so Shepard is (nearly) exact there
    assert err[interior].max() < 1e-10
    # and it still returns a weighted average of neighbouring values
    fluid = kind == FLUID
    assert np.all(out[fluid] > _field(x, z)[fluid].min() - 1e-9)
    assert np.all(out[fluid] < _field(x, z)[fluid].max() + 1e-9)


def test_mls_corrects_a_perturbed_field():
    """MLS is a filter: applied to noisy data it returns something different from the input
    (and closer to the underlying linear field in the interior)."""
    x, z, rho, mass, kind, cs, grid, interior, edge = _setup(_field, seed=3)
    rng = np.random.default_rng(7)
    fluid = kind == FLUID
    noisy = rho.copy()
    noisy[fluid] += rng.normal(0.0, 1.0, fluid.sum())
    out = _run(x, z, noisy, mass, kind, cs, grid, True)
    exact = _field(x, z)
    assert np.abs(out - exact)[interior].mean() < 0.5 * np.abs(noisy - exact)[interior].mean()
