"""Design answers pooled from many records of one sea (coastsph.app.records): a sweep folder of
made-up members over wavemaker.seed, whose volumes and peaks are known."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from coastsph import load_case
from coastsph.app.records import pool, report_records, seed_members
from coastsph.app.report import design_answers, one_in_n_maximum
from coastsph.case.load import case_to_toml
from coastsph.config.errors import ConfigError
from coastsph.waves import wavenumber
from coastsph.waves.spectra import components

CASE = Path(__file__).parents[1] / "data" / "cases" / "design_wall.toml"
DT = 0.02


def record(seed: int, scale: float) -> xr.Dataset:
    """A sea at three gauges, one overtopping event of ``scale`` * 4e-4 m^3/m every 6 s after
    12 s, a force peak each 6 s: 300 s."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 300.0, DT)
    f, a, _ = components("jonswap", 0.06, 1.5, 3.3, 0.5 / 1.5, 3.0 / 1.5, 200)
    ph = rng.uniform(0, 2 * np.pi, f.size)
    k = wavenumber(2 * np.pi * f, 0.3)
    xs = [2.0, 2.25, 2.6]
    eta = np.column_stack([np.cos(np.outer(t, 2 * np.pi * f) - k * x + ph) @ a for x in xs])
    ev = np.arange(12.0, 295.0, 6.0)
    V = sum(scale * 4e-4 * np.clip((t - e) / 0.3, 0, 1) for e in ev)
    fx = 440.0 + sum(rng.uniform(20, 80) * np.exp(-((t - e - 0.2) / 0.15) ** 2) for e in ev)
    return xr.Dataset(
        {"eta": (("time", "surface_gauge"), eta),
         "overtopped_volume": (("time", "overtopping_section"), V[:, None]),
         "fx": (("time", "force_probe"), fx[:, None])},
        coords={"time": t, "surface_gauge": ["S1", "S2", "S3"],
                "surface_gauge_x": ("surface_gauge", xs), "overtopping_section": ["Q"],
                "force_probe": ["F"]})


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    root = tmp_path_factory.mktemp("seeds")
    for i, seed in enumerate((1, 2, 3)):
        m = root / f"member_{i:03d}"
        m.mkdir()
        c = load_case(CASE, [f"wavemaker.seed={seed}"])
        (m / "case.toml").write_text(case_to_toml(c))
        (m / "member.json").write_text(json.dumps({"wavemaker.seed": seed}))
        (m / "summary.json").write_text(json.dumps({"stop_reason": "stop_time"}))
        record(seed, float(i + 1)).to_netcdf(m / "probes.nc")
    return root


def test_pooled_q_is_the_total_volume_over_the_total_record_with_both_errors(sweep):
    case = load_case(CASE)
    (sweep / "tmp").mkdir(exist_ok=True)
    per = [design_answers(case, record(s, float(i + 1)), sweep / "tmp")[1]
           for i, s in enumerate((1, 2, 3))]
    lines, a = pool(case, per)
    V = sum(p["overtopping"]["volume"] for p in per)
    R = sum(p["record_s"] for p in per)
    assert a["records"] == 3 and a["waves"] == sum(p["waves"] for p in per)
    assert a["overtopping"]["q"] == pytest.approx(V / R)
    q1 = per[0]["overtopping"]["q"]
    assert a["overtopping"]["q"] == pytest.approx(2 * q1, rel=1e-3)        # scales 1, 2, 3
    assert a["overtopping"]["q_se_between_records"] == pytest.approx(q1 / math.sqrt(3), rel=1e-3)
    ev = [v for p in per for v in p["overtopping"]["event_volumes"]]
    assert a["overtopping"]["events"] == len(ev) == 3 * per[0]["overtopping"]["events"]
    assert a["overtopping"]["q_se"] == pytest.approx(math.sqrt(sum(v * v for v in ev)) / R)
    # the 1/250 load from every record's peaks together
    pk = [v for p in per for v in p["force"]["peak_list"]]
    assert a["force"]["F1_250"] == pytest.approx(one_in_n_maximum(pk, 250)[0])
    hm0 = math.sqrt(np.mean([p["incident"]["Hm0"] ** 2 for p in per]))
    assert a["incident"]["Hm0"] == pytest.approx(hm0)
    assert "eurotop" in a["overtopping"] and "goda" in a
    assert any("EurOtop asks for 500-1000 waves" in ln for ln in lines)


def test_a_sweep_report_pools_the_members_and_refuses_other_keys(sweep, tmp_path):
    path = report_records(sweep, tmp_path / "rep")
    text = path.read_text()
    assert "3 finished records" in text and "Design answers from pooled records" in text
    assert json.loads((tmp_path / "rep" / "design.json").read_text())["records"] == 3
    assert len(seed_members(sweep)) == 3
    bad = tmp_path / "bad"
    (bad / "member_000").mkdir(parents=True)
    (bad / "member_000" / "member.json").write_text(json.dumps({"spacing": 0.02}))
    with pytest.raises(ConfigError, match="varies spacing; a sweep report pools records of one sea"):
        seed_members(bad)


def test_coastsph_report_on_a_seed_sweep_folder(sweep, tmp_path):
    from typer.testing import CliRunner
    from coastsph.app.cli import app
    r = CliRunner().invoke(app, ["report", str(sweep), "-o", str(tmp_path / "r")])
    assert r.exit_code == 0, r.output
    assert (tmp_path / "r" / "report.md").is_file() and "wrote" in r.output
    r = CliRunner().invoke(app, ["report", str(sweep), "--set", "design.start=5"])
    assert r.exit_code == 2
