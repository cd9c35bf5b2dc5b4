"""The wall-pressure impact table of validate (coastsph.app.validate.impact) on series with known
peak, plateau and noise, and the Buchner dam-break case's set-up."""

import math

import numpy as np
import pytest

from coastsph import load_case
from coastsph.app.validate import impact

H, G, RHO = 0.6, 9.81, 1000.0
T = math.sqrt(H / G)
P = RHO * G * H


def _series(noise=0.0, seed=0):
    t = np.arange(0.0, 2.0, 0.0005)
    tp = 2.5 * T
    # an impact at tp on a plateau of 0.4, and a later, higher second impact that is not it
    p = 0.4 * P * (t > tp - 0.01) + 0.5 * P * np.exp(-((t - tp) / 0.004) ** 2) \
        + 0.8 * P * np.exp(-((t - 6.0 * T) / 0.01) ** 2)
    rng = np.random.default_rng(seed)
    wet = t > tp - 0.01                 # a dry transducer reads 0 before the water arrives
    return t, p + noise * P * rng.standard_normal(t.size) * wet, tp


def test_peak_time_and_plateau_are_recovered():
    t, p, tp = _series()
    r = impact(t, p, H, RHO, G)
    assert r["arrival"] == pytest.approx(tp / T - 0.01 / T, abs=0.002)
    assert r["peak"] == pytest.approx(0.9, abs=0.01)
    assert r["peak_time"] == pytest.approx(tp / T, abs=0.001)
    assert r["plateau"] == pytest.approx(0.4, abs=1e-6)
    assert r["noise"] < 0.02      # the second impact's own shape, smoothed over 5 ms


def test_a_series_that_never_arrives_reads_zero():
    t = np.arange(0.0, 1.0, 0.001)
    r = impact(t, np.zeros_like(t), H)
    assert r["peak"] == 0.0 and np.isnan(r["peak_time"])


def test_noise_is_the_high_frequency_part():
    t, p, _ = _series(noise=0.05, seed=1)
    r = impact(t, p, H, RHO, G)
    # white noise of 0.05 rho g H minus its 10-sample running mean keeps sqrt(1 - 1/10) of it
    assert r["noise"] == pytest.approx(0.05 * math.sqrt(0.9), rel=0.1)
    assert r["plateau"] == pytest.approx(0.4, abs=0.01)


def test_buchner_case_puts_the_transducers_on_the_right_wall():
    case = load_case("buchner_2002_dambreak")
    probes = {p.name: p for p in case.probes}
    assert probes["P1"].x == case.flume.length == 3.22
    assert probes["P1"].sensor_size == 0.09
    assert probes["P1"].z == pytest.approx(0.16 - 0.045)
    assert probes["P2"].z == pytest.approx(0.584 - 0.045)
    d = np.loadtxt(probes["P1"].data)
    assert d[:, 1].max() == pytest.approx(0.86 * RHO * G * H, rel=0.05)   # Buchner's P1 peak
    assert case.validation.reference_height == 0.6
