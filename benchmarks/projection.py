"""Projected wall time of a full case from a short timed run (for cases too long to run here).

Builds the case (with its settling run), warms up on a copy, times ``--steps`` steps and
projects the steps and wall time to the case's end time from the mean dt.  The projection
counts the start's throughput; a breaking wave later costs somewhat more.

    python benchmarks/projection.py hsiao_lin_2010_case1 --set spacing=0.005 --set 'time.scheme="verlet"'
"""

from __future__ import annotations

import argparse
import copy
import json
import sys
import time


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--steps", type=int, default=300)
    a = ap.parse_args(argv)
    import numpy as np
    from coastsph import build, load_case
    case = load_case(a.case, a.set)
    t0 = time.perf_counter()
    m = build(case).model
    t_build = time.perf_counter() - t0
    warm = copy.deepcopy(m)
    for _ in range(5):
        warm.step(warm.stable_dt())
    del warm
    dts = []
    t1 = time.perf_counter()
    for _ in range(a.steps):
        dt = m.stable_dt()
        dts.append(dt)
        m.step(dt)
    wall = time.perf_counter() - t1
    steps = case.end_time / float(np.mean(dts))
    print(json.dumps({"case": a.case, "sets": a.set, "particles": m.n, "build_s": round(t_build, 1),
                      "timed_steps": a.steps, "wall_s": round(wall, 1), "mean_dt_s": float(np.mean(dts)),
                      "particle_steps_per_s": m.n * a.steps / wall,
                      "projected_steps": round(steps),
                      "projected_wall_min": round(steps * wall / a.steps / 60.0, 1)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
