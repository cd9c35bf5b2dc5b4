"""[initial_wave]: the exact solitary wave placed in the flume at t = 0."""

import copy

import numpy as np
import pytest

from coastsph.case.build import build
from coastsph.case.load import validate_case
from coastsph.config.errors import ConfigError
from coastsph.sph.particles import FLUID

BASE = {"name": "iw", "spacing": 0.02, "end_time": 0.3, "flume": {"length": 6.0, "height": 0.5},
        "water": {"level": 0.2}, "initial_wave": {"height": 0.07, "x": 2.0}}


def _case(**over):
    d = copy.deepcopy(BASE)
    for k, v in over.items():
        sect, _, key = k.partition("__")
        if key:
            d.setdefault(sect, {})[key] = v
        else:
            d[sect] = v
    return validate_case(d)


@pytest.fixture(scope="module")
def built():
    return build(_case())


@pytest.mark.parametrize("over, match", [
    ({"initial_wave__x": 7.0}, "initial_wave.x"),
    ({"initial_wave__height": 0.18}, "initial_wave.height"),
    ({"initial_wave__height": 0.01}, "initial_wave.height"),
    ({"water": {"level": 0.2, "settle_time": 0.2}}, "water.settle_time"),
    ({"bathymetry": {"points": [[0, 0], [2.5, 0], [4.0, 0.1], [6.0, 0.1]]}}, "not flat"),
    ({"wavemaker": {"type": "piston", "wave": "solitary", "height": 0.05},
      "initial_wave": {"height": 0.07, "x": 1.5}}, "paddle"),
])
def test_bad_placements_are_one_line_errors(over, match):
    with pytest.raises(ConfigError, match=match) as e:
        _case(**over)
    assert "\n" not in str(e.value)


def test_no_settling_and_particles_fill_the_wave(built):
    assert built.settled.get("steps", 0) == 0
    p = built.model.particles
    fl = p.kind == FLUID
    dx = 0.02
    from coastsph.case.initial_wave import PlacedWave
    pw = PlacedWave(built.case, built.geometry.represented_level)
    # every column's top particle is within one spacing under the wave's surface
    for x in (1.0, 1.5, 1.9, 2.0, 2.3, 3.0):
        col = fl & (np.abs(p.x - x) < 0.5 * dx + 1e-9)
        top = p.z[col].max()
        surf = 0.2 + pw.elevation(np.array([p.x[col][0]]))[0]
        assert surf - dx <= top < surf, (x, top, surf)
    # the added volume is the wave's volume (4 d^2 sqrt(H/3d) to first order) within a row
    n_still = int(round(6.0 / dx)) * int(round(0.2 / dx))
    added = (fl.sum() - n_still) * dx * dx
    vol = 4 * 0.2 ** 2 * np.sqrt(0.07 / 0.6)
    assert added == pytest.approx(vol, rel=0.1)


def test_particles_carry_the_wave_velocity_and_pressure(built):
    p = built.model.particles
    fl = p.kind == FLUID
    from coastsph.case.initial_wave import PlacedWave
    pw = PlacedWave(built.case, built.geometry.represented_level)
    u, w, pr = pw.state(p.x[fl], p.z[fl], 1000.0)
    assert np.array_equal(p.u[fl], u) and np.array_equal(p.w[fl], w)
    assert p.u[fl].max() > 0.3            # under the crest, about c H / (d + H)
    m = built.model
    ph = built.case.physics
    from coastsph.sph.eos import tait_b
    from coastsph.sph.settings import sound_speed
    B = tait_b(sound_speed(ph, built.depth), ph.rho0, ph.gamma)
    p_tait = B * ((p.rho[fl] / ph.rho0) ** ph.gamma - 1.0)
    assert np.allclose(p_tait, np.maximum(pr, 0), rtol=1e-9, atol=1e-6)
    # under the crest the pressure at the bed is below hydrostatic under the crest (the fluid
    # accelerates downwards there) and above the still-water value
    near = fl & (np.abs(p.x - 2.0) < 0.011) & (p.z < 0.011)
    pb = p_tait[near[fl]].max()
    assert 1000 * 9.81 * 0.19 < pb < 1000 * 9.81 * 0.26
    assert m.particles is p


def test_the_wave_travels_at_its_celerity_keeping_its_height():
    from coastsph.probes import ProbeContext, surface_elevation
    from coastsph.simulation.loop import Simulation
    b = build(_case(), check=False)
    Simulation(b.model, stop_time=0.3).run()
    ctx = ProbeContext(b.model, b.geometry)
    xs = np.arange(2.0, 3.6, 0.01)
    eta = np.array([surface_elevation(ctx, x, 0.0, 0.4) for x in xs]) - \
        b.geometry.represented_level
    from coastsph.case.initial_wave import PlacedWave
    c = PlacedWave(b.case, b.geometry.represented_level).wave.celerity
    # the crest's centre (the centroid of the part above half the height: the particle surface
    # is flat over a few spacings at the crest) has moved c t; the height is kept
    top = eta > 0.5 * eta.max()
    xc = float((xs[top] * eta[top]).sum() / eta[top].sum())
    assert xc == pytest.approx(2.0 + c * 0.3, abs=0.03)
    assert eta.max() == pytest.approx(0.07, rel=0.1)
