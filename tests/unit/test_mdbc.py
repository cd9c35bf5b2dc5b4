"""mDBC (coastsph.sph.mdbc): ghost nodes mirrored across the wall, the first-order extrapolation
that gives the wall particles the fluid's hydrostatic density, and the two wall velocities
(continuity: mirrored; viscous terms: physics.wall_slip).  The still tank itself is in
tests/physics/test_walls_still.py."""

import numpy as np
import pytest

from coastsph.case.build import build
from coastsph.case.load import validate_case
from coastsph.config.errors import ConfigError
from coastsph.sph.particles import FLUID, MOVING

TANK = {"name": "tank", "spacing": 0.01, "end_time": 0.1, "flume": {"length": 0.6, "height": 0.45},
        "water": {"level": 0.3, "settle_time": 0.0}, "physics": {"boundary": "mdbc"}}


@pytest.fixture(scope="module")
def tank():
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
    # a uniform flow over the bed: continuity must see it mirrored in the bed (tangential
    # kept, normal reversed: an impermeable wall, no spurious divergence); the viscous terms
    # 2 u_wall - u_g under no-slip, the mirrored velocity under free-slip; 'wall' gives both
    # the wall's own velocity (zero)
    p, (uc, wc, uv, wv), bed = _uniform_flow_over_the_bed(wall_slip=slip)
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


def test_wall_guard_puts_fluid_back_out_of_the_bed_and_leaves_resting_water(tank):
    from coastsph.sph.mdbc import GUARD_DISTANCE, wall_guard
    m = tank.model
    p = m.particles.copy()
    dx = m.spacing
    fl = np.nonzero(p.kind == FLUID)[0]
    bottom = fl[(p.z[fl] < dx) & (p.x[fl] > 0.2) & (p.x[fl] < 0.4)]
    assert bottom.size > 5 and np.allclose(p.z[bottom], 0.5 * dx)
    a, b_ = bottom[0], bottom[1]
    p.z[a], p.w[a], p.u[a] = -0.7 * dx, -0.3, 0.2        # went through the bed, still going down
    p.z[b_], p.w[b_] = 0.05 * dx, 0.4                    # too close, moving away: keep its w
    z0, w0 = p.z.copy(), p.w.copy()
    from coastsph.sph.neighbours import sort_by_cell
    order, cs = sort_by_cell(p.x, p.z, m.grid)
    q = p.copy()
    q.permute(order)
    inv = np.argsort(order)
    g = m.grid
    um, wm = q.u.copy(), q.w.copy()     # the Verlet state of the step before
    moved = wall_guard(q.x, q.z, q.u, q.w, q.kind, q.gx, q.gz, cs, g.xmin, g.zmin, g.cell,
                       g.ncx, g.ncz, dx, um, wm)
    # a moved particle's next leap starts from its new velocity
    assert np.array_equal(um[inv], q.u[inv]) and np.array_equal(wm[inv], q.w[inv])
    z1, w1, u1 = q.z[inv], q.w[inv], q.u[inv]
    assert moved == 2
    assert z1[a] == pytest.approx(GUARD_DISTANCE * dx) and abs(w1[a]) < 1e-12 and u1[a] == pytest.approx(0.2)
    assert z1[b_] == pytest.approx(GUARD_DISTANCE * dx) and w1[b_] == 0.4
    # everything else, the water resting dx/2 above the bed included, untouched
    rest = np.ones(p.z.size, bool)
    rest[[a, b_]] = False
    assert np.array_equal(z1[rest], z0[rest]) and np.array_equal(w1[rest], w0[rest])
