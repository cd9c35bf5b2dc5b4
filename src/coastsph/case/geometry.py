"""Geometry: the flume, its bathymetry and structures, and the particles that fill them.

Two layers of builders:

- Low-level lattice builders (:func:`fluid_block`, :func:`wall_segment_vertical`, :func:`tank`,
  :func:`piston`) for rectangles.  Fluid particles sit at cell centres of a lattice of spacing
  ``dx`` aligned with the wall surfaces, so the first fluid row is dx/2 inside the water.  Wall
  particles sit in ``layers`` rows behind each wall surface, the first at dx/2 behind it, each row
  shifted by dx/2 along the wall from the previous one (the staggered arrangement of dynamic
  boundary particles, Crespo et al. 2007).

- :class:`FlumeGeometry` for any case: the wet region (flume minus bed minus structures) is a
  shapely polygon; boundary layer k (k = 0 .. layers-1) is its outward offset at (k + 1/2) dx
  with mitred corners, sampled at about dx along every straight piece (vertices included for even
  layers, piece midpoints for odd ones: staggered), so the layers follow each surface, slope and
  corner without gaps; particles closer than 0.55 dx to an earlier one are dropped.  Fluid fills
  the cell-centre lattice points of the wet region at least dx/2 from every solid surface, below
  the still-water level (connected to the seaward end unless ``water.fill = "all"``) or inside a
  water block.  :func:`check_particles` reports overlaps, fluid closer than dx/2 to a wall,
  leaks and gaps as :class:`~coastsph.config.errors.ConfigError`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..config.bed import bed_polyline, bed_z, structure_polygon
from ..config.errors import ConfigError
from ..sph.particles import FIXED, FLUID, MOVING, Particles
from ..wavemakers import paddle_x, validate_wavemaker
from .open_boundaries import ends as open_ends

FLUME_GROUP = 1          # boundary group of the flume walls and bed
FIRST_STRUCTURE_GROUP = 2  # structures are numbered from here in case order
PADDLE_GROUP = 1000       # the wave maker's moving particles


def has_paddle(case) -> bool:
    """Whether a paddle is built: a ``[wavemaker]`` without an ``[inlet]`` (with one, the
    wave maker's waves come in through the open end instead)."""
    return case.wavemaker is not None and case.inlet is None


def open_left(case) -> bool:
    """No wall at x = 0: ``flume.left_wall = false``, a paddle, or an inlet."""
    return not case.flume.left_wall or case.wavemaker is not None or case.inlet is not None


def open_right(case) -> bool:
    """No wall at x = flume.length: ``flume.right_wall = false`` or an outlet."""
    return not case.flume.right_wall or case.outlet is not None


def _along(a0: float, a1: float, dx: float, faces: bool = False) -> np.ndarray:
    """Points along [a0, a1]: cell centres (i + 1/2) dx, or the cell faces i dx including both
    ends; either set is symmetric about the segment's middle."""
    n = int(np.floor((a1 - a0) / dx + 1e-9))
    if faces:
        return a0 + np.arange(n + 1) * dx
    return a0 + (np.arange(n) + 0.5) * dx


def fluid_block(x0: float, x1: float, z0: float, z1: float, dx: float) -> Particles:
    """Fluid particles filling the rectangle [x0, x1] x [z0, z1] on a dx lattice."""
    xs = _along(x0, x1, dx)
    zs = _along(z0, z1, dx)
    X, Z = np.meshgrid(xs, zs)
    return Particles.new(X.ravel(), Z.ravel(), FLUID, group=0)


def wall_segment_vertical(x_surface: float, outward: int, z0: float, z1: float, dx: float,
                          layers: int, kind: int = FIXED, group: int = 1) -> Particles:
    """Wall particles behind a vertical surface at ``x_surface``; ``outward`` = -1 (wall to the
    left of the fluid) or +1 (to the right); rows span z0..z1."""
    xs, zs = [], []
    for k in range(layers):
        zk = _along(z0, z1, dx, faces=(k % 2 == 1))
        xs.append(np.full(zk.shape, x_surface + outward * (k + 0.5) * dx))
        zs.append(zk)
    return Particles.new(np.concatenate(xs), np.concatenate(zs), kind, group=group)


def wall_segment_horizontal(z_surface: float, outward: int, x0: float, x1: float, dx: float,
                            layers: int, kind: int = FIXED, group: int = 1) -> Particles:
    """Wall particles below (``outward`` = -1) or above (+1) a horizontal surface."""
    xs, zs = [], []
    for k in range(layers):
        xk = _along(x0, x1, dx, faces=(k % 2 == 1))
        xs.append(xk)
        zs.append(np.full(xk.shape, z_surface + outward * (k + 0.5) * dx))
    return Particles.new(np.concatenate(xs), np.concatenate(zs), kind, group=group)


def tank(length: float, height: float, dx: float, layers: int, group: int = 1) -> Particles:
    """An open-topped rectangular tank [0, length] x [0, height]: floor and two side walls."""
    t = layers * dx
    floor = wall_segment_horizontal(0.0, -1, 0.0, length, dx, layers, group=group)
    left = wall_segment_vertical(0.0, -1, -t, height, dx, layers, group=group)
    right = wall_segment_vertical(length, +1, -t, height, dx, layers, group=group)
    return floor.concat(left).concat(right)


def piston(x_surface: float, z0: float, z1: float, dx: float, layers: int, group: int) -> Particles:
    """A vertical paddle of moving boundary particles with its wet face at ``x_surface``
    (fluid to its right)."""
    return wall_segment_vertical(x_surface, -1, z0, z1, dx, layers, kind=MOVING, group=group)


# ---------------------------------------------------------------------------- case geometry
def validate_case_geometry(case) -> None:
    """Raise ValueError naming the key and value of anything geometrically impossible."""
    from shapely.validation import explain_validity
    L, H = case.flume.length, case.flume.height
    dx = case.spacing
    bed = np.asarray(case.bathymetry.points, dtype=float)
    if bed[:, 1].max() >= H:
        raise ValueError(f"bathymetry.points: bed z = {bed[:, 1].max()} m reaches the flume top "
                         f"(flume.height = {H} m)")
    zb = float(bed_z(case, np.linspace(0, L, 2001)).min())
    if dx > min(L, H - zb) / 8:
        raise ValueError(f"spacing = {dx} m is too coarse for a {L} m x {H - zb:.3g} m flume "
                         "(at least 8 particles across each)")
    lv = case.water.level
    if lv is not None:
        if lv > H:
            raise ValueError(f"water.level = {lv} m is above the flume top (flume.height = {H} m)")
        if lv <= zb:
            raise ValueError(f"water.level = {lv} m is below the lowest bed point z = {zb} m")
    for i, b in enumerate(case.water.blocks):
        if b.x0 < 0 or b.x1 > L or b.z1 > H or b.z0 < zb - 1e-12:
            raise ValueError(f"water.blocks.{i} = [{b.x0}, {b.x1}] x [{b.z0}, {b.z1}] m is outside "
                             f"the flume [0, {L}] x [{zb}, {H}] m")
    if lv is None and not case.water.blocks:
        raise ValueError("water: no water (give water.level or [[water.blocks]])")
    names = set()
    for i, s in enumerate(case.structures):
        key = f"structures.{i}"
        if s.name in names or s.name == "flume":
            raise ValueError(f"{key}.name = {s.name!r}: name used twice (or reserved)")
        names.add(s.name)
        if s.type != "polygon" and not 0 <= s.toe <= L:
            raise ValueError(f"{key}.toe = {s.toe} m is outside the flume [0, {L}] m")
        poly = structure_polygon(s, case)
        if not poly.is_valid:
            raise ValueError(f"{key}.points: not a simple polygon ({explain_validity(poly)})")
        x0, z0, x1, z1 = poly.bounds
        if x0 < 0 or x1 > L or z1 > H:
            raise ValueError(f"{key} ({s.name!r}) spans x = [{x0:.4g}, {x1:.4g}] m, z up to "
                             f"{z1:.4g} m: outside the flume [0, {L}] x [.., {H}] m")
        if s.type != "polygon" and x1 - x0 < dx:
            raise ValueError(f"{key} ({s.name!r}) is narrower than one spacing ({dx} m)")
    pnames = set()
    for i, p in enumerate(case.probes):
        key = f"probes.{i}"
        if p.name in pnames:
            raise ValueError(f"{key}.name = {p.name!r}: name used twice")
        pnames.add(p.name)
        p.check(case, key)   # each probe checks its own position and references (coastsph.probes)
    _check_design(case)
    for i, dz in enumerate(case.damping):
        if dz.x0 < 0 or dz.x1 > L + 1e-9:
            raise ValueError(f"damping.{i} = [{dz.x0}, {dz.x1}] m is outside the flume [0, {L}] m")
    from .open_boundaries import check as check_open_ends
    check_open_ends(case)
    if has_paddle(case):
        validate_wavemaker(case)
        if case.physics.boundary == "mdbc" and case.wavemaker.type == "flap":
            raise ValueError("physics.boundary = 'mdbc': a flap wave maker rotates, and mDBC "
                             "supports translating boundaries only (use 'dbc' or a piston)")
    if case.initial_wave is not None:
        from .initial_wave import check as check_initial_wave
        check_initial_wave(case)
    fluid_area = (lv - zb) * L if lv is not None else 0.0
    fluid_area += sum((b.x1 - b.x0) * (b.z1 - b.z0) for b in case.water.blocks)
    n_est = fluid_area / dx / dx + 2 * (L + 2 * H) * case.physics.boundary_layers / dx
    if not n_est <= 2.0e7:        # (also NaN, from numbers too large for a float)
        raise ValueError(f"spacing = {dx} m gives about {n_est:.3g} particles (more than 2e7)")


def _check_design(case) -> None:
    """The [design] section names surface gauges and a structure of the case."""
    import difflib
    d = case.design
    surface = [p.name for p in case.probes if p.type == "surface"]

    def known(key, name, names, what):
        if name not in names:
            near = difflib.get_close_matches(name, names, n=1)
            hint = f" (did you mean {near[0]!r}?)" if near else ""
            raise ValueError(f"{key} = {name!r}: no {what} of that name{hint}")
    for i, n in enumerate(d.separation):
        known(f"design.separation.{i}", n, surface, "surface gauge")
    if len(d.separation) == 1 or len(set(d.separation)) != len(d.separation):
        raise ValueError(f"design.separation = {d.separation}: give two or three different gauges")
    if d.toe_gauge is not None:
        known("design.toe_gauge", d.toe_gauge, surface, "surface gauge")
    if d.structure is not None:
        known("design.structure", d.structure, [s.name for s in case.structures], "structure")
    if d.start is not None and d.end is not None and not d.end > d.start:
        raise ValueError(f"design.end = {d.end} s must be later than design.start = {d.start} s")


def _sample_ring(coords: np.ndarray, dx: float, phase: float) -> np.ndarray:
    """Points along each straight piece of a closed ring: n = round(len/dx) equal parts, at
    fractions (j + phase)/n (phase 0 includes the piece's start vertex)."""
    out = []
    for (x0, z0), (x1, z1) in zip(coords[:-1], coords[1:]):
        ln = math.hypot(x1 - x0, z1 - z0)
        if ln < 1e-12:
            continue
        n = max(1, int(round(ln / dx)))
        t = (np.arange(n) + phase) / n
        out.append(np.column_stack([x0 + t * (x1 - x0), z0 + t * (z1 - z0)]))
    return np.concatenate(out) if out else np.zeros((0, 2))


def _dedupe(pts: np.ndarray, rmin: float) -> np.ndarray:
    """Indices of points kept when each point closer than rmin to an earlier kept one is dropped."""
    from scipy.spatial import cKDTree
    if len(pts) == 0:
        return np.zeros(0, dtype=np.int64)
    tree = cKDTree(pts)
    pairs = tree.query_pairs(rmin, output_type="ndarray")
    if len(pairs) == 0:
        return np.arange(len(pts))
    drop = np.zeros(len(pts), dtype=bool)
    nbrs: dict = {}
    for a, b in pairs:
        lo, hi = (a, b) if a < b else (b, a)
        nbrs.setdefault(lo, []).append(hi)
    for i in range(len(pts)):
        if drop[i]:
            continue
        for j in nbrs.get(i, ()):
            drop[j] = True
    return np.nonzero(~drop)[0]


@dataclass
class FlumeGeometry:
    """The solid and wet regions of a case (shapely polygons) and the ground profile."""

    case: object
    container: object        # the flume interior up to its top, above the bed
    structures: dict         # name -> polygon
    wet: object              # container minus structures: where water may be
    groups: dict = field(default_factory=dict)   # name -> boundary group id
    ground_x: np.ndarray = None
    ground_z: np.ndarray = None

    @classmethod
    def from_case(cls, case) -> "FlumeGeometry":
        from shapely.geometry import Polygon
        from shapely.ops import unary_union
        L, H = case.flume.length, case.flume.height
        pad = (case.physics.boundary_layers + 2) * case.spacing
        bed = bed_polyline(case, pad)
        inside = bed[(bed[:, 0] > 0) & (bed[:, 0] < L)]
        ring = [(0.0, H), (0.0, float(bed_z(case, 0.0)))] + [tuple(p) for p in inside] +                [(L, float(bed_z(case, L))), (L, H)]
        container = Polygon(ring)
        structures = {s.name: structure_polygon(s, case) for s in case.structures}
        wet = container.difference(unary_union(list(structures.values()))) if structures else container
        groups = {"flume": FLUME_GROUP}
        groups.update({s.name: FIRST_STRUCTURE_GROUP + i for i, s in enumerate(case.structures)})
        if has_paddle(case):
            groups["paddle"] = PADDLE_GROUP
        geo = cls(case, container, structures, wet, groups)
        geo._ground()
        return geo

    def _ground(self):
        """Ground z (m) along the flume every spacing/2: top of the lowest solid piece under x."""
        import shapely
        from shapely.geometry import LineString, box
        case = self.case
        L, H = case.flume.length, case.flume.height
        dx = case.spacing
        xs = np.linspace(0.0, L, max(2, int(math.ceil(2 * L / dx)) + 1))
        zlow = float(np.asarray(case.bathymetry.points)[:, 1].min()) - 2.0
        solid = box(-1.0, zlow, L + 1.0, H).difference(self.wet)
        lines = [LineString([(x, zlow + 1e-9), (x, H - 1e-9)]) for x in xs]
        cuts = shapely.intersection(np.array(lines, dtype=object), solid)
        gz = np.empty(xs.size)
        for i, g in enumerate(cuts):
            parts = [p for p in shapely.get_parts(g) if not p.is_empty]
            if not parts:
                gz[i] = zlow
                continue
            low = min(parts, key=lambda p: p.bounds[1])
            gz[i] = low.bounds[3]
        self.ground_x, self.ground_z = xs, gz

    @property
    def represented_level(self) -> float | None:
        """The still-water level the particles represent: the top of the last whole lattice row
        (rows are dx thick from the lowest ground), the nearest to ``water.level``; the
        hydrostatic initial state uses it.  It differs from ``water.level`` by at most dx/2."""
        lv = self.case.water.level
        if lv is None:
            return None
        dx = self.case.spacing
        z0 = float(self.ground_z.min())
        return z0 + math.floor((lv - z0) / dx + 0.5 + 1e-9) * dx

    def wall_surface(self, particles: bool = False):
        """The wet region's outline below the flume top: the wall, bed and structure lines the
        water can touch (shapely geometry); with ``particles`` the outline the wall particles
        follow (:attr:`particle_wet`)."""
        from shapely.geometry import box
        H = self.case.flume.height
        big = 10.0 * (self.case.flume.length + H)
        wet = self.particle_wet if particles else self.wet
        L = self.case.flume.length
        tiny = 1e-9 * max(L, 1.0)
        # an open end's face is no wall
        x0 = tiny if self.case.inlet is not None else -big
        x1 = L - tiny if self.case.outlet is not None else big
        return wet.boundary.intersection(box(x0, -big, x1, H - 1e-9 * max(H, 1.0)))

    def _lattice(self, extra_rows: int = 0):
        """The fluid lattice: cell centres every spacing from x = 0 and from the lowest ground,
        up to the flume top (and ``extra_rows`` rows above it); returns xs, zs and their
        meshgrid X, Z (m)."""
        dx = self.case.spacing
        L, H = self.case.flume.length, self.case.flume.height
        z0 = float(self.ground_z.min())
        xs = (np.arange(int(math.floor(L / dx + 1e-9))) + 0.5) * dx
        zs = z0 + (np.arange(int(math.floor((H - z0) / dx + 1e-9)) + extra_rows) + 0.5) * dx
        X, Z = np.meshgrid(xs, zs)
        return xs, zs, X, Z

    @cached_property
    def particle_wet(self):
        """The wet region the particles are laid out in: :attr:`wet` itself, or under
        ``physics.boundary_layout = "stairs"`` the union of the fluid lattice's cells (dx
        squares about the lattice points) whose centres are wet, continued above the flume top
        (so that the outline there stays open)."""
        case = self.case
        if case.physics.boundary_layout != "stairs":
            return self.wet
        import shapely
        from shapely.geometry import box
        from shapely.ops import unary_union
        dx = case.spacing
        L, H = case.flume.length, case.flume.height
        z0 = float(self.ground_z.min())
        xs, zs, X, Z = self._lattice(extra_rows=2)
        nz = zs.size
        # a centre on a face (to rounding) counts as solid
        wet = shapely.contains_xy(self.wet.buffer(-1e-6 * dx), X.ravel(), Z.ravel()).reshape(X.shape)
        wet |= (Z > H - 0.5 * dx) & shapely.contains_xy(self.wet.buffer(2 * dx), X, np.full_like(Z, H - 0.5 * dx))
        boxes = []
        for r in range(nz):
            row = np.concatenate([[False], wet[r], [False]]).astype(np.int8)
            d = np.diff(row)
            for a, b in zip(np.nonzero(d == 1)[0], np.nonzero(d == -1)[0]):
                boxes.append(box(a * dx, zs[r] - 0.5 * dx, b * dx, zs[r] + 0.5 * dx))
        return unary_union(boxes).intersection(box(-1.0, z0 - 1.0, L + 1.0, H + 2 * dx)) \
            if boxes else self.wet

    def first_wall_layer(self, p: Particles) -> np.ndarray:
        """Mask of the wall particles of ``p`` within 0.75 spacing of the wall surface: the first
        layer, whose pressure is the wall's (studies and tests of wall pressure)."""
        import shapely
        d = shapely.distance(shapely.points(p.x, p.z), self.wall_surface())
        return (p.kind != FLUID) & (d < 0.75 * self.case.spacing)

    @cached_property
    def _solid(self):
        """The solid the walls stand for, below the flume's top and between its ends (the end
        walls included where the flume has them): that box less :attr:`particle_wet`, prepared
        for point queries."""
        import shapely
        from shapely.geometry import box
        c = self.case
        zlow = float(self.ground_z.min()) - (c.physics.boundary_layers + 2) * c.spacing
        thick = (c.physics.boundary_layers + 2) * c.spacing    # the end walls, where there are
        x0 = 0.0 if open_left(c) else -thick
        x1 = c.flume.length + (0.0 if open_right(c) else thick)
        solid = box(x0, zlow, x1, c.flume.height).difference(self.particle_wet)
        shapely.prepare(solid)
        return solid

    def fluid_inside_walls(self, p: Particles) -> np.ndarray:
        """Indices of the fluid particles of ``p`` that are inside a wall: in the solid behind
        the wall surfaces the particles are laid out on (:attr:`particle_wet`), or behind the
        piston's face where it is now (a flap's is not checked).  Water must never be there: the walls hold it off by
        their pressure alone (no particle is put back); the run counts these at every output."""
        import shapely
        fl = np.nonzero(p.kind == FLUID)[0]
        inside = shapely.contains_xy(self._solid, p.x[fl], p.z[fl])
        face = self._piston_face(p)
        if face is not None:
            inside |= p.x[fl] < face
        return fl[inside]

    def _piston_face(self, p: Particles) -> float | None:
        """x (m) of a piston's face where it is now, or None without a piston."""
        pad = p.group == self.groups.get("paddle", -1)
        if not pad.any() or self.case.wavemaker.type != "piston":
            return None
        return paddle_x(self.case) + float(np.mean(p.x[pad] - p.xref[pad]))

    def depth_inside_walls(self, p: Particles, idx: np.ndarray) -> np.ndarray:
        """How far (m) each of the fluid particles ``idx`` (from :meth:`fluid_inside_walls`) is
        behind the wall surface: the distance to the outline the wall particles follow, or
        behind the piston's face."""
        import shapely
        d = shapely.distance(shapely.points(p.x[idx], p.z[idx]), self.wall_surface(particles=True))
        face = self._piston_face(p)
        if face is not None:
            d = np.where(p.x[idx] < face, np.maximum(d, face - p.x[idx]), d)
        return np.asarray(d, dtype=float)

    def ground(self, x) -> np.ndarray:
        """Local ground elevation (m): bed or structure top at x."""
        return np.interp(x, self.ground_x, self.ground_z)

    # ---------------------------------------------------------------- particles
    def boundary_points(self) -> tuple[np.ndarray, np.ndarray]:
        """Staggered boundary layers offset from the wet region: (points (n, 2), group ids)."""
        import shapely
        case = self.case
        dx = case.spacing
        L, H = case.flume.length, case.flume.height
        layers = case.physics.boundary_layers
        pts = []
        for k in range(layers):
            grown = self.particle_wet.buffer((k + 0.5) * dx, join_style="mitre", mitre_limit=10.0)
            for poly in shapely.get_parts(grown):
                for ring in [poly.exterior, *poly.interiors]:
                    pts.append(_sample_ring(np.asarray(ring.coords), dx, 0.5 * (k % 2)))
        P = np.concatenate(pts) if pts else np.zeros((0, 2))
        eps = 1e-9 * max(L, H)
        keep = P[:, 1] <= H + eps
        from .open_boundaries import reach_outside
        out_l, out_r = reach_outside(case)
        if open_left(case):
            # no left wall; but the bed goes on under a paddle standing at x = 0 (a solitary
            # wave's), or water finds the hole under the paddle's heel (issue 35)
            under = (P[:, 1] < float(bed_z(case, 0.0)) - 0.25 * dx) if has_paddle(case) \
                else np.zeros(len(P), bool)
            keep &= (P[:, 0] >= -eps) | under
        if open_right(case):
            keep &= P[:, 0] <= L + eps
        P = P[keep]
        # the bed goes on, flat, under an open end's buffer (and the kernel's reach beyond it)
        extra = []
        for x_face, reach, sign in ((0.0, out_l, -1), (L, out_r, 1)):
            if reach > 0:
                zb = float(bed_z(case, x_face))
                far = x_face + sign * (reach + (layers + 2) * dx)
                strip = wall_segment_horizontal(zb, -1, min(x_face, far), max(x_face, far), dx,
                                                layers)
                extra.append(np.column_stack([strip.x, strip.z]))
        if extra:
            P = np.concatenate([P, *extra])
        # nothing inside the water (thin solids offset from both sides)
        near = self.particle_wet.buffer(0.5 * dx * (1 - 1e-6))
        P = P[~shapely.contains_xy(near, P[:, 0], P[:, 1])]
        P = P[_dedupe(P, 0.55 * dx)]
        grp = np.full(len(P), FLUME_GROUP, dtype=np.int32)
        # on stairs a wall particle may stand up to a spacing outside its structure's true face
        reach = 1e-6 * dx if case.physics.boundary_layout != "stairs" else 0.75 * dx
        for name, poly in self.structures.items():
            inside = shapely.contains_xy(poly.buffer(reach), P[:, 0], P[:, 1])
            grp[inside] = self.groups[name]
        return P, grp

    def fluid_points(self) -> tuple[np.ndarray, np.ndarray]:
        """Fluid lattice points and the hydrostatic surface z above each (m)."""
        import shapely
        from scipy import ndimage
        case = self.case
        dx = case.spacing
        H = case.flume.height
        xs, zs, X, Z = self._lattice()
        inner = self.particle_wet.buffer(-0.5 * dx * (1 - 1e-6), join_style="mitre")
        ok = shapely.contains_xy(inner, X.ravel(), Z.ravel()).reshape(X.shape)
        xp = paddle_x(case) if has_paddle(case) else None
        if xp is not None:
            ok &= X > xp
        surface = np.full(X.shape, -np.inf)
        lv = self.represented_level
        level = np.full(X.shape, np.nan if lv is None else lv)
        if lv is not None and case.initial_wave is not None:
            from .initial_wave import PlacedWave
            level = level + PlacedWave(case, lv).elevation(xs)[None, :]
        if lv is not None:
            wet = ok & (Z < level)
            if case.water.fill == "connected" and wet.any():
                lab, _ = ndimage.label(wet)
                first = int(np.nonzero(wet.any(axis=0))[0][0])
                seeds = np.unique(lab[:, first][lab[:, first] > 0])
                wet = np.isin(lab, seeds)
            surface[wet] = level[wet]
        levelled = np.isfinite(surface)
        for b in case.water.blocks:
            inb = ok & (X > b.x0) & (X < b.x1) & (Z > b.z0) & (Z < b.z1)
            surface[inb] = np.maximum(surface[inb], b.z1)
        sel = np.isfinite(surface)
        F, surf = np.column_stack([X[sel], Z[sel]]), surface[sel]
        from_level = levelled[sel]
        if len(F) == 0:
            return F, surf
        # where a surface is not aligned with the lattice (slopes), the lattice leaves gaps of up
        # to 1.5 dx in front of it, into which the water would fall at t = 0: fill them with a
        # row of particles dx/2 in front of the surface, dx apart, wherever no lattice particle
        # is within 0.75 dx; each takes the hydrostatic surface of its nearest lattice neighbour
        from scipy.spatial import cKDTree
        band = []
        for poly in shapely.get_parts(inner):
            for ring in [poly.exterior, *poly.interiors]:
                band.append(_sample_ring(np.asarray(ring.coords), dx, 0.0))
        Bp = np.concatenate(band) if band else np.zeros((0, 2))
        Bp = Bp[(Bp[:, 1] < H - dx)]
        if xp is not None:
            Bp = Bp[Bp[:, 0] > xp + 0.4 * dx]
        if len(Bp):
            tree = cKDTree(F)
            d, j = tree.query(Bp)
            ok_b = (d >= 0.75 * dx) & (d <= 1.6 * dx)
            Bp, js = Bp[ok_b], j[ok_b]
            ok_b = Bp[:, 1] < surf[js] - 0.5 * dx * (1 - 1e-6)
            # only where there is water: below the level (next to connected water) or in a block
            inw = from_level[js].copy()
            for b in case.water.blocks:
                inw |= (Bp[:, 0] > b.x0) & (Bp[:, 0] < b.x1) & (Bp[:, 1] > b.z0) & (Bp[:, 1] < b.z1)
            ok_b &= inw
            Bp, js = Bp[ok_b], js[ok_b]
            Bp = Bp[keep := _dedupe(Bp, 0.75 * dx)]
            js = js[keep]
            F = np.concatenate([F, Bp])
            surf = np.concatenate([surf, surf[js]])
        return F, surf


def build_particles(geo: FlumeGeometry, rho0: float, g: float, B: float, gamma: float,
                    fluid=None) -> Particles:
    """Fluid and boundary particles of a case, hydrostatic (Eq. 19) under the local surface;
    boundary particles take the surface of the nearest fluid particle within their layers
    (rho0 where dry).  ``fluid``: the (points, surfaces) of :meth:`FlumeGeometry.fluid_points`,
    when the caller has them already."""
    from scipy.spatial import cKDTree
    from ..sph.eos import hydrostatic_density
    case = geo.case
    dx = case.spacing
    F, surf = fluid if fluid is not None else geo.fluid_points()
    P, grp = geo.boundary_points()
    fluid = Particles.new(F[:, 0], F[:, 1], FLUID, group=0)
    walls = Particles.new(P[:, 0], P[:, 1], FIXED, group=0)
    walls.group[:] = grp
    if has_paddle(case):
        xp = paddle_x(case)
        paddle = wall_segment_vertical(xp, -1, float(bed_z(case, xp)), case.flume.height, dx,
                                       case.physics.boundary_layers, kind=MOVING, group=PADDLE_GROUP)
        walls = walls.concat(paddle)
        P = np.concatenate([P, np.column_stack([paddle.x, paddle.z])])
    bsurf = np.full(len(P), -np.inf)
    if len(F) and len(P):
        d, j = cKDTree(F).query(P, distance_upper_bound=(case.physics.boundary_layers + 1.5) * dx)
        hit = np.isfinite(d)
        bsurf[hit] = surf[j[hit]]
    if case.physics.boundary == "mdbc":
        wall_ghosts(walls, geo)
    p = fluid.concat(walls)
    s = np.concatenate([surf, bsurf])
    p.rho[:] = np.where(np.isfinite(s), hydrostatic_density(p.z, np.where(np.isfinite(s), s, 0.0),
                                                              rho0, g, B, gamma), rho0)
    p.mass[:] = rho0 * dx * dx
    if case.initial_wave is not None and geo.represented_level is not None:
        from .initial_wave import apply
        apply(p, case, geo.represented_level, s, rho0, B, gamma)
    return p


def wall_ghosts(walls: Particles, geo: FlumeGeometry) -> None:
    """Set the mDBC ghost offsets (gx, gz) of boundary particles: twice the vector to the nearest
    point of the wall surface the water touches (the wet region's outline below the flume top);
    the paddle's particles mirror across its face."""
    from ..sph.mdbc import ghost_offsets
    case = geo.case
    off = ghost_offsets(np.column_stack([walls.x, walls.z]), geo.wall_surface(particles=True))
    paddle = walls.group == PADDLE_GROUP
    if paddle.any():
        xp = paddle_x(case)
        off[paddle, 0] = 2.0 * (xp - walls.x[paddle])
        off[paddle, 1] = 0.0
    # the bed under an open end's buffer: mirrored across the bed's flat continuation
    for name, _, x_face, inward in open_ends(case):
        out = inward * (walls.x - x_face) < 0
        off[out, 0] = 0.0
        off[out, 1] = 2.0 * (float(bed_z(case, x_face)) - walls.z[out])
    walls.gx[:] = off[:, 0]
    walls.gz[:] = off[:, 1]


def check_particles(p: Particles, geo: FlumeGeometry) -> dict:
    """Raise ConfigError on overlapping particles (< 0.5 dx apart), fluid closer than 0.5 dx to a
    boundary particle, fluid outside the wet region (a leak), or a wall-adjacent fluid particle
    with no boundary particle within 2 h (a gap).  Returns counts for the run log."""
    import shapely
    from scipy.spatial import cKDTree
    case = geo.case
    dx = case.spacing
    h = case.physics.h_factor * dx
    pts = np.column_stack([p.x, p.z])
    fl = p.kind == FLUID
    pairs = cKDTree(pts).query_pairs(0.5 * dx * (1 - 1e-6), output_type="ndarray")
    if len(pairs):
        a = pairs[0, 0]
        raise ConfigError(f"geometry: {len(pairs)} pairs of particles closer than 0.5 spacing, the "
                          f"first at x = {p.x[a]:.4g} m, z = {p.z[a]:.4g} m (overlapping solids?)")
    if fl.any() and (~fl).any():
        tb = cKDTree(pts[~fl])
        d, _ = tb.query(pts[fl])
        bad = np.nonzero(d < 0.5 * dx * (1 - 1e-6))[0]
        if bad.size:
            i = np.nonzero(fl)[0][bad[0]]
            raise ConfigError(f"geometry: {bad.size} fluid particles closer than 0.5 spacing to a "
                              f"wall, the first at x = {p.x[i]:.4g} m, z = {p.z[i]:.4g} m")
        leak = ~shapely.contains_xy(geo.wet, p.x[fl], p.z[fl])
        if leak.any():
            i = np.nonzero(fl)[0][np.nonzero(leak)[0][0]]
            raise ConfigError(f"geometry: {int(leak.sum())} fluid particles outside the flume (a "
                              f"leak), the first at x = {p.x[i]:.4g} m, z = {p.z[i]:.4g} m")
        # gap: fluid within 1.5 dx of a solid surface needs boundary particles within 2 h
        inner = geo.wet.buffer(-1.5 * dx)
        close = ~shapely.contains_xy(inner, p.x[fl], p.z[fl])
        close &= p.z[fl] < case.flume.height - 1.5 * dx
        if open_left(case):
            close &= p.x[fl] > (paddle_x(case) if has_paddle(case) else 0.0) + 1.5 * dx
        if open_right(case):
            close &= p.x[fl] < case.flume.length - 1.5 * dx
        nb = tb.query_ball_point(pts[fl][close], 2 * h, return_length=True)
        gaps = np.nonzero(np.asarray(nb) == 0)[0]
        if gaps.size:
            i = np.nonzero(fl)[0][np.nonzero(close)[0][gaps[0]]]
            raise ConfigError(f"geometry: a gap in the walls: {gaps.size} fluid particles next to a "
                              f"surface have no boundary particle within 2h, the first at "
                              f"x = {p.x[i]:.4g} m, z = {p.z[i]:.4g} m")
    return {"fluid": int(fl.sum()), "boundary": int((~fl).sum())}
