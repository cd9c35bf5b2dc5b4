"""Hostile input (issue 7): a fuzzed case loader that never raises anything but ConfigError, a
100 MB file, and no eval / pickle / shell in the code."""

import re
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from coastsph.case.load import apply_override, load_case, validate_case
from coastsph.config.errors import ConfigError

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


# --- pathological files and overrides: each used to end in a traceback ---------------------------

BASE = """
name = "bad"
spacing = 0.02
end_time = 0.1
[flume]
length = 2.0
height = 0.6
[water]
level = 0.3
[[probes]]
type = "surface"
name = "g"
x = 1.0
"""


def _one_line_config_error(fn, *args, match=None):
    with pytest.raises(ConfigError) as ei:
        fn(*args)
    msg = str(ei.value)
    assert msg and "\n" not in msg and "\r" not in msg, msg
    if match is not None:
        assert re.search(match, msg), msg
    return msg


@pytest.mark.parametrize("text", [
    "a = " + "[" * 100_000 + "]" * 100_000,                      # RecursionError in tomllib
    "a = " + "{b = " * 100_000 + "1" + "}" * 100_000,
    BASE.replace("spacing = 0.02", "spacing = " + "[" * 5000 + "]" * 5000),
], ids=["arrays", "inline-tables", "arrays-in-a-key"])
def test_deeply_nested_toml_is_a_config_error(tmp_path, text):
    f = tmp_path / "deep.toml"
    f.write_text(text)
    _one_line_config_error(load_case, f, match=r"deep\.toml.*nested too deeply")


def test_a_5000_digit_integer_is_a_config_error(tmp_path):
    f = tmp_path / "big.toml"                                   # ValueError (int max str digits)
    f.write_text(BASE.replace("spacing = 0.02", "spacing = " + "1" * 5000))
    _one_line_config_error(load_case, f, match=r"big\.toml")


def test_an_integer_beyond_64_bits_is_refused():
    # TOML integers are 64-bit; a larger one used to pass and break later (repr, tomli_w, numba)
    _one_line_config_error(validate_case, {"physics": {"filter_every": 10 ** 30}},
                           match=r"physics\.filter_every.*64-bit")
    _one_line_config_error(validate_case, {"spacing": 10 ** 5000}, match=r"^spacing")


@pytest.mark.parametrize("key", ["a\nb", "\ud800", "ok\x00"], ids=["newline", "surrogate", "nul"])
def test_odd_keys_are_named_on_one_line(key):
    msg = _one_line_config_error(validate_case, {"water": {key: 1}})
    assert msg.startswith("water.") and repr(key)[1:-1] in msg, msg


def test_a_newline_in_a_key_or_tag_of_a_file_stays_on_one_line(tmp_path):
    f = tmp_path / "c.toml"
    f.write_text(BASE + '"a\\nb" = 1\n')
    _one_line_config_error(load_case, f, match=r"a\\nb: unknown key")
    f.write_text(BASE.replace('type = "surface"', 'type = "a\\nb"'))
    _one_line_config_error(load_case, f, match=r"probes\.0: type 'a\\nb'")


def test_a_non_text_key_is_named():
    _one_line_config_error(validate_case, {"flume": {1: 2}}, match=r"^flume\.1")


def test_an_overflowing_geometry_names_a_key(tmp_path):
    f = tmp_path / "c.toml"                                     # OverflowError in dx ** 2
    f.write_text(BASE.replace("length = 2.0", "length = 1e300").replace("height = 0.6", "height = 1e300")
                 .replace("spacing = 0.02", "spacing = 1e200").replace("level = 0.3", "level = 1e299")
                 .replace("x = 1.0", "x = 1e200"))
    _one_line_config_error(load_case, f, match=r"^spacing = 1e\+200")


def test_an_unusable_data_path_is_a_config_error(tmp_path):
    f = tmp_path / "c.toml"                                     # OSError: file name too long
    f.write_text(BASE + 'data = "' + "a" * 300 + '"\n')
    _one_line_config_error(load_case, f, match=r"^probes\.0\.data")


def test_a_data_path_through_a_symlink_loop_is_a_config_error(tmp_path):
    (tmp_path / "loop").symlink_to("loop")                      # RuntimeError in Path.resolve
    f = tmp_path / "c.toml"
    f.write_text(BASE + 'data = "loop/x.txt"\n')
    _one_line_config_error(load_case, f, match=r"^probes\.0\.data")


def test_a_folder_or_an_unusable_name_as_the_case_is_a_config_error(tmp_path):
    _one_line_config_error(load_case, tmp_path, match="a folder")
    _one_line_config_error(load_case, tmp_path / ("a" * 5000 + ".toml"))    # ENAMETOOLONG
    _one_line_config_error(load_case, str(tmp_path / "a\x00.toml"))


@pytest.mark.parametrize("exc", [FileNotFoundError(2, "No such file or directory"),
                                 PermissionError(13, "Permission denied"), IsADirectoryError(21, "x"),
                                 MemoryError()], ids=["vanished", "denied", "dir", "memory"])
def test_a_file_that_cannot_be_read_is_a_config_error(tmp_path, monkeypatch, exc):
    import builtins
    f = tmp_path / "c.toml"
    f.write_text(BASE)
    real = builtins.open

    def fake(p, *a, **k):
        if str(p) == str(f):
            raise exc
        return real(p, *a, **k)
    monkeypatch.setattr(builtins, "open", fake)
    monkeypatch.setattr(Path, "read_bytes", lambda self: fake(self).read())
    monkeypatch.setattr(Path, "read_text", lambda self, *a, **k: fake(self).read())
    _one_line_config_error(load_case, f, match=r"c\.toml")


def test_a_memory_error_while_parsing_is_a_config_error(tmp_path, monkeypatch):
    import tomllib

    real = tomllib.loads

    def boom(text):
        if text == BASE:
            raise MemoryError
        return real(text)
    f = tmp_path / "c.toml"
    f.write_text(BASE)
    monkeypatch.setattr(tomllib, "loads", boom)
    _one_line_config_error(load_case, f, match=r"c\.toml")


SETS = ["probes.²=1", "probes.².x=1", "probes." + "9" * 5000 + ".x=1", "probes.0.x=" + "1" * 5000,
        "spacing=" + "[" * 100_000, "spacing=" + "[" * 100_000 + "]" * 100_000,
        "probes.0=" + "{a=" * 5000 + "1" + "}" * 5000, "\ud800=1", "water.\ud800=1", "a\nb=1",
        "probes.0=3", "name.x=1", "probes.0.x.y=1", "water.level=\ud800"]


@pytest.mark.parametrize("s", SETS, ids=[f"set{i:02d}" for i in range(len(SETS))])
def test_pathological_overrides_are_config_errors(tmp_path, s):
    f = tmp_path / "c.toml"
    f.write_text(BASE)
    _one_line_config_error(load_case, f, [s])


@pytest.mark.parametrize("v", ["a=" + "[" * 100_000, "a=" + "1" * 5000, "a=1:2:" + "9" * 5000],
                         ids=["nested", "digits", "count"])
def test_pathological_vary_values_are_config_errors(v):
    from coastsph.app.sweep import parse_vary
    _one_line_config_error(parse_vary, v)


@settings(max_examples=300, deadline=None)
@given(st.text(max_size=40), st.text(max_size=40))
def test_fuzzed_overrides_raise_only_config_errors(key, value):
    import tomllib
    data = tomllib.loads(BASE)
    try:
        apply_override(data, f"{key}={value}")
        validate_case(data)
    except ConfigError as e:
        assert "\n" not in str(e)


def test_the_cli_turns_a_pathological_file_into_one_line_and_exit_2(tmp_path):
    from typer.testing import CliRunner
    from coastsph.app.cli import app
    f = tmp_path / "deep.toml"
    f.write_text("a = " + "[" * 100_000 + "]" * 100_000)
    for args in (["show", str(f)], ["run", str(f), "--out", str(tmp_path / "o"), "--no-progress"],
                 ["show", "dambreak", "--set", "spacing=" + "[" * 100_000]):
        r = CliRunner().invoke(app, args)
        assert r.exit_code == 2, (args[:2], r.output[-300:])
        lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
        assert len(lines) == 1 and lines[0].startswith("coastsph: error: "), r.stderr[-300:]
    assert not (tmp_path / "o").exists()
