"""Case files (issue 3): loading, overrides, the resolved case, and a table of malformed files
each of which must give exit code 2, one line naming the key, and no output folder."""

from pathlib import Path

import pytest
from typer.testing import CliRunner

from coastsph.case.load import apply_override, builtin_cases, case_to_toml, load_case, parse_value
from coastsph.app.cli import app
from coastsph.config.errors import ConfigError

BASE = """
name = "bad"
spacing = 0.02
end_time = 0.1
[flume]
length = 2.0
height = 0.6
[water]
level = 0.3
"""

SEAWALL = """
[[structures]]
type = "seawall"
name = "wall"
toe = 1.0
crest_height = 0.4
crest_width = 0.05
seaward_slope = 1.0
landward_slope = 1.0
"""

# (file text, text the one-line message must contain)
MALFORMED = [
    ("spacing = = 0.02", "TOML syntax error"),
    ("spacng = 0.01\n" + BASE, "spacng: unknown key (did you mean 'spacing'?)"),
    (BASE.replace("spacing = 0.02", 'spacing = "fine"'), "spacing = 'fine'"),
    (BASE.replace("spacing = 0.02", "spacing = 0"), "spacing = 0"),
    (BASE.replace("spacing = 0.02", "spacing = -0.01"), "spacing = -0.01"),
    (BASE.replace("spacing = 0.02", "spacing = nan"), "spacing = nan"),
    (BASE.replace("spacing = 0.02", "spacing = inf"), "spacing = inf"),
    (BASE.replace("spacing = 0.02", "spacing = 1e300"), "spacing = 1e+300"),
    (BASE.replace("spacing = 0.02", "spacing = 0.0001"), "more than 2e7"),
    (BASE.replace("end_time = 0.1", "end_time = 0"), "end_time = 0"),
    (BASE.replace("length = 2.0", "length = -2.0"), "flume.length = -2.0"),
    (BASE.replace("height = 0.6", "height = 0"), "flume.height = 0"),
    (BASE.replace("level = 0.3", "level = 0.9"), "water.level = 0.9 m is above the flume top"),
    (BASE.replace("level = 0.3", "level = -0.1"), "water.level = -0.1 m is below the lowest bed"),
    (BASE.replace("level = 0.3", "levle = 0.3"), "water.levle: unknown key (did you mean 'level'?)"),
    (BASE + "[physics]\nh_factr = 1.4", "physics.h_factr: unknown key (did you mean 'h_factor'?)"),
    (BASE + "[physics]\nviscosity = 'turbulent'", "physics.viscosity = 'turbulent'"),
    (BASE + "[physics]\ngamma = 1", "physics.gamma = 1"),
    (BASE + "[time]\ncfl = 2", "time.cfl = 2"),
    (BASE + "[bathymetry]\npoints = [[0, 0], [1, 0], [0.5, 0.1]]", "bathymetry.points: x must increase"),
    (BASE + "[bathymetry]\npoints = [[0, 0], [1, 0.7]]", "bathymetry.points: bed z = 0.7"),
    (BASE + SEAWALL.replace("toe = 1.0", "toe = 2.5"), "structures.0.toe = 2.5 m is outside the flume"),
    (BASE + SEAWALL.replace("crest_height = 0.4", "crest_height = 0.9"), "structures.0 ('wall') spans"),
    (BASE + SEAWALL.replace("seaward_slope = 1.0", "seaward_slope = -1"), "structures.0.seaward_slope = -1"),
    (BASE + SEAWALL.replace('type = "seawall"', 'type = "sea_wall"'), "structures.0: type 'sea_wall'"),
    (BASE + SEAWALL.replace("crest_width = 0.05", "crest_widht = 0.05"),
     "structures.0.crest_widht: unknown key (did you mean 'crest_width'?)"),
    (BASE + SEAWALL + SEAWALL, "structures.1.name = 'wall': name used twice"),
    (BASE + '[[structures]]\ntype = "polygon"\nname = "bow"\npoints = [[0.4, 0], [0.6, 0.2], [0.6, 0], [0.4, 0.2]]',
     "structures.0.points: not a simple polygon"),
    (BASE + '[[structures]]\ntype = "polygon"\nname = "p"\npoints = [[0.4, 0], [0.6, 0.2]]',
     "structures.0.points"),
    (BASE + '[[probes]]\ntype = "surface"\nname = "WG1"\nx = 3.0', "probes.0.x = 3.0 m ('WG1') is outside"),
    (BASE + '[[probes]]\ntype = "pressure"\nname = "P"\nx = 1.0\nz = 0.8', "probes.0.z = 0.8 m ('P') is outside"),
    (BASE + '[[probes]]\ntype = "force"\nname = "F"\nstructure = "wal"', "probes.0.structure = 'wal'"),
    (BASE + '[[probes]]\ntype = "surface"\nname = "WG1"\nx = 1.0\ndata = "missing.txt"',
     "probes.0.data"),
    (BASE + '[[probes]]\ntype = "surface"\nname = "a b"\nx = 1.0', "probes.0.name = 'a b'"),
    (BASE + '[[probes]]\ntype = "gauge"\nname = "g"', "probes.0: type 'gauge'"),
    (BASE + '[[probes]]\ntype = "surface"\nname = "WG1"\nx = 1.0\n[[probes]]\ntype = "surface"\nname = "WG1"\nx = 1.5',
     "probes.1.name = 'WG1': name used twice"),
    (BASE + "[output]\nvtk = { every = 0.1, iterations = 5 }", "output.vtk: give one of"),
    (BASE + "[output]\nimages = { times = [0.1], field = 'vorticity' }", "output.images.field = 'vorticity'"),
    (BASE + "[output]\nprobes = { every = -1 }", "output.probes.every = -1"),
    (BASE.replace("[water]\nlevel = 0.3", ""), "water: no water"),
    (BASE + "[[water.blocks]]\nx0 = 0.5\nx1 = 0.2\nz0 = 0\nz1 = 0.2", "water.blocks.0: x1 = 0.2 must be larger"),
    ("name = " + '"' + "x" * 200 + '"', "name = 'xxxx"),
    (BASE + '[[probes]]\ntype = "surface"\nname = "WG1"\nx = 1.0\ndata = "../../../etc/passwd"',
     "probes.0.data = '../../../etc/passwd': the path leaves the case file's folder"),
    (BASE + '[[probes]]\ntype = "surface"\nname = "WG1"\nx = 1.0\ndata = "/etc/passwd"',
     "the path leaves the case file's folder"),
    (BASE + '[wavemaker]\nwave = "file"\nfile = "../paddle.txt"', "wavemaker.file = '../paddle.txt': the path leaves"),
    ("\x00\x01binary", "TOML syntax error"),
    ("spacing = 0.01\n" + BASE, "TOML syntax error"),        # a key given twice
    (BASE + "[flume]\nlength = 3", "TOML syntax error"),     # a table given twice
    (BASE.replace("spacing = 0.02", "spacing = [0.02]"), "spacing: Input should be a valid number"),
    (BASE.replace("spacing = 0.02", "spacing = true"), "spacing = True: a number, not a boolean"),
    (BASE + "[physics]\nfilter_every = 2.5", "physics.filter_every = 2.5"),
    (BASE + "[physics]\nboundary_layers = 100", "physics.boundary_layers = 100"),
    (BASE + "[output]\ncheckpoint = { every = 0.1, keep = 0 }", "output.checkpoint.keep = 0"),
    (BASE + "[time]\ndt = 1e-30\ndt_mode = 'fixed'\ndt_min = 1e-8", "time.dt = 1e-30 s is below time.dt_min"),
]


@pytest.mark.parametrize("text, expect", MALFORMED, ids=[f"bad{i:02d}" for i in range(len(MALFORMED))])
def test_malformed_case_is_one_line_exit_2_and_writes_nothing(tmp_path, text, expect):
    f = tmp_path / "bad.toml"
    f.write_text(text)
    out = tmp_path / "out"
    r = CliRunner().invoke(app, ["run", str(f), "--out", str(out), "--no-progress"])
    assert r.exit_code == 2, r.output
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, r.stderr
    assert lines[0].startswith("coastsph: error: ") and expect in lines[0], lines[0]
    assert r.exception is None or isinstance(r.exception, SystemExit)
    assert not out.exists()


def test_at_least_40_malformed_cases():
    assert len(MALFORMED) >= 40


def test_builtin_cases_are_listed_documented_and_load():
    cases = builtin_cases()
    assert "dambreak" in cases
    for name, desc in cases.items():
        assert desc, f"{name} has no description"
        c = load_case(name)
        assert c.name == name


def test_overrides_parse_toml_values_and_address_list_items():
    assert parse_value("0.01") == 0.01 and parse_value("true") is True
    assert parse_value("[1, 2]") == [1, 2] and parse_value("mls") == "mls"
    c = load_case("dambreak", ["spacing=0.04", "physics.density_filter=none", "probes.0.name=tip",
                               "output.vtk={iterations = 10}"])
    assert c.spacing == 0.04 and c.physics.density_filter == "none"
    assert c.probes[0].name == "tip" and c.output.vtk.iterations == 10
    d = {"probes": [{"x": 1}]}
    with pytest.raises(ConfigError, match="not an item"):
        apply_override(d, "probes.3.x=2")
    with pytest.raises(ConfigError, match="expected key=value"):
        apply_override(d, "probes")


def test_resolved_case_round_trips(tmp_path):
    c = load_case("dambreak", ["spacing=0.03"])
    f = tmp_path / "c.toml"
    f.write_text(case_to_toml(c))
    c2 = load_case(f, trusted=True)           # the resolved data path is absolute
    assert c2 == c


def test_data_paths_are_relative_to_the_case_file(tmp_path):
    (tmp_path / "wg1.txt").write_text("0 0\n1 0.01\n")
    f = tmp_path / "c.toml"
    f.write_text(BASE + '[[probes]]\ntype = "surface"\nname = "WG1"\nx = 1.0\ndata = "wg1.txt"')
    c = load_case(f)
    assert Path(c.probes[0].data) == (tmp_path / "wg1.txt").resolve()
