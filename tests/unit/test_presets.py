"""``physics.preset``: the coastal default and the paper's set, and what a case may override."""

import tomllib
from importlib import resources

import pytest

from coastsph.case.load import builtin_cases, load_case, validate_case
from coastsph.sph.presets import PRESETS
from coastsph.sph.settings import PhysicsParams, TimeParams

BASE = {"spacing": 0.02, "flume": {"length": 6.0, "height": 0.5}, "water": {"level": 0.2},
        "wavemaker": {"wave": "solitary", "height": 0.05}}


def test_the_coastal_preset_is_the_defaults():
    ph, tm = PhysicsParams(), TimeParams()
    assert ph.preset == "coastal" and PRESETS["coastal"]["physics"] == {}
    assert (ph.boundary, ph.wall_pressure, ph.density_filter, ph.xsph_eps) == ("mdbc", "carried",
                                                                                 "none", 0.0)
    assert ph.density_diffusion == 0.1 and ph.shifting == "fickian" and ph.shifting_continuity
    assert ph.h_factor == 2.0 and tm.dt_mode == "adaptive" and tm.scheme == "predictor-corrector"
    assert validate_case(BASE).wavemaker.motion == "exact"


def test_the_paper_preset_is_the_papers_model():
    c = validate_case({**BASE, "physics": {"preset": "paper"}})
    ph, tm = c.physics, c.time
    assert (ph.h_factor, ph.boundary, ph.density_filter, ph.filter_every, ph.xsph_eps) == (
        1.3, "dbc", "mls", 30, 0.5)
    assert (ph.viscosity, ph.sps, ph.density_diffusion, ph.shifting) == ("laminar", True, 0.0,
                                                                          "none")
    assert (tm.scheme, tm.dt_mode, tm.dt) == ("predictor-corrector", "fixed", 5e-5)
    assert c.wavemaker.motion == "eq17-18"
    assert ph.boundary_layers == 3


def test_a_key_given_overrides_its_preset():
    c = validate_case({**BASE, "physics": {"preset": "paper", "h_factor": 2.0, "xsph_eps": 0.3},
                       "time": {"dt_mode": "adaptive"},
                       "wavemaker": {"wave": "solitary", "height": 0.05, "motion": "exact"}})
    assert (c.physics.h_factor, c.physics.xsph_eps, c.physics.boundary) == (2.0, 0.3, "dbc")
    assert c.time.dt_mode == "adaptive" and c.time.dt == 5e-5
    assert c.wavemaker.motion == "exact"
    c = load_case("dambreak", ["physics.preset=paper", "physics.boundary=mdbc"])
    assert (c.physics.boundary, c.physics.h_factor, c.time.dt_mode) == ("mdbc", 1.3, "fixed")
    c = validate_case({**BASE, "wavemaker": {"wave": "solitary", "height": 0.05,
                                             "motion": "eq17-18"}})
    assert c.wavemaker.motion == "eq17-18" and c.physics.preset == "coastal"


def test_an_unknown_preset_names_the_choices():
    from coastsph.config.errors import ConfigError
    with pytest.raises((ConfigError, ValueError), match="physics.preset.*'coastal'.*'paper'"):
        load_case("dambreak", ["physics.preset=fast"])


@pytest.mark.parametrize("name", builtin_cases())
def test_every_builtin_case_runs_the_default_with_no_physics_keys(name):
    text = resources.files("coastsph.cases").joinpath(f"{name}.toml").read_text()
    assert "physics" not in tomllib.loads(text)
    c = load_case(name)
    assert c.physics == PhysicsParams()
