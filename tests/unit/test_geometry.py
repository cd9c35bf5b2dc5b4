"""Geometry builders (issue 3): positions, counts, no gaps, wet area, dry land, the checks."""

import math

import numpy as np
import pytest
import shapely

from coastsph import build, load_case
from coastsph.case.load import validate_case
from coastsph.config.errors import ConfigError
from coastsph.config.bed import _trapezoid_points
from coastsph.case.geometry import check_particles, fluid_block, tank
from coastsph.sph.particles import FIXED, FLUID


def case(**over):
    d = {"name": "t", "spacing": 0.05, "flume": {"length": 1.0, "height": 0.6},
         "water": {"level": 0.3}, "water_settle": None}
    d.pop("water_settle")
    d.update(over)
    return validate_case(d)


def test_rectangular_flume_matches_the_hand_built_lattice_tank():
    """A flat flume: fluid at cell centres, the first wall layer dx/2 behind each face and
    aligned with the fluid columns/rows; the same particles as the lattice builders except at
    the two bottom corners, which both fill (checked by counts per layer)."""
    c = case()
    b = build(c, settle=False)
    p = b.model.particles
    dx, L, H = 0.05, 1.0, 0.6
    fl = p.kind == FLUID
    ref = fluid_block(0, L, 0, 0.3, dx)
    assert sorted(zip(p.x[fl].round(9), p.z[fl].round(9))) == sorted(zip(ref.x.round(9), ref.z.round(9)))
    # wall layers k = 0, 1, 2 at (k + 1/2) dx behind each face; under the bed layer 0 and 2 sit
    # under the fluid columns (L/dx = 20 each), layer 1 at the 19 faces between them
    w = ~fl
    x, z = p.x[w] / dx, p.z[w] / dx
    under = (x > 0) & (x < L / dx)
    rows, counts = np.unique(np.round(z[under], 9), return_counts=True)
    assert list(rows) == [-2.5, -1.5, -0.5] and list(counts) == [20, 19, 20]
    def on_int(v):
        return np.allclose(v, np.round(v), atol=1e-9)
    assert on_int(x[under & np.isclose(z, -0.5)] - 0.5) and on_int(x[under & np.isclose(z, -1.5)])
    # side walls: columns at -0.5, -1.5, -2.5 dx (and mirrored), rows up to the wall top; the odd
    # layer's corner point sits half a spacing off the diagonal (at -1.0 dx)
    cols, counts = np.unique(np.round(x[x < 0], 9), return_counts=True)
    assert list(cols) == [-2.5, -1.5, -1.0, -0.5] and list(counts) == [15, 15, 1, 14]
    assert z.max() <= H / dx + 1e-6
    # total: bed rows 20 + 21 + 20 (layer 1 includes the faces at x = 0 and L) + 2 x 45
    assert len(x) == 61 + 2 * 45
    assert abs(len(x) - len(tank(L, H, dx, 3))) <= 6       # the hand-built lattice tank
    check_particles(p, b.geometry)


def test_hsiao_lin_seawall_trapezoid_vertices():
    c = validate_case({
        "spacing": 0.01, "flume": {"length": 15.0, "height": 0.6},
        "bathymetry": {"points": [[0, 0], [10, 0], [15, 0.25]]}, "water": {"level": 0.2},
        "structures": [{"type": "seawall", "name": "sw", "toe": 13.6, "crest_height": 0.076,
                        "crest_width": 0.048, "seaward_slope": 0.3 / 0.076,
                        "landward_slope": 1.8}]})
    pts = _trapezoid_points(c.structures[0], c, -1.0)
    (x0, z0), (x1, z1), (x2, z2), (x3, z3) = pts[:4]
    assert (x0, z0) == pytest.approx((13.6, 0.18))
    assert (x1, z1) == pytest.approx((13.9, 0.256))
    assert (x2, z2) == pytest.approx((13.948, 0.256))
    assert (x3, z3) == pytest.approx((14.045, 0.2022), abs=5e-4)   # data README: 14.045 m


@pytest.fixture(scope="module")
def seawall_built():
    from pathlib import Path
    return build(load_case(Path(__file__).parents[1] / "data" / "cases" / "still_seawall.toml"),
                 settle=False)


def test_no_gaps_every_wall_adjacent_fluid_particle_has_wall_neighbours(seawall_built):
    from scipy.spatial import cKDTree
    b = seawall_built
    p = b.model.particles
    fl = p.kind == FLUID
    dx = b.case.spacing
    h = b.model.h
    inner = b.geometry.wet.buffer(-1.5 * dx)
    near = fl & ~shapely.contains_xy(inner, p.x, p.z) & (p.z < b.case.flume.height - 2 * dx)
    assert near.sum() > 50
    tree = cKDTree(np.c_[p.x[~fl], p.z[~fl]])
    counts = tree.query_ball_point(np.c_[p.x[near], p.z[near]], 2 * h, return_length=True)
    assert np.all(np.asarray(counts) >= 3)
    # and nothing overlaps or comes closer than dx/2 to a wall
    check_particles(p, b.geometry)


def test_fluid_volume_matches_the_wet_area_within_one_row(seawall_built):
    b = seawall_built
    dx = b.case.spacing
    lv = b.geometry.represented_level
    from shapely.geometry import box
    sea = b.geometry.wet.intersection(box(0, -1, b.case.structures[0].toe + 0.6, lv))
    parts = sorted(shapely.get_parts(sea), key=lambda g: g.bounds[0])
    wet = parts[0]                        # the sea, connected to x = 0
    n = (b.model.particles.kind == FLUID).sum()
    perimeter = wet.exterior.length
    assert abs(n * dx * dx - wet.area) < perimeter * dx


def test_dry_land_behind_the_seawall_stays_dry(seawall_built):
    p = seawall_built.model.particles
    crest_x = 1.8 + 2.0 * 0.25
    assert not np.any((p.kind == FLUID) & (p.x > crest_x))
    c2 = seawall_built.case.model_copy(update={"water": seawall_built.case.water.model_copy(
        update={"fill": "all"})})
    b2 = build(c2, settle=False)
    q = b2.model.particles
    assert np.any((q.kind == FLUID) & (q.x > crest_x))     # 'all' floods the low land


def test_structure_particles_are_grouped_by_name(seawall_built):
    p = seawall_built.model.particles
    gid = seawall_built.geometry.groups["seawall"]
    sel = (p.kind == FIXED) & (p.group == gid)
    assert sel.sum() > 50
    poly = seawall_built.geometry.structures["seawall"]
    assert shapely.contains_xy(poly.buffer(1e-6), p.x[sel], p.z[sel]).all()


def test_submerged_breakwater_has_water_over_its_crest():
    c = case(flume={"length": 3.0, "height": 0.8}, water={"level": 0.5}, spacing=0.02,
             structures=[{"type": "breakwater", "name": "bw", "toe": 1.0, "height": 0.35,
                          "crest_width": 0.2, "seaward_slope": 2.0, "landward_slope": 2.0}])
    b = build(c, settle=False)
    p = b.model.particles
    over = (p.kind == FLUID) & (p.x > 1.7) & (p.x < 1.9)
    assert over.any() and p.z[over].min() > 0.35
    check_particles(p, b.geometry)


def test_ground_profile_follows_bed_and_structure(seawall_built):
    g = seawall_built.geometry
    assert g.ground(0.5) == pytest.approx(0.0, abs=1e-9)
    assert g.ground(1.5) == pytest.approx(0.05, abs=1e-6)        # 1:10 slope from x = 1
    assert g.ground(2.33) == pytest.approx(0.33, abs=1e-6)       # the crest
    assert g.ground(2.7) == pytest.approx(0.17, abs=1e-6)        # landward of the wall


def test_check_reports_overlap_leak_and_gap():
    c = case()
    b = build(c, settle=False)
    p = b.model.particles.copy()
    fl = np.nonzero(p.kind == FLUID)[0]
    p.x[fl[0]] = p.x[fl[1]] + 1e-4
    p.z[fl[0]] = p.z[fl[1]]
    with pytest.raises(ConfigError, match="closer than 0.5 spacing"):
        check_particles(p, b.geometry)
    p = b.model.particles.copy()
    p.x[fl[0]] = 0.5
    p.z[fl[0]] = -0.3                  # under the bed, far from any wall particle? no: a leak
    with pytest.raises(ConfigError, match="leak|closer"):
        check_particles(p, b.geometry)
    p = b.model.particles.copy()
    keep = ~((p.kind != FLUID) & (p.x > 0.3) & (p.x < 0.7) & (p.z < 0))
    p.permute(np.nonzero(keep)[0])
    with pytest.raises(ConfigError, match="gap"):
        check_particles(p, b.geometry)


def test_polygon_structure_and_self_intersection():
    good = case(structures=[{"type": "polygon", "name": "box",
                             "points": [[0.4, -0.1], [0.6, -0.1], [0.6, 0.2], [0.4, 0.2]]}])
    b = build(good, settle=False)
    assert (b.model.particles.group == b.geometry.groups["box"]).sum() > 10
    with pytest.raises(ConfigError, match="structures.0.points: not a simple polygon"):
        case(structures=[{"type": "polygon", "name": "bow",
                          "points": [[0.4, 0.0], [0.6, 0.2], [0.6, 0.0], [0.4, 0.2]]}])


def test_represented_level_is_the_nearest_row_top():
    b = build(case(water={"level": 0.31}), settle=False)
    assert b.geometry.represented_level == pytest.approx(0.3)
    b = build(case(water={"level": 0.33}), settle=False)
    assert b.geometry.represented_level == pytest.approx(0.35)
    assert math.isclose(b.model.particles.z[b.model.particles.kind == FLUID].max(), 0.325)


def test_stairs_put_fluid_and_the_first_wall_rows_on_one_lattice():
    # boundary_layout = "stairs": the faces are rounded to the fluid lattice, so every fluid
    # particle is a lattice point (no filler row along a slope) and the first wall row in front
    # of the 1:2 face and the 1:10 beach sits on the same lattice, a spacing from the water
    from pathlib import Path
    from scipy.spatial import cKDTree
    path = Path(__file__).parents[1] / "data" / "cases" / "still_seawall.toml"
    b = build(load_case(path, ["physics.boundary_layout=stairs"]), settle=False)
    p = b.model.particles
    dx = b.case.spacing
    z0 = float(b.geometry.ground_z.min())
    fl = p.kind == FLUID

    def on_lattice(x, z):
        fx = (x / dx - 0.5) % 1.0
        fz = ((z - z0) / dx - 0.5) % 1.0
        return (np.minimum(fx, 1 - fx) < 1e-6) & (np.minimum(fz, 1 - fz) < 1e-6)

    assert on_lattice(p.x[fl], p.z[fl]).all()
    d, _ = cKDTree(np.c_[p.x[fl], p.z[fl]]).query(np.c_[p.x[~fl], p.z[~fl]])
    first = d < 1.05 * dx
    assert first.sum() > 100
    assert on_lattice(p.x[~fl][first], p.z[~fl][first]).all()
    check_particles(p, b.geometry)
    # the layers outline has the filler row: fluid off the lattice along the slope
    q = build(load_case(path), settle=False).model.particles
    assert not on_lattice(q.x[q.kind == FLUID], q.z[q.kind == FLUID]).all()
    # the sea wall's particles are still its own
    gid = b.geometry.groups["seawall"]
    assert ((p.kind == FIXED) & (p.group == gid)).sum() > 50
