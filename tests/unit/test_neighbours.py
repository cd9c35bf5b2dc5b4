"""Cell-linked-list neighbour search (neighbours.py) against brute force."""

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from coastsph.sph.neighbours import (Grid, cell_ids, count_neighbours, counting_sort,
                                     neighbour_lists, sort_by_cell)


def _brute_pairs(x, z, radius):
    d2 = (x[:, None] - x[None, :]) ** 2 + (z[:, None] - z[None, :]) ** 2
    a, b = np.nonzero(d2 < radius * radius)
    return {(int(i), int(j)) for i, j in zip(a, b) if i != j}


def _cell_pairs(x, z, grid, radius):
    order, cs = sort_by_cell(x, z, grid)
    xs = np.ascontiguousarray(x[order])
    zs = np.ascontiguousarray(z[order])
    off, idx = neighbour_lists(xs, zs, cs, grid.xmin, grid.zmin, grid.cell, grid.ncx, grid.ncz,
                               radius)
    n = x.shape[0]
    assert off.shape == (n + 1,) and off[0] == 0 and off[-1] == idx.shape[0]
    assert np.all(np.diff(off) >= 0)
    pairs = []
    for a in range(n):
        for b in idx[off[a]:off[a + 1]]:
            # map sorted indices back to the original particle numbers
            pairs.append((int(order[a]), int(order[b])))
    assert len(pairs) == len(set(pairs)), "duplicate neighbours"
    counts = count_neighbours(xs, zs, cs, grid.xmin, grid.zmin, grid.cell, grid.ncx, grid.ncz,
                              radius)
    np.testing.assert_array_equal(counts, np.diff(off))
    return set(pairs), order, cs


def _check_cell_start(x, z, grid, order, cs):
    ids = cell_ids(x, z, grid.xmin, grid.zmin, grid.cell, grid.ncx, grid.ncz)
    assert cs.shape == (grid.ncells + 1,)
    assert cs[0] == 0 and cs[-1] == x.shape[0]
    assert np.all(np.diff(cs) >= 0)
    sorted_ids = ids[order]
    for c in range(grid.ncells):
        assert np.all(sorted_ids[cs[c]:cs[c + 1]] == c)
    np.testing.assert_array_equal(np.diff(cs), np.bincount(ids, minlength=grid.ncells))


def _assert_matches_brute(x, z, grid, radius):
    got, order, cs = _cell_pairs(x, z, grid, radius)
    want = _brute_pairs(x, z, radius)
    assert got == want
    _check_cell_start(x, z, grid, order, cs)
    return want


# ---------------------------------------------------------------------------- counting sort

def test_counting_sort_stable_permutation():
    rng = np.random.default_rng(1)
    ncells = 17
    ids = rng.integers(0, ncells, size=500).astype(np.int64)
    order, cs = counting_sort(ids, ncells)
    assert sorted(order.tolist()) == list(range(ids.size))  # a permutation
    np.testing.assert_array_equal(order, np.argsort(ids, kind="stable"))  # stable
    assert np.all(np.diff(ids[order]) >= 0)
    np.testing.assert_array_equal(cs, np.concatenate([[0], np.cumsum(np.bincount(ids, minlength=ncells))]))


def test_counting_sort_empty_cells_and_empty_input():
    ids = np.array([4, 4, 0, 4, 0], dtype=np.int64)
    order, cs = counting_sort(ids, 6)
    np.testing.assert_array_equal(order, [2, 4, 0, 1, 3])
    np.testing.assert_array_equal(cs, [0, 2, 2, 2, 2, 5, 5])
    order, cs = counting_sort(np.zeros(0, dtype=np.int64), 3)
    assert order.shape == (0,)
    np.testing.assert_array_equal(cs, [0, 0, 0, 0])


def test_cell_ids_clamp_outside_particles():
    grid = Grid(0.0, 0.0, 0.1, 4, 3)
    x = np.array([-0.05, -5.0, 0.45, 10.0, 0.05, 0.1, 0.2])
    z = np.array([0.05, -1.0, 0.35, 0.05, -0.01, 0.1, 0.3])
    ids = cell_ids(x, z, grid.xmin, grid.zmin, grid.cell, grid.ncx, grid.ncz)
    assert np.all((ids >= 0) & (ids < grid.ncells))
    assert ids[0] == 0            # left of the box -> cx = 0
    assert ids[1] == 0            # far below-left -> corner cell
    assert ids[2] == 3 * 3 + 2    # beyond both top and right edge -> last cell (column-major)
    assert ids[3] == 3 * 3        # far right -> cx = ncx - 1, cz = 0
    assert ids[4] == 0
    # exact multiples of the cell size: in [k cell, (k+1) cell) up to rounding of 1/cell
    assert ids[5] in (0, 1, 3, 4)
    assert ids[6] in (1 * 3 + 2, 2 * 3 + 2, 1 * 3 + 1, 2 * 3 + 1)


# ---------------------------------------------------------------------------- deterministic sets

def test_edges_and_outside_deterministic():
    cell = 0.05
    grid = Grid.covering(0.0, 0.3, 0.0, 0.2, cell)
    assert (grid.ncx, grid.ncz) == (6, 4)
    # every lattice point at exact multiples of the cell size (cell edges and corners), including
    # the far edges x = 0.3, z = 0.2 which fall outside the last cell and get clamped
    kx = np.arange(0, 7) * cell
    kz = np.arange(0, 5) * cell
    X, Z = np.meshgrid(kx, kz)
    xe, ze = X.ravel(), Z.ravel()
    # half-cell points on the edges between them
    xh = np.concatenate([kx[:-1] + 0.5 * cell, np.zeros(4)])
    zh = np.concatenate([np.zeros(6), kz[:-1] + 0.5 * cell])
    # slightly outside the box on every side (clamped into edge cells)
    xo = np.array([-0.01, -0.03, 0.31, 0.34, 0.12, 0.12, -0.02, 0.32, 0.001, 0.299])
    zo = np.array([0.07, 0.19, 0.02, 0.15, -0.02, 0.23, -0.04, 0.24, -0.001, 0.201])
    x = np.concatenate([xe, xh, xo])
    z = np.concatenate([ze, zh, zo])
    for radius in (cell, 0.999 * cell, 0.7 * cell, 0.5 * cell):
        want = _assert_matches_brute(x, z, grid, radius)
        assert len(want) > 0
    # with radius == cell, lattice neighbours at exactly one cell distance are excluded (r < radius)
    want = _brute_pairs(x, z, cell)
    i00 = 0
    i10 = 1
    assert (i00, i10) not in want


def test_random_with_outside_particles_deterministic():
    rng = np.random.default_rng(42)
    cell = 0.026
    grid = Grid.covering(0.0, 0.4, -0.1, 0.2, cell)
    n = 700
    x = rng.uniform(-0.02, 0.42, n)
    z = rng.uniform(-0.12, 0.22, n)
    # a few exactly on cell edges
    x[:40] = rng.integers(0, grid.ncx + 1, 40) * cell
    z[20:60] = grid.zmin + rng.integers(0, grid.ncz + 1, 40) * cell
    want = _assert_matches_brute(x, z, grid, cell)
    assert len(want) > 1000


def test_coincident_particles_and_single_cell():
    grid = Grid.covering(0.0, 0.01, 0.0, 0.01, 0.1)  # one cell
    assert grid.ncells == 1
    x = np.array([0.005, 0.005, 0.02, 0.2])
    z = np.array([0.005, 0.005, 0.0, 0.0])
    want = _assert_matches_brute(x, z, grid, 0.1)
    assert (0, 1) in want and (1, 0) in want
    assert (0, 3) not in want


def test_sorted_input_unchanged_order():
    grid = Grid.covering(0.0, 1.0, 0.0, 1.0, 0.25)
    x = np.array([0.1, 0.1, 0.3, 0.6, 0.9])     # column-major: by column, then row
    z = np.array([0.1, 0.6, 0.1, 0.1, 0.9])
    order, cs = sort_by_cell(x, z, grid)
    np.testing.assert_array_equal(order, np.arange(5))


def test_columns_ordered_by_z_and_ties_stable():
    """Inside each cell the particles are ordered by z (so each column is), ties keeping their
    input order: the force pass's z windows rely on it."""
    rng = np.random.default_rng(4)
    grid = Grid.covering(0.0, 1.0, 0.0, 1.0, 0.25)
    x = rng.uniform(0.0, 1.0, 400)
    z = np.round(rng.uniform(0.0, 1.0, 400), 2)       # rounded: many ties
    order, cs = sort_by_cell(x, z, grid)
    assert np.array_equal(np.sort(order), np.arange(400))
    zo = z[order]
    for c in range(grid.ncx):
        col = zo[cs[c * grid.ncz]:cs[(c + 1) * grid.ncz]]
        assert np.all(np.diff(col) >= 0.0)
    ids = (np.floor(x / 0.25) * grid.ncz + np.floor(z / 0.25)).astype(int)[order]
    same = (np.diff(ids) == 0) & (np.diff(zo) == 0)
    assert same.any() and np.all(np.diff(order)[same] > 0)    # stable on ties


def test_near_fluid_flags_exactly_the_walls_with_fluid_in_reach():
    """A wall particle is flagged dry (0) only if no fluid particle is stored in its 3 x 3
    cells, so a dry one has no fluid within one cell side; fluid is never dry."""
    from coastsph.sph.neighbours import near_fluid
    rng = np.random.default_rng(7)
    grid = Grid.covering(0.0, 2.0, 0.0, 1.0, 0.1)
    n = 600
    x = rng.uniform(0.0, 2.0, n)
    z = rng.uniform(0.0, 1.0, n)
    kind = np.where((x < 0.8) & (z < 0.5), 0, 1).astype(np.int8)    # fluid (0) in one corner
    order, cs = sort_by_cell(x, z, grid)
    x, z, kind = x[order], z[order], kind[order]
    near = near_fluid(cs, kind, grid.ncx, grid.ncz, 0)
    assert np.all(near[kind == 0] == 1)
    fl = kind == 0
    d = np.hypot(x[:, None] - x[fl][None, :], z[:, None] - z[fl][None, :]).min(axis=1)
    assert np.all(d[near == 0] >= grid.cell)                 # dry: no fluid within a cell side
    assert np.any(near[kind == 1] == 0) and np.any(near[kind == 1] == 1)
    cx = np.floor(x / 0.1).astype(int)
    cz = np.floor(z / 0.1).astype(int)
    fcx, fcz = cx[fl], cz[fl]
    expect = np.array([np.any((np.abs(fcx - cx[i]) <= 1) & (np.abs(fcz - cz[i]) <= 1))
                       for i in range(n)])
    assert np.array_equal(near == 1, expect)


# ---------------------------------------------------------------------------- hypothesis

@st.composite
def _particle_sets(draw):
    cell = draw(st.floats(0.01, 0.2))
    ncx = draw(st.integers(1, 7))
    ncz = draw(st.integers(1, 7))
    xmin = draw(st.floats(-1.0, 1.0))
    zmin = draw(st.floats(-1.0, 1.0))
    n = draw(st.integers(0, 120))
    seed = draw(st.integers(0, 2 ** 32 - 1))
    frac_r = draw(st.floats(0.2, 1.0))
    rng = np.random.default_rng(seed)
    # some particles outside the box on every side (clamped into the edge cells)
    out = draw(st.sampled_from([0.1, 0.5, 2.5]))
    x = xmin + rng.uniform(-out, ncx + out, n) * cell
    z = zmin + rng.uniform(-out, ncz + out, n) * cell
    # snap some to exact cell edges
    k = n // 4
    x[:k] = xmin + rng.integers(0, ncx + 1, k) * cell
    z[k // 2:k + k // 2] = zmin + rng.integers(0, ncz + 1, k) * cell
    return Grid(float(xmin), float(zmin), float(cell), ncx, ncz), x, z, frac_r * cell


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_particle_sets())
def test_neighbour_lists_match_brute_force(data):
    grid, x, z, radius = data
    _assert_matches_brute(x, z, grid, radius)
