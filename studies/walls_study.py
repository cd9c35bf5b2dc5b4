"""Walls study (issue 16): the still tank under each wall treatment, one change at a time.

    python studies/walls_study.py still [--set physics.boundary=mdbc ...] [--tag NAME]

Builds a closed tank (0.6 m long, water 0.3 m deep, spacing 0.01 m unless --spacing), runs it
``--time`` seconds with the adaptive step and prints, as one JSON line appended to
docs/validation/fidelity_data/walls.jsonl:

- the largest fluid speed at the end and its place, and the mean kinetic energy per unit mass;
- the pressure at the first layer of wall particles (bed and side walls) averaged over the last
  ``--average`` seconds, against rho0 g (level - z): the worst relative error at depths below 3
  spacings, and the worst error relative to rho0 g level anywhere under water;
- the gap: the mean distance of the lowest fluid row above the bed surface, in spacings;
- the largest density step of a fluid particle next to a wall.

Page: docs/validation/walls.md (rows in docs/validation/fidelity_data/walls.jsonl).
Regenerate (from the project root): ``python studies/walls_study.py still [--set
physics.boundary=mdbc ...]``.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from coastsph.case.build import build
from coastsph.case.load import validate_case
from coastsph.sph.particles import FLUID
from coastsph.simulation.loop import Simulation
from study_io import PAGES, append_rows      # (this folder: the scripts run from it)

OUT = PAGES / "fidelity_data" / "walls.jsonl"


def _set(d: dict, key: str, value: str):
    *path, last = key.split(".")
    for k in path:
        d = d.setdefault(k, {})
    try:
        v = json.loads(value)
    except json.JSONDecodeError:
        v = value
    d[last] = v


def tank_case(spacing, length, depth, sets, slope=None, height=None):
    """A closed tank ``length`` long (m) holding still water ``depth`` deep (m), ``height`` high
    (m; default 1.5 depth), not settled; ``sets``: KEY=VALUE overrides."""
    d = {"name": "tank", "spacing": spacing, "end_time": 1.0,
         "flume": {"length": length, "height": 1.5 * depth if height is None else height},
         "water": {"level": depth, "settle_time": 0.0}}
    if slope is not None:
        # a 1:slope beach rising from x = length/3 to above the water (the tilted tank)
        top = 1.2 * depth
        d["structures"] = [{"type": "seawall", "name": "beach", "toe": length / 3,
                            "crest_height": top, "seaward_slope": slope,
                            "crest_width": max(length - length / 3 - slope * top, 0.0),
                            "landward_slope": 0.0}]
    for s in sets:
        k, v = s.split("=", 1)
        _set(d, k, v)
    return validate_case(d)


def _first_layer(b, m):
    """Mask of the wall particles of the first layer (FlumeGeometry.first_wall_layer)."""
    return b.geometry.first_wall_layer(m.particles)


def still(args):
    sets = list(args.set)
    if args.settle:
        sets.append(f"water.settle_time={args.settle}")
    case = tank_case(args.spacing, args.length, args.depth, sets, args.slope)
    t0 = time.perf_counter()
    b = build(case, settle=bool(args.settle))
    m = b.model
    Simulation(m, stop_time=args.time - args.average).run()
    # the wall pressure averaged over the last ``average`` seconds, per wall particle (the
    # walls do not move, so a particle is known by its place)
    lv = b.geometry.represented_level
    dx = m.spacing
    acc: dict = {}
    n_avg = 0
    vmax_t = 0.0
    t = m.time
    while t < args.time - 1e-9:
        t = min(t + 0.002, args.time)
        Simulation(m, stop_time=t).run()
        p = m.particles
        first = _first_layer(b, m) & (p.z < lv)
        P = m.pressure()
        for xi, zi, pi in zip(p.x[first], p.z[first], P[first]):
            k = (round(xi / dx, 3), round(zi / dx, 3))
            acc[k] = acc.get(k, 0.0) + pi
        n_avg += 1
        fl = p.kind == FLUID
        vmax_t = max(vmax_t, float(np.hypot(p.u[fl], p.w[fl]).max()))
    wall = time.perf_counter() - t0
    p = m.particles
    fl = p.kind == FLUID
    sp = np.hypot(p.u, p.w)
    i = int(np.argmax(np.where(fl, sp, -1)))
    keys = np.array(list(acc.keys())) * dx
    pav = np.array(list(acc.values())) / max(n_avg, 1)
    depth = lv - keys[:, 1]
    ref = m.physics.rho0 * m.physics.gravity * depth
    err = (pav - ref) / ref
    deep = depth > 3 * dx
    # the still-water surface near the walls (m): the highest fluid within 2 spacings of a
    # side wall against the represented level
    bottom = fl & (p.z < 1.5 * dx) & (p.x > 3 * dx) & (p.x < args.length / 3 - 3 * dx)
    row = {"study": "still", "tag": args.tag or ",".join(args.set) or "default",
           "spacing": dx, "h_factor": m.physics.h_factor, "time": args.time,
           "settle": args.settle, "average": args.average,
           "boundary": m.physics.boundary, "wall_slip": m.physics.wall_slip,
           "slope": args.slope,
           "vmax": float(sp[i]), "vmax_x": float(p.x[i]), "vmax_z": float(p.z[i]),
           "vmax_avg_window": vmax_t,
           "ke": float(0.5 * (sp[fl] ** 2).mean()),
           # relative error of the time-averaged wall pressure, at depths > 3 spacings
           "wall_p_err_max": float(np.abs(err[deep]).max()),
           "wall_p_err_mean": float(err[deep].mean()),
           # and against rho0 g (level) everywhere under water
           "wall_p_err_full": float(np.abs(pav - ref).max() / (m.physics.rho0 * 9.81 * lv)),
           "gap_rows": float(p.z[bottom].mean() / dx) if bottom.any() else None,
           "fluid_below_bed": int((fl & (p.z < -0.1 * dx)).sum()),
           "fluid_inside_walls": int(b.geometry.fluid_inside_walls(p).size),
           "no_penetration_corrections": int(getattr(m, "no_penetration_corrections", 0)),
           "steps": m.iteration, "wall_s": round(wall, 1)}
    if args.profile:
        o = np.argsort(keys[:, 0] * 1e3 + keys[:, 1])
        for (xx, zz), e in zip(keys[o], err[o]):
            print(f"  x {xx:+.3f} z {zz:+.3f}  err {e:+.4f}")
    print(json.dumps(row))
    if not args.no_save:
        append_rows(OUT, [row])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("study", choices=["still"])
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--tag", default="")
    ap.add_argument("--spacing", type=float, default=0.01)
    ap.add_argument("--length", type=float, default=0.6)
    ap.add_argument("--depth", type=float, default=0.3)
    ap.add_argument("--time", type=float, default=2.0)
    ap.add_argument("--slope", type=float, default=None)
    ap.add_argument("--settle", type=float, default=0.0, help="water.settle_time (s)")
    ap.add_argument("--average", type=float, default=0.5,
                    help="average the wall pressure over the last this many seconds")
    ap.add_argument("--profile", action="store_true", help="print the averaged wall pressure")
    ap.add_argument("--no-save", action="store_true")
    a = ap.parse_args()
    still(a)


if __name__ == "__main__":
    main()
