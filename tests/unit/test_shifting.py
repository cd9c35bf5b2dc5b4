"""Particle shifting (coastsph.sph.shifting): down the concentration gradient inside the fluid, along
the surface at a free surface, nothing in still water, and a more uniform distribution."""

import numpy as np
import pytest

from coastsph.sph.interaction import CellList, ParticleArrays
from coastsph.sph.neighbours import Grid, sort_by_cell
from coastsph.sph.particles import FIXED, FLUID
from coastsph.sph.shifting import MAX_SHIFT, ShiftArrays, shifts

DX = 0.01
H = 2.0 * DX


def _lattice(nx=30, nz=20, top=True):
    xs = (np.arange(nx) + 0.5) * DX
    zs = (np.arange(nz) + 0.5) * DX
    X, Z = np.meshgrid(xs, zs)
    return X.ravel(), Z.ravel()


def _shift(x, z, u, w, kind=None, coef_dt=2.0 * 1e-3, surface=1.5):
    n = x.size
    kind = np.full(n, FLUID, np.int8) if kind is None else kind
    g = Grid.covering(x.min() - 3 * H, x.max() + 3 * H, z.min() - 3 * H, z.max() + 3 * H, 2.1 * H)
    order, cs = sort_by_cell(x, z, g)
    x, z, u, w, kind = (a[order] for a in (x, z, u, w, kind))
    rho = np.full(n, 1000.0)
    mass = np.full(n, 1000.0 * DX * DX)
    sx, sz, div = np.zeros(n), np.zeros(n), np.zeros(n)
    shifts(ParticleArrays(x, z, u, w, rho, mass, kind, u, w), CellList.of(cs, g, z, kind), H, DX,
           coef_dt, surface, ShiftArrays(sx, sz, div))
    return x, z, sx, sz, div, kind


def test_still_water_is_not_shifted():
    x, z = _lattice()
    rng = np.random.default_rng(1)
    x = x + rng.normal(0, 0.1 * DX, x.size)
    *_, sx, sz, div, _ = _shift(x, z, np.zeros_like(x), np.zeros_like(x))
    assert np.all(sx == 0) and np.all(sz == 0)
    assert div.max() == pytest.approx(2.0, abs=0.1)      # 2 inside the fluid in 2-D


def test_regular_interior_is_not_shifted_and_disorder_is():
    x, z = _lattice()
    u = np.full_like(x, 1.0)
    xs, zs, sx, sz, div, _ = _shift(x, z, u, np.zeros_like(x))
    inner = (xs > 4 * H) & (xs < 30 * DX - 4 * H) & (zs > 4 * H) & (zs < 20 * DX - 4 * H)
    assert np.abs(sx[inner]).max() < 1e-12 and np.abs(sz[inner]).max() < 1e-12
    # one particle displaced towards its neighbour is pushed back towards its lattice site
    k = np.argmin((x - 15.5 * DX) ** 2 + (z - 10.5 * DX) ** 2)
    x2 = x.copy()
    x2[k] += 0.3 * DX
    xs, zs, sx, sz, _, _ = _shift(x2, z, u, np.zeros_like(x))
    j = np.argmin((xs - x2[k]) ** 2 + (zs - z[k]) ** 2)
    assert sx[j] < 0 and abs(sz[j]) < 0.1 * abs(sx[j])


def test_repeated_shifts_make_a_disordered_cloud_more_uniform():
    x, z = _lattice(40, 30)
    rng = np.random.default_rng(3)
    x = x + rng.uniform(-0.25, 0.25, x.size) * DX
    z = z + rng.uniform(-0.25, 0.25, x.size) * DX
    u = np.full_like(x, 2.0)

    def nearest(x, z):
        from scipy.spatial import cKDTree
        d, _ = cKDTree(np.column_stack([x, z])).query(np.column_stack([x, z]), k=2)
        inner = (x > 6 * H) & (x < 40 * DX - 6 * H) & (z > 6 * H) & (z < 30 * DX - 6 * H)
        return d[inner, 1]

    d0 = nearest(x, z)
    for _ in range(40):
        x, z, sx, sz, _, _ = _shift(x, z, u, np.zeros_like(x))
        x, z = x + sx, z + sz
    d1 = nearest(x, z)
    assert d1.min() > d0.min() + 0.1 * DX           # the closest pairs were pushed apart
    assert d1.std() < 0.7 * d0.std()


def test_free_surface_particles_move_only_along_the_surface():
    x, z = _lattice(40, 12)
    u = np.full_like(x, 1.0)
    # a bump of particles disordered along the top row: the shift there must not lift them
    top = z > 11 * DX
    rng = np.random.default_rng(5)
    x = x + np.where(top, rng.uniform(-0.3, 0.3, x.size) * DX, 0.0)
    xs, zs, sx, sz, div, _ = _shift(x, z, u, np.zeros_like(x))
    t = zs > 11 * DX
    mid = (xs > 4 * H) & (xs < 40 * DX - 4 * H)
    assert np.all(div[t & mid] < 1.5)
    assert np.abs(sz[t & mid]).max() < 1e-3 * np.abs(sx[t & mid]).max() + 1e-15
    assert np.abs(sx[t & mid]).max() > 0
    # without the surface treatment the top row would be pushed up, out of the water
    *_, sx2, sz2, _, _ = _shift(x, z, u, np.zeros_like(x), surface=1e-9)
    assert sz2[t & mid].mean() > 0.01 * np.abs(sx[t & mid]).max()


def test_walls_count_in_the_concentration_and_are_not_shifted():
    x, z = _lattice(30, 20)
    kind = np.where(z < 3 * DX, FIXED, FLUID).astype(np.int8)
    u = np.where(kind == FLUID, 1.0, 0.0)
    xs, zs, sx, sz, _, ks = _shift(x, z, u, np.zeros_like(x), kind=kind)
    assert np.all(sx[ks != FLUID] == 0) and np.all(sz[ks != FLUID] == 0)
    near = (ks == FLUID) & (zs < 4 * DX) & (xs > 4 * H) & (xs < 30 * DX - 4 * H)
    assert np.abs(sz[near]).max() < 1e-12           # no pull towards or push from the bed


def test_shift_is_capped():
    x, z = _lattice()
    x = x.copy()
    x[300] += 0.45 * DX
    u = np.full_like(x, 100.0)                      # an absurd speed: D huge
    *_, sx, sz, _, _ = _shift(x, z, u, np.zeros_like(x))
    assert np.hypot(sx, sz).max() <= MAX_SHIFT * DX * (1 + 1e-12)


def test_model_applies_shifting(dambreak_model):
    m0 = dambreak_model(0.05, "end_time=0.05", 'physics.shifting="none"')
    m1 = dambreak_model(0.05, "end_time=0.05", 'physics.shifting="fickian"')
    for m in (m0, m1):
        for _ in range(40):
            m.step(2e-4)
    fl0 = m0.particles.kind == FLUID
    assert np.isfinite(m1.particles.x).all()
    assert not np.allclose(np.sort(m0.particles.x[fl0]), np.sort(m1.particles.x[fl0]))


def test_rows_under_the_surface_are_not_lifted():
    # the kernel sum falls over the 2h under the surface, so down-gradient shifting would lift
    # those rows too; in the free-surface region (within 2h of a surface particle) it must not
    x, z = _lattice(40, 14)
    rng = np.random.default_rng(7)
    x = x + np.where(z > 9 * DX, rng.uniform(-0.3, 0.3, x.size) * DX, 0.0)
    u = np.full_like(x, 1.0)
    xs, zs, sx, sz, div, _ = _shift(x, z, u, np.zeros_like(x))
    mid = (xs > 4 * H) & (xs < 40 * DX - 4 * H)
    region = mid & (zs > 14 * DX - 2 * H - 0.5 * DX)
    assert np.abs(sx[region]).max() > 0
    assert np.abs(sz[region]).max() < 1e-3 * np.abs(sx[region]).max() + 1e-15


def _reference(x, z, u, w, kind, coef_dt, surface, rho, mass):
    """Lind et al.'s shift with the free-surface region, written out over all pairs (numpy)."""
    from coastsph.sph.kernels import wendland_fac, wendland_w
    from coastsph.sph.shifting import TENSILE_N, TENSILE_R
    alpha = 7.0 / (4.0 * np.pi * H * H)
    dx = x[:, None] - x[None, :]
    dz = z[:, None] - z[None, :]
    r = np.hypot(dx, dz)
    inr = (r < 2 * H) & ~np.eye(x.size, dtype=bool)
    fac = np.where(inr, [[wendland_fac(v, H, alpha) for v in row] for row in r], 0.0)
    wr = np.where(inr, [[wendland_w(v, H, alpha) for v in row] for row in r], 0.0)
    wr /= wendland_w(DX, H, alpha)
    vb = (mass / rho)[None, :]
    t = 1.0 + TENSILE_R * wr ** TENSILE_N
    gcx = np.sum(vb * t * fac * dx, axis=1)
    gcz = np.sum(vb * t * fac * dz, axis=1)
    div = -np.sum(vb * fac * r * r, axis=1)
    fl = kind == FLUID
    surf = fl & (div < surface)
    near = surf | np.any(inr & surf[None, :], axis=1)
    d = coef_dt * H * np.hypot(u, w)
    ox, oz = -d * gcx, -d * gcz
    g = np.hypot(gcx, gcz)
    nx, nz = -gcx / np.where(g > 0, g, 1), -gcz / np.where(g > 0, g, 1)
    on = np.where(near, ox * nx + oz * nz, 0.0)
    ox, oz = ox - on * nx, oz - on * nz
    m = np.hypot(ox, oz)
    s = np.where(m > MAX_SHIFT * DX, MAX_SHIFT * DX / np.where(m > 0, m, 1), 1.0)
    keep = fl & (div >= 0.5 * surface)
    return np.where(keep, ox * s, 0.0), np.where(keep, oz * s, 0.0), np.where(fl, div, 0.0)


def test_pair_sweep_equals_the_sum_over_all_pairs():
    # a disordered block on a wall with a free surface, a splash and a moving patch: the
    # column sweep (each pair once, reactions to both) gives every pair sum of the formula
    x, z = _lattice(24, 14)
    rng = np.random.default_rng(11)
    kind = np.where(z < 2 * DX, FIXED, FLUID).astype(np.int8)
    x = x + np.where(kind == FLUID, rng.uniform(-0.3, 0.3, x.size) * DX, 0.0)
    z = z + np.where(kind == FLUID, rng.uniform(-0.3, 0.3, x.size) * DX, 0.0)
    x = np.append(x, 12 * DX)                       # a drop above the surface
    z = np.append(z, 17 * DX)
    kind = np.append(kind, FLUID).astype(np.int8)
    u = np.where(kind == FLUID, 1.0 + rng.uniform(0, 1, x.size), 0.0)
    w = np.where(kind == FLUID, rng.uniform(-0.5, 0.5, x.size), 0.0)
    xs, zs, sx, sz, div, ks = _shift(x, z, u, w, kind=kind)
    order = [int(np.argmin((xs - a) ** 2 + (zs - b) ** 2)) for a, b in zip(x, z)]
    us, ws = u[np.argsort(order)], w[np.argsort(order)]
    n = xs.size
    rx, rz, rdiv = _reference(xs, zs, us, ws, ks, 2e-3, 1.5, np.full(n, 1000.0),
                              np.full(n, 1000.0 * DX * DX))
    scale = np.abs(rx).max() + np.abs(rz).max()
    assert scale > 0 and (np.abs(rdiv) > 0).sum() > n // 2
    assert np.allclose(div, rdiv, rtol=0, atol=1e-12)
    assert np.allclose(sx, rx, rtol=0, atol=1e-10 * scale)
    assert np.allclose(sz, rz, rtol=0, atol=1e-10 * scale)
    assert sx[np.argmax(zs)] == 0 and sz[np.argmax(zs)] == 0   # the drop
