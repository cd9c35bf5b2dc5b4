"""Still water against walls: the mDBC wall pressure and the 'wall' pressure probe
(issue 16; the study is studies/walls_study.py, the findings docs/validation/walls.md).

A closed tank 0.6 m long with water 0.3 m deep at spacing 0.01 m, settled 0.3 s, then run 1 s;
the wall pressures are averaged over the last 0.4 s (sampled every 5 ms) so that the acoustic
ringing of the weakly compressible water (period about 0.04 s) averages out."""

import math

import numpy as np
import pytest

from coastsph.case.build import build
from coastsph.case.load import validate_case
from coastsph.sph.particles import FLUID
from coastsph.probes import make_probes
from coastsph.probes.base import ProbeContext
from coastsph.simulation.loop import Simulation

DX = 0.01
DEPTH = 0.3
G = 9.81


def _tank(boundary):
    probes = []
    for meth in ("carried", "shepard", "wall"):
        for name, x, z in (("bed_half", 0.3, 0.5 * DX), ("bed", 0.3, 0.0), ("side", 0.0, 0.1)):
            probes.append({"type": "pressure", "name": f"{meth}_{name}", "x": x, "z": z,
                           "method": meth})
    return validate_case({
        "name": "tank", "spacing": DX, "end_time": 1.0,
        "flume": {"length": 0.6, "height": 0.45},
        "water": {"level": DEPTH, "settle_time": 0.3},
        "physics": {"boundary": boundary}, "probes": probes})


def _first_layer(b):
    return b.geometry.first_wall_layer(b.model.particles)


def _run(boundary):
    b = build(_tank(boundary))
    m = b.model
    probes = make_probes(b)
    Simulation(m, stop_time=0.6).run()
    lv = b.geometry.represented_level
    wall_p: dict = {}
    reads = {pr.config.name: [] for pr in probes}
    vmax = 0.0
    t = m.time
    while t < 1.0 - 1e-9:
        t += 0.005
        Simulation(m, stop_time=t).run()
        p = m.particles
        first = _first_layer(b) & (p.z < lv)
        P = m.pressure()
        for xi, zi, pi in zip(p.x[first], p.z[first], P[first]):
            wall_p.setdefault((round(xi / DX, 2), round(zi / DX, 2)), []).append(pi)
        ctx = ProbeContext(m, b.geometry)
        for pr in probes:
            reads[pr.config.name].append(pr.sample(ctx)[0])
        fl = p.kind == FLUID
        vmax = max(vmax, float(np.hypot(p.u[fl], p.w[fl]).max()))
    return b, lv, wall_p, reads, vmax


@pytest.fixture(scope="module")
def mdbc():
    return _run("mdbc")


@pytest.fixture(scope="module")
def dbc():
    return _run("dbc")


def test_mdbc_wall_pressure_is_hydrostatic_at_every_depth(mdbc):
    _, lv, wall_p, _, _ = mdbc
    errs = []
    for (xk, zk), vals in wall_p.items():
        depth = lv - zk * DX
        if depth > 2 * DX:
            errs.append((np.mean(vals) - 1000 * G * depth) / (1000 * G * depth))
    errs = np.array(errs)
    print(f"\nmDBC wall pressure: {errs.size} wall particles, error {errs.min():+.4f} to "
          f"{errs.max():+.4f} of rho g d")
    assert errs.size > 40
    # measured -1.5 % to +0.9 % at depths over 2 spacings with the Riemann term (physics.
    # wall_riemann: the ringing's velocities load the walls), within 1 % without it; the
    # dynamic boundary is off by 10 % (docs/validation/walls.md section 8.2)
    assert np.abs(errs).max() < 0.02


def test_mdbc_water_stays_still(mdbc):
    # the no-slip velocity in continuity (before issue 16) set the water circulating: 3.5 m/s
    # at 2 s; the mirrored velocity (before issue 35) 0.017 m/s at 1 s and 0.05 m/s at 4 s.
    # With the wall's own velocity in continuity, measured 0.008 m/s at 4 s
    # (docs/validation/walls.md section 8)
    *_, vmax = mdbc
    print(f"\nmDBC still tank: largest speed {vmax:.4f} m/s")
    assert vmax < 0.005


def test_dbc_wall_pressure_is_not_hydrostatic(dbc):
    # the reason for mDBC: the dynamic boundary's own pressure is off by several per cent
    _, lv, wall_p, _, _ = dbc
    errs = np.array([(np.mean(v) - 1000 * G * (lv - zk * DX)) / (1000 * G * (lv - zk * DX))
                     for (xk, zk), v in wall_p.items() if lv - zk * DX > 2 * DX])
    print(f"\nDBC wall pressure: error {errs.min():+.4f} to {errs.max():+.4f} of rho g d")
    assert np.abs(errs).max() > 0.02


@pytest.mark.parametrize("which", ["mdbc", "dbc"])
def test_wall_probe_reads_hydrostatic_next_to_the_bed(which, request):
    _, lv, _, reads, _ = request.getfixturevalue(which)
    out = []
    for name, z in (("bed_half", 0.5 * DX), ("bed", 0.0), ("side", 0.1)):
        ref = 1000 * G * (lv - z)
        got = float(np.mean(reads[f"wall_{name}"]))
        out.append(f"{name} {got / ref - 1:+.4f}")
        # 0.5 spacing above the bed, on the bed and on a side wall: within 2 % of hydrostatic
        assert abs(got / ref - 1) < 0.02, (name, got, ref)
        assert min(reads[f"wall_{name}"]) > 0.5 * ref     # never 0 ("dry") under water
    print(f"\n{which} 'wall' probe:", ", ".join(out))


@pytest.mark.parametrize("which, tol", [("mdbc", 0.01), ("dbc", 0.02)])
def test_the_default_probe_reads_hydrostatic_on_every_wall(which, tol, request):
    # 'carried' (the default method): each fluid particle's pressure carried to the point
    # along gravity; on the bed, half a spacing above it and on a side wall, under either
    # boundary (under the dynamic boundary it carries the pressure across the gap)
    _, lv, _, reads, _ = request.getfixturevalue(which)
    out = []
    for name, z in (("bed_half", 0.5 * DX), ("bed", 0.0), ("side", 0.1)):
        ref = 1000 * G * (lv - z)
        got = float(np.mean(reads[f"carried_{name}"]))
        out.append(f"{name} {got / ref - 1:+.4f}")
        assert abs(got / ref - 1) < tol, (name, got, ref)
        assert min(reads[f"carried_{name}"]) > 0.5 * ref
    print(f"\n{which} 'carried' probe:", ", ".join(out))


def test_shepard_probe_reads_low_on_the_bed_under_dbc(dbc):
    # what the 'wall' method fixes: on the floor under the dynamic boundary's gap the Shepard
    # interpolation reads the water 1-2 h above it (measured 2.1 % low at 0.3 m depth)
    _, lv, _, reads, _ = dbc
    got = float(np.mean(reads["shepard_bed"]))
    assert got < 0.985 * 1000 * G * lv


@pytest.mark.parametrize("boundary, bound_max", [("dbc", 0.01), ("mdbc", 0.1)])
def test_stairs_hold_still_water_on_a_slope(boundary, bound_max):
    # a 1:1 face rising through the surface: with the wall particles in rows along the face
    # ('layers') a current runs up it (0.37 m/s after 2 s, docs/validation/walls.md); with the
    # face rounded to the fluid's lattice ('stairs') the water stays still: under the dynamic
    # boundary everywhere (measured 0.006 m/s); under mDBC (the coastal default) the body of the
    # water (90 % of it below 0.004 m/s) but not its edge on the face, where the fastest
    # particle moves at 0.14 m/s (8 % of sqrt(g h)) with or without shifting, density diffusion
    # or XSPH: the shortfall docs/validation.md names
    case = validate_case({
        "name": "slope", "spacing": DX, "end_time": 1.0, "flume": {"length": 0.6, "height": 0.45},
        "water": {"level": DEPTH, "settle_time": 0.3},
        "structures": [{"type": "seawall", "name": "beach", "toe": 0.2, "crest_height": 0.36,
                        "seaward_slope": 1.0, "crest_width": 0.039, "landward_slope": 0.0}],
        "physics": {"boundary_layout": "stairs", "boundary": boundary}})
    b = build(case)
    m = b.model
    Simulation(m, stop_time=1.0).run()
    p = m.particles
    fl = p.kind == FLUID
    speed = np.hypot(p.u[fl], p.w[fl])
    vmax = float(speed.max())
    print(f"\nstairs, 1:1 face, {boundary}: largest speed {vmax:.4f} m/s")
    assert vmax < bound_max * math.sqrt(G * DEPTH)
    assert np.percentile(speed, 90) < 0.005 * math.sqrt(G * DEPTH)
