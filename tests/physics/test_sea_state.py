"""An irregular sea (JONSWAP, Hm0 = 0.04 m, Tp = 1.2 s, 30 components) in a flat flume 0.3 m
deep, at a coarse 0.03 m (ten particles per depth; about two minutes).  Over one repeat of the
signal (14.4 s after the 2.4 s ramp) the gauges' Hm0, Tp and Tm-1,0 are compared with the
target.  Asserted, with what this resolution reaches (printed with -s; the target is 5 % on
Hm0 and Tp): the peak period within 5 % (measured: exact, 1.200 s at both gauges), Tm-1,0
within 10 % (1.142 and 1.131 against 1.092 s), Hm0 within 20 % (measured 92 % and 83 % at 1.2
and 2.4 m): at ten particles per depth the waves lose height on their way, the short ones
more, as regular waves do (tests/physics/test_regular_waves.py).  The paddle's calibration
on this run (coastsph calibrate) asks for more in every band the gauge measured.

The run takes about two minutes, so the module is in the ``slow`` tier (``pytest -m slow``); the
default tier runs the irregular paddle through tests/integration/test_resume.py (a second-order
sea with absorption, resumed bit for bit) and the spectral analysis on made-up series
(tests/unit/test_sea_states.py, test_design_report.py)."""

from pathlib import Path

import numpy as np
import pytest

from coastsph import load_case
from coastsph.app.runner import run_case
from coastsph.waves import spectrum
from coastsph.waves.spectra import components

CASE = Path(__file__).parents[1] / "data" / "cases" / "irregular_flat.toml"

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def sea_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("sea")
    r = run_case(load_case(CASE), out)
    return r, out


@pytest.fixture(scope="module")
def sea(sea_run):
    ds = sea_run[0].probes.dataset()
    names = list(ds["surface_gauge"].values)
    return ds.time.values, ds["eta"].values, names


def test_gauges_see_the_target_spectrum(sea):
    t, e, names = sea
    w = (t >= 2.4) & (t < 2.4 + 14.4)
    f, a, _ = components("jonswap", 0.04, 1.2, 3.3, 0.5 / 1.2, 3.0 / 1.2, 30)
    target_tm10 = float(np.sum(a ** 2 / f) / np.sum(a ** 2))
    for g in ("G1", "G2"):
        sp = spectrum(t[w], e[w, names.index(g)])
        print(f"\n{g}: Hm0 = {sp.Hm0:.4f} m ({sp.Hm0 / 0.04:.0%} of 0.04), Tp = {sp.Tp:.3f} s, "
              f"Tm-1,0 = {sp.Tm10:.3f} s (target {target_tm10:.3f})")
        assert sp.Tp == pytest.approx(1.2, rel=0.05)
        assert sp.Tm10 == pytest.approx(target_tm10, rel=0.10)
        assert sp.Hm0 == pytest.approx(0.04, rel=0.20)


def test_calibration_asks_for_the_height_the_flume_lost(sea_run):
    from coastsph.wavemakers.calibration import paddle_correction
    r, out = sea_run
    case = load_case(out / "case.toml", trusted=True)
    pairs, rows = paddle_correction(case, r.probes.dataset(), "G1", bands=6, start=2.4)
    print("\ncorrection at G1:", pairs)
    measured = [r_ for r_ in rows if r_["measured_band"]]
    assert len(measured) >= 4
    assert all(1.0 < r_["factor"] <= 2.0 for r_ in measured if r_["measured"] < 0.9 * r_["target"])
    # the factor restores each band's energy: sqrt(target / measured) where not clipped
    for r_ in measured:
        assert r_["factor"] == pytest.approx(min(2.0, max(0.5, (r_["target"] / r_["measured"]) ** 0.5)))
    f = [p[0] for p in pairs]
    assert f == sorted(f) and f[0] > 0.5 / 1.2 - 1e-9 and f[-1] < 3.0 / 1.2


def test_report_gives_the_sea_state_of_the_run(sea, sea_run):
    """``coastsph report RUN_DIR`` on the run: the design answers' sea-state table, its numbers
    (design.json) those of the gauges' own records over the report's record."""
    import json

    from typer.testing import CliRunner

    from coastsph.app.cli import app
    from coastsph.app.report import _band_of, record_window
    from coastsph.waves import sea_state
    t, e, names = sea
    out = sea_run[1]
    r = CliRunner().invoke(app, ["report", str(out), "--set", "design.start=4.0"])
    assert r.exit_code == 0, r.output
    md = (out / "report" / "report.md").read_text()
    assert md.startswith("# Report: irregular_flat") and "## Design answers" in md
    assert "| G1 | 1.200 |" in md and "no manual predictions" in md
    got = json.loads((out / "report" / "design.json").read_text())
    case = load_case(out / "case.toml", ["design.start=4.0"], trusted=True)
    t0, t1, _ = record_window(case, t)
    assert (t0, t1) == (4.0, pytest.approx(t[-1]))
    w = t >= t0 - 1e-9
    for j, g in enumerate(names):
        st = sea_state(t[w], e[w, j], band=_band_of(case.wavemaker))   # the generated band
        assert got["gauges"][g]["Hm0"] == pytest.approx(st.Hm0, rel=1e-9)
        assert got["gauges"][g]["waves"] == st.waves
    # the report changes design.* and validation.* keys only
    r = CliRunner().invoke(app, ["report", str(out), "--set", "spacing=0.01"])
    assert r.exit_code == 2 and "design.* and validation.*" in r.output
