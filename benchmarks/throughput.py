"""Throughput benchmark: the dam break with the full paper physics.

The fixed set: h = 1.4 dx, SPS on, XSPH on, MLS every 30 steps, laminar viscosity,
predictor-corrector (two force evaluations per step; a "step" here is the whole time step),
kept fixed so that the figures compare across versions; ``--default-numerics`` runs the case's
defaults instead (whatever they are now: h = 2 dx since the fidelity issue).  For each requested particle count
the script builds the dam break at the matching spacing, warms up (compilation excluded), runs
``--steps`` steps, and prints particles, steps, wall seconds, particle-steps per second and peak
memory per particle (bytes held in the model's arrays divided by N; the resident-set growth
is in the JSON too).

    python benchmarks/throughput.py                       # about 10k, 40k, 160k particles
    python benchmarks/throughput.py --particles 40000 --threads 2 --steps 200 --repeat 5 --json
    python benchmarks/throughput.py --time-to-solution      # 1.0 s of the dam break at 0.01 m
    python benchmarks/throughput.py --time-to-solution --default-numerics
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import sys
import time


def _rss_bytes() -> int:
    with open("/proc/self/statm") as fh:
        return int(fh.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def model_bytes(model) -> int:
    """Bytes held in the model's arrays: two particle states, force/work arrays, cell lists."""
    import numpy as np
    seen = {}
    for obj in (model.particles, model.half, model.F):
        for v in vars(obj).values():
            if isinstance(v, np.ndarray):
                seen[id(v)] = v.nbytes          # arrays shared between states count once
    for a in (*model._tau_next, model._rho_tmp, model.cell_start,
              getattr(model, "sort_x", None), getattr(model, "sort_z", None)):
        if a is not None:
            seen[id(a)] = a.nbytes
    return sum(seen.values())


EXTRA: list[str] = []   # --set overrides (e.g. physics.boundary="mdbc")
# the benchmark's fixed set: the paper's physics with h = 1.4 dx, kept fixed so that figures stay
# comparable across versions whatever the defaults become; --default-numerics drops it
# (every key the defaults have changed on is pinned: since 0.4.0 the walls, diffusion and
# shifting too, which the coastal preset sets otherwise)
FIXED_SET = ["physics.h_factor=1.4", "physics.sps=true", "physics.xsph_eps=0.5",
             'physics.density_filter="mls"', "physics.filter_every=30",
             'physics.boundary="dbc"', "physics.density_diffusion=0", 'physics.shifting="none"']
NUMERICS = ["fixed"]


def _case(dx: float, lagged: bool):
    from coastsph import load_case
    fixed = FIXED_SET if NUMERICS[0] == "fixed" else []
    return load_case("dambreak", [f"spacing={dx!r}", *fixed,
                                  f"physics.sps_lagged={str(lagged).lower()}", *EXTRA])


def spacing_for(n_target: int, lagged: bool) -> float:
    """Spacing giving about n_target particles (fluid plus walls) for the dam-break geometry."""
    from coastsph.case.geometry import FlumeGeometry
    dx = math.sqrt(2.0 / n_target)
    for _ in range(4):
        geo = FlumeGeometry.from_case(_case(dx, lagged))
        n = len(geo.fluid_points()[0]) + len(geo.boundary_points()[0])
        dx *= math.sqrt(n / n_target)
    return dx


START_AT: list[float] = []   # --start-at: wall-clock time (time.time()) to start timing at


def run_one(n_target: int, steps: int, warmup: int, lagged: bool) -> dict:
    from coastsph import build
    dx = spacing_for(n_target, lagged)
    rss0 = _rss_bytes()
    model = build(_case(dx, lagged), check=False).model
    for _ in range(warmup):
        model.step(model.stable_dt())
    if START_AT:
        # a pair of runs (benchmarks/sharing.py) starts its timed steps together
        time.sleep(max(0.0, START_AT[0] - time.time()))
    t0 = time.perf_counter()
    for _ in range(steps):
        model.step(model.stable_dt())
    wall = time.perf_counter() - t0
    n = model.n
    arrays = model_bytes(model)
    return {"particles": n, "spacing_m": dx, "steps": steps, "wall_s": wall,
            "particle_steps_per_s": n * steps / wall,
            "bytes_per_particle": arrays / n,
            "rss_growth_bytes_per_particle": (_rss_bytes() - rss0) / n,
            "threads": int(os.environ.get("NUMBA_NUM_THREADS", "0")) or os.cpu_count(),
            "sps_lagged": lagged, "numerics": NUMERICS[0]}


def fresh_model(case):
    """A freshly built model of ``case`` whose loops are compiled: a 5-step warm-up on a copy
    first, so that compilation stays out of the timing."""
    from coastsph import build
    warm = build(case, check=False).model
    for _ in range(5):
        warm.step(warm.stable_dt())
    return build(case, check=False).model


def time_to_solution(dx: float = 0.01, end_time: float = 1.0) -> dict:
    """Wall time to simulate ``end_time`` s of the dam break at spacing ``dx`` with the default
    adaptive dt, no output (compilation excluded: a 5-step warm-up on a copy first)."""
    model = fresh_model(_case(dx, True))
    t0 = time.perf_counter()
    while model.time < end_time - 1e-12:
        model.step(min(model.stable_dt(), end_time - model.time))
    wall = time.perf_counter() - t0
    return {"particles": model.n, "spacing_m": dx, "simulated_s": end_time,
            "steps": model.iteration, "wall_s": wall, "sorts": getattr(model, "sorts", None),
            "particle_steps_per_s": model.n * model.iteration / wall}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, nargs="*", default=[10_000, 40_000, 160_000])
    ap.add_argument("--threads", type=int, default=None, help="Numba threads (default: all)")
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--warmup", type=int, default=20)
    ap.add_argument("--repeat", type=int, default=1, help="runs per size; the median is printed")
    ap.add_argument("--fresh-sps", action="store_true",
                    help="separate SPS gradient pass (default: the lagged gradient, one walk per evaluation)")
    ap.add_argument("--json", action="store_true", help="one JSON object per run on stdout")
    ap.add_argument("--time-to-solution", action="store_true",
                    help="instead: wall time for 1.0 s of the dam break at 0.01 m (default dt)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help='override a case key, e.g. --set physics.boundary=\'"mdbc"\' (repeatable)')
    ap.add_argument("--default-numerics", action="store_true",
                    help="the case's default numerics instead of the fixed set (h = 1.4 dx, the "
                         "paper's physics)")
    ap.add_argument("--start-at", type=float, default=None,
                    help="after the warm-up wait until this time.time() to start timing "
                         "(benchmarks/sharing.py)")
    a = ap.parse_args(argv)
    EXTRA[:] = a.set
    START_AT[:] = [] if a.start_at is None else [a.start_at]
    NUMERICS[:] = ["default" if a.default_numerics else "fixed"]
    if a.threads:
        # must be set before numba starts its thread pool
        os.environ["NUMBA_NUM_THREADS"] = str(a.threads)
    import numba
    if a.threads:
        numba.set_num_threads(a.threads)
    if a.time_to_solution:
        r = time_to_solution()
        r["threads"] = numba.get_num_threads()
        print(json.dumps(r) if a.json else
              f"{r['particles']} particles, {r['steps']} steps, {r['wall_s']:.1f} s wall for "
              f"{r['simulated_s']} s simulated ({r['particle_steps_per_s'] / 1e6:.2f} M "
              f"particle-steps/s, {r['sorts']} cell sorts)")
        return 0
    if not a.json:
        print(f"{'particles':>10} {'steps':>6} {'wall s':>8} {'Mpart-steps/s':>14} {'B/particle':>11}")
    for n in a.particles:
        runs = [run_one(n, a.steps, a.warmup, not a.fresh_sps) for _ in range(a.repeat)]
        for r in runs:
            r["threads"] = numba.get_num_threads()
        if a.json:
            for r in runs:
                print(json.dumps(r))
            continue
        med = statistics.median(r["particle_steps_per_s"] for r in runs)
        r = runs[0]
        print(f"{r['particles']:>10d} {r['steps']:>6d} {statistics.median(x['wall_s'] for x in runs):>8.2f} "
              f"{med / 1e6:>14.3f} {r['bytes_per_particle']:>11.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
