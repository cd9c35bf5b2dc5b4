"""Python API, moving-boundary hook, blow-up detection and thread-count independence."""

import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from coastsph import Simulation, build, load_case
from coastsph.errors import BlowUpError
from coastsph.geometry import fluid_block, piston, tank
from coastsph.model import Domain, Model
from coastsph.motion import constant_velocity, sinusoidal_piston
from coastsph.params import PhysicsParams
from coastsph.particles import FLUID, MOVING
from coastsph.schedules import IterationInterval, SpecifiedTimes, TimeInterval


def test_api_few_lines():
    model = build(load_case("dambreak", ["spacing=0.05", "end_time=0.05"])).model
    sim = Simulation(model, stop_time=0.05)
    sim.run()
    assert abs(model.time - 0.05) < 1e-12 and model.iteration == len(sim.dt_history)
    assert "Simulation" in repr(sim) and "fluid" in repr(sim)


def test_schedules_hit_output_times_exactly():
    model = build(load_case("dambreak", ["spacing=0.05", "end_time=0.05"])).model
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


def test_blow_up_is_detected_with_particle_and_step():
    model = build(load_case("dambreak", ["spacing=0.05", "end_time=0.05"])).model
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
