"""The design answers of regular and solitary waves (coastsph.app.wave_answers) and the
end-of-run summary (coastsph.app.results), on made-up series whose answers are known: an
incident regular wave with a reflected one of known Kr at two gauges, a wall force of known
still-water load and per-wave peaks, a known volume over the crest each wave."""

import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from coastsph import load_case
from coastsph.app.results import result_lines, run_results, still_end
from coastsph.app.wave_answers import regular_record, wave_answers
from coastsph.design import goda_wall
from coastsph.waves import group_velocity, wavenumber

CASE = Path(__file__).parents[2] / "examples" / "vertical_wall_regular.toml"
DT = 0.01
H_INC, KR, T = 0.08, 0.6, 1.6
F0, PEAKS = 440.0, 60.0      # N/m: the still-water load and every wave's peak above it
V_WAVE = 3e-3                # m^3/m over the crest per wave


def made_up(case, overtop=True, end=40.0):
    t = np.arange(0.0, end, DT)
    xs = [3.5, 3.8, 5.5, 5.96]
    om = 2 * np.pi / T
    k = wavenumber(om, 0.4)
    on = t >= 5.0                               # nothing before the waves arrive
    eta = np.zeros((t.size, len(xs)))
    for j, x in enumerate(xs):
        eta[:, j] = on * 0.5 * H_INC * (np.cos(om * t - k * x) + KR * np.cos(om * t + k * x + 0.3))
    # one force peak of PEAKS per period after 8 s, on the still-water load, with noise
    ph = ((t - 8.0) / T) % 1.0
    fx = F0 + (t >= 8.0) * PEAKS * np.maximum(0.0, np.sin(2 * np.pi * ph)) ** 4
    fx += np.random.default_rng(1).normal(0.0, 2.0, t.size)
    V = np.zeros_like(t)
    if overtop:
        V = V_WAVE * np.clip(np.floor((t - 8.25) / T) + 1, 0, None) * (t >= 8.25)
    return xr.Dataset(
        {"eta": (("time", "surface_gauge"), eta),
         "overtopped_volume": (("time", "overtopping_section"), V[:, None]),
         "fx": (("time", "force_probe"), fx[:, None]),
         "moment": (("time", "force_probe"), 0.1 * fx[:, None])},
        coords={"time": t, "surface_gauge": ["WG1", "WG2", "toe", "wall_face"],
                "surface_gauge_x": ("surface_gauge", xs), "overtopping_section": ["crest"],
                "force_probe": ["F_wall"]})


@pytest.fixture(scope="module")
def case():
    return load_case(CASE)


@pytest.fixture(scope="module")
def answers(case, tmp_path_factory):
    ds = made_up(case)
    return wave_answers(case, ds, tmp_path_factory.mktemp("wa")), ds


def test_the_record_is_the_last_whole_periods_at_the_structure_and_says_why_when_short(case):
    t0, n, why = regular_record(case, np.arange(0.0, 40.0, DT))
    assert n == 5 and why == "" and math.isclose(t0, 39.99 - 5 * T)
    t0, n, why = regular_record(case, np.arange(0.0, 14.0, DT))
    assert n < 5 and "validation.periods = 5 asks for 5" in why and "ramp" in why


def test_the_incident_height_is_separated_and_shoaled_to_the_toe(answers):
    (lines, a), _ = answers
    sh = math.sqrt(group_velocity(T, 0.4) / group_velocity(T, 0.3))
    assert a["incident"]["Kr"] == pytest.approx(KR, abs=0.02)
    assert a["incident"]["H_separated"] == pytest.approx(H_INC, rel=0.02)
    assert a["incident"]["H_toe"] == pytest.approx(H_INC * sh, rel=0.02)


def test_discharge_per_wave_and_resolution_in_litres(answers, case):
    (lines, a), _ = answers
    o = a["overtopping"]["crest"]
    rec = a["record_end_s"] - a["record_start_s"]
    assert o["per_wave"] == pytest.approx(V_WAVE, rel=0.05)
    assert o["q"] == pytest.approx(V_WAVE / T, rel=0.05)
    assert o["q_resolution"] == pytest.approx(case.spacing ** 2 / rec)
    text = "\n".join(lines)
    assert "l/s per m" in text and "one particle over the record" in text
    assert "EurOtop (2018) does not apply to regular waves" in text and "sqrt(2) H" in text


def test_force_above_the_still_water_load_per_wave_beside_goda_with_the_runs_density(answers, case):
    (lines, a), _ = answers
    f = a["force"]["F_wall"]
    assert f["still"] == pytest.approx(F0, abs=1.0)
    assert f["per_wave_mean"] == pytest.approx(PEAKS, rel=0.15)    # each peak carries the noise
    assert f["waves"] == 5
    assert f["noise"] == pytest.approx(2.0, rel=0.25)
    g = a["goda"]
    assert g["rho"] == case.physics.rho0 == 1000.0
    ref = goda_wall(a["incident"]["H_toe"], T, 0.3, 0.08, depth_5h=g["hb"], rho=1000.0)
    assert g["force"] == pytest.approx(ref.force)
    assert "Goda (2000)" in "\n".join(lines)


def test_no_water_over_the_crest_is_below_resolution_and_the_high_surface_is_named(case, tmp_path):
    ds = made_up(case, overtop=False)
    ds["eta"][:, 3] = ds["eta"][:, 3] * 2.5           # the surface at the wall above the crest
    lines, a = wave_answers(case, ds, tmp_path)
    text = "\n".join(lines)
    assert "below what the particles resolve" in text
    assert "yet no water crossed" in text and "wall_face" in text


def test_a_solitary_wave_says_why_goda_and_eurotop_do_not_apply(tmp_path):
    text = CASE.read_text().replace('wave = "regular"\nheight = 0.08\nperiod = 1.6',
                                    'wave = "solitary"\nheight = 0.08')
    assert 'wave = "solitary"' in text
    (tmp_path / "sol.toml").write_text(text)
    c = load_case(tmp_path / "sol.toml")
    ds = made_up(c)
    lines, a = wave_answers(c, ds, tmp_path)
    text = "\n".join(lines)
    assert "a solitary wave has no period, so it does not apply" in text
    assert "a solitary wave is one wave, so it does not apply" in text
    assert a["waves"] == 1 and a["overtopping"]["crest"]["volume"] > 0


def test_the_summary_gives_heights_discharge_and_the_force_above_still_water(case):
    ds = made_up(case)
    r = run_results(case, ds)
    assert r["record"]["still_water_until_s"] == pytest.approx(still_end(case))
    f = r["force"]["F_wall"]
    assert f["still"] == pytest.approx(F0, abs=1.0)
    assert f["peak_above_still"] == pytest.approx(f["peak"] - f["still"])
    k = wavenumber(2 * np.pi / T, 0.4)
    local = H_INC * abs(1 + KR * np.exp(1j * (2 * k * 3.5 + 0.3)))    # the partial standing wave
    assert r["surface"]["WG1"]["H"] == pytest.approx(local, rel=0.03)
    q = r["overtopping"]["crest"]
    assert q["q_l_per_s_per_m"] == pytest.approx(1000 * V_WAVE / T, rel=0.15)
    text = "\n".join(result_lines(r))
    assert "F_wall (force): peak horizontal force fx" in text and "above the still-water load" in text
    assert "crest (overtopping)" in text and "l/s per m" in text


def test_the_crest_level_is_the_bed_at_the_toe_plus_the_crest_height(case):
    from coastsph.app.report import crest_level
    assert crest_level(case) == pytest.approx(0.1 + 0.38)          # the toe on the 1:20 beach
    assert crest_level(load_case(CASE, ["design.crest=0.5"])) == 0.5
