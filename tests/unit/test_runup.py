"""The run-up gauge (probes/runup.py): still water reads the waterline on a sea wall's face,
a dry stretch reads NaN, and the case keys are checked."""

import math

import pytest

from coastsph import load_case
from coastsph.case.build import build
from coastsph.config.errors import ConfigError
from coastsph.probes import ProbeContext, make_probes
from coastsph.probes.runup import RunupGauge

CASE = "tests/data/cases/still_seawall.toml"
RUNUP = ['probes=[{type = "runup", name = "R", x0 = 1.8, x1 = 2.3}, '
         '{type = "runup", name = "dry", x0 = 2.45, x1 = 2.9}]']


def test_still_water_reaches_the_still_water_level_on_the_face():
    case = load_case(CASE, RUNUP)
    built = build(case)
    r, dry = make_probes(built)
    assert isinstance(r, RunupGauge) and [v.name for v in r.variables] == \
        ["runup", "runup_z", "runup_x"]
    ctx = ProbeContext(built.model, built.geometry)
    runup, z, x = r.sample(ctx)
    dx = case.spacing
    # the top of the highest particle touching the face is the surface the lattice represents
    # (0.26 m: the top of the whole rows nearest to water.level = 0.25 m), within the settling
    lv = built.geometry.represented_level
    assert lv == pytest.approx(0.26)
    assert z == pytest.approx(lv, abs=0.25 * dx)
    assert runup == pytest.approx(z - case.water.level)
    # on the 1:2 face (toe at x = 1.8 m on the 1:10 bed, z = 0.08 m) that level is at
    # x = 1.8 + 2 (0.26 - 0.08) = 2.16 m; the particle sits up to a few spacings seaward of it
    assert 2.16 - 4 * dx < x < 2.16, x
    assert all(math.isnan(v) for v in dry.sample(ctx))       # behind the wall: dry land


def test_the_runup_keys_are_checked_naming_the_key():
    with pytest.raises(ConfigError, match="x1 = 1.0 must be larger than x0 = 2.0"):
        load_case(CASE, ['probes=[{type = "runup", name = "R", x0 = 2.0, x1 = 1.0}]'])
    with pytest.raises(ConfigError, match=r"probes.0 = \[2.0, 3.5\] m \('R'\) is outside"):
        load_case(CASE, ['probes=[{type = "runup", name = "R", x0 = 2.0, x1 = 3.5}]'])
    with pytest.raises(ConfigError, match="probes.0.layer"):
        load_case(CASE, ['probes=[{type = "runup", name = "R", x0 = 2.0, x1 = 2.5, layer = 0}]'])
