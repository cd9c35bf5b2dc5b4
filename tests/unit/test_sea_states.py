"""Design sea states: spectra, irregular waves from a seed, NewWave focused groups."""

import math

import numpy as np
import pytest

from coastsph.case.load import validate_case
from coastsph.config.errors import ConfigError
from coastsph.wavemakers import (FocusedConfig, FocusedPaddle, IrregularConfig, IrregularPaddle,
                                 PaddleSite, make_wavemaker)
from coastsph.waves import spectrum, wavenumber
from coastsph.waves.spectra import (components, expected_max_crest, jonswap, newwave_amplitudes,
                                    pierson_moskowitz, spectral_moment)

BASE = {"spacing": 0.02, "flume": {"length": 12.0, "height": 0.8}, "water": {"level": 0.4}}


def test_jonswap_level_peak_and_shape():
    f = np.linspace(0.05, 10.0, 40001)
    for gamma in (1.0, 3.3, 7.0):
        S = jonswap(f, 0.12, 1.6, gamma)
        assert 4.0 * math.sqrt(spectral_moment(f, S, 0)) == pytest.approx(0.12, rel=2e-3)
        assert f[np.argmax(S)] == pytest.approx(1 / 1.6, rel=1e-3)
    # the peak enhancement sharpens the peak; gamma = 1 is Pierson-Moskowitz
    s1, s33 = jonswap(f, 0.12, 1.6, 1.0), jonswap(f, 0.12, 1.6, 3.3)
    assert s33.max() > 1.5 * s1.max()
    assert np.allclose(pierson_moskowitz(f, 0.12, 1.6), s1)


def test_components_carry_the_target_m0_exactly():
    f, a, df = components("jonswap", 0.1, 1.5, 3.3, 0.5 / 1.5, 3.0 / 1.5, 150)
    assert len(f) == 150 and df == pytest.approx(2.5 / 1.5 / 150)
    assert 4.0 * math.sqrt(np.sum(a ** 2) / 2.0) == pytest.approx(0.1, rel=1e-12)
    assert np.all(a > 0) and np.allclose(np.diff(f), df)
    assert np.allclose(f / df, np.round(f / df))        # whole multiples: repeats after 1/df
    assert f[0] == pytest.approx(0.5 / 1.5, abs=df) and f[-1] == pytest.approx(2.0, abs=df)


def test_irregular_sea_meets_its_target_spectrum_and_is_reproducible():
    site = PaddleSite(depth=0.4, level=0.4, spacing=0.02, x_face=0.2)
    cfg = IrregularConfig(hm0=0.06, tp=1.4, seed=7)
    m = make_wavemaker(cfg, site)
    assert isinstance(m, IrregularPaddle)
    t = np.arange(0.0, m.repeat_period, 0.02)
    eta = m.target_series(t)
    sp = spectrum(t, eta, nperseg=t.size // 8)
    assert sp.Hm0 == pytest.approx(0.06, rel=0.05)        # the 5 %
    assert sp.Tp == pytest.approx(1.4, rel=0.05)
    # the same seed, the same sea; another seed, another sea of the same spectrum
    again = make_wavemaker(cfg, site)
    other = make_wavemaker(cfg.model_copy(update={"seed": 8}), site)
    assert [again.motion(s) for s in (3.0, 7.5)] == [m.motion(s) for s in (3.0, 7.5)]
    assert other.motion(7.5) != m.motion(7.5)
    assert np.allclose(other.amps, m.amps)


def test_irregular_paddle_motion_velocity_and_excursion():
    m = IrregularPaddle(hm0=0.05, tp=1.2, depth=0.3, ramp_time=2.4, n_components=80)
    # velocity is the derivative of the displacement, ramp included
    for t in (0.7, 1.9, 5.3, 11.1):
        x1, _ = m.motion(t - 1e-6)
        x2, _ = m.motion(t + 1e-6)
        assert m.motion(t)[1] == pytest.approx((x2 - x1) / 2e-6, rel=1e-5, abs=1e-9)
    # each component's stroke is its amplitude over its own piston transfer function
    kh = np.asarray(wavenumber(m.omegas, 0.3)) * 0.3
    tf = 2 * (np.cosh(2 * kh) - 1) / (np.sinh(2 * kh) + 2 * kh)
    assert np.allclose(m.strokes, m.amps / tf)
    t = np.arange(0.0, m.repeat_period, 0.003)
    x = np.array([m.motion(s)[0] for s in t])
    assert np.abs(x).max() <= m.max_excursion
    assert -x.min() <= m.max_backward_excursion and m.max_excursion < 1.02 * np.abs(x).max()
    assert m.motion(0.0) == (0.0, 0.0) and m.target_elevation(-1.0) == 0.0


def test_focused_group_comes_into_focus_at_its_place_and_time():
    site = PaddleSite(depth=0.4, level=0.4, spacing=0.02, x_face=0.3)
    cfg = FocusedConfig(hm0=0.05, tp=1.3, focus_x=6.0, focus_time=14.0)
    m = make_wavemaker(cfg, site)
    assert isinstance(m, FocusedPaddle)
    crest = expected_max_crest(0.05, 1000.0)
    assert crest == pytest.approx(0.05 / 4 * math.sqrt(2 * math.log(1000)))
    assert m.crest == pytest.approx(crest) and np.sum(m.amps) == pytest.approx(crest)
    t = np.arange(8.0, 20.0, 0.005)
    eta = m.linear_elevation(6.0, t)
    assert eta.max() == pytest.approx(crest, rel=1e-9)
    assert t[np.argmax(eta)] == pytest.approx(14.0, abs=0.005)
    # away from the focus the group is spread out: lower crests (0.74 of it at the paddle)
    t_all = np.arange(0.0, 30.0, 0.005)
    for x in (0.3, 2.0, 4.5):
        assert m.linear_elevation(x, t_all).max() < 0.9 * crest
    assert m.linear_elevation(0.3, t_all).max() < 0.8 * crest
    # at the paddle the target is the group's linear elevation there (after the ramp)
    tt = np.arange(4.0, 12.0, 0.01)
    assert np.allclose(m.target_series(tt), m.linear_elevation(0.3, tt), atol=1e-12)
    # a given crest overrides the storm
    m2 = make_wavemaker(cfg.model_copy(update={"crest": 0.03}), site)
    assert np.sum(m2.amps) == pytest.approx(0.03)
    f, a, _ = newwave_amplitudes("jonswap", 0.03, 1.3, 3.3, 0.5 / 1.3, 3 / 1.3, 200)
    assert np.allclose(m2.amps, a)


@pytest.mark.parametrize("wm, msg", [
    ({"wave": "irregular", "tp": 1.2}, "wavemaker: hm0: irregular waves need the significant height"),
    ({"wave": "irregular", "hm0": 0.05}, "wavemaker: tp: irregular waves need the peak period"),
    ({"wave": "irregular", "hm0": 0.05, "tp": 1.2, "f_min": 2.0, "f_max": 1.5}, "f_max = 1.5: must exceed"),
    ({"wave": "irregular", "hm0": 0.05, "tp": 1.2, "spectrum": "bretschneider"}, "wavemaker.spectrum"),
    ({"wave": "irregular", "hm0": 0.5, "tp": 1.2}, "wavemaker.hm0 = 0.5 m is not smaller"),
    ({"wave": "irregular", "hm0": 0.2, "tp": 0.6}, "steeper than the Miche limit"),
    ({"wave": "irregular", "hm0": 0.05, "tp": 1.2, "gamma": 0.5}, "wavemaker.gamma"),
    ({"wave": "focused", "hm0": 0.05, "tp": 1.2, "focus_time": 10.0}, "focus_x"),
    ({"wave": "focused", "hm0": 0.05, "tp": 1.2, "focus_x": 5.0}, "focus_time"),
    ({"wave": "focused", "hm0": 0.05, "tp": 1.2, "focus_x": 5.0, "focus_time": 9.0, "seed": 3},
     "wavemaker.seed: unknown key"),
])
def test_sea_state_errors_name_the_key(wm, msg):
    with pytest.raises(ConfigError, match=msg):
        validate_case({**BASE, "wavemaker": wm})


def test_sea_state_case_tables_validate_and_absorb():
    c = validate_case({**BASE, "wavemaker": {"wave": "irregular", "hm0": 0.05, "tp": 1.2,
                                             "spectrum": "pierson-moskowitz", "seed": 3,
                                             "active_absorption": True}})
    assert type(c.wavemaker) is IrregularConfig and c.wavemaker.seed == 3
    c = validate_case({**BASE, "wavemaker": {"wave": "focused", "hm0": 0.05, "tp": 1.2,
                                             "focus_x": 5.0, "focus_time": 9.0}})
    assert type(c.wavemaker) is FocusedConfig
    assert c.wavemaker.crest_amplitude() == pytest.approx(expected_max_crest(0.05, 1000.0))


def test_paddle_correction_scales_the_components_it_covers():
    site = PaddleSite(depth=0.4, level=0.4, spacing=0.02, x_face=0.2)
    plain = make_wavemaker(IrregularConfig(hm0=0.06, tp=1.4, seed=7), site)
    fc = [[0.5, 1.2], [1.0, 1.6]]
    fixed = make_wavemaker(IrregularConfig(hm0=0.06, tp=1.4, seed=7, correction=fc), site)
    factor = np.interp(plain.freqs, [0.5, 1.0], [1.2, 1.6])   # constant beyond the ends
    assert np.allclose(fixed.amps, plain.amps * factor)
    assert np.allclose(fixed.strokes, plain.strokes * factor)
    assert fixed.phases.tolist() == plain.phases.tolist()
    t = np.arange(3.0, 9.0, 0.5)
    assert not np.allclose(fixed.target_series(t), plain.target_series(t))
    with pytest.raises(ValueError, match="increasing"):
        IrregularConfig(hm0=0.06, tp=1.4, correction=[[1.0, 1.2], [0.5, 1.2]])
    with pytest.raises(ValueError, match="0.2-5"):
        IrregularConfig(hm0=0.06, tp=1.4, correction=[[1.0, 9.0]])


def test_spectral_density_by_name():
    from coastsph.waves.spectra import density
    f = np.linspace(0.3, 3.0, 50)
    assert np.allclose(density("jonswap", f, 0.1, 1.5, 2.0), jonswap(f, 0.1, 1.5, 2.0))
    assert np.allclose(density("pierson-moskowitz", f, 0.1, 1.5, 7.0), jonswap(f, 0.1, 1.5, 1.0))
    with pytest.raises(ValueError, match="spectrum = 'bretschneider'"):
        density("bretschneider", f, 0.1, 1.5)
