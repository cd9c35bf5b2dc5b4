"""Does water get into the walls?  A short flume (4 m, water 0.2 m deep, a 1:20 beach from
x = 2 m, a piston making a solitary wave 0.07 m high: Hsiao & Lin's set-up, shortened), run
``--time`` seconds with the case's defaults and ``--set`` overrides; every 0.05 s the fluid
particles inside a wall are counted
(:meth:`coastsph.case.geometry.FlumeGeometry.fluid_inside_walls`).  One JSON line per run,
appended to docs/validation/fidelity_data/leaks.jsonl: the most inside at once, the outputs with
any, the deepest one's distance behind the wall surface (in spacings), where the first were,
and the fluid removed (particles that fell out of the domain).

    python studies/leak_study.py [--spacing 0.02] [--time 6] [--set physics.boundary=mdbc ...]

Page: docs/validation/walls.md (section 8).
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from coastsph.case.build import build
from coastsph.case.load import validate_case
from coastsph.simulation.loop import Simulation
from study_io import PAGES, append_rows      # (this folder: the scripts run from it)
from walls_study import _set

OUT = PAGES / "fidelity_data" / "leaks.jsonl"


def flume_case(spacing: float, end: float, sets):
    d = {"name": "leak", "spacing": spacing, "end_time": end,
         "flume": {"length": 4.0, "height": 0.4},
         "bathymetry": {"points": [[0.0, 0.0], [2.0, 0.0], [4.0, 0.1]]},
         "water": {"level": 0.2},
         "wavemaker": {"type": "piston", "wave": "solitary", "height": 0.07}}
    for s in sets:
        k, v = s.split("=", 1)
        _set(d, k, v)
    return validate_case(d)


def run(spacing: float, end: float, sets) -> dict:
    b = build(flume_case(spacing, end, sets))
    m = b.model
    geo = b.geometry
    import shapely
    surface = geo.wall_surface(particles=True)
    counts, first, deepest = [], None, 0.0
    t0 = time.perf_counter()
    t = 0.0
    while t < end - 1e-9:
        t = min(t + 0.05, end)
        Simulation(m, stop_time=t).run()
        idx = geo.fluid_inside_walls(m.particles)
        counts.append(int(idx.size))
        if idx.size:
            p = m.particles
            d = shapely.distance(shapely.points(p.x[idx], p.z[idx]), surface)
            deepest = max(deepest, float(d.max()) / spacing)
        if idx.size and first is None:
            p = m.particles
            first = {"t": m.time, "x": np.round(p.x[idx[:10]], 3).tolist(),
                     "z": np.round(p.z[idx[:10]], 3).tolist()}
    c = np.array(counts)
    return {"spacing": spacing, "time": end, "sets": list(sets),
            "boundary": m.physics.boundary, "inside_max": int(c.max()),
            "outputs_with_inside": int((c > 0).sum()), "outputs": int(c.size),
            "deepest_inside_spacings": round(deepest, 3),
            "first_inside": first, "removed": int(m.removed),
            "no_penetration_corrections": int(m.no_penetration_corrections), "steps": int(m.iteration),
            "wall_s": round(time.perf_counter() - t0, 1)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--spacing", type=float, default=0.02)
    ap.add_argument("--time", type=float, default=6.0)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--no-save", action="store_true")
    a = ap.parse_args()
    row = run(a.spacing, a.time, a.set)
    print(json.dumps(row))
    if not a.no_save:
        append_rows(OUT, [row])


if __name__ == "__main__":
    main()
