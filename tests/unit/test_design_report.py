"""The design answers of a sea-state report (coastsph.app.report), on made-up series whose
answers are known: an incident JONSWAP sea with a reflected one of known Kr, overtopping events
of known volumes, run-up and force peaks drawn from a Rayleigh distribution."""

import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from coastsph import load_case
from coastsph.design import goda_wall, overtopping_volumes, runup_smooth_slope
from coastsph.app.report import (design_answers, exceedance_level, one_in_n_maximum,
                                 overtopping_events, up_crossings, wave_peaks)
from coastsph.waves import wavenumber
from coastsph.waves.spectra import components

CASE = Path(__file__).parents[1] / "data" / "cases" / "design_wall.toml"
DT = 0.02


def waves_of(t, starts, periods, peaks, trough):
    """One wave per window: a crest of the given peak in its first half, a trough of depth
    ``trough`` in its second, 0 outside the windows."""
    y = np.zeros_like(t)
    for a, T, p in zip(starts, periods, peaks):
        m = (t >= a) & (t < a + T)
        s = np.sin(2 * np.pi * (t[m] - a) / T)
        y[m] = np.where(s > 0, p * s, trough * s)
    return y


@pytest.fixture(scope="module")
def made_up():
    rng = np.random.default_rng(3)
    t = np.arange(0.0, 300.0, DT)
    f, a, _ = components("jonswap", 0.06, 1.5, 3.3, 0.5 / 1.5, 3.0 / 1.5, 300)
    ph_i = rng.uniform(0, 2 * np.pi, f.size)
    ph_r = rng.uniform(0, 2 * np.pi, f.size)
    k = wavenumber(2 * np.pi * f, 0.3)
    xs = [2.0, 2.25, 2.6]
    eta = np.zeros((t.size, 3))
    for j, x in enumerate(xs):
        eta[:, j] = (np.cos(np.outer(t, 2 * np.pi * f) - k * x + ph_i) @ a
                     + 0.3 * np.cos(np.outer(t, 2 * np.pi * f) + k * x + ph_r) @ a)
    # one overtopping event, of a known volume, every 6 s after 10 s, on a jittering record
    ev_t = np.arange(12.0, 298.0, 6.0)
    ev_v = rng.uniform(2e-4, 8e-4, ev_t.size)   # each above the floor of 1/4 particle
    V = np.zeros_like(t)
    for tt, v in zip(ev_t, ev_v):
        V += v * np.clip((t - tt) / 0.3, 0.0, 1.0)
    V += rng.normal(0.0, 2e-7, t.size)
    # wave-by-wave run-up and force peaks, Rayleigh-distributed, one per wave of the toe gauge
    # S3, 0.4 s after it
    ups = up_crossings(t, eta[:, 2])
    ups = ups[ups >= 5.0]
    starts = ups[:-1] + 0.4
    periods = np.diff(ups)
    ru = rng.rayleigh(0.02, starts.size)
    fp = rng.rayleigh(50.0, starts.size)
    R = waves_of(t, starts, periods, ru, 0.02)
    fx = 440.0 + waves_of(t, starts, periods, fp, 40.0)
    ds = xr.Dataset(
        {"eta": (("time", "surface_gauge"), eta),
         "overtopped_volume": (("time", "overtopping_section"), V[:, None]),
         "runup": (("time", "runup_gauge"), R[:, None]),
         "fx": (("time", "force_probe"), fx[:, None]),
         "moment": (("time", "force_probe"), 0.1 * fx[:, None])},
        coords={"time": t, "surface_gauge": ["S1", "S2", "S3"],
                "surface_gauge_x": ("surface_gauge", xs), "overtopping_section": ["Q"],
                "runup_gauge": ["R"], "force_probe": ["F"]})
    w = t >= 10.0
    truth = {"q": float(ev_v[ev_t < t[-1] - 0.3].sum() / (t[-1] - 10.0)), "events": int(ev_t.size),
             "q_se": float(math.sqrt((ev_v ** 2).sum()) / (t[-1] - 10.0)),
             "largest_event": float(ev_v.max()),
             "runup_peaks": ru[starts >= 10.0], "force_peaks": fp[starts >= 10.0],
             "lag": 0.4}
    del w
    return ds, truth


@pytest.fixture(scope="module")
def answers(made_up, tmp_path_factory):
    ds, _ = made_up
    out = tmp_path_factory.mktemp("design")
    lines, a = design_answers(load_case(CASE), ds, out)
    return lines, a, out


def test_incident_sea_and_reflection_are_separated(answers):
    _, a, _ = answers
    assert a["incident"]["Hm0"] == pytest.approx(0.06, rel=0.05)
    assert a["incident"]["Kr"] == pytest.approx(0.3, abs=0.05)
    assert a["incident"]["Tp"] == pytest.approx(1.5, rel=0.08)
    # the total sea at a gauge carries the reflected energy too: sqrt(1 + 0.3^2) = 1.044
    assert a["gauges"]["S1"]["Hm0"] > a["incident"]["Hm0"]


def test_mean_discharge_events_and_sampling_error(answers, made_up):
    _, a, _ = answers
    _, truth = made_up
    ov = a["overtopping"]
    assert ov["q"] == pytest.approx(truth["q"], rel=0.01)
    assert ov["events"] == truth["events"]
    assert ov["q_se"] == pytest.approx(truth["q_se"], rel=0.02)
    # a vertical wall: EurOtop Eq. 7.1, with its band around the value
    assert ov["eurotop_low"] < ov["eurotop"] < ov["eurotop_high"]


def test_runup_two_percent_level(answers, made_up):
    _, a, _ = answers
    _, truth = made_up
    r2 = a["runup"]["R2"]
    p = truth["runup_peaks"]
    assert np.percentile(p, 96.5) <= r2 <= np.percentile(p, 99.5)


def test_force_peaks_their_one_in_250_and_goda(answers, made_up):
    lines, a, out = answers
    _, truth = made_up
    F = a["force"]
    assert F["static"] == pytest.approx(440.0, rel=1e-6)
    assert F["peak"] == pytest.approx(truth["force_peaks"].max(), rel=1e-3)
    # one peak per wave of the toe gauge, found 0.4 s after it (the lag of best correlation);
    # every wave but the first and the last, which the record cuts
    assert F["lag_s"] == pytest.approx(truth["lag"], abs=0.06)
    assert truth["force_peaks"].size - 2 <= F["peaks"] <= truth["force_peaks"].size
    # fewer than 250 waves: the Weibull extrapolation, against a Monte-Carlo 1/250 of the
    # Rayleigh distribution the peaks were drawn from
    assert F["method"].startswith("Weibull")
    big = np.sort(np.random.default_rng(0).rayleigh(50.0, 2_500_000))[::-1]
    assert F["F1_250"] == pytest.approx(big[: big.size // 250].mean(), rel=0.15)
    g = goda_wall(1.8 * a["incident"]["Hm0"], a["goda"]["period"], 0.3, 0.08, rho=1000.0)
    assert a["goda"]["force"] == pytest.approx(g.force)
    # a plain wall on the bed: Takahashi's coefficient is about zero and does not replace a2
    assert abs(a["goda"]["alpha_impulsive"]) < 0.01 and a["goda"]["alpha2"] == 0.0
    assert any("a* = max(a2, aI) = 0.000" in line for line in lines)
    # the wall is vertical: no EurOtop run-up to set beside the gauge's
    assert any("a vertical face has none" in line for line in lines)
    assert any("Goda (2000)" in ln for ln in lines)
    assert (out / "design_series.png").is_file() and (out / "design_spectra.png").is_file()


def test_a_runup_gauge_that_never_sees_water_above_still_water_says_so(made_up, tmp_path):
    ds, _ = made_up
    low = ds.assign(runup=ds["runup"] * 0.0 - 0.2)
    lines, a = design_answers(load_case(CASE), low, tmp_path)
    assert a["runup"]["max"] == pytest.approx(-0.2)
    assert any("never saw water above the still-water level" in line for line in lines)


def test_wave_peaks_ignore_noise_within_a_wave():
    t = np.arange(0.0, 20.0, 0.01)
    y = np.sin(2 * np.pi * t / 2.0) + 0.05 * np.sin(2 * np.pi * t / 0.03)
    assert wave_peaks(t, y).size == 9
    assert wave_peaks(t, y, min_period=1.0).size == 9
    assert wave_peaks(t, y, hysteresis=0.0).size > 9


def test_one_in_n_counts_when_the_record_is_long_enough():
    p = np.arange(1.0, 501.0)
    v, how = one_in_n_maximum(p, 250)
    assert how == "empirical" and v == pytest.approx(499.5)


def test_exceedance_level_counts_waves_without_a_peak():
    peaks = np.arange(1.0, 51.0)          # 50 peaks in 100 waves: 2 % are the highest 2
    assert exceedance_level(peaks, 100) == pytest.approx(49.0)
    assert exceedance_level(peaks, 50) == pytest.approx(50.0)


def test_events_are_separated_by_gaps_and_floored():
    t = np.arange(0.0, 10.0, 0.1)
    V = np.where(t > 2.0, 1.0, 0.0) + np.where(t > 2.15, 0.5, 0.0) + np.where(t > 7.0, 1e-6, 0.0)
    ev = overtopping_events(t, V, gap=0.5, floor=1e-3)
    assert len(ev) == 1 and ev[0][2] == pytest.approx(1.5)


def test_eurotop_individual_volumes_keep_the_mean():
    ru = runup_smooth_slope(0.06, 1.36, 1 / 3).value
    d = overtopping_volumes(5e-4, 0.06, 1.36, 0.08, ru, 1000)
    # the Weibull mean times the overtopping waves is the discharge times the duration
    assert d.a * math.gamma(1 + 1 / d.b) * d.n_ov == pytest.approx(5e-4 * 1000 * 1.36 / 1.1)
    # at Rc = Ru2%, 2 % of the waves overtop
    assert overtopping_volumes(5e-4, 0.06, 1.36, ru, ru, 1000).p_ov == pytest.approx(0.02)
    assert overtopping_volumes(5e-4, 0.06, 1.36, 0.08, ru, 10000).v_max > d.v_max > 0


def test_a_focused_group_is_one_event_beside_the_storms_largest(made_up, tmp_path):
    ds, truth = made_up
    case = load_case(CASE, ["wavemaker.wave='focused'", "wavemaker.focus_x=4.2",
                            "wavemaker.focus_time=20.0", "design.slope=3.0"])
    lines, a = design_answers(case, ds, tmp_path)
    text = "\n".join(lines)
    assert "The focused group at the gauges" in text and "Sea state at the gauges" not in text
    assert a["gauges"]["S1"]["crest"] == pytest.approx(float(ds["eta"].values[ds.time.values >= 10, 0].max()))
    # the whole record after design.start is the event; against the target sea's extremes
    assert a["overtopping"]["largest_event"] == pytest.approx(truth["largest_event"], rel=0.01)
    assert a["overtopping"]["eurotop_vmax"] > 0 and "largest individual volume" in text
    assert a["runup"]["eurotop_largest"] > runup_smooth_slope(0.06, 1.3, 1 / 3).value * 0.5


def test_sweep_tabulates_q_against_eurotop(made_up, tmp_path):
    """A sweep's members that are sea states on a structure: q, its error and EurOtop's beside
    each other in sweep.nc, sweep_overtopping.md and the figure."""
    import json
    import shutil

    from coastsph.app.sweep import add_design_answers
    ds, truth = made_up
    folders = []
    for i in range(2):
        f = tmp_path / f"member_{i:03d}"
        f.mkdir()
        shutil.copy(CASE, f / "case.toml")
        ds.to_netcdf(f / "probes.nc")
        (f / "summary.json").write_text(json.dumps({"stop_reason": "stop_time"}))
        folders.append(f)
    sweep = xr.Dataset(coords={"wavemaker.hm0": [0.05, 0.06]})
    sweep["status"] = (("wavemaker.hm0",), np.array(["done", "failed"], dtype=object))
    assert add_design_answers(sweep, folders, ["done", "failed"], tmp_path)
    assert float(sweep["q"].values[0]) == pytest.approx(truth["q"], rel=0.01)
    assert np.isnan(sweep["q"].values[1])            # a failed member has no answers
    assert float(sweep["q_eurotop_low"][0]) < float(sweep["q_eurotop"][0]) < float(sweep["q_eurotop_high"][0])
    md = (tmp_path / "sweep_overtopping.md").read_text()
    assert "| member_000 |" in md and "not run" in md
    assert (tmp_path / "sweep_overtopping.png").stat().st_size > 1000


def test_the_run_up_band_is_shown_where_eurotop_gives_one():
    from coastsph.app.report import _band
    surging = runup_smooth_slope(0.0625, 1.316, 1 / 3)       # xi = 2.4: Eq. 5.2's maximum
    assert surging.low == surging.high and "no band given" in _band(surging)
    breaking = runup_smooth_slope(0.08, 1.0, 1 / 6)           # xi = 0.74: Eq. 5.1
    assert breaking.low < breaking.value < breaking.high
    assert f"({breaking.low:.3g}-{breaking.high:.3g})" in _band(breaking)


def test_no_event_is_no_verdict_where_the_band_is_below_what_the_particles_resolve(made_up,
                                                                                  tmp_path):
    ds, _ = made_up
    dry = ds.assign(overtopped_volume=ds["overtopped_volume"] * 0.0)
    (tmp_path / "long").mkdir()
    (tmp_path / "short").mkdir()
    # a 290 s record resolves 0.002 l/s per m, below EurOtop's band for this wall: a verdict
    lines, a = design_answers(load_case(CASE), dry, tmp_path / "long")
    ov = a["overtopping"]
    assert ov["q"] == 0.0 and not ov["unresolved"] and not ov["inside_band"]
    assert any("outside the manual's 90 % band" in line for line in lines)
    # a 30 s record resolves only 0.02 l/s per m, above the band's lower edge: no verdict
    lines, a = design_answers(load_case(CASE, ["design.end=40"]), dry, tmp_path / "short")
    ov = a["overtopping"]
    assert ov["unresolved"] and ov["q_resolution"] > ov["eurotop_low"]
    assert any("no verdict" in line for line in lines)
