"""A solitary wave in a flat flume: h0 = 0.2 m, H0 = 0.07 m, piston with the paper's
Eq. 17-18, spacing 0.02 m (10 particles per depth, about 40 s a run).

Asserted (numbers printed with -s; the study behind the default kernel is
docs/validation/fidelity.md):
- the crest reaches 10 h0 from the paddle at the speed of Eq. 16 within 5 %;
- its height there is within 15 % of H0 (the first-order paddle makes it about 7 % high);
- at 20 h0 it keeps at least 90 % of its height at 10 h0 with the default h = 2.0 dx;
- with the former default h = 1.4 dx it does not (about 84 %): the kernel support is what
  keeps the height, see test_the_kernel_support_keeps_the_height;
- the profile at 10 h0 against Eq. 14 (crest aligned) has A_r within 0.25 of 1, P_d < 0.4 and
  r > 0.9.
"""

from pathlib import Path

import numpy as np
import pytest

from coastsph import load_case
from coastsph.app.runner import run_case
from coastsph.waves import agreement, solitary_celerity, solitary_profile

CASE = Path(__file__).parents[1] / "data" / "cases" / "solitary_flat.toml"
H0, h0 = 0.07, 0.2


def _run(*sets):
    r = run_case(load_case(CASE, list(sets)))
    ds = r.probes.dataset()
    return r, ds.time.values, ds["eta"].values


@pytest.fixture(scope="module")
def mls():
    return _run()


def _crest(t, e):
    k = int(np.argmax(e))
    return float(e[k]), float(t[k])


def test_crest_height_and_speed(mls):
    r, t, e = mls
    (h10, t10), (h20, t20) = _crest(t, e[:, 0]), _crest(t, e[:, 1])
    c = (4.0 - 2.0) / (t20 - t10)
    print(f"\nsolitary dx = 0.02: crest {h10:.4f} m at 10 h0 ({h10 / H0:.0%} of H0), {h20:.4f} m "
          f"at 20 h0 ({h20 / h10:.0%} of 10 h0); speed {c:.3f} m/s (Eq. 16: "
          f"{solitary_celerity(H0, h0):.3f})")
    assert c == pytest.approx(solitary_celerity(H0, h0), rel=0.05)
    assert abs(h10 - H0) < 0.15 * H0
    assert h20 >= 0.90 * h10


def test_profile_against_eq14(mls):
    r, t, e = mls
    h10, t10 = _crest(t, e[:, 0])
    win = (t > t10 - 1.0) & (t < t10 + 1.0)
    ana = solitary_profile(2.0, t[win] - t10, H0, h0, x0=2.0)
    a = agreement(t[win], e[win, 0], t[win], ana)
    print(f"\nprofile at 10 h0 vs Eq. 14: A_r = {a.A_r:.3f}, P_d = {a.P_d:.3f}, r = {a.correlation:.3f}")
    assert abs(a.A_r - 1.0) < 0.25 and a.P_d < 0.4 and a.correlation > 0.9


@pytest.mark.slow   # a second run (35 s): the former default's loss, against the default
def test_the_kernel_support_keeps_the_height(mls):
    """With the former default h = 1.4 dx (about 25 neighbours) the crest loses more than a
    tenth of its height between 10 and 20 h0; with the default 2.0 dx (about 50) it keeps it,
    and it is higher at 20 h0 than the 1.4 dx wave by more than 10 % of H0."""
    r1, t1, e1 = _run("physics.h_factor=1.4")
    h10, _ = _crest(t1, e1[:, 0])
    h20, _ = _crest(t1, e1[:, 1])
    d10, _ = _crest(mls[1], mls[2][:, 0])
    d20, _ = _crest(mls[1], mls[2][:, 1])
    print(f"\nh = 1.4 dx: {h10:.4f} -> {h20:.4f} m ({h20 / h10:.0%}); default: {d10:.4f} -> "
          f"{d20:.4f} m ({d20 / d10:.0%})")
    assert h20 < 0.90 * h10
    assert d20 >= 0.90 * d10
    assert d20 > h20 + 0.1 * H0
