"""Dam-break surge front against laboratory data.

Tolerance and why: the experimental fronts (Koshizuka & Oka 1996; Martin & Moyce 1952) start
late because the gate takes a finite time to lift, while the simulation releases the column
instantly; every WCSPH code shows its front ahead of these data by about 0.1-0.3 L at a given
time (see e.g. the DualSPHysics and PySPH dam-break comparisons).  We therefore assert
(1) the RMS front error against the data, without any shift, is below 0.35 L;
(2) after fitting a single release delay (0 <= delay <= 0.1 s) the RMS error is below 0.06 L,
i.e. the front *shape in time* (acceleration and speed) matches the data;
(3) MLS on and off give fronts within 0.05 L of each other;
(4) the Verlet integrator (time.scheme = "verlet") meets (1) and (2) and stays within 0.02 L of
the predictor-corrector.
The measured values are printed (run with -s) and reported in docs/validation.md.

These runs use dx = 0.04 m (25 particles across the column) to stay quick, with
h = 1.4 dx: the default h = 2.0 dx would make the kernel support 2h = 0.16 m, a sixth of the
column, which rounds the front at this spacing (rms after the delay 0.067 L, and MLS on/off
0.14 L apart at the far wall).  The default kernel's front is checked at dx = 0.02 m in
docs/validation/fidelity.md (0.042 m after the delay, the same as 1.4 dx).
"""

from pathlib import Path

import numpy as np
import pytest

from coastsph import load_case
from coastsph.app.runner import run_case

DATA = Path(__file__).parents[1] / "data" / "dam_break"
G = 9.81
L = 1.0


def _ko_si():
    return np.loadtxt(DATA / "dualsphysics_EXP_X-DamTipPosition_Koshizuka_Oka1996.txt", skiprows=2)


def _mm():
    d = np.loadtxt(DATA / "pysph_martin_moyce_n2_2_a2.25in.txt")
    return np.c_[d[:, 0] / np.sqrt(2 * G / L), d[:, 1] * L]


def _rms(front, data, delay=0.0, xmax=3.8):
    sel = (data[:, 1] < xmax) & (data[:, 0] - delay > 0.0) & (data[:, 0] - delay <= front[-1, 0])
    sim = np.interp(data[sel, 0] - delay, front[:, 0], front[:, 1])
    return float(np.sqrt(np.mean((sim - data[sel, 1]) ** 2))) / L


def _best_delay(front, data):
    delays = np.linspace(0.0, 0.1, 101)
    errs = [_rms(front, data, d) for d in delays]
    k = int(np.argmin(errs))
    return delays[k], errs[k]


@pytest.fixture(scope="module")
def fronts():
    out = {}
    for key, phys in (("mls", ['physics.density_filter="mls"']),
                      ("none", ['physics.density_filter="none"']),
                      ("fresh_sps", ['physics.density_filter="mls"', "physics.sps_lagged=false"]),
                      ("verlet", ['physics.density_filter="mls"', 'time.scheme="verlet"'])):
        case = load_case("dambreak", ["spacing=0.04", "physics.h_factor=1.4", "end_time=0.7",
                                      "output.probes={every=0.01}", "output.images={}",
                                      "output.vtk={}"] + phys)
        out[key] = run_case(case).probes.series("front")
    return out


@pytest.mark.parametrize("filt", ["mls", "none", "verlet"])
@pytest.mark.parametrize("dataset", ["koshizuka_oka", "martin_moyce"])
def test_front_against_data(fronts, filt, dataset):
    data = _ko_si() if dataset == "koshizuka_oka" else _mm()
    front = fronts[filt]
    rms = _rms(front, data)
    delay, rms_shift = _best_delay(front, data)
    print(f"\n{dataset} filter={filt}: RMS {rms:.3f} L unshifted; delay {delay:.3f} s -> RMS {rms_shift:.3f} L")
    assert rms < 0.35
    assert rms_shift < 0.06


def test_mls_does_not_change_the_front(fronts):
    a, b = fronts["mls"], fronts["none"]
    n = min(len(a), len(b))
    assert np.max(np.abs(a[:n, 1] - b[:n, 1])) < 0.05 * L + 1e-12


def test_lagged_sps_gradient_matches_a_fresh_gradient_pass(fronts):
    a, b = fronts["mls"], fronts["fresh_sps"]
    n = min(len(a), len(b))
    assert np.max(np.abs(a[:n, 1] - b[:n, 1])) < 0.02 * L


def test_verlet_gives_the_predictor_correctors_front(fronts):
    # one force evaluation a step instead of two, at the same dt criteria
    a, b = fronts["mls"], fronts["verlet"]
    n = min(len(a), len(b))
    assert n > 50
    assert np.max(np.abs(a[:n, 1] - b[:n, 1])) < 0.02 * L
