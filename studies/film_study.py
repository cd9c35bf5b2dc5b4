"""Thin films at rest on a bed: does the wall hold up a film 1, 2 or 3 particles deep?

A closed tank 0.6 m long with water ``n`` spacings deep (n = 1, 2, 3, ...), built at rest with
its hydrostatic density and not settled; one force evaluation, and for the fluid row next to
the bed (away from the side walls, 0.1 < x < 0.5 m) the vertical acceleration a_z (m/s^2: 0 is
equilibrium, -g is free fall), with the branch each bed particle's ghost took under mDBC
(``inside``: 1 the first-order extrapolation, 0.5 Shepard, 0 no fluid, rho0) and the
pressure (Pa) of each of the bed's wall layers beside rho0 g (level - z).  Each row is one JSON line appended to
docs/validation/fidelity_data/films.jsonl.

    python studies/film_study.py [--spacing 0.02] [--depths 1 2 3 5] [--set physics.boundary=dbc ...]
    python studies/film_study.py --scan       # the wall pressure that would hold each film

``--scan`` (dynamic boundary, whose wall densities the force pass does not rewrite): every wall
particle is given s times its hydrostatic pressure, s = 0.8 ... 1.6, and the bottom row's a_z is
recorded for each s, with the s at which it would be zero.

Page: docs/validation/walls.md (rows in docs/validation/fidelity_data/films.jsonl).
Regenerate (from the project root): ``python studies/film_study.py`` and ``python
studies/film_study.py --set physics.boundary=dbc``.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from coastsph.case.build import build
from coastsph.sph.particles import FLUID
from study_io import PAGES, append_rows      # (this folder: the scripts run from it)
from walls_study import tank_case

OUT = PAGES / "fidelity_data" / "films.jsonl"
G = 9.81


def _film(spacing: float, rows: int, sets, settle: float = 0.0):
    """The tank 0.6 m long with a film ``rows`` spacings deep (``sets``: overrides), built at
    rest (or settled ``settle`` seconds, as a case's build settles still water) and sorted into
    its cells as the first step sorts it; and the mask of the middle of the tank (0.1 < x <
    0.5 m, away from the side walls)."""
    sets = [*sets, f"water.settle_time={settle}"]
    b = build(tank_case(spacing, 0.6, rows * spacing, sets, height=0.3), settle=settle > 0)
    m = b.model
    m._sort(m.half)          # the cell lists, as the first step makes them
    p = m.particles
    return b, (p.x > 0.1) & (p.x < 0.5)


def film(spacing: float, rows: int, sets, settle: float = 0.0) -> dict:
    """One film ``rows`` particles deep: the bottom fluid row's a_z and the bed's state; with
    ``settle`` (s) after the build's damped settling, with how far the bottom row sank."""
    b, mid = _film(spacing, rows, ["physics.boundary=mdbc", *sets], settle)
    m = b.model
    p = m.particles
    F = m.compute_forces(p)
    fl = p.kind == FLUID
    bottom = fl & mid & (p.z < spacing)
    az = F.az[bottom]
    row = {"spacing": spacing, "rows": rows, "sets": list(sets), "settle_s": settle,
           # the bottom row's height above the bed surface (z = 0), in spacings: 0.5 as built
           "bottom_height_mean": float(p.z[bottom].mean() / spacing),
           "bottom_height_min": float(p.z[bottom].min() / spacing),
           "fluid_below_bed": int(np.sum(fl & (p.z < 0.0))),
           "boundary": m.physics.boundary, "fluid_in_bottom_row": int(bottom.sum()),
           "az_mean": float(az.mean()), "az_min": float(az.min()), "az_max": float(az.max()),
           "az_mean_over_g": float(az.mean() / G),
           # every row's mean a_z, bottom first (the top row of any film reads about -1.6 m/s^2
           # at 0.02 m: the free surface's truncated support, under either boundary)
           "az_rows": [float(F.az[fl & mid & (p.z > k * spacing) & (p.z < (k + 1) * spacing)]
                             .mean()) for k in range(rows)]}
    P = m.pressure()
    lv = b.geometry.represented_level
    state = np.asarray(getattr(m, "_mdbc_state", np.zeros(m.n)))   # (mDBC only)
    row["layers"] = []
    for k in range(m.physics.boundary_layers):      # the bed's wall layers, the first first
        lay = (p.kind != FLUID) & mid & (p.z < -k * spacing) & (p.z > -(k + 1) * spacing)
        ref = m.physics.rho0 * m.physics.gravity * (lv - p.z[lay])
        entry = {"pressure_pa": float(np.mean(P[lay])), "hydrostatic_pa": float(np.mean(ref))}
        if m.physics.boundary == "mdbc":
            entry["branches"] = {str(v): int(np.sum(state[lay] == v)) for v in (1.0, 0.5, 0.0)}
        row["layers"].append(entry)
    return row


def scan(spacing: float, rows: int, scales=(0.8, 1.0, 1.2, 1.4, 1.6)) -> dict:
    """The bottom row's a_z with every wall particle at ``scale`` times its hydrostatic
    pressure, for each scale, and the scale that would balance it (interpolated)."""
    b, mid = _film(spacing, rows, ["physics.boundary=dbc"])
    m = b.model
    p = m.particles
    ph = m.physics
    wall = p.kind != FLUID
    hydro = ph.rho0 * ph.gravity * np.maximum(b.geometry.represented_level - p.z[wall], 0.0)
    bottom = (p.kind == FLUID) & mid & (p.z < spacing)
    az = []
    for sc in scales:
        p.rho[wall] = ph.rho0 * (sc * hydro / m.B + 1.0) ** (1.0 / ph.gamma)   # Tait, inverted
        az.append(float(m.compute_forces(p).az[bottom].mean()))
    balance = float(np.interp(0.0, az, scales)) if np.all(np.diff(az) > 0) else None
    return {"spacing": spacing, "rows": rows, "scan": "wall pressure / hydrostatic",
            "scales": list(scales), "az": az, "balancing_scale": balance}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--spacing", type=float, default=0.02)
    ap.add_argument("--depths", type=int, nargs="*", default=[1, 2, 3, 5])
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--settle", type=float, default=0.0, help="settle this long first (s)")
    ap.add_argument("--no-save", action="store_true")
    ap.add_argument("--scan", action="store_true", help="the wall pressure that holds each film")
    a = ap.parse_args()
    rows = [scan(a.spacing, n) if a.scan else film(a.spacing, n, a.set, a.settle) for n in a.depths]
    for r in rows:
        print(json.dumps(r))
    if not a.no_save:
        append_rows(OUT, rows)


if __name__ == "__main__":
    main()
