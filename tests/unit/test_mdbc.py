"""mDBC (coastsph.sph.mdbc): ghost nodes mirrored across the wall, the wall density carried
from the fluid around each wall particle (the default) or extrapolated from its ghost node, the
wall's acceleration, the two wall velocities (continuity; viscous terms: physics.wall_slip) and
the count of fluid inside walls.  The still tank itself is in tests/physics/test_walls_still.py,
thin films in tests/physics/test_films.py."""

import numpy as np
import pytest

from coastsph.case.build import build
from coastsph.case.load import validate_case
from coastsph.config.errors import ConfigError
from coastsph.sph.particles import FLUID, MOVING

TANK = {"name": "tank", "spacing": 0.01, "end_time": 0.1, "flume": {"length": 0.6, "height": 0.45},
        "water": {"level": 0.3, "settle_time": 0.0}, "physics": {"boundary": "mdbc"}}


EXTRAPOLATED = {**TANK, "physics": {"boundary": "mdbc", "wall_pressure": "extrapolated"}}


@pytest.fixture(scope="module")
def tank():
    return build(validate_case(EXTRAPOLATED), settle=False)


@pytest.fixture(scope="module")
def carried():
    return build(validate_case(TANK), settle=False)


def test_ghosts_mirror_the_wall_particles_into_the_water(tank):
    p = tank.model.particles
    wall = p.kind != FLUID
    gx, gz = p.gx[wall], p.gz[wall]
    x, z = p.x[wall], p.z[wall]
    bed = (z < 0) & (x > 0.05) & (x < 0.55)
    # bed layers at -0.5, -1.5, -2.5 dx: ghosts at +0.5, +1.5, +2.5 dx
    assert np.allclose(gx[bed], 0.0, atol=1e-12)
    assert np.allclose(z[bed] + gz[bed], -z[bed], atol=1e-9)
    left = (x < 0) & (z > 0.05) & (z < 0.4)
    assert np.allclose(x[left] + gx[left], -x[left], atol=1e-9) and np.allclose(gz[left], 0, atol=1e-12)
    assert np.all(p.gx[~wall] == 0) and np.all(p.gz[~wall] == 0)


def test_wall_density_is_the_extrapolated_hydrostatic_one(tank):
    m = tank.model
    p = m.particles
    m.apply_mdbc(p)
    P = m.pressure()
    lv = tank.geometry.represented_level
    wall = p.kind != FLUID
    under = wall & (p.z < lv - 0.03) & (p.x > -0.03) & (p.x < 0.63)
    ref = 1000 * 9.81 * (lv - p.z[under])
    # the lattice is hydrostatic, so the linear extrapolation is exact: within 0.5 % of rho g D
    assert np.abs(P[under] - ref).max() < 0.005 * 1000 * 9.81 * lv
    # first order used under the water; dry wall particles above it take rho0
    assert np.all(m._mdbc_state[under] == 1.0)
    dry = wall & (p.z > lv + 0.05)
    assert np.all(p.rho[dry] == 1000.0)


def test_the_dynamic_boundary_is_untouched():
    b = build(validate_case({**TANK, "physics": {"boundary": "dbc"}}), settle=False)
    p = b.model.particles
    assert np.all(p.gx == 0) and np.all(p.gz == 0)


def test_paddle_ghosts_and_flap_refused():
    d = {**TANK, "flume": {"length": 2.0, "height": 0.45},
         "wavemaker": {"type": "piston", "wave": "regular", "height": 0.02, "period": 1.0}}
    b = build(validate_case(d), settle=False)
    p = b.model.particles
    pad = p.kind == MOVING
    assert pad.any() and np.all(p.gz[pad] == 0) and np.all(p.gx[pad] > 0)
    d["wavemaker"] = {**d["wavemaker"], "type": "flap"}
    with pytest.raises(ConfigError, match="physics.boundary"):
        validate_case(d)


def test_settling_with_a_paddle_stays_finite():
    # the settling run holds the paddle still (no motion); its wall velocity must not feed back
    # through the extrapolated one (it did: NaN at t = 0 on Hsiao & Lin)
    d = {**TANK, "flume": {"length": 1.0, "height": 0.45}, "spacing": 0.02,
         "water": {"level": 0.3, "settle_time": 0.05},
         "wavemaker": {"type": "piston", "wave": "solitary", "height": 0.06}}
    b = build(validate_case(d))
    m = b.model
    for _ in range(20):
        m.step(2e-4)
    p = m.particles
    assert np.isfinite(p.x).all() and np.isfinite(p.rho).all()
    assert np.abs(p.u[p.kind == FLUID]).max() < 1.0


def _uniform_flow_over_the_bed(**physics):
    """The tank under mDBC with ``physics``, its fluid moving at u = (0.3, -0.2) m/s: the
    particles, the four velocities the force pass would use, and a mask of bed particles."""
    b = build(validate_case({**TANK, "physics": {"boundary": "mdbc", **physics}}), settle=False)
    m = b.model
    p = m.particles
    fl = p.kind == FLUID
    p.u[fl] = 0.3
    p.w[fl] = -0.2
    m._sort(m.half)
    p = m.particles
    uc, wc, uv, wv = m.apply_mdbc(p)
    bed = (p.kind != FLUID) & (p.z < 0) & (p.x > 0.1) & (p.x < 0.5)
    assert bed.sum() > 30
    return p, (uc, wc, uv, wv), bed


@pytest.mark.parametrize("slip", ["no-slip", "free-slip", "wall"])
def test_continuity_sees_the_mirrored_velocity_the_viscous_terms_the_slip(slip):
    # (physics.wall_continuity = "mirrored") a uniform flow over the bed: continuity must see
    # it mirrored in the bed (tangential
    # kept, normal reversed: an impermeable wall, no spurious divergence); the viscous terms
    # 2 u_wall - u_g under no-slip, the mirrored velocity under free-slip; 'wall' gives both
    # the wall's own velocity (zero)
    p, (uc, wc, uv, wv), bed = _uniform_flow_over_the_bed(wall_slip=slip,
                                                          wall_continuity="mirrored")
    fl = p.kind == FLUID
    assert np.all(uc[fl] == p.u[fl]) and np.all(uv[fl] == p.u[fl])
    if slip == "wall":
        assert np.all(uc[bed] == 0) and np.all(wc[bed] == 0)
        assert np.all(uv[bed] == 0) and np.all(wv[bed] == 0)
        return
    assert np.allclose(uc[bed], 0.3) and np.allclose(wc[bed], 0.2)
    if slip == "no-slip":
        assert np.allclose(uv[bed], -0.3) and np.allclose(wv[bed], 0.2)
    else:
        assert np.allclose(uv[bed], 0.3) and np.allclose(wv[bed], 0.2)


@pytest.mark.parametrize("choice, expected", [("mirrored", (0.3, 0.2)), ("wall", (0.0, 0.0))])
def test_wall_continuity_choices_on_a_uniform_flow(choice, expected):
    # continuity sees the flow mirrored in the bed or the bed's own velocity (zero); the
    # viscous terms keep the no-slip velocity whatever the choice
    _, (uc, wc, uv, wv), bed = _uniform_flow_over_the_bed(wall_continuity=choice)
    assert np.allclose(uc[bed], expected[0]) and np.allclose(wc[bed], expected[1])
    assert np.allclose(uv[bed], -0.3) and np.allclose(wv[bed], 0.2)


def test_near_the_free_surface_the_ghost_is_not_extrapolated(tank):
    # a ghost whose support is cut by the free surface (fluid and wall together fill less than
    # 0.9 of it) takes the Shepard value: extrapolating a gradient from half a support set the
    # side-wall pressure oscillating along the wall (docs/validation/walls.md)
    m = tank.model
    p = m.particles
    m.apply_mdbc(p)
    lv = tank.geometry.represented_level
    side = (p.kind != FLUID) & (p.x < 0) & (p.x > -0.011)
    top = side & (p.z > lv - 0.01) & (p.z < lv)
    deep = side & (p.z > 0.1) & (p.z < 0.2)
    assert top.any() and deep.any()
    assert np.all(m._mdbc_state[top] == 0.5)
    assert np.all(m._mdbc_state[deep] == 1.0)


def test_carried_wall_pressure_is_hydrostatic_in_every_wet_wall_particle(carried):
    # each fluid neighbour's pressure carried to the wall particle along g: every wall particle
    # that sees water - all three bed layers, the side walls up to the surface, where the
    # extrapolated rule fell back to a Shepard value or rho0 - reads rho g (level - z)
    m = carried.model
    p = m.particles
    m.apply_mdbc(p)
    P = m.pressure()
    lv = carried.geometry.represented_level
    wall = p.kind != FLUID
    wet = m._mdbc_state == 1.0
    from scipy.spatial import cKDTree
    fl = p.kind == FLUID
    sees = np.asarray(cKDTree(np.c_[p.x[fl], p.z[fl]]).query(np.c_[p.x, p.z])[0]) < 2 * m.h
    under = wall & (p.z < lv)
    assert np.array_equal(wet[under], sees[under]) and wet[under].mean() > 0.95
    under &= wet          # (deep corner particles, beyond 2h of any fluid, take rho0)
    ref = 1000 * 9.81 * (lv - p.z[under])
    assert np.abs(P[under] - ref).max() < 0.002 * 1000 * 9.81 * lv
    # wall particles above the water that see it carry its pressure up: less, not below 0
    above = wall & wet & (p.z > lv)
    assert above.any() and np.all(P[above] >= 0) and np.all(P[above] < 1000 * 9.81 * 0.04)
    dry = wall & (p.z > lv + 0.05)
    assert np.all(p.rho[dry] == 1000.0) and np.all(m._mdbc_state[dry] == 0.0)


def test_carried_pressure_follows_the_wall_acceleration(carried):
    # water pushed by a wall accelerating at a (m/s^2) into it has dp/dx = -rho a: a left
    # wall given that acceleration (the kernel takes it per group) must read the field
    # p = rho g (level - z) + rho a (x_r - x) continued into the wall
    from coastsph.sph.interaction import ParticleArrays
    from coastsph.sph.mdbc import WallLoad, WallVelocities, carried_update
    m = carried.model
    p = m.particles.copy()
    m._sort(m.half)
    p = m.particles.copy()
    lv = carried.geometry.represented_level
    a = 30.0
    fl = p.kind == FLUID
    target = 1000 * 9.81 * (lv - p.z) + 1000 * a * (0.6 - p.x)
    p.rho[fl] = 1000 * (target[fl] / m.B + 1) ** (1 / 7)
    ng = int(p.group.max()) + 1
    ax = np.full(ng, a)
    vel = WallVelocities(*np.zeros((4, m.n)))
    state = np.zeros(m.n)
    carried_update(ParticleArrays.of(p), p.group, p.gx, p.gz, m.cells, m.h,
                   WallLoad(m.B, 1000.0, 7.0, 9.81, ax, np.zeros(ng)), 0, state, vel, True)
    P = m.pressure(p.rho)
    left = (p.kind != FLUID) & (p.x < 0) & (p.z > 0.02) & (p.z < lv - 0.02)
    assert left.sum() > 30
    err = np.abs(P[left] - target[left]).max()
    assert err < 0.002 * target[left].max()
    # the same wall at rest reads the hydrostatic part only: the acceleration's share is real
    carried_update(ParticleArrays.of(p), p.group, p.gx, p.gz, m.cells, m.h,
                   WallLoad(m.B, 1000.0, 7.0, 9.81, np.zeros(ng), np.zeros(ng)), 0, state, vel,
                   True)
    assert np.abs(m.pressure(p.rho)[left] - target[left]).max() > 20 * err


def test_a_piston_wall_acceleration_is_its_motion_s():
    # the paddle's acceleration comes from its motion (central difference of the velocity):
    # a regular-wave piston X(t) = X0 sin(w t) (after the ramp) has a = -w^2 X(t)
    d = {**TANK, "flume": {"length": 2.0, "height": 0.45},
         "wavemaker": {"type": "piston", "wave": "regular", "height": 0.02, "period": 1.0,
                       "ramp_periods": 0}}
    b = build(validate_case(d), settle=False)
    m = b.model
    p = m.particles
    pad = p.kind == MOVING
    gid = int(p.group[pad][0])
    motion = m.motions[gid]
    for t in (0.3, 0.55, 0.8):
        m.apply_motions(p, t)
        ax, az = m.wall_accelerations(p)
        e = 1e-6
        u1 = motion.state(t + e, p.xref[pad][:1], p.zref[pad][:1])[2][0]
        u0 = motion.state(t - e, p.xref[pad][:1], p.zref[pad][:1])[2][0]
        assert ax[gid] == pytest.approx((u1 - u0) / (2 * e), rel=1e-3, abs=1e-6)
        assert abs(ax[gid]) > 0.01 and az[gid] == 0.0
        assert np.all(ax[np.arange(ax.size) != gid] == 0.0)


def test_fluid_inside_walls_is_counted_and_resting_water_is_not(carried):
    geo = carried.geometry
    p = carried.model.particles.copy()
    assert geo.fluid_inside_walls(p).size == 0
    dx = carried.model.spacing
    fl = np.nonzero(p.kind == FLUID)[0]
    bottom = fl[(p.z[fl] < dx) & (p.x[fl] > 0.2) & (p.x[fl] < 0.4)]
    side = fl[(p.x[fl] > 0.6 - dx) & (p.z[fl] > 0.1) & (p.z[fl] < 0.2)]
    p.z[bottom[0]] = -0.1 * dx              # just through the bed
    p.x[side[0]] = 0.6 + 0.3 * dx           # through the right wall
    idx = geo.fluid_inside_walls(p)
    assert sorted(idx) == sorted([bottom[0], side[0]])
    d = dict(zip(idx, geo.depth_inside_walls(p, idx)))
    assert d[bottom[0]] == pytest.approx(0.1 * dx) and d[side[0]] == pytest.approx(0.3 * dx)


def test_fluid_behind_the_moving_piston_face_is_inside_it():
    d = {**TANK, "flume": {"length": 2.0, "height": 0.45},
         "wavemaker": {"type": "piston", "wave": "regular", "height": 0.02, "period": 1.0,
                       "ramp_periods": 0}}
    b = build(validate_case(d), settle=False)
    m = b.model
    p = m.particles
    pad = p.kind == MOVING
    m.apply_motions(p, 0.25)                # the piston forward, into the water that has not moved
    fl = np.nonzero(p.kind == FLUID)[0]
    ahead = fl[p.x[fl] < p.x[pad].max() + 0.5 * m.spacing]
    assert ahead.size > 10 and sorted(b.geometry.fluid_inside_walls(p)) == sorted(ahead)
    m.apply_motions(p, 0.75)                # the piston back: none inside
    assert float(np.mean(p.x[pad] - p.xref[pad])) < -0.005
    assert b.geometry.fluid_inside_walls(p).size == 0
    face = p.x[pad].max()
    near = fl[np.argsort(p.x[fl])[:3]]      # the fluid nearest the paddle
    q = p.copy()
    q.x[near] = face - 0.2 * m.spacing      # behind the face where it is now
    assert sorted(b.geometry.fluid_inside_walls(q)) == sorted(near)


def test_no_penetration_stops_the_motion_into_the_wall_not_the_particle(carried):
    # a particle closer than dx/4 to the bed and moving into it loses that velocity (relative
    # to the wall's), keeps its position and its velocity along the wall; one moving away, and
    # the water resting dx/2 above the bed, are untouched
    from coastsph.sph.nopenetration import NO_PENETRATION_DISTANCE, stop_approach
    m = carried.model
    m._sort(m.half)
    p = m.particles.copy()
    dx = m.spacing
    fl = np.nonzero(p.kind == FLUID)[0]
    bottom = fl[(p.z[fl] < dx) & (p.x[fl] > 0.2) & (p.x[fl] < 0.4)]
    a, c = bottom[0], bottom[3]
    p.z[a], p.u[a], p.w[a] = 0.1 * dx, 0.2, -0.3        # close, going in
    p.z[c], p.w[c] = 0.2 * dx, 0.4                      # close, going out
    z0, u0, w0 = p.z.copy(), p.u.copy(), p.w.copy()
    um, wm = p.u.copy(), p.w.copy()
    assert NO_PENETRATION_DISTANCE * dx > 0.2 * dx
    n = stop_approach(p.x, p.z, p.u, p.w, p.kind, p.gx, p.gz, m.cells, dx, um, wm)
    assert n >= 1
    assert p.w[a] == pytest.approx(0.0, abs=1e-12) and p.u[a] == pytest.approx(0.2)
    assert um[a] == p.u[a] and wm[a] == p.w[a]
    assert np.array_equal(p.z, z0)                       # no position is changed
    rest = np.ones(p.z.size, bool)
    rest[a] = False
    assert np.array_equal(p.w[rest], w0[rest]) and np.array_equal(p.u[rest], u0[rest])


@pytest.mark.parametrize("w", [-0.2, 0.1])
def test_the_wall_carries_the_riemann_pressure_of_water_moving_at_it(w):
    # physics.wall_riemann: water moving at the bed at speed v_n loads it with
    # p + rho c0 v_n (the linearised solid-wall Riemann problem), away from it with less
    b = build(validate_case(TANK), settle=False)
    m = b.model
    m._sort(m.half)
    p = m.particles
    rest = m.pressure().copy()
    m.apply_mdbc(p)
    still = m.pressure()
    fl = p.kind == FLUID
    p.w[fl] = w
    m.apply_mdbc(p)
    moving = m.pressure()
    bed = (p.kind != FLUID) & (p.z < 0) & (p.x > 0.1) & (p.x < 0.5)
    expected = 1000 * m.c0 * (-w)          # the bed's normal points up: w < 0 runs at it
    assert bed.sum() > 30 and np.allclose(rest[fl], moving[fl])
    assert np.allclose(moving[bed] - still[bed], expected, rtol=0.02)
    off = build(validate_case({**TANK, "physics": {"boundary": "mdbc", "wall_riemann": False}}),
                settle=False).model
    off._sort(off.half)
    q = off.particles
    q.w[q.kind == FLUID] = w
    off.apply_mdbc(q)
    assert np.allclose(off.pressure()[bed], still[bed], rtol=1e-9)
