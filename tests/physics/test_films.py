"""Thin films at rest on an mDBC bed (issue 35; the study is studies/film_study.py, the findings
docs/validation/walls.md section 8).

A tank 0.6 m long at 0.02 m spacing holds water 1, 2 or 3 particles deep.  The bottom fluid
row's vertical acceleration a_z is the sum of two shares: the wall's, and the free surface's
(the hydrostatic lattice is not in discrete equilibrium under a free surface: the top rows of
deep water read -1.6, +1.2 and +0.3 m/s^2 at 0.02 m, whatever holds the bed).  The wall's share is
what a film's bottom row reads beyond what the row at the same depth below the surface of deep
water reads."""

import numpy as np
import pytest

from coastsph.case.build import build
from coastsph.case.load import validate_case
from coastsph.sph.particles import FLUID

DX = 0.02
G = 9.81


def _film(rows, settle=0.0, **physics):
    case = validate_case({
        "name": "film", "spacing": DX, "end_time": 1.0,
        "flume": {"length": 0.6, "height": 0.3},
        "water": {"level": rows * DX, "settle_time": settle},
        "physics": {"boundary": "mdbc", **physics}})
    b = build(case, settle=settle > 0)
    m = b.model
    m._sort(m.half)
    p = m.particles
    F = m.compute_forces(p)
    fl = (p.kind == FLUID) & (p.x > 0.1) & (p.x < 0.5)
    rows_az = [float(F.az[fl & (p.z > k * DX) & (p.z < (k + 1) * DX)].mean()) for k in range(rows)]
    return b, rows_az


@pytest.fixture(scope="module")
def deep():
    """Each row's a_z in water 10 particles deep, counted from the top (the free surface's share)."""
    return _film(10)[1][::-1]


@pytest.mark.parametrize("rows", [1, 2, 3])
def test_the_carried_wall_holds_a_thin_film_with_its_weight(deep, rows):
    _, az = _film(rows)
    wall_share = az[0] - deep[rows - 1]
    assert abs(wall_share) < 0.05 * G


@pytest.mark.parametrize("rows", [1, 2])
def test_the_extrapolated_wall_let_a_thin_film_sink(deep, rows):
    # the rule before issue 35: the deeper layers' ghosts fall at or above the film's surface
    # and take a Shepard value without the depth between ghost and wall, or rho0
    _, az = _film(rows, wall_pressure="extrapolated")
    assert az[0] - deep[rows - 1] < -0.3 * G


@pytest.mark.parametrize("rows", [1, 2, 3])
def test_a_settled_film_rests_on_the_bed(rows):
    # measured +0.003 g (2 rows) and +0.054 g (3 rows) under the coastal preset (its
    # density diffusion and shifting settle the film a little differently from the MLS filter
    # and XSPH, under which the 3-row film read -0.029 g)
    b, az = _film(rows, settle=0.3)
    p = b.model.particles
    assert abs(az[0]) < 0.075 * G
    bottom = (p.kind == FLUID) & (p.z < DX)
    mid = bottom & (p.x > 0.1) & (p.x < 0.5)
    # the bottom row has not sunk: at dx/2 within 5 % of dx below (and within 10 % above: the
    # coastal preset's settled 3-row film stands 0.055 dx high), and in the corners against
    # the side walls (where a one-particle film's end particle drops to 0.36 dx) above 0.3 dx
    rel = p.z[mid] / DX - 0.5
    assert rel.min() > -0.05 and rel.max() < 0.1
    assert p.z[bottom].min() > 0.3 * DX
    assert b.geometry.fluid_inside_walls(p).size == 0
