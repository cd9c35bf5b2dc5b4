"""Fluid that legitimately leaves the domain is removed and counted, not a crash (issue 2/7)."""

import numpy as np
import pytest

from coastsph import Simulation, build, load_case
from coastsph.errors import BlowUpError
from coastsph.particles import FLUID


def test_escaping_fluid_is_removed_and_counted():
    m = build(load_case("dambreak", ["spacing=0.05", "end_time=0.01"])).model
    sim = Simulation(m, stop_time=0.01)
    n_fluid = m.particles.count(FLUID)
    i = int(np.nonzero(m.particles.kind == FLUID)[0][-1])
    m.particles.z[i] = m.domain.zmax + 0.1   # a splash over the top
    m.particles.w[i] = 3.0
    sim.run()
    assert m.removed == 1 and m.particles.count(FLUID) == n_fluid - 1


def test_unphysically_fast_escape_is_a_blow_up():
    m = build(load_case("dambreak", ["spacing=0.05", "end_time=0.01"])).model
    sim = Simulation(m, stop_time=0.01)
    i = int(np.nonzero(m.particles.kind == FLUID)[0][-1])
    m.particles.x[i] = m.domain.xmax + 0.1
    m.particles.u[i] = 10 * m.c0
    with pytest.raises(BlowUpError, match="left the domain"):
        sim.run()
