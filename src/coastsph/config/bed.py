"""The bed and the structures as a case describes them: the bed line and each structure's
polygon, computed from the case's configuration alone (no particles).

Wave makers, probes and the case's geometry checks all ask where the bed is; this module answers
from ``case.bathymetry`` and ``case.structures`` so that none of them needs the particle builders
of :mod:`coastsph.case.geometry`.
"""

from __future__ import annotations

import math

import numpy as np


def bed_polyline(case, pad: float) -> np.ndarray:
    """Bed points (x, z) extended flat to [-pad, length + pad]."""
    pts = np.asarray(case.bathymetry.points, dtype=float).reshape(-1, 2)
    L = case.flume.length
    x = np.concatenate([[min(-pad, pts[0, 0] - pad)], pts[:, 0], [max(L + pad, pts[-1, 0] + pad)]])
    z = np.concatenate([[pts[0, 1]], pts[:, 1], [pts[-1, 1]]])
    return np.column_stack([x, z])


def bed_z(case, x) -> np.ndarray:
    """Bed elevation (m) at x from the bathymetry polyline (flat beyond its ends)."""
    pts = np.asarray(case.bathymetry.points, dtype=float).reshape(-1, 2)
    return np.interp(x, pts[:, 0], pts[:, 1])


def _trapezoid_points(s, case, deep: float) -> list:
    """Vertices of a trapezoid standing on the bed: toe, crest corners, landward foot, then down
    to ``deep`` below the bed so that its union with the bed leaves no sliver."""
    zt = float(bed_z(case, s.toe))
    zc = zt + (s.crest_height if s.type == "seawall" else s.height)
    x1 = s.toe + (zc - zt) * s.seaward_slope
    x2 = x1 + s.crest_width
    # landward face z = zc - (x - x2)/landward_slope meets the bed: bisection on a monotone gap
    def gap(x):
        return (zc - (x - x2) / s.landward_slope if s.landward_slope > 0 else -math.inf) - bed_z(case, x)
    if s.landward_slope == 0 or gap(x2) <= 0:
        x3 = x2
    else:
        lo, hi = x2, x2 + (zc - min(np.asarray(case.bathymetry.points)[:, 1])) * s.landward_slope + 1e-9
        if gap(hi) > 0:
            hi = x2 + 1e3
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if gap(mid) > 0 else (lo, mid)
        x3 = 0.5 * (lo + hi)
    z3 = float(bed_z(case, x3))
    return [(s.toe, zt), (x1, zc), (x2, zc), (x3, z3), (x3, deep), (s.toe, deep)]


def structure_polygon(s, case, deep: float | None = None):
    """shapely Polygon of a structure config (seawall, breakwater or polygon)."""
    from shapely.geometry import Polygon
    if deep is None:
        deep = min(np.asarray(case.bathymetry.points)[:, 1]) - 1.0
    if s.type == "polygon":
        return Polygon(s.points)
    return Polygon(_trapezoid_points(s, case, deep))
