"""Open boundaries (coastsph.sph.openbc, coastsph.case.open_boundaries): the incident wave's
kinematics, the exchange of particles across a face, the case's checks and its geometry."""

import math
from pathlib import Path

import numpy as np
import pytest

from coastsph import load_case
from coastsph.case.build import build
from coastsph.config.errors import ConfigError
from coastsph.sph.openbc import FILL_DISTANCE, OpenBoundary
from coastsph.sph.particles import BUFFER, FIXED, FLUID, MOVING, Particles
from coastsph.waves.incident import IncidentWave
from coastsph.waves.theory import stokes2_elevation, wavenumber

CASE = Path(__file__).parents[1] / "data" / "cases" / "open_flume.toml"


def test_linear_wave_carries_its_flux_and_its_surface():
    # the depth-integrated velocity of a linear wave is c eta: what a face must pass for the
    # wave to enter with its height
    d, a, T = 0.3, 0.02, 1.2
    om = 2 * math.pi / T
    wave = IncidentWave(np.array([a]), np.array([om]), np.array([0.3]), d)
    k = wavenumber(om, d)
    z = np.linspace(-d, 0.0, 2001)
    for t in (0.1, 0.45, 0.8):
        u, w = wave.velocity(t, np.zeros(z.size), z)
        flux = float(np.sum(0.5 * (u[1:] + u[:-1]) * np.diff(z)))
        eta = wave.elevation(t)
        assert flux == pytest.approx(om / k * eta, rel=1e-5, abs=1e-9)
        # w at the surface is d eta / dt
        e2 = wave.elevation(t + 1e-6)
        assert w[-1] == pytest.approx((e2 - eta) / 1e-6, rel=1e-4, abs=1e-7)
        assert w[0] == 0.0


def test_stokes_second_order_surface_matches_the_theory():
    d, H, T = 0.3, 0.05, 1.5
    wave = IncidentWave(np.array([H / 2]), np.array([2 * math.pi / T]), np.array([0.0]), d,
                        stokes2=H)
    for t in (0.2, 0.7, 1.1):
        assert wave.elevation(t) == pytest.approx(float(stokes2_elevation(0.0, t, H, T, d)),
                                                  abs=1e-12)
        x = np.array([0.0, 0.3, 1.1])
        assert np.allclose(wave.elevations(t, x),
                           [float(stokes2_elevation(v, t, H, T, d)) for v in x], atol=1e-12)


def test_ramp_starts_the_wave_from_rest():
    wave = IncidentWave(np.array([0.02]), np.array([5.0]), np.array([0.0]), 0.3, ramp=2.0,
                        start=1.0)
    u, w = wave.velocity(0.9, np.zeros(3), np.array([-0.1, -0.2, -0.3]))
    assert wave.elevation(0.9) == 0.0 and not u.any() and not w.any()
    assert 0 < abs(wave.elevation(1.5)) < 0.02 * abs(math.cos(2.5))


def _face(**kw):
    args = dict(name="inlet", x_face=0.0, inward=1, layers=4, spacing=0.01, z_bed=0.0,
                level=0.1, rho0=1000.0, B=1e5, gamma=7.0, g=9.81, reach=0.08)
    args.update(kw)
    return OpenBoundary(**args)


def _state(ob, fluid_x=()):
    p = ob.initial_particles()
    if len(fluid_x):
        xs, zs = np.meshgrid(np.asarray(fluid_x), (np.arange(10) + 0.5) * 0.01)
        p = p.concat(Particles.new(xs.ravel(), zs.ravel(), FLUID, mass=0.1))
    return p


def test_the_initial_buffer_is_the_lattice_below_the_level():
    ob = _face()
    p = ob.initial_particles()
    assert len(p) == 4 * 10 and np.all(p.kind == BUFFER)
    assert np.allclose(np.unique(p.x), [-0.035, -0.025, -0.015, -0.005])
    assert p.z.max() == pytest.approx(0.095) and p.rho.max() > p.rho.min() > 1000.0


def test_exchange_converts_removes_and_fills():
    ob = _face()
    p = _state(ob, fluid_x=[0.005, 0.015])
    n0 = len(p)
    # a buffer particle that crossed the face, fluid that crossed out, one beyond the far end
    b_in = np.nonzero((p.kind == BUFFER) & np.isclose(p.x, -0.005) & np.isclose(p.z, 0.055))[0][0]
    p.x[b_in] = 0.001
    f_out = np.nonzero((p.kind == FLUID) & np.isclose(p.x, 0.005) & np.isclose(p.z, 0.025))[0][0]
    p.x[f_out] = -0.002
    b_far = np.nonzero((p.kind == BUFFER) & np.isclose(p.x, -0.035) & np.isclose(p.z, 0.085))[0][0]
    p.x[b_far] = -0.0405
    keep = np.ones(n0, bool)
    new = ob.exchange(p, keep, 0.0)
    assert p.kind[b_in] == FLUID and p.kind[f_out] == BUFFER
    assert not keep[b_far] and keep.sum() == n0 - 1
    # the far end's point (-0.035, 0.085) is free again: one new particle there, and none where
    # the converted fluid particle now stands in for the one that left (-0.005, 0.055 is
    # 0.0075 from (-0.002, 0.025)? no: 0.03 away; it is free too)
    pts = sorted(zip(np.round(new.x, 4), np.round(new.z, 4)))
    assert (-0.035, 0.085) in pts
    assert all(k == BUFFER for k in new.kind) and np.all(new.mass == ob.mass)
    # every new particle is at least FILL_DISTANCE spacings from every particle kept
    kept = np.nonzero(keep & (p.kind != FIXED))[0]
    d = np.hypot(new.x[:, None] - p.x[kept][None, :], new.z[:, None] - p.z[kept][None, :])
    assert d.min() >= FILL_DISTANCE * 0.01 - 1e-12
    assert ob.volume_in > 0 and ob.volume_out > 0


def test_exchange_of_a_full_buffer_at_rest_changes_nothing():
    ob = _face()
    p = _state(ob, fluid_x=[0.005])
    keep = np.ones(len(p), bool)
    assert ob.exchange(p, keep, 0.0) is None and keep.all()


def test_the_buffer_follows_the_measured_surface():
    ob = _face()
    p = _state(ob, fluid_x=[0.005])
    ob.e_m = -0.02            # the surface fell by two spacings: the top two rows go
    keep = np.ones(len(p), bool)
    assert ob.exchange(p, keep, 0.0) is None
    gone = ~keep
    assert gone.sum() == 8 and np.all(p.z[gone] > 0.07)
    ob.e_m = 0.01             # it rose by one: a row is made
    keep = np.ones(len(p), bool)
    p2 = _state(ob, fluid_x=[0.005])
    new = ob.exchange(p2, keep, 0.0)
    assert new is not None and len(new) == 4 and np.allclose(new.z, 0.105)


def test_measured_surface_of_water_at_rest_is_zero():
    ob = _face()
    xs, zs = np.meshgrid((np.arange(12) + 0.5) * 0.01, (np.arange(10) + 0.5) * 0.01)
    p = Particles.new(xs.ravel(), zs.ravel(), FLUID, mass=1000.0 * 0.01 ** 2)
    ob.measure(p, 0.0)
    assert abs(ob.eta_m) < 1e-3 * 0.01 * 10 and ob.de_dt == 0.0
    ob.measure(p, 0.001)
    assert abs(ob.de_dt) < 1e-9


def test_the_leaving_wave_is_taken_where_it_is():
    # a wave leaving through the face reaches the buffer later than the window's centre
    ob = _face(absorb=True)
    ob.e_m, ob.de_dt = 0.01, 0.05
    c = math.sqrt(9.81 * 0.1)
    s = np.array([0.04, 0.0, -0.02])
    assert np.allclose(ob.leaving(ob.x_face + s), 0.01 - (0.04 - s) / c * 0.05)
    assert not _face(absorb=False).leaving(np.array([0.0])).any()


def test_a_case_with_an_inlet_and_an_outlet_builds_without_paddle_or_end_walls():
    b = build(load_case(str(CASE)), settle=False)
    p = b.model.particles
    assert not np.any(p.kind == MOVING)
    names = [ob.name for ob in b.model.open_boundaries]
    assert names == ["inlet", "outlet"]
    L = b.case.flume.length
    for ob in b.model.open_boundaries:
        mine = (p.kind == BUFFER) & ob.near(p.x)
        assert mine.sum() == ob.layers * 8          # 0.32 m: 8 rows of 0.04 m
        # the bed goes on under it
        under = (p.kind == FIXED) & (ob.s_of(p.x) < -ob.width) & (p.z < 0)
        assert under.any()
    # no end wall above the bed
    walls = p.kind == FIXED
    assert not np.any(walls & (p.z > 0.02) & ((p.x < 0.0) | (p.x > L)))
    # mDBC ghosts of the bed under a buffer point straight up
    under = walls & (p.x < -0.1)
    assert np.allclose(p.gx[under], 0.0) and np.all(p.gz[under] > 0)
    assert b.model.domain.xmin < -b.model.open_boundaries[0].width


@pytest.mark.parametrize("change, key", [
    ({"wavemaker": None}, "inlet"),
    ({"wavemaker": {"wave": "solitary", "height": 0.05}}, "wavemaker.wave"),
    ({"wavemaker": {"wave": "regular", "height": 0.04, "period": 1.0, "active_absorption": True}},
     "wavemaker.active_absorption"),
    ({"wavemaker": {"wave": "regular", "height": 0.04, "period": 1.0, "x": 0.2}}, "wavemaker.x"),
    ({"wavemaker": {"wave": "irregular", "hm0": 0.04, "tp": 1.2, "order": 2}}, "wavemaker.order"),
    ({"water": {"blocks": [{"x0": 0.1, "x1": 0.5, "z0": 0.0, "z1": 0.2}]}}, "inlet"),
])
def test_an_impossible_open_end_is_a_one_line_error_naming_its_key(change, key):
    import tomllib
    d = tomllib.loads(CASE.read_text())
    for k, v in change.items():
        if v is None:
            d.pop(k)
        else:
            d[k] = v
    with pytest.raises((ConfigError, ValueError)) as e:
        from coastsph.case.load import validate_case
        build(validate_case(d), settle=False)
    assert key in str(e.value) and "\n" not in str(e.value)


def test_paddle_distance_imposes_the_wave_the_paddle_makes_that_far_away():
    import tomllib
    from coastsph.case.load import validate_case
    d = tomllib.loads(CASE.read_text())
    near = build(validate_case(d), settle=False).model.open_boundaries[0].wave
    d.setdefault("inlet", {})["paddle_distance"] = 0.7
    far = build(validate_case(d), settle=False).model.open_boundaries[0].wave
    assert far.x0 == -0.7 and near.x0 == 0.0
    t = 5.0 + np.linspace(0.0, 3.0, 31)                  # past the smooth start
    here = np.array([far.elevation(tt, 0.0) for tt in t])
    there = np.array([near.elevation(tt, 0.7) for tt in t])
    assert np.allclose(here, there, atol=1e-12) and np.abs(here).max() > 0.01


def test_a_sea_s_velocities_are_the_sum_of_its_components():
    # many components, some in deep water for this depth (k d up to about 30): the compiled sum
    # against each component's Airy velocity written out
    rng = np.random.default_rng(2)
    om = np.linspace(2.0, 30.0, 60)
    a = rng.uniform(0.0, 0.004, om.size)
    ph = rng.uniform(0.0, 2 * np.pi, om.size)
    d = 0.3
    wave = IncidentWave(a, om, ph, d, x0=-0.4)
    x = rng.uniform(0.0, 0.3, 40)
    zr = rng.uniform(-d, 0.02, 40)
    u, w = wave.velocity(3.0, x, zr)
    zz = np.clip(zr, -d, 0.0) + d
    k = np.array([wavenumber(o, d) for o in om])
    th = om[:, None] * 3.0 + ph[:, None] - k[:, None] * (x[None, :] + 0.4)
    f = (a * om / np.sinh(k * d))[:, None]
    ur = np.sum(f * np.cosh(k[:, None] * zz[None, :]) * np.cos(th), axis=0)
    wr = -np.sum(f * np.sinh(k[:, None] * zz[None, :]) * np.sin(th), axis=0)
    assert np.abs(ur).max() > 0.01
    assert np.allclose(u, ur, rtol=1e-12, atol=1e-14) and np.allclose(w, wr, rtol=1e-12, atol=1e-14)
    eta = wave.elevations(3.0, x)
    assert np.allclose(eta, np.sum(a[:, None] * np.cos(th), axis=0), atol=1e-14)
