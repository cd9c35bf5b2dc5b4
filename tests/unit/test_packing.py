"""The density the particles carry against the kernel sum of their positions
(docs/validation/packing.md): continuity alone keeps their difference fixed, particle by particle;
XSPH, the density filter, shifting and mDBC's mirrored wall velocity break that tie; the coastal
preset keeps it (no XSPH, no filter, ``physics.shifting_continuity`` and
``physics.wall_continuity = "wall"``)."""

import numpy as np
import pytest

from coastsph.sph.filters import density_filter
from coastsph.sph.kernels import kernel_sum
from coastsph.sph.neighbours import Grid, sort_by_cell
from coastsph.sph.particles import FIXED, FLUID


def _offset_drift(model, steps=150, dt=2e-4):
    """Per fluid particle: the change of (carried density - kernel sum) over ``steps`` steps
    (kg/m^3), the particles followed through the cell sorts by a label in ``xref``."""
    p = model.particles
    fl = p.kind == FLUID
    p.xref[fl] = np.arange(fl.sum())          # fluid particles have no rest position to keep
    o0 = (p.rho - kernel_sum(p.x, p.z, p.mass, model.h))[fl]
    for _ in range(steps):
        model.step(dt)
    p = model.particles
    fl = p.kind == FLUID
    o1 = np.empty(fl.sum())
    o1[p.xref[fl].astype(int)] = (p.rho - kernel_sum(p.x, p.z, p.mass, model.h))[fl]
    return o1 - o0


@pytest.mark.parametrize("overrides, tied", [
    ((), True),                                              # the coastal preset as it is
    (('physics.boundary="dbc"', 'physics.shifting="none"'), True),
    (("physics.xsph_eps=0.5",), False),
    (("physics.xsph_eps=0", 'physics.shifting="fickian"', "physics.shifting_continuity=false"),
     False),
    (("physics.xsph_eps=0", 'physics.shifting="fickian"', "physics.shifting_continuity=true"),
     True),
    (("physics.xsph_eps=0", 'physics.shifting="fickian"', "physics.shifting_continuity=true",
      'time.scheme="verlet"'), True),
    (("physics.xsph_eps=0", 'physics.boundary="mdbc"', 'physics.wall_continuity="mirrored"'), False),
    (("physics.xsph_eps=0", 'physics.boundary="mdbc"'), True),
])
def test_continuity_keeps_density_tied_to_thekernel_sum(dambreak_model, overrides, tied):
    """Without a filter, the carried density follows the kernel sum exactly (the continuity
    equation is its time derivative) unless the particles move in a way continuity does not
    see: with XSPH velocities, by shifts continuity is not told of, or (under mDBC) past walls
    whose velocity continuity takes as the mirrored flow's (``physics.wall_continuity =
    "mirrored"``).  The coastal preset (mDBC, shifting in continuity, no XSPH) keeps the tie;
    its density diffusion is a flux between particles, not a motion, so it is off here to
    isolate the tie (the diffusion's own conservation is tested in test_terms)."""
    m = dambreak_model(0.05, "end_time=0.05", 'physics.density_filter="none"',
                       "physics.density_diffusion=0", *overrides)
    d = np.abs(_offset_drift(m))
    if tied:
        assert d.max() < 0.05          # kg/m^3, over 150 steps of a collapsing column
    else:
        assert d.max() > 0.25          # kg/m^3, five times the tied bound


DX = 0.01
H = 2.0 * DX


def _block(seed=0, nx=30, nz=24, jitter=0.25):
    """A jittered block of fluid on two rows of wall particles; the carried density is the
    kernel sum (so it is higher where the particles crowd), and the interior mask."""
    rng = np.random.default_rng(seed)
    X, Z = np.meshgrid((np.arange(nx) + 0.5) * DX, (np.arange(nz) + 0.5) * DX)
    x = X.ravel() + rng.uniform(-jitter, jitter, X.size) * DX
    z = Z.ravel() + rng.uniform(-jitter, jitter, X.size) * DX
    kind = np.full(x.size, FLUID, dtype=np.int8)
    xw = (np.arange(-4, nx + 4) + 0.5) * DX
    x = np.concatenate([x, xw, xw + 0.5 * DX])
    z = np.concatenate([z, np.full(xw.size, -0.5 * DX), np.full(xw.size, -1.5 * DX)])
    kind = np.concatenate([kind, np.full(2 * xw.size, FIXED, dtype=np.int8)])
    mass = np.full(x.size, 1000.0 * DX * DX)
    grid = Grid.covering(-5 * DX, (nx + 5) * DX, -3 * DX, (nz + 3) * DX, 2.05 * H)
    order, cs = sort_by_cell(x, z, grid)
    x, z, mass, kind = (np.ascontiguousarray(a[order]) for a in (x, z, mass, kind))
    margin = np.minimum.reduce([x, nx * DX - x, nz * DX - z])
    full = margin > 2.0 * H            # the kernel's support inside the block
    rho = np.where(full, kernel_sum(x, z, mass, H), 1000.0)
    interior = (kind == FLUID) & (margin > 4.0 * H)
    return x, z, rho, mass, kind, cs, grid, interior


def _filter(b):
    x, z, rho, mass, kind, cs, grid, _ = b
    out = np.empty_like(rho)
    density_filter(x, z, rho, mass, kind, cs, grid.xmin, grid.zmin, grid.cell, grid.ncx,
                   grid.ncz, H, True, out)
    return out


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_mls_filter_lowers_the_density_of_crowded_particles(seed):
    """Why the coastal preset has no filter: where the particles crowd the kernel sum is high,
    and the plain MLS filter pulls the crowded particles' density down, lowering the
    mass-weighted mean at every application (so the particles crowd further to make it up),
    while it takes out most of the particle-to-particle scatter."""
    b = _block(seed)
    rho, mass, kind, interior = b[2], b[3], b[4], b[7]
    fl = kind == FLUID
    plain = _filter(b) - rho
    assert (mass * plain)[fl].sum() / mass[fl].sum() < -0.4                 # kg/m^3
    assert plain[interior].mean() < -0.5
    assert (rho + plain)[interior].std() < 0.6 * rho[interior].std()
    assert np.array_equal((rho + plain)[~fl], rho[~fl])        # walls untouched


def test_the_remedies_resume_bit_for_bit(dambreak_model, tmp_path):
    """The coastal preset (with a filter added, to cross a filter step) keeps a run's sums in
    a fixed order: a checkpointed run continues exactly."""
    from coastsph import Simulation
    from coastsph.output import checkpoint as ckpt
    on = ('physics.density_filter="mls"',)
    m = dambreak_model(0.1, *on)
    sim = Simulation(m, stop_iteration=30)
    sim.run()
    path = ckpt.write(tmp_path, sim, {})
    fresh = dambreak_model(0.1, *on)
    ckpt.restore_model(fresh, ckpt.read(path))
    for model in (m, fresh):                                   # 40 more steps, past a filter step
        Simulation(model, stop_iteration=70).run()
    assert fresh.filter_applications == m.filter_applications >= 2
    for k in ("x", "z", "u", "w", "rho"):
        assert np.array_equal(getattr(fresh.particles, k), getattr(m.particles, k)), k
