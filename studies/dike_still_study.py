"""The EurOtop dike in still water: does a wall treatment move water up the slope by itself?

    python studies/dike_still_study.py [--time 10] [--set physics.boundary=mdbc ...]
                                              [--tag NAME] [--case eurotop_dike] [--no-save]

The built-in case (the same flume, dike, spacing and numerics) without its wave maker: the
paddle end is a plain wall, and the water starts at rest in its hydrostatic state. Under a
wall treatment that held still water the water's edge on the slope would stay at the still
water level, and nothing would reach the crest. The walls study found, on a tilted tank, that
a current runs up an inclined face in still water (0.2 m/s under the dynamic boundary, 0.5 m/s
under mDBC on 1:2); this run measures it where the overtopping is read, with the case's own
resolution and face.

Every 0.1 s it records:

- the largest fluid speed, and the largest speed of fluid within 2 spacings of the slope (the
  face's first rows);
- the mean velocity along the face (positive up the slope) of that fluid;
- the water's edge on the slope: the highest fluid within 2.5 spacings of the slope surface
  (the run-up gauge's layer), above the still-water level;
- fluid past the crest's overtopping probe (count of particles landward of it);
- the mean level over the flat approach (x = 1 to 4 m): the mean over columns one spacing wide
  of the highest fluid particle's centre, as a change from its value at t = 0.

It prints one JSON line and appends it to docs/validation/fidelity_data/dike_still.jsonl
(each line: the options, the final values and the time series' largest values).

Page: docs/design.md, "The built-in dike" (rows in docs/validation/fidelity_data/dike_still.jsonl).
Regenerate (from the project root): ``python studies/dike_still_study.py --time 10``.
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np

from coastsph.case.build import build
from coastsph.case.load import apply_override, read_case_file, validate_case
from coastsph.sph.particles import FLUID
from coastsph.simulation.loop import Simulation
from study_io import PAGES, append_rows      # (this folder: the scripts run from it)

OUT = PAGES / "fidelity_data" / "dike_still.jsonl"


def still_case(name: str, sets: list[str], end_time: float):
    """The case without its wave maker (and without the design section, which names gauges
    for a sea), its end time set."""
    data, _ = read_case_file(name)
    data.pop("wavemaker", None)
    data.pop("design", None)
    data["end_time"] = end_time
    data["output"] = {}
    for s in sets:
        apply_override(data, s)
    return validate_case(data)


def run(args):
    case = still_case(args.case, list(args.set), args.time)
    dike = case.structures[0]
    toe, cot = dike.toe, dike.seaward_slope
    crest_z = dike.crest_height
    edge_x = toe + cot * crest_z                     # seaward edge of the crest
    over_x = next((p.x for p in case.probes if p.type == "overtopping"), None)
    t0 = time.perf_counter()
    b = build(case)
    m = b.model
    dx = m.spacing
    level = b.geometry.represented_level
    # the slope's unit vector (up the face) and its outward normal
    s = np.array([cot, 1.0]) / math.hypot(cot, 1.0)
    n = np.array([-1.0, cot]) / math.hypot(cot, 1.0)
    cols = np.arange(1.0, min(4.0, toe - dx), dx)

    def flat_level(x, z):
        k = np.floor((x - cols[0]) / dx).astype(int)
        ok = (k >= 0) & (k < len(cols))
        top = np.full(len(cols), -np.inf)
        np.maximum.at(top, k[ok], z[ok])
        return float(top[np.isfinite(top)].mean())

    def over_slope(x, z):
        """(fluid over the slope's extent, distance from the slope's line) (m)."""
        return (x > toe - dx) & (x < edge_x + dx), (x - toe) * n[0] + z * n[1]

    def edge(x, z):
        """The highest fluid centre within 2.5 spacings of the slope, over the still level."""
        on, d = over_slope(x, z)
        on = on & (d < 2.5 * dx)
        return float(z[on].max() - level) if on.any() else None

    p = m.particles
    fl = p.kind == FLUID
    level0 = flat_level(p.x[fl], p.z[fl])
    edge0 = edge(p.x[fl], p.z[fl])
    rows = []
    t = 0.0
    while t < args.time - 1e-9:
        t = min(t + args.every, args.time)
        Simulation(m, stop_time=t).run()
        p = m.particles
        fl = p.kind == FLUID
        x, z, u, w = p.x[fl], p.z[fl], p.u[fl], p.w[fl]
        sp = np.hypot(u, w)
        # distance from the slope's line, for fluid over the slope's extent
        on, d = over_slope(x, z)
        face = on & (d < 2.0 * dx)
        along = u * s[0] + w * s[1]
        rows.append({
            "t": round(t, 4),
            "vmax": float(sp.max()),
            "vmax_face": float(sp[face].max()) if face.any() else 0.0,
            "u_along_face": float(along[face].mean()) if face.any() else 0.0,
            "edge": edge(x, z),
            "past_crest": int((x > over_x).sum()) if over_x is not None else 0,
            "level_change": flat_level(x, z) - level0,
        })
    wall = time.perf_counter() - t0
    last = rows[-1]
    edge_peak = max(r["edge"] for r in rows if r["edge"] is not None)
    out = {"study": "dike_still", "case": args.case, "tag": args.tag or ",".join(args.set)
           or "default", "boundary": m.physics.boundary,
           "layout": case.physics.boundary_layout,
           "spacing": dx, "time": args.time, "level": level,
           "vmax_end": last["vmax"], "vmax_face_end": last["vmax_face"],
           "u_along_face_end": last["u_along_face"], "edge_end": last["edge"],
           "vmax_peak": max(r["vmax"] for r in rows),
           "vmax_face_peak": max(r["vmax_face"] for r in rows),
           "edge_start": edge0,
           "edge_peak": edge_peak,
           "edge_rise_peak": edge_peak - edge0,
           "edge_rise_end": last["edge"] - edge0,
           "past_crest_end": last["past_crest"],
           "level_change_end": last["level_change"],
           "level_change_mean_last_half": float(np.mean(
               [r["level_change"] for r in rows if r["t"] > args.time / 2])),
           "u_along_face_mean_last_half": float(np.mean(
               [r["u_along_face"] for r in rows if r["t"] > args.time / 2])),
           "steps": m.iteration, "wall_s": round(wall, 1)}
    if args.series:
        for r in rows:
            print(json.dumps(r))
    print(json.dumps(out))
    if not args.no_save:
        append_rows(OUT, [out])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="eurotop_dike")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--tag", default="")
    ap.add_argument("--time", type=float, default=10.0)
    ap.add_argument("--every", type=float, default=0.1)
    ap.add_argument("--series", action="store_true", help="print every sample")
    ap.add_argument("--no-save", action="store_true")
    run(ap.parse_args())


if __name__ == "__main__":
    main()
