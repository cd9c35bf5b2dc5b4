"""Still water in a tank stays still and hydrostatic."""

import math

import numpy as np
import pytest

from coastsph.case.still_water import build_still_water
from coastsph.sph.settings import PhysicsParams
from coastsph.sph.particles import FLUID
from coastsph.simulation.loop import Simulation

G = 9.81


@pytest.fixture(scope="module")
def settled():
    depth = 0.5
    m = build_still_water(length=1.0, depth=depth, spacing=0.025, physics=PhysicsParams())
    mass0 = m.particles.mass[m.particles.kind == FLUID].copy()
    sim = Simulation(m, stop_time=2.0)
    sim.run()
    return m, depth, mass0, sim


def test_bottom_pressure_is_hydrostatic(settled):
    m, depth, _, _ = settled
    p = m.particles
    fl = p.kind == FLUID
    bottom = fl & (p.z < 3 * m.spacing)
    pres = m.pressure()[bottom]
    expected = 1000.0 * G * (depth - p.z[bottom])
    err = abs(pres.mean() - expected.mean()) / expected.mean()
    assert err < 0.03, f"mean bottom pressure {pres.mean():.1f} Pa vs rho g (h - z) {expected.mean():.1f} Pa"


def test_water_stays_still(settled):
    m, depth, _, _ = settled
    p = m.particles
    fl = p.kind == FLUID
    vmax = np.sqrt(p.u[fl] ** 2 + p.w[fl] ** 2).max()
    assert vmax < 0.02 * math.sqrt(G * depth), f"max speed {vmax:.4f} m/s"


def test_no_particle_leaves_and_mass_is_conserved(settled):
    m, depth, mass0, _ = settled
    p = m.particles
    fl = p.kind == FLUID
    assert np.all((p.x[fl] > 0) & (p.x[fl] < 1.0) & (p.z[fl] > 0) & (p.z[fl] < 1.5 * depth))
    assert fl.sum() == mass0.size
    assert p.mass[fl].sum() == mass0.sum()


def test_adaptive_dt_was_logged_and_sane(settled):
    m, depth, _, sim = settled
    dts = np.asarray(sim.dt_history)
    assert dts.size == m.iteration
    assert abs(dts.sum() - 2.0) < 1e-9
    # the CFL limit h/c0 bounds the step
    assert dts.max() <= m.h / m.c0 + 1e-12
