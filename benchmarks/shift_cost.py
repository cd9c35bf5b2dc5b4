"""What one shifting call costs beside one force evaluation, on a developed dam-break state.

Builds the dam break at ``--dx`` with the default numerics (the coastal preset: Fickian
shifting), runs it to ``--time`` once and keeps that state in ``--state`` (an .npz; a later
call, of this or another version of the code, reloads it, so that versions are timed on the same
particles), then times ``--repeat`` rounds of ``--calls`` calls of ``shifting.shifts`` and of
``Model.compute_forces`` interleaved, and prints the median ms per call of each and their ratio.

    python benchmarks/shift_cost.py --dx 0.01 --time 0.3 --threads 2 --state runs/db01_t03.npz
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.01)
    ap.add_argument("--time", type=float, default=0.3)
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--state", default=None, help="npz keeping the developed state")
    ap.add_argument("--calls", type=int, default=30)
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args(argv)
    if a.threads:
        os.environ["NUMBA_NUM_THREADS"] = str(a.threads)
    import numba
    import numpy as np
    from coastsph import Simulation, build, load_case
    from coastsph.sph.interaction import ParticleArrays
    from coastsph.sph.shifting import shifts
    if a.threads:
        numba.set_num_threads(a.threads)
    m = build(load_case("dambreak", [f"spacing={a.dx}"]), check=False).model
    p = m.particles
    names = ("x", "z", "u", "w", "rho")
    if a.state and os.path.exists(a.state):
        st = np.load(a.state)
        if st["x"].size != len(p):
            raise SystemExit(f"--state {a.state} holds {st['x'].size} particles, the case {len(p)}")
        for k in names:
            getattr(p, k)[:] = st[k]
        m.sort_x = None                       # positions changed: sort before use
    else:
        Simulation(m, stop_time=a.time).run()
        p = m.particles
        if a.state:
            np.savez(a.state, **{k: getattr(p, k) for k in names})
    if m._stale(p):
        m._sort(m.half)
    p = m.particles
    ph = m.physics
    args = (ParticleArrays.of(p), m.cells, m.h, m.spacing, ph.shifting_coefficient * 1e-4,
            ph.shifting_surface, m._shift)
    shifts(*args)
    m.compute_forces(p)
    ts, tf = [], []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        for _ in range(a.calls):
            shifts(*args)
        ts.append((time.perf_counter() - t0) / a.calls * 1e3)
        t0 = time.perf_counter()
        for _ in range(a.calls):
            m.compute_forces(p)
        tf.append((time.perf_counter() - t0) / a.calls * 1e3)
    out = {"particles": len(p), "threads": numba.get_num_threads(),
           "shifts_ms": round(statistics.median(ts), 3),
           "force_eval_ms": round(statistics.median(tf), 3),
           "shifts_per_force_eval": round(statistics.median(ts) / statistics.median(tf), 3),
           "shifts_ms_all": [round(t, 2) for t in ts], "force_ms_all": [round(t, 2) for t in tf]}
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
