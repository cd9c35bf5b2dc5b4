"""Warnings before a run (coastsph.case.advice and the probes' advise) and the cost estimate
(coastsph.app.estimate), on the user's vertical wall of examples/."""

import json
import math
from pathlib import Path

import pytest

from coastsph import load_case
from coastsph.app import estimate as est
from coastsph.case.advice import advise, level_spacings
from coastsph.case.build import build

CASE = Path(__file__).parents[2] / "examples" / "vertical_wall_regular.toml"


def warnings_of(*sets):
    return advise(build(load_case(CASE, list(sets)), settle=False))


@pytest.fixture(scope="module")
def coarse():
    """The case as first written by the user: spacing 0.03 m, the section in the water, a
    run-up gauge over the vertical face."""
    return warnings_of("spacing=0.03", "probes.4.x=5.9",
                       'probes.2={type = "runup", name = "R", x0 = 5.8, x1 = 6.1}')


def test_few_particles_per_wave_height_is_named_with_the_spacing_that_gives_five(coarse):
    w = [x for x in coarse if x.startswith("wavemaker.height")]
    assert len(w) == 1 and "2.7 particle spacings" in w[0] and "spacing <= 0.016 m" in w[0]
    assert not [x for x in warnings_of("spacing=0.016") if x.startswith("wavemaker.height")]


def test_the_level_moved_by_the_lattice_names_the_freeboard_change_and_better_spacings(coarse):
    w = [x for x in coarse if x.startswith("water.level")]
    assert len(w) == 1
    assert "as 0.39 m" in w[0] and "grows from 0.08 to 0.09 m (+13 %)" in w[0]   # 12.5 %
    assert "spacing = 0.03077 m or 0.02857 m keeps the level" in w[0]
    for s in level_spacings(0.40, 0.0, 0.03):
        assert abs(0.40 / s - round(0.40 / s)) < 1e-9            # whole rows to the level
    assert not [x for x in warnings_of() if x.startswith("water.level")]    # 0.02: 20 rows


def test_a_section_in_the_water_and_a_runup_gauge_on_a_vertical_face_are_named(coarse):
    sec = [x for x in coarse if x.startswith("probes.4.x")]
    assert len(sec) == 1 and "stands in the still water" in sec[0]
    ru = [x for x in coarse if x.startswith("probes.2 ")]
    assert len(ru) == 1 and "vertical wall" in ru[0] and "surface gauge" in ru[0]
    fine = warnings_of()
    assert not [x for x in fine if x.startswith("probes.")]      # the case as committed


def test_the_dynamic_boundary_names_probes_it_keeps_dry_and_sheets_it_stops():
    w = warnings_of('physics.boundary="dbc"',
                    'probes.6={type = "velocity", name = "v_wall", x = 5.99, z = 0.2}',
                    "probes.3.x=5.99")
    assert any(x.startswith("probes.6 ('v_wall', velocity)") and "closer than h" in x for x in w)
    assert any(x.startswith("probes.4 ('crest', overtopping)") and "'dbc'" in x for x in w)
    assert any(x.startswith("probes.3 ('wall_face', surface)") for x in w)


def test_the_estimate_counts_steps_from_the_acoustic_step_and_learns_the_machine(tmp_path,
                                                                                 monkeypatch):
    monkeypatch.setenv("COASTSPH_CACHE_DIR", str(tmp_path))
    b = build(load_case(CASE), settle=False)
    e = est.estimate(b, threads=2)
    m = b.model
    assert e.particles == m.n
    assert e.dt == pytest.approx(0.2 * m.h / m.c0)
    assert e.steps == pytest.approx(1.05 * 14.0 / e.dt, rel=1e-3)
    assert "no run recorded" in e.how
    est.record_rate("mdbc", 2.0, 2, 1.0e6, 500, 7000)              # too short: not kept
    est.record_rate("mdbc", 2.0, 2, 1.0e5, 5000, 1000)             # too small: not kept
    assert not (tmp_path / "throughput.json").exists()
    for r in (1.0e6, 2.0e6, 3.0e6):
        est.record_rate("mdbc", 2.0, 2, r, 5000, 7000)
    e2 = est.estimate(b, threads=2)
    assert e2.rate == 2.0e6 and "median of 3" in e2.how
    assert json.loads((tmp_path / "throughput.json").read_text())["mdbc/h2/2"] == [1e6, 2e6, 3e6]
    f = est.estimate(build(load_case(CASE, ['time.dt_mode="fixed"', "time.dt=1e-4"]), settle=False), 2)
    assert f.steps == 140000 and f.dt == 1e-4


def test_the_sound_speed_the_flow_allows():
    # Monaghan's two limits: 10 times the largest speed, and 10 sqrt(g h0)
    from coastsph.app.runner import FlowWatch
    w = FlowWatch()
    w.vmax = 0.5
    s = w.summary(16 * math.sqrt(9.81 * 0.3), 0.3)
    assert s["sound_speed_factor_allowed"] == 10.0
    w.vmax = 3.0
    s = w.summary(16 * math.sqrt(9.81 * 0.3), 0.3)
    assert s["sound_speed_factor_allowed"] == pytest.approx(30.0 / math.sqrt(9.81 * 0.3))
    assert "sound_speed_factor_allowed" not in w.summary(20.0)
