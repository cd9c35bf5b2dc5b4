"""Second-order sea states (Schaffer 1996): the bound waves against
Stokes and Longuet-Higgins & Stewart, the paddle against Madsen (1971) and mass conservation in
the long-wave limit, and the second-order paddle of the irregular and focused makers."""

import math

import numpy as np
import pytest

from coastsph.case.load import validate_case
from coastsph.config.errors import ConfigError
from coastsph.wavemakers import IrregularConfig, PaddleSite, make_wavemaker, ramp
from coastsph.waves import wavenumber
from coastsph.waves.second_order import pair_transfer, second_order_series, transfer_matrices
from coastsph.waves.theory import piston_transfer, stokes2_elevation

G = 9.81
BASE = {"name": "t", "spacing": 0.05, "end_time": 1.0, "flume": {"length": 6.0, "height": 0.6},
        "water": {"level": 0.3}}


@pytest.mark.parametrize("period", [0.8, 1.5, 3.0])
def test_one_component_is_stokes_second_order_wave(period):
    h, H = 0.3, 0.04
    w = 2 * math.pi / period
    eta, _ = pair_transfer(w, w, h, G)
    # stokes2 - its first harmonic, at the crest phase: the second harmonic's amplitude
    a2 = float(stokes2_elevation(0.0, 0.0, H, period, h, g=G)) - H / 2
    assert abs(eta.imag) < 1e-12
    assert eta.real * (H / 2) ** 2 == pytest.approx(a2, rel=1e-10)


@pytest.mark.parametrize("kh", [0.3, 0.8, 1.5])
def test_narrow_group_set_down_is_longuet_higgins_stewart(kh):
    h = 0.3
    k0 = kh / h
    w0 = math.sqrt(G * k0 * math.tanh(kh))
    w = np.array([w0 * (1 - 5e-4), w0 * (1 + 5e-4)])
    _, _, em, _ = transfer_matrices(w, h, G)
    n = 0.5 * (1 + 2 * kh / math.sinh(2 * kh))
    cg = n * w0 / k0
    # eta_low = -g (2 n - 1/2) / (g h - cg^2) a1 a2 cos(dtheta)  (radiation stress, LH&S 1962)
    assert 2 * em[0, 1].real == pytest.approx(-G * (2 * n - 0.5) / (G * h - cg ** 2), rel=2e-3)
    # one coefficient per pair: the matrix is Hermitian
    assert em[1, 0] == pytest.approx(np.conj(em[0, 1]))


def test_regular_paddle_tends_to_madsen_in_shallow_water():
    h = 0.3
    for period, tol in ((4.0, 0.005), (8.0, 0.001)):
        w = 2 * math.pi / period
        kh = float(wavenumber(w, h, G)) * h
        _, X = pair_transfer(w, w, h, G)
        H = 0.02
        madsen = H ** 2 / (32 * h) * (3 * math.cosh(kh) / math.sinh(kh) ** 3
                                      - 2 / piston_transfer(kh))
        # X = (a / c) sin(wt) at first order; Madsen's S2/2 sin(2 w t) = Re[-i S2/2 e^{2iwt}]
        assert abs(X.real) < 1e-3 * abs(X)
        assert -X.imag * (H / 2) ** 2 == pytest.approx(madsen, rel=tol)


@pytest.mark.parametrize("h, T, modes, tol", [(0.3, 1.5, 10, 1e-3), (0.3, 1.0, 10, 4e-3),
                                              (0.1, 6.0, 10, 2e-3), (0.3, 1.5, 0, None)])
def test_subharmonic_paddle_carries_the_bound_long_wave_flux(h, T, modes, tol):
    # h dX2/dt = c_g eta_bound in the narrow-band limit: the paddle supplies the volume flux of
    # the set-down that travels with the group (mass conservation).  It holds with the
    # evanescent modes; the progressive modes alone miss it by 9 % at kh = 0.8.
    w0 = 2 * math.pi / T
    w = np.array([w0 * (1 - 5e-4), w0 * (1 + 5e-4)])
    mats = transfer_matrices(w, h, G, modes=modes)
    t = np.linspace(0.0, T, 401)[:-1]
    a = np.array([0.002, 0.002])
    eta, _, dx = second_order_series(t, w, a, np.zeros(2), mats)
    k0 = float(wavenumber(w0, h, G))
    cg = 0.5 * (1 + 2 * k0 * h / math.sinh(2 * k0 * h)) * w0 / k0
    # averaged over a carrier period only the difference-frequency part is left
    if tol is None:
        assert abs(h * dx.mean() / (cg * eta.mean()) - 1.0) > 0.05
    else:
        assert h * dx.mean() == pytest.approx(cg * eta.mean(), rel=tol)
    assert eta.mean() < 0 and dx.mean() < 0     # set-down and return flow under the group


def _site():
    return PaddleSite(depth=0.3, level=0.3, spacing=0.02, x_face=0.2)


def test_second_order_paddle_adds_the_interpolated_correction_with_the_ramp_squared():
    cfg = IrregularConfig(hm0=0.05, tp=1.2, seed=4, components=60)
    first = make_wavemaker(cfg, _site())
    second = make_wavemaker(cfg.model_copy(update={"order": 2}), _site())
    assert first._mats is None and second._mats is not None
    mats = second._mats
    t = np.array([0.31, 1.7, 4.05, 9.9, 23.456])
    e2, x2, dx2 = second_order_series(t, second.omegas, second.amps, second.phases, mats)
    x2 = x2 - second._x2_0
    for i, tt in enumerate(t):
        r = ramp(tt, 2.4)[0]
        x1, u1 = first.motion(tt)
        x, u = second.motion(tt)
        # the table's cubic Hermite reads the exact series to well inside 1e-4 of its range
        scale = np.abs(x2).max()
        e, xi, ui = second.second_order(tt)
        assert xi == pytest.approx(x2[i], abs=1e-4 * scale)
        assert ui == pytest.approx(dx2[i], abs=2e-3 * np.abs(dx2).max())
        assert e == pytest.approx(e2[i], abs=1e-2 * np.abs(e2).max())   # linear: 0.5 %
        assert x == pytest.approx(x1 + r * r * xi, abs=1e-12)
        assert second.target_elevation(tt) == pytest.approx(
            first.target_elevation(tt) + r * r * e, abs=1e-12)
        if tt > 2.4:
            assert u == pytest.approx(u1 + ui, abs=1e-12)
    # the velocity is the derivative of the displacement (ramp and table included)
    for tt in (1.3, 6.01, 15.5):
        xa, _ = second.motion(tt - 1e-6)
        xb, _ = second.motion(tt + 1e-6)
        assert second.motion(tt)[1] == pytest.approx((xb - xa) / 2e-6, rel=1e-4, abs=1e-8)
    # blocks depend only on their index: a fresh maker read out of order gives the same bits
    again = make_wavemaker(cfg.model_copy(update={"order": 2}), _site())
    again.motion(30.0)
    assert again.motion(9.9) == second.motion(9.9)
    # the excursion bounds cover the corrected motion
    ts = np.arange(0.0, 40.0, 0.01)
    xs = np.array([second.motion(s)[0] for s in ts])
    assert np.abs(xs).max() <= second.max_excursion
    assert -xs.min() <= second.max_backward_excursion
    # the vectorised target carries the bound waves too
    tt = np.array([3.0, 7.5, 12.25])
    assert np.allclose(second.target_series(tt), [second.target_elevation(v) for v in tt],
                       atol=1e-2 * np.abs(e2).max())


def test_the_subharmonic_cutoff_leaves_out_the_slow_pairs():
    w = 2 * math.pi * np.array([0.5, 0.52, 0.6, 0.9])
    _, _, em, xm = transfer_matrices(w, 0.3, G, min_difference=0.05)
    df = np.abs(w[:, None] - w[None, :]) / (2 * math.pi)
    assert np.all(em[df < 0.05] == 0) and np.all(xm[df < 0.05] == 0)
    assert np.all(em[df >= 0.05] != 0)


@pytest.mark.parametrize("extra, msg", [
    ({"type": "flap", "order": 2}, "order = 2: the second-order correction is for a piston"),
    ({"order": 3}, "wavemaker.order"),
    ({"order": 2, "subharmonic_cutoff": 1.5}, "wavemaker.subharmonic_cutoff"),
])
def test_second_order_keys_are_checked(extra, msg):
    with pytest.raises(ConfigError, match=msg):
        validate_case({**BASE, "wavemaker": {"wave": "irregular", "hm0": 0.04, "tp": 1.2,
                                             **extra}})


def test_bichromatic_group_at_second_order():
    from coastsph.wavemakers.bichromatic import BichromaticPaddle
    first = BichromaticPaddle((0.04, 0.03), (1.6, 1.2), 0.3)
    second = BichromaticPaddle((0.04, 0.03), (1.6, 1.2), 0.3, order=2)
    p = second.second
    assert np.allclose(p.freqs, [1 / 1.6, 1 / 1.2]) and np.allclose(p.amps, [0.02, 0.015])
    for t in (0.5, 3.3, 9.7):
        # the first-order part is the plain group's; the rest is the second-order motion
        r = ramp(t - 0.0, first.ramp_time)[0]
        e2, x2, _ = p.second_order(t)
        assert second.motion(t)[0] == pytest.approx(first.motion(t)[0] + r * r * x2, abs=1e-12)
        assert second.target_elevation(t) == pytest.approx(first.target_elevation(t) + r * r * e2,
                                                           abs=1e-12)
    # the group's long wave is a set-down under its crest: the bound elevation at the time the
    # two components are in phase (t = 0 of the signal, a multiple of the group period) is below
    # zero once the sum harmonics are averaged out over a carrier period
    tg = 1.6 * 1.2 / 0.4
    tt = np.linspace(3 * tg - 0.7, 3 * tg + 0.7, 141)
    e = np.array([p.second_order(v)[0] for v in tt])
    assert e.mean() < -0.5 * abs(2 * p._mats[2][0, 1].real * 0.02 * 0.015)
    with pytest.raises(ConfigError, match="order = 2: the second-order correction is for a piston"):
        validate_case({**BASE, "wavemaker": {"wave": "bichromatic", "type": "flap",
                                             "heights": [0.03, 0.02], "periods": [1.6, 1.2],
                                             "order": 2}})



def test_evanescent_modes_solve_their_dispersion_relation_and_fill_the_piston_profile():
    from coastsph.waves.second_order import evanescent_wavenumbers, first_order_modes
    h, w = 0.3, 2 * math.pi / 1.2
    kap = evanescent_wavenumbers(w, h, 8, G)
    assert np.allclose(w ** 2, -G * kap * np.tan(kap * h), rtol=1e-10)
    j = np.arange(1, 9)
    assert np.all((kap * h > (j - 0.5) * math.pi) & (kap * h < j * math.pi))
    # the modes' horizontal velocity at the paddle adds up to the piston's uniform velocity
    k, phi, X = first_order_modes([w], h, 200, G)
    z = np.linspace(-0.95 * h, -0.05 * h, 7)
    u = sum((-1j * k[0, j]) * phi[0, j] * np.cosh(k[0, j] * (z + h)) / np.cosh(k[0, j] * h)
            for j in range(201))
    assert np.allclose(u, 1j * w * X[0], rtol=2e-2)
