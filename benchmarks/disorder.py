"""The cost of disorder: one force pass on the same dam-break states, and a bare candidate walk.

States: the start (particles on the lattice), the start with every fluid particle moved by up
to +-0.15 dx, t = 0.5 s and t = 1.0 s.  For each: the median time of a force pass with 2 and
1 threads.  Then the bare walk over the 3 x 3-cell candidates (the distance test and nothing
else, with a branch on it) on the start and the t = 1.0 s states: the same number of candidates
costs about three times as much in disordered water, because the in-reach branch can no longer
be predicted.

    python benchmarks/disorder.py --dx 0.02
"""

from __future__ import annotations

import argparse
import copy
import os
import sys
import time


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.02)
    ap.add_argument("--reps", type=int, default=60)
    a = ap.parse_args(argv)
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import numba
    import numpy as np
    from numba import njit
    import throughput as tp
    from coastsph.sph.particles import FLUID

    @njit(cache=False)
    def bare_walk(x, z, cs, ncx, ncz, r2max):
        """Candidates of the 3 x 3 cells (half walk) and those within reach, with a branch."""
        cand = 0
        inreach = 0
        for c in range(ncx):
            col = c * ncz
            nxt = col + ncz
            for r in range(ncz):
                lo = max(r - 1, 0)
                hi = min(r + 2, ncz)
                for i in range(cs[col + r], cs[col + r + 1]):
                    ranges = ((i + 1, cs[col + hi]),
                              (cs[nxt + lo], cs[nxt + hi]) if c + 1 < ncx else (0, 0))
                    for b0, b1 in ranges:
                        for b in range(b0, b1):
                            dx = x[i] - x[b]
                            dz = z[i] - z[b]
                            cand += 1
                            if dx * dx + dz * dz >= r2max:
                                continue
                            inreach += 1
        return cand, inreach

    def force_ms(m):
        m._sort(m.half)
        out = {}
        for th in (2, 1):
            numba.set_num_threads(min(th, numba.config.NUMBA_NUM_THREADS))
            m.compute_forces(m.particles)
            ts = []
            for _ in range(5):
                t = time.perf_counter()
                for _ in range(a.reps // 5):
                    m.compute_forces(m.particles)
                ts.append((time.perf_counter() - t) / (a.reps // 5) * 1e3)
            out[th] = float(np.median(ts))
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
        return out

    def walk_ms(m):
        p, g = m.particles, m.grid
        r2 = 4.0 * m.h * m.h
        bare_walk(p.x, p.z, m.cell_start, g.ncx, g.ncz, r2)
        t = time.perf_counter()
        for _ in range(100):
            cand, inr = bare_walk(p.x, p.z, m.cell_start, g.ncx, g.ncz, r2)
        return (time.perf_counter() - t) / 100 * 1e3, cand, inr

    tp.NUMERICS[:] = ["fixed"]
    m = tp.fresh_model(tp._case(a.dx, True))
    m._sort(m.half)
    start = copy.deepcopy(m)
    rows = [("start (lattice)", force_ms(copy.deepcopy(m)))]
    j = copy.deepcopy(m)
    fl = j.particles.kind == FLUID
    rng = np.random.default_rng(1)
    j.particles.x[fl] += rng.uniform(-0.15, 0.15, fl.sum()) * a.dx
    j.particles.z[fl] += rng.uniform(-0.15, 0.15, fl.sum()) * a.dx
    j.sort_x = None
    rows.append(("start, jittered +-0.15 dx", force_ms(j)))
    for tt in (0.5, 1.0):
        while m.time < tt - 1e-12:
            m.step(min(m.stable_dt(), tt - m.time))
        rows.append((f"t = {tt} s", force_ms(copy.deepcopy(m))))
    print(f"{m.n} particles; ms per force pass (median)")
    for name, v in rows:
        print(f"  {name:28s} 2 threads {v[2]:7.3f}   1 thread {v[1]:7.3f}   ratio {v[1] / v[2]:.2f}")
    m._sort(m.half)
    for name, s in (("start (lattice)", start), ("t = 1.0 s", m)):
        ms, cand, inr = walk_ms(s)
        print(f"  bare candidate walk, {name:16s} {ms:6.3f} ms, {cand} candidates, {inr} in reach")
    return 0


if __name__ == "__main__":
    sys.exit(main())
