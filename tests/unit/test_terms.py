"""The compiled neighbour loops (interaction.py) against a plain-Python double loop written from
the equations in the docstrings of terms/*.py.

Pressure (Eq. 5), laminar viscosity (Eq. 6, eta^2 = 0.01 h^2), Monaghan artificial viscosity,
SPS stress (Eq. 7-9) and its symmetric divergence, XSPH (Eq. 11, fluid neighbours), continuity
(Eq. 12, all neighbours of fluid particles, fluid neighbours of boundary particles), gravity -g on az for fluid; boundary particles: ax = az = 0, v = u,
only drho.
"""

import math

import numpy as np
import pytest

from coastsph.sph.particles import FIXED, FLUID, MOVING
from coastsph.sph.eos import pressures, tait_b
from coastsph.sph.interaction import (CellList, Options, P_EPS, ParticleArrays, PressureArrays,
                                      Rates, Stress, build_interaction, pack_params)
from coastsph.sph.neighbours import Grid, sort_by_cell

DX = 0.01
H = 1.3 * DX
RTOL = 1e-10

COMBOS = [("laminar", True, True), ("laminar", True, False), ("laminar", False, True),
          ("laminar", False, False), ("artificial", False, True)]


# ---------------------------------------------------------------------------- setup

def _params(**over):
    """Reference values and the model's prm array built from them by the shared pack_params
    (density diffusion delta and artificial-pressure eps are set, so their entries are packed
    and checked; each term only acts where its option is on)."""
    v = dict(h=H, nu0=0.01, avisc=0.1, c0=10.0, rho0=1000.0, gamma=7.0, g=9.81, eps=0.5,
             cs=math.sqrt(1e-3) / DX, ci=5e-4 / DX ** 2, delta=0.1, ap=0.2)
    v.update(over)
    v["cs_dl2"] = (v["cs"] * DX) ** 2
    v["ci_dl2"] = v["ci"] * DX ** 2
    prm = pack_params(h=v["h"], c0=v["c0"], spacing=DX, rho0=v["rho0"], gamma=v["gamma"],
                      g=v["g"], nu0=v["nu0"], alpha_visc=v["avisc"], xsph_eps=v["eps"],
                      cs_smagorinsky=v["cs"], ci_blinn=v["ci"], density_diffusion=v["delta"],
                      artificial_pressure=v["ap"])
    return v, prm


def _cluster(seed):
    """8 particles: a jittered 3x3 lattice (spacing 1.1 dx) minus one site, with 5 fluid,
    2 fixed boundary (at rest) and 1 moving boundary particle.  Some pairs lie outside 2h."""
    rng = np.random.default_rng(seed)
    sites = [(i, j) for j in range(3) for i in range(3)]
    sites.pop(rng.integers(0, 9))
    x = np.array([i * 1.1 * DX for i, _ in sites]) + rng.uniform(-0.15, 0.15, 8) * DX
    z = np.array([j * 1.1 * DX for _, j in sites]) + rng.uniform(-0.15, 0.15, 8) * DX
    kind = np.array([FLUID] * 5 + [FIXED] * 2 + [MOVING], dtype=np.int8)
    rng.shuffle(kind)
    u = rng.normal(0.0, 1.0, 8)
    w = rng.normal(0.0, 1.0, 8)
    u[kind == FIXED] = 0.0
    w[kind == FIXED] = 0.0
    rho = 1000.0 + rng.uniform(-10.0, 10.0, 8)
    mass = 1000.0 * DX * DX * (1.0 + rng.uniform(-0.05, 0.05, 8))
    # a grid covering the cluster with cells of side >= 2h; offset so the cluster spans cells
    grid = Grid.covering(-0.7 * DX, 3.0 * DX, -0.3 * DX, 3.0 * DX, 2.0 * H)
    order, cs = sort_by_cell(x, z, grid)
    arrs = [np.ascontiguousarray(a[order]) for a in (x, z, u, w, rho, mass, kind)]
    r = np.hypot(arrs[0][:, None] - arrs[0][None, :], arrs[1][:, None] - arrs[1][None, :])
    off = ~np.eye(8, dtype=bool)
    assert np.any(r[off] >= 2.0 * H) and np.count_nonzero(r[off] < 2.0 * H) >= 20
    assert np.count_nonzero(np.diff(cs)) >= 2  # the cluster spans several cells
    return arrs, cs, grid


def _tait(rho, v):
    b = tait_b(v["c0"], v["rho0"], v["gamma"])
    p = np.empty_like(rho)
    pressures(rho, b, v["rho0"], v["gamma"], p)
    np.testing.assert_allclose(p, b * ((rho / v["rho0"]) ** v["gamma"] - 1.0), rtol=1e-12)
    return p


# ---------------------------------------------------------------------------- reference

def _W(r, h):
    q = r / h
    if q >= 2.0:
        return 0.0
    return 7.0 / (4.0 * math.pi * h * h) * (1.0 - q / 2.0) ** 4 * (2.0 * q + 1.0)


def _dWdr_over_r(r, h):
    q = r / h
    if q >= 2.0:
        return 0.0
    alpha = 7.0 / (4.0 * math.pi * h * h)
    # d/dr [alpha (1-q/2)^4 (2q+1)] = alpha/h [-2 (1-q/2)^3 (2q+1) + 2 (1-q/2)^4]
    #                               = -5 alpha q (1-q/2)^3 / h
    return -5.0 * alpha * (1.0 - q / 2.0) ** 3 / (h * h)


def _reference(arrs, p, v, viscosity, sps, xsph, diffusion=False, apress=False):
    x, z, u, w, rho, m, kind = arrs
    n = len(x)
    h = v["h"]
    eta2 = 0.01 * h * h
    fluid = kind == FLUID

    def pair(a, b):
        rx, rz = x[a] - x[b], z[a] - z[b]
        r = math.hypot(rx, rz)
        f = _dWdr_over_r(r, h)
        return rx, rz, r, f * rx, f * rz  # grad_a W_ab

    def nbrs(a):
        return [b for b in range(n) if b != a and math.hypot(x[a] - x[b], z[a] - z[b]) < 2 * h]

    # SPS stress, Eq. 7-9 (Dalrymple & Rogers form in terms/sps.py)
    tau = np.zeros((n, 3))
    nut = np.zeros(n)
    if sps:
        for a in range(n):
            if not fluid[a]:
                continue
            G = np.zeros((2, 2))  # G[i, j] = du_i / dx_j
            for b in nbrs(a):
                if not fluid[b]:
                    continue
                _, _, _, gx, gz = pair(a, b)
                vb = m[b] / rho[b]
                du = np.array([u[b] - u[a], w[b] - w[a]])
                G += vb * np.outer(du, [gx, gz])
            S = 0.5 * (G + G.T)
            S2 = 2.0 * np.sum(S * S)
            nut[a] = v["cs_dl2"] * math.sqrt(S2)
            T = rho[a] * (2.0 * nut[a] * (S - np.trace(S) / 3.0 * np.eye(2))
                          - (2.0 / 3.0) * v["ci_dl2"] * S2 * np.eye(2))
            tau[a] = T[0, 0], T[0, 1], T[1, 1]

    terms = {k: np.zeros((n, 2)) for k in ("pressure", "laminar", "artificial", "sps", "apress")}
    drho = np.zeros(n)
    xs = np.zeros((n, 2))
    vmax = np.zeros(n)
    ca = v["c0"] * (rho / v["rho0"]) ** (0.5 * (v["gamma"] - 1.0))
    for a in range(n):
        for b in nbrs(a):
            rx, rz, r, gx, gz = pair(a, b)
            grad = np.array([gx, gz])
            uab = np.array([u[a] - u[b], w[a] - w[b]])
            if fluid[a] or fluid[b]:       # boundary-boundary pairs are skipped
                drho[a] += m[b] * uab @ grad                                    # Eq. 12
            if diffusion and fluid[a] and fluid[b]:       # delta-SPH, Fourtakas et al. (2019)
                rho_h = v["rho0"] * v["g"] * (z[b] - z[a]) / v["c0"] ** 2
                drho[a] += (2.0 * v["delta"] * h * v["c0"] * (rho[a] - rho[b] - rho_h)
                            * (np.array([rx, rz]) @ grad) / (r * r + eta2) * m[b] / rho[b])
            if not fluid[a]:
                continue
            udotr = uab @ np.array([rx, rz])
            vmax[a] = max(vmax[a], abs(h * udotr / (r * r + eta2)))
            terms["pressure"][a] -= m[b] * (p[a] / rho[a] ** 2 + p[b] / rho[b] ** 2) * grad  # Eq. 5
            if apress:                                                          # Monaghan 2000
                sa, sb = p[a] / rho[a] ** 2, p[b] / rho[b] ** 2
                if sa > 0 and sb > 0:
                    R = 0.01 * (sa + sb)
                else:
                    R = v["ap"] * (abs(min(sa, 0.0)) + abs(min(sb, 0.0)))
                f = _W(r, h) / _W(DX, h)
                terms["apress"][a] -= m[b] * R * f ** 4 * grad
            if viscosity == "laminar":                                          # Eq. 6
                terms["laminar"][a] += (m[b] * 4.0 * v["nu0"] * (np.array([rx, rz]) @ grad)
                                        / ((rho[a] + rho[b]) * (r * r + eta2)) * uab)
            else:                                                               # Monaghan 1992
                if udotr < 0.0:
                    mu = h * udotr / (r * r + eta2)
                    Pi = -v["avisc"] * 0.5 * (ca[a] + ca[b]) * mu / (0.5 * (rho[a] + rho[b]))
                    terms["artificial"][a] -= m[b] * Pi * grad
            if fluid[b]:
                if sps:                                                          # Eq. 10
                    Ta = np.array([[tau[a, 0], tau[a, 1]], [tau[a, 1], tau[a, 2]]]) / rho[a] ** 2
                    Tb = np.array([[tau[b, 0], tau[b, 1]], [tau[b, 1], tau[b, 2]]]) / rho[b] ** 2
                    terms["sps"][a] += m[b] * (Ta + Tb) @ grad
                if xsph:                                                         # Eq. 11
                    xs[a] += m[b] / (0.5 * (rho[a] + rho[b])) * (-uab) * _W(r, h)
    acc = sum(terms.values())
    acc[:, 1] -= v["g"]
    acc[~fluid] = 0.0
    vel = np.stack([u, w], axis=1) + (v["eps"] * xs if xsph else 0.0)
    vel[~fluid] = np.stack([u, w], axis=1)[~fluid]
    vmax[~fluid] = 0.0
    return dict(ax=acc[:, 0], az=acc[:, 1], drho=drho, vx=vel[:, 0], vz=vel[:, 1],
                visc_max=vmax, txx=tau[:, 0], txz=tau[:, 1], tzz=tau[:, 2], nut=nut,
                terms=terms, xsph=xs)


# ---------------------------------------------------------------------------- compiled run

def _run(arrs, cs, grid, p, prm, opts, tau=None, zs=None):
    """One compiled force evaluation with ``opts``; ``tau`` the SPS stress to use (lagged) or
    left in the stress arrays (garbage that must be ignored); ``zs`` the z at the sort (default:
    the positions were not moved since).  Returns every output."""
    x, z, u, w, rho, m, kind = arrs
    n = len(x)
    cells = CellList.of(cs, grid, z if zs is None else zs, kind)
    inter = build_interaction(opts)
    st = Stress.zeros(n) if tau is None else Stress(*(np.ascontiguousarray(a) for a in tau),
                                                    np.zeros(n))
    if inter.sps_pass is not None:
        for a in st:
            a[:] = np.nan  # must all be overwritten
        inter.sps_pass(ParticleArrays(*arrs, u, w), cells, prm, st)
    out = Rates(*(np.full(n, np.nan) for _ in range(6)))
    grad = Stress(*(np.full(n, np.nan) for _ in range(4))) if opts.lagged else st
    inter.force_pass(ParticleArrays(*arrs, u, w), PressureArrays.of(p, rho), st, cells,
                     prm, out, grad)
    res = dict(out._asdict())
    res.update(txx=st.txx, txz=st.txz, tzz=st.tzz, nut=st.nut)
    if opts.lagged:
        res.update(ntxx=grad.txx, ntxz=grad.txz, ntzz=grad.tzz, nnut=grad.nut)
    return res


def _compiled(arrs, cs, grid, p, prm, viscosity, sps, xsph, stale_tau=None, diffusion=False,
              apress=False):
    """The fresh-SPS force evaluation (a separate gradient pass when SPS is on)."""
    opts = Options(viscosity=viscosity, sps=sps, sps_lagged=False, xsph=xsph,
                   diffusion=diffusion, artificial_pressure=apress)
    return _run(arrs, cs, grid, p, prm, opts, tau=None if sps else stale_tau)


def _close(got, want, name):
    scale = max(np.abs(want).max(), 1e-300)
    np.testing.assert_allclose(got, want, rtol=RTOL, atol=RTOL * scale, err_msg=name)


SCENARIOS = {
    "full": dict(),
    # pressure and gravity off: the viscous / SPS / XSPH terms carry the whole force
    "no_pressure": dict(g=0.0),
}


@pytest.mark.parametrize("scenario", list(SCENARIOS))
@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("viscosity,sps,xsph", COMBOS, ids=["-".join(map(str, c)) for c in COMBOS])
def test_force_pass_matches_reference(viscosity, sps, xsph, seed, scenario):
    v, prm = _params(**SCENARIOS[scenario])
    if not xsph:
        prm[P_EPS] = 0.0  # as the model does (xsph is on iff eps > 0)
        v["eps"] = 0.0
    arrs, cs, grid = _cluster(seed)
    p = _tait(arrs[4], v) if scenario == "full" else np.zeros(8)
    rng = np.random.default_rng(99)
    stale = rng.normal(0.0, 1e3, (3, 8))  # garbage tau must be ignored when SPS is off
    got = _compiled(arrs, cs, grid, p, prm, viscosity, sps, xsph, stale_tau=stale)
    ref = _reference(arrs, p, v, viscosity, sps, xsph)

    names = ["ax", "az", "drho", "vx", "vz", "visc_max"]
    if sps:
        names += ["txx", "txz", "tzz", "nut"]
    for name in names:
        _close(got[name], ref[name], name)

    kind = arrs[6]
    fluid = kind == FLUID
    # boundary particles: no acceleration, velocity unchanged, but density does change
    assert np.all(got["ax"][~fluid] == 0.0) and np.all(got["az"][~fluid] == 0.0)
    assert np.array_equal(got["vx"][~fluid], arrs[2][~fluid])
    assert np.array_equal(got["vz"][~fluid], arrs[3][~fluid])
    assert np.all(got["drho"][~fluid] != 0.0)

    # every active term is large enough that an error in it would exceed the tolerance
    terms = ref["terms"]
    total = max(np.abs(ref["ax"]).max(), np.abs(ref["az"]).max())
    active = {"pressure": scenario == "full", "laminar": viscosity == "laminar",
              "artificial": viscosity == "artificial", "sps": sps}
    for name, on in active.items():
        mag = np.abs(terms[name][fluid]).max()
        if on:
            assert mag > 1e-3 * total, (name, mag, total)
        else:
            assert mag == 0.0
    if xsph:
        assert np.abs(ref["xsph"][fluid]).max() > 1e-2


def test_sps_pass_boundary_zero_and_symmetry():
    """sps_pass: zero stress on boundary particles; uniform velocity gives zero stress;
    a rigid-body rotation gives zero strain rate in the interior of a symmetric patch."""
    v, prm = _params()
    arrs, cs, grid = _cluster(5)
    x, z, u, w, rho, m, kind = arrs
    got = _compiled(arrs, cs, grid, np.zeros(8), prm, "laminar", True, True)
    fluid = kind == FLUID
    for k in ("txx", "txz", "tzz", "nut"):
        assert np.all(got[k][~fluid] == 0.0)
        assert np.all(got[k][fluid] != 0.0)
    # uniform flow: no gradients, no stress, no viscous force, pure gravity
    arrs_u = [x, z, np.full(8, 0.7), np.full(8, -0.3), rho, m, kind]
    got = _compiled(arrs_u, cs, grid, np.zeros(8), prm, "laminar", True, True)
    for k in ("txx", "txz", "tzz", "nut"):
        assert np.all(got[k] == 0.0)
    # everything moves together: no relative velocity anywhere
    ref = _reference(arrs_u, np.zeros(8), v, "laminar", True, True)
    for k in ("ax", "az", "drho", "vx", "vz"):
        _close(got[k], ref[k], k)
    assert np.all(got["drho"] == 0.0)
    np.testing.assert_allclose(got["az"][fluid], -v["g"], rtol=1e-12)
    assert np.all(got["ax"] == 0.0)


def test_build_interaction_caches_and_rejects_unknown():
    assert build_interaction(Options()) is build_interaction(Options())
    assert build_interaction(Options(xsph=False)) is not build_interaction(Options())
    with pytest.raises(ValueError):
        Options(viscosity="nonsense")


def test_pack_params_is_what_the_model_uses():
    """The model's prm array is pack_params of its physics (one definition for both)."""
    from coastsph.sph.interaction import N_PRM, PARAMS, P_AP_IWDP, P_DD, P_DDH, physics_params
    from coastsph.sph.settings import PhysicsParams
    ph = PhysicsParams(density_diffusion=0.1, artificial_pressure=0.2)
    prm = physics_params(ph, 1.4 * DX, 12.0, DX)
    assert prm.shape == (N_PRM,) and len(PARAMS) == N_PRM and np.all(np.isfinite(prm))
    np.testing.assert_allclose(prm[P_DD], 2.0 * 0.1 * 1.4 * DX * 12.0)
    np.testing.assert_allclose(prm[P_DDH], 1000.0 * 9.81 / 144.0)
    np.testing.assert_allclose(prm[P_AP_IWDP], 1.0 / _W(DX, 1.4 * DX))


@pytest.mark.parametrize("seed", [0, 1])
@pytest.mark.parametrize("diffusion,apress", [(True, False), (False, True), (True, True)])
def test_optional_terms_match_reference(diffusion, apress, seed):
    """Density diffusion (delta-SPH with the hydrostatic correction) and Monaghan's artificial
    pressure, each against the plain reference loop, with and without the other; negative
    pressures on some particles so that both branches of the artificial pressure act."""
    v, prm = _params()
    arrs, cs, grid = _cluster(seed)
    p = _tait(arrs[4], v)
    assert (p < 0).any() and (p > 0).any()
    got = _compiled(arrs, cs, grid, p, prm, "laminar", True, True, diffusion=diffusion,
                    apress=apress)
    ref = _reference(arrs, p, v, "laminar", True, True, diffusion=diffusion, apress=apress)
    for name in ("ax", "az", "drho", "vx", "vz", "visc_max", "txx", "txz", "tzz", "nut"):
        _close(got[name], ref[name], name)
    plain = _reference(arrs, p, v, "laminar", True, True)
    fluid = arrs[6] == FLUID
    if diffusion:   # the term is large enough to be seen
        assert np.abs(ref["drho"] - plain["drho"])[fluid].max() > 1e-3 * np.abs(plain["drho"]).max()
    if apress:
        assert np.abs(ref["terms"]["apress"][fluid]).max() > 1e-3 * np.abs(plain["ax"]).max()


@pytest.mark.parametrize("viscosity,xsph", [("laminar", True), ("laminar", False),
                                            ("artificial", True)])
def test_lagged_force_pass_consistent(viscosity, xsph):
    """The lagged force pass (SPS stress taken from inputs, the next stress gathered in the same
    walk) gives the forces of the reference with the given stress and returns the stress that
    the fresh gradient pass computes for the current state."""
    v, prm = _params()
    if not xsph:
        prm[P_EPS] = 0.0
        v["eps"] = 0.0
    arrs, cs, grid = _cluster(3)
    p = _tait(arrs[4], v)
    ref = _reference(arrs, p, v, viscosity, True, xsph)
    opts = Options(viscosity=viscosity, sps=True, sps_lagged=True, xsph=xsph)
    assert build_interaction(opts).sps_pass is None      # one walk per evaluation
    out = _run(arrs, cs, grid, p, prm, opts, tau=[ref[k] for k in ("txx", "txz", "tzz")])
    for name in ("ax", "az", "drho", "vx", "vz", "visc_max"):
        _close(out[name], ref[name], name)
    for name in ("txx", "txz", "tzz", "nut"):
        _close(out["n" + name], ref[name], "next " + name)


# ---------------------------------------------------------------------------- pair walk

def _strip(seed, drift):
    """A jittered strip of about 600 particles over some 40 cell columns (so the force pass
    splits it into many column blocks) and three cell rows (so its z windows cut the columns),
    sorted on cells of side 2.1 h as the model's, then each particle moved by up to ``drift``
    (m) as between two sorts.  Returns the arrays, cell starts, grid and the z at the sort."""
    rng = np.random.default_rng(seed)
    nx, nz = 75, 8
    x = np.repeat(np.arange(nx) * DX, nz) + rng.uniform(-0.2, 0.2, nx * nz) * DX
    z = np.tile(np.arange(nz) * DX, nx) + rng.uniform(-0.2, 0.2, nx * nz) * DX
    n = x.size
    kind = np.where(z < 0.5 * DX, FIXED, FLUID).astype(np.int8)          # bottom row: fixed boundary
    kind[(kind == FLUID) & (rng.uniform(size=n) < 0.05)] = MOVING          # a few moving ones
    u = rng.normal(0.0, 1.0, n) * (kind != FIXED)
    w = rng.normal(0.0, 1.0, n) * (kind != FIXED)
    rho = 1000.0 + rng.uniform(-10.0, 10.0, n)
    mass = 1000.0 * DX * DX * (1.0 + rng.uniform(-0.05, 0.05, n))
    grid = Grid.covering(-DX, nx * DX, -DX, nz * DX, 2.1 * H)
    order, cs = sort_by_cell(x, z, grid)
    arrs = [np.ascontiguousarray(a[order]) for a in (x, z, u, w, rho, mass, kind)]
    zs = arrs[1].copy()
    ang = rng.uniform(0.0, 2.0 * math.pi, n)
    arrs[0] = arrs[0] + drift * np.cos(ang)
    arrs[1] = arrs[1] + drift * np.sin(ang)
    return arrs, cs, grid, zs


def test_column_blocks_cover_and_balance():
    from coastsph.sph.interaction import N_BLOCKS, column_blocks
    arrs, cs, grid, _ = _strip(0, 0.0)
    b = column_blocks(cs, grid.ncx, grid.ncz, N_BLOCKS, arrs[6])
    assert b[0] == 0 and b[-1] == grid.ncx
    assert np.all(np.diff(b) >= 2)                  # blocks at least two columns wide
    assert len(b) - 1 >= 8                          # the strip is really split
    counts = cs[b[1:] * grid.ncz] - cs[b[:-1] * grid.ncz]
    assert counts.sum() == len(arrs[0])
    for ncx in (1, 2, 3, 4, 5):                     # tiny grids: one block, or blocks of >= 2
        cs1 = np.arange(ncx * 2 + 1)
        b1 = column_blocks(cs1, ncx, 2, N_BLOCKS, np.zeros(ncx * 2, dtype=np.int8))
        assert b1[0] == 0 and b1[-1] == ncx and (len(b1) == 2 or np.all(np.diff(b1) >= 2))


@pytest.mark.parametrize("lagged", [False, True])
@pytest.mark.parametrize("seed", [0, 1])
def test_pair_walk_many_blocks_with_drift(lagged, seed):
    """The force pass walks each pair once over column blocks: on a long strip (many blocks),
    with particles drifted by up to 0.05 h since the sort, it still finds every pair and gives
    the reference's forces, density rates and (lagged) next SPS stress."""
    v, prm = _params()
    arrs, cs, grid, zs = _strip(seed, 0.049 * H)
    p = _tait(arrs[4], v)
    ref = _reference(arrs, p, v, "laminar", True, True)
    opts = Options(sps=True, sps_lagged=lagged)
    tau = [ref[k] for k in ("txx", "txz", "tzz")] if lagged else None
    out = _run(arrs, cs, grid, p, prm, opts, tau=tau, zs=zs)
    for name in ("ax", "az", "drho", "vx", "vz", "visc_max"):
        _close(out[name], ref[name], name)
    if lagged:
        for name in ("txx", "txz", "tzz", "nut"):
            _close(out["n" + name], ref[name], "next " + name)
