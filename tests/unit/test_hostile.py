"""Hostile input (issue 7): a fuzzed case loader that never raises anything but ConfigError, a
100 MB file, and no eval / pickle / shell in the code."""

import re
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from coastsph.casefile import load_case, validate_case
from coastsph.errors import ConfigError

SRC = Path(__file__).parents[2] / "src" / "coastsph"

KEYS = ["name", "spacing", "end_time", "flume", "length", "height", "water", "level", "blocks",
        "x0", "x1", "z0", "z1", "structures", "type", "toe", "crest_height", "crest_width",
        "seaward_slope", "landward_slope", "points", "probes", "x", "z", "physics", "time", "dt",
        "wavemaker", "wave", "period", "output", "every", "bathymetry", "seawall", "polygon",
        "surface", "force", "structure", "damping", "rate", "h_factor", "viscosity"]
scalars = st.one_of(st.none(), st.booleans(), st.integers(-10**20, 10**20),
                    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=20),
                    st.sampled_from(["seawall", "breakwater", "polygon", "surface", "piston",
                                     "solitary", "regular", "mls", "laminar", "fixed"]))
values = st.recursive(scalars, lambda inner: st.one_of(
    st.lists(inner, max_size=5), st.dictionaries(st.sampled_from(KEYS), inner, max_size=6)),
    max_leaves=25)
cases = st.dictionaries(st.sampled_from(KEYS), values, max_size=10)


@settings(max_examples=600, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(cases)
def test_fuzzed_case_tables_raise_only_config_errors(data):
    try:
        validate_case(data)
    except ConfigError as e:
        assert str(e) and "\n" not in str(e)


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=300))
def test_fuzzed_case_files_raise_only_config_errors(tmp_path_factory, text):
    f = tmp_path_factory.mktemp("fz") / "c.toml"
    f.write_bytes(text.encode("utf-8", errors="replace"))
    try:
        load_case(f)
    except ConfigError as e:
        assert "\n" not in str(e)


def test_a_100_mb_case_file_is_refused_without_reading_it(tmp_path):
    f = tmp_path / "huge.toml"
    with open(f, "wb") as fh:
        fh.write(b'name = "')
        fh.seek(100 * 1024 * 1024)
        fh.write(b'"\n')
    with pytest.raises(ConfigError, match="more than 1000000"):
        load_case(f)


def test_no_eval_pickle_or_shell_in_the_code():
    bad = re.compile(r"\beval\(|\bexec\(|\bpickle\b|shell\s*=\s*True|os\.system\(|allow_pickle\s*=\s*True")
    hits = [f"{p.name}: {ln.strip()}" for p in SRC.rglob("*.py")
            for ln in p.read_text().splitlines() if bad.search(ln)]
    assert hits == []
