"""Python API, moving-boundary hook, blow-up detection and thread-count independence."""

import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from coastsph import Simulation, build, load_case
from coastsph.simulation.loop import BlowUpError
from coastsph.case.geometry import fluid_block, piston, tank
from coastsph.sph.model import Domain, Model
from coastsph.sph.motion import constant_velocity, sinusoidal_piston
from coastsph.sph.settings import PhysicsParams
from coastsph.sph.particles import FLUID, MOVING
from coastsph.simulation.schedules import IterationInterval, SpecifiedTimes, TimeInterval


def test_api_few_lines():
    model = build(load_case("dambreak", ["spacing=0.05", "end_time=0.05"])).model   # as the README
    sim = Simulation(model, stop_time=0.05)
    sim.run()
    assert abs(model.time - 0.05) < 1e-12 and model.iteration == len(sim.dt_history)
    assert "Simulation" in repr(sim) and "fluid" in repr(sim)


def test_schedules_hit_output_times_exactly(dambreak_model):
    model = dambreak_model(0.05, "end_time=0.05")
    sim = Simulation(model, stop_time=0.05)
    seen = []
    sim.add_callback(lambda s: seen.append(s.model.time), TimeInterval(0.0123), "t")
    spec = []
    sim.add_callback(lambda s: spec.append(s.model.time), SpecifiedTimes([0.017, 0.031]), "s")
    its = []
    sim.add_callback(lambda s: its.append(s.model.iteration), IterationInterval(7), "i")
    sim.run()
    np.testing.assert_allclose(seen, [0, 0.0123, 0.0246, 0.0369, 0.0492], atol=1e-12)
    np.testing.assert_allclose(spec, [0.017, 0.031], atol=1e-12)
    assert all(i % 7 == 0 for i in its) and len(its) >= 2


def _piston_model(motion):
    dx = 0.02
    ph = PhysicsParams()
    fluid = fluid_block(0.1, 1.0, 0.0, 0.3, dx)
    walls = tank(1.0, 0.5, dx, ph.boundary_layers)
    pad = piston(0.1, 0.0, 0.5, dx, ph.boundary_layers, group=7)
    p = fluid.concat(walls).concat(pad)
    p.mass[:] = ph.rho0 * dx * dx
    m = 6 * dx
    return Model(p, ph, dx, 0.3, Domain(-m, 1.0 + m, -m, 0.8), motions={7: motion})


def test_moving_wall_follows_its_motion_and_pushes_fluid():
    model = _piston_model(constant_velocity(0.2))
    p = model.particles
    x_fluid0 = p.x[p.kind == FLUID].mean()
    Simulation(model, stop_time=0.1).run()
    p = model.particles
    mv = p.kind == MOVING
    np.testing.assert_allclose(p.x[mv], p.xref[mv] + 0.2 * 0.1, atol=1e-12)
    np.testing.assert_allclose(p.u[mv], 0.2)
    # fluid in front of the paddle was pushed: it moves forward and none is behind the paddle
    fl = p.kind == FLUID
    assert p.x[fl].mean() > x_fluid0 + 1e-3
    assert p.u[fl & (p.x < 0.2)].mean() > 0.05
    assert p.x[fl].min() > 0.1 + 0.02


def test_sinusoidal_paddle_state():
    m = sinusoidal_piston(0.1, 2.0)
    x, z, u, w = m.state(0.5, np.zeros(2), np.ones(2))
    np.testing.assert_allclose(x, 0.05)
    np.testing.assert_allclose(u, 0.0, atol=1e-15)
    np.testing.assert_allclose(z, 1.0)


def test_blow_up_is_detected_with_particle_and_step(dambreak_model):
    model = dambreak_model(0.05, "end_time=0.05")
    sim = Simulation(model, stop_time=0.05, check_every=1)
    sim.run()
    fl = np.nonzero(model.particles.kind == FLUID)[0]
    model.particles.u[fl[3]] = np.nan
    k = int(np.nonzero(np.isnan(model.particles.u))[0][0])
    with pytest.raises(BlowUpError) as e:
        sim.check()
    assert e.value.particle == k and e.value.step == model.iteration
    assert "non-finite" in str(e.value) and "fluid" in str(e.value)


SCRIPT = textwrap.dedent("""
    import numpy as np, sys
    from coastsph import Simulation, build, load_case
    m = build(load_case("dambreak", ["spacing=0.04", "physics.sps_lagged=%s"])).model
    Simulation(m, stop_time=0.05).run()
    p = m.particles
    o = np.lexsort((p.zref, p.xref))  # stable identity: rest position
    np.save(sys.argv[1], np.stack([p.x[o], p.z[o], p.u[o], p.w[o], p.rho[o]]))
""")


@pytest.mark.parametrize("lagged", [False, True])
def test_same_result_for_one_and_two_threads(tmp_path, lagged):
    res = []
    for nt in (1, 2):
        env = dict(os.environ, NUMBA_NUM_THREADS=str(nt))
        f = tmp_path / f"out{nt}.npy"
        r = subprocess.run([sys.executable, "-c", SCRIPT % str(lagged).lower(), str(f)], env=env,
                           capture_output=True, text=True, timeout=600)
        assert r.returncode == 0, r.stderr
        res.append(np.load(f))
    assert np.array_equal(res[0], res[1])


def test_lazy_cell_sort_matches_sorting_every_step(dambreak_model):
    """The model re-sorts its cells only when a particle drifted SKIN h / 2: a dam break run that
    way ends where a run sorting before every force evaluation ends (the same particles, matched
    by their initial positions, to 1e-12 m), with far fewer sorts."""
    runs = []
    for lazy in (True, False):
        model = dambreak_model(0.05)
        if not lazy:
            model._stale = lambda s: True
        p0 = model.particles
        start = {(a, b): (c, d) for a, b, c, d in zip(p0.xref, p0.zref, p0.x, p0.z)}
        assert len(start) == model.n                       # initial positions identify particles
        for _ in range(300):
            model.step(model.stable_dt())
        p = model.particles
        order = np.lexsort((p.zref, p.xref))
        moved = max(np.hypot(x - start[(a, b)][0], z - start[(a, b)][1])
                    for a, b, x, z in zip(p.xref, p.zref, p.x, p.z))
        runs.append((model.sorts, p.x[order], p.z[order], moved))
    (s_lazy, x1, z1, moved), (s_all, x2, z2, _) = runs
    # sorting always: every place that checks (the two force evaluations, the shift, the
    # no-penetration pass) sorts, 600 or more in 300 steps
    assert s_all >= 600 and 1 <= s_lazy <= s_all // 4
    assert moved > 0.5 * 0.05                               # the column has started to fall
    assert np.max(np.hypot(x1 - x2, z1 - z2)) < 1e-12     # never re-sorting: 1.5e-8
