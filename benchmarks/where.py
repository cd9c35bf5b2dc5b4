"""Where the dam break's step time goes, per window of simulated time.

Runs the dam break (no output) to 1 s and prints, for each 0.1 s window: the wall time, the time
in force passes, cell sorts and density filters, the sorts, and at the window's end the pairs
within 2h (fluid-fluid, fluid-wall) and the candidate pairs of the 3 x 3 cells.

    python benchmarks/where.py --dx 0.02 --threads 2
"""

from __future__ import annotations

import argparse
import os
import sys
import time


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.02)
    ap.add_argument("--end-time", type=float, default=1.0)
    ap.add_argument("--window", type=float, default=0.1)
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--default-numerics", action="store_true")
    a = ap.parse_args(argv)
    if a.threads:
        os.environ["NUMBA_NUM_THREADS"] = str(a.threads)
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import numba
    import numpy as np
    import throughput as tp
    from coastsph.sph.neighbours import neighbour_lists
    from coastsph.sph.particles import FLUID
    if a.threads:
        numba.set_num_threads(a.threads)
    tp.NUMERICS[:] = ["default" if a.default_numerics else "fixed"]
    m = tp.fresh_model(tp._case(a.dx, True))
    spent = {"force": 0.0, "sort": 0.0, "filter": 0.0}

    def timed(name, f):
        def g(*args, **kw):
            t = time.perf_counter()
            r = f(*args, **kw)
            spent[name] += time.perf_counter() - t
            return r
        return g

    m.compute_forces = timed("force", m.compute_forces)
    m._sort = timed("sort", m._sort)
    m.apply_density_filter = timed("filter", m.apply_density_filter)
    g = m.grid

    def pairs():
        p = m.particles
        off, idx = neighbour_lists(p.x, p.z, m.cell_start, g.xmin, g.zmin, g.cell, g.ncx, g.ncz,
                                   2.0 * m.h)
        fl = p.kind == FLUID
        a_ = np.repeat(np.arange(len(p.x)), np.diff(off))
        ff = int(np.sum(fl[a_] & fl[idx]) // 2)
        fw = int(np.sum(fl[a_] ^ fl[idx]) // 2)
        cnt = np.diff(m.cell_start).reshape(g.ncx, g.ncz)
        pad = np.pad(cnt, 1)
        s9 = sum(pad[1 + i:1 + i + g.ncx, 1 + j:1 + j + g.ncz] for i in (-1, 0, 1) for j in (-1, 0, 1))
        return ff, fw, int(np.sum(cnt * s9) // 2)

    print(f"{m.n} particles, {numba.get_num_threads()} threads, {tp.NUMERICS[0]} numerics")
    print(f"{'t':>5} {'wall':>6} {'force':>6} {'sort':>5} {'filter':>6} {'sorts':>5} "
          f"{'ff pairs':>9} {'fw pairs':>8} {'candidates':>10}")
    w0, s0, t_next, before = time.perf_counter(), m.sorts, a.window, dict(spent)
    while m.time < a.end_time - 1e-12:
        m.step(min(m.stable_dt(), a.end_time - m.time))
        if m.time >= t_next - 1e-12:
            wall = time.perf_counter() - w0
            d = {k: spent[k] - before[k] for k in spent}
            ff, fw, cand = pairs()
            print(f"{m.time:5.2f} {wall:6.2f} {d['force']:6.2f} {d['sort']:5.2f} {d['filter']:6.2f} "
                  f"{m.sorts - s0:5d} {ff:9d} {fw:8d} {cand:10d}", flush=True)
            t_next += a.window
            w0, s0, before = time.perf_counter(), m.sorts, dict(spent)
    return 0


if __name__ == "__main__":
    sys.exit(main())
