"""Cell-linked-list neighbour search.

The domain box is cut into square cells of side ``cell >= 2h`` (the kernel support).  Particles
are kept sorted by cell index ``cx * ncz + cz`` (column-major; counting sort, O(N)), and inside
each cell by z (an insertion sort, near O(N) because the order changes little between sorts), so
each cell column is one contiguous range of the arrays ordered by z: the particles of a column
of three neighbouring cells are one contiguous slice read with unit stride, and the force pass
(:mod:`coastsph.sph.interaction`) narrows it to the particles within one cell side in z by a
sliding window.  Column-major, because flumes are long: the force pass splits the columns into
blocks of equal work that threads sweep in parallel.  ``cell_start[c] .. cell_start[c+1]`` are
the particles of cell ``c``.  Particles outside the box are clamped into the edge cells (the
simulation's domain check reports or removes them before that matters).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit, prange


@dataclass(frozen=True)
class Grid:
    """A uniform cell grid: origin (m), cell side (m), cell counts."""

    xmin: float
    zmin: float
    cell: float
    ncx: int
    ncz: int

    @classmethod
    def covering(cls, xmin: float, xmax: float, zmin: float, zmax: float, cell: float) -> "Grid":
        ncx = max(1, int(np.ceil((xmax - xmin) / cell)))
        ncz = max(1, int(np.ceil((zmax - zmin) / cell)))
        return cls(float(xmin), float(zmin), float(cell), ncx, ncz)

    @property
    def ncells(self) -> int:
        return self.ncx * self.ncz


@njit(inline="always", cache=True)
def cell_of(x, z, xmin, zmin, inv_cell, ncx, ncz):
    cx = int((x - xmin) * inv_cell)
    cz = int((z - zmin) * inv_cell)
    if cx < 0:
        cx = 0
    elif cx >= ncx:
        cx = ncx - 1
    if cz < 0:
        cz = 0
    elif cz >= ncz:
        cz = ncz - 1
    return cx, cz


CELLS_PER_RADIUS = 1


@njit(inline="always", cache=True)
def stencil(x, z, xmin, zmin, inv_cell, ncx, ncz):
    """The cells within CELLS_PER_RADIUS of the cell of (x, z): columns cx0 .. cx1-1, and in each
    column the cells cz0 .. cz1-1, whose particles are the contiguous range
    cell_start[col + cz0] .. cell_start[col + cz1] with col = cx * ncz.  With radius-wide cells (1, the default) that
    is 3 x 3; finer cells (2 or 3 per radius) check fewer candidate pairs but measured slower
    (2.9 -> 2.1 and 2.4 M particle-steps/s at 40k), so 1 it is."""
    cx, cz = cell_of(x, z, xmin, zmin, inv_cell, ncx, ncz)
    k = CELLS_PER_RADIUS
    return max(cx - k, 0), min(cx + k + 1, ncx), max(cz - k, 0), min(cz + k + 1, ncz)


@njit(parallel=True, cache=True)
def cell_ids(x, z, xmin, zmin, cell, ncx, ncz):
    inv = 1.0 / cell
    out = np.empty(x.shape[0], dtype=np.int64)
    for i in prange(x.shape[0]):
        cx, cz = cell_of(x[i], z[i], xmin, zmin, inv, ncx, ncz)
        out[i] = cx * ncz + cz
    return out


@njit(cache=True)
def counting_sort(ids, ncells):
    """Stable permutation sorting ``ids`` and the CSR offsets ``cell_start`` (len ncells + 1)."""
    n = ids.shape[0]
    counts = np.zeros(ncells + 1, dtype=np.int64)
    for i in range(n):
        counts[ids[i] + 1] += 1
    for c in range(ncells):
        counts[c + 1] += counts[c]
    cell_start = counts.copy()
    fill = counts[:-1].copy()
    order = np.empty(n, dtype=np.int64)
    for i in range(n):
        c = ids[i]
        order[fill[c]] = i
        fill[c] += 1
    return order, cell_start


@njit(cache=True)
def sort_within_cells(order, cell_start, key):
    """Order each cell's particles by ``key`` (stable insertion sort of ``order`` in place; near
    linear when the order is nearly sorted already, as it is from one cell sort to the next)."""
    for c in range(cell_start.shape[0] - 1):
        for i in range(cell_start[c] + 1, cell_start[c + 1]):
            o = order[i]
            k = key[o]
            j = i - 1
            while j >= cell_start[c] and key[order[j]] > k:
                order[j + 1] = order[j]
                j -= 1
            order[j + 1] = o


@njit(parallel=True, cache=True)
def near_fluid(cell_start, kind, ncx, ncz, fluid_code):
    """Per particle (int8): 1 if a particle of kind ``fluid_code`` is stored in its cell or one
    of the eight around it.  Between two sorts no particle moves more than (cell - 2h) / 2, so
    a particle with 0 has no fluid within 2h until the next sort: a dry wall particle, which
    the force pass skips."""
    nc = ncx * ncz
    wet_cell = np.zeros(nc, dtype=np.int8)
    for c in prange(nc):
        for a in range(cell_start[c], cell_start[c + 1]):
            if kind[a] == fluid_code:
                wet_cell[c] = 1
                break
    out = np.zeros(kind.shape[0], dtype=np.int8)
    for cx in prange(ncx):
        for cz in range(ncz):
            wet = 0
            for i in range(max(cx - 1, 0), min(cx + 2, ncx)):
                for j in range(max(cz - 1, 0), min(cz + 2, ncz)):
                    wet |= wet_cell[i * ncz + j]
            c = cx * ncz + cz
            for a in range(cell_start[c], cell_start[c + 1]):
                out[a] = wet
    return out


def sort_by_cell(x: np.ndarray, z: np.ndarray, grid: Grid):
    """Return (order, cell_start) for positions x, z on ``grid``: by cell, and by z inside each
    cell (so every cell column is ordered by z)."""
    ids = cell_ids(x, z, grid.xmin, grid.zmin, grid.cell, grid.ncx, grid.ncz)
    order, cs = counting_sort(ids, grid.ncells)
    sort_within_cells(order, cs, z)
    return order, cs


@njit(parallel=True, cache=True)
def count_neighbours(x, z, cell_start, xmin, zmin, cell, ncx, ncz, radius):
    """Number of other particles within ``radius`` of each particle (sorted arrays)."""
    n = x.shape[0]
    inv = 1.0 / cell
    r2max = radius * radius
    out = np.zeros(n, dtype=np.int64)
    for a in prange(n):
        cx0, cx1, cz0, cz1 = stencil(x[a], z[a], xmin, zmin, inv, ncx, ncz)
        k = 0
        for cx in range(cx0, cx1):
            col = cx * ncz
            for b in range(cell_start[col + cz0], cell_start[col + cz1]):
                dx = x[a] - x[b]
                dz = z[a] - z[b]
                if b != a and dx * dx + dz * dz < r2max:
                    k += 1
        out[a] = k
    return out


@njit(cache=True)
def neighbour_lists(x, z, cell_start, xmin, zmin, cell, ncx, ncz, radius):
    """CSR neighbour lists (offsets, indices) within ``radius``; for tests and probes."""
    counts = count_neighbours(x, z, cell_start, xmin, zmin, cell, ncx, ncz, radius)
    n = x.shape[0]
    offsets = np.zeros(n + 1, dtype=np.int64)
    for a in range(n):
        offsets[a + 1] = offsets[a] + counts[a]
    idx = np.empty(offsets[n], dtype=np.int64)
    inv = 1.0 / cell
    r2max = radius * radius
    for a in range(n):
        cx0, cx1, cz0, cz1 = stencil(x[a], z[a], xmin, zmin, inv, ncx, ncz)
        k = offsets[a]
        for cx in range(cx0, cx1):
            col = cx * ncz
            for b in range(cell_start[col + cz0], cell_start[col + cz1]):
                dx = x[a] - x[b]
                dz = z[a] - z[b]
                if b != a and dx * dx + dz * dz < r2max:
                    idx[k] = b
                    k += 1
    return offsets, idx
