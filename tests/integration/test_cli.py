"""The command line end to end."""

import json
import subprocess
import sys
from pathlib import Path

import pytest
import xarray as xr

CMD = [sys.executable, "-m", "coastsph"]
CASES = Path(__file__).parents[1] / "data" / "cases"


def run(*args, cwd=None):
    return subprocess.run(CMD + list(args), capture_output=True, text=True, cwd=cwd, timeout=600)


def test_run_builtin_case_writes_netcdf_vtk_png_and_plot_draws_them(tmp_path):
    out = tmp_path / "db"
    r = run("run", "dambreak", "--dx", "0.05", "--end-time", "0.1", "--output-every", "0.05",
            "--image-times", "0.05,0.1", "--out", str(out), "--no-progress")
    assert r.returncode == 0, r.stderr
    vtus = sorted((out / "vtk").glob("particles_*.vtu"))
    assert len(vtus) == 3  # t = 0, 0.05, 0.1
    pvd = (out / "vtk" / "particles.pvd").read_text()
    assert pvd.count("<DataSet") == 3 and 'timestep="0.1"' in pvd
    assert len(list((out / "images").glob("pressure_t*.png"))) == 2
    with xr.open_dataset(out / "probes.nc") as ds:
        assert ds.time.size == 11 and ds["time"].attrs["units"] == "s"
        assert list(ds["front_gauge"].values) == ["front"]
        assert ds["front"].attrs["units"] == "m" and ds["fx"].attrs["units"] == "N/m"
        assert float(ds["front"].isel(time=0, front_gauge=0)) == pytest.approx(1.0 - 0.025)
        assert float(ds["front"].isel(time=-1, front_gauge=0)) > 1.0
    lines = (out / "probes.csv").read_text().splitlines()
    assert lines[0].startswith("time_s,front.front_m,") and len(lines) == 12
    s = json.loads((out / "summary.json").read_text())
    assert s["stop_reason"] == "stop_time" and abs(s["time_s"] - 0.1) < 1e-12
    assert s["steps"] > 0 and s["dt_max_s"] <= s["h"] / s["c0"]
    assert s["coastsph_version"] and s["resolved_case"]["spacing"] == 0.05
    # fluid inside walls is counted at every output (none here)
    assert s["fluid_inside_walls_max"] == 0 and s["fluid_inside_walls_first"] is None
    assert (out / "case.toml").read_text().count("spacing = 0.05") == 1
    assert len((out / "dt.csv").read_text().splitlines()) == s["steps"] + 1
    assert "stop: stop_time" in (out / "run.log").read_text()
    r = run("plot", str(out))
    assert r.returncode == 0, r.stderr
    for f in ("probes.png", "snapshots.png"):
        assert (out / "plots" / f).stat().st_size > 10_000
    assert any((out / "plots").glob("animation.*"))


def test_run_case_file_with_overrides(tmp_path):
    out = tmp_path / "sw"
    r = run("run", str(CASES / "still_seawall.toml"), "--set", "end_time=0.02",
            "--set", "output.vtk={}", "--set", "output.images={}", "--set", "water.settle_time=0",
            "--out", str(out), "--no-progress")
    assert r.returncode == 0, r.stderr
    with xr.open_dataset(out / "probes.nc") as ds:
        assert set(ds["surface_gauge"].values) == {"WG1", "WG2"}
        assert ds["eta"].attrs["units"] == "m" and ds.time.size == 1  # probes every 0.05 s
    assert not (out / "vtk").exists()


def test_show_prints_the_resolved_case_and_round_trips(tmp_path):
    r = run("show", "dambreak", "--set", "spacing=0.03", "--set", "physics.h_factor=1.5")
    assert r.returncode == 0, r.stderr
    assert "spacing = 0.03" in r.stdout and "h_factor = 1.5" in r.stdout
    assert "cs_smagorinsky = 0.12" in r.stdout          # defaults are filled in
    f = tmp_path / "shown.toml"
    f.write_text(r.stdout)
    r2 = run("show", str(f))
    assert r2.returncode == 0 and r2.stdout == r.stdout


def test_plot_geometry_before_running(tmp_path):
    png = tmp_path / "geo.png"
    r = run("plot-geometry", str(CASES / "still_seawall.toml"), "-o", str(png))
    assert r.returncode == 0, r.stderr
    assert png.stat().st_size > 20_000 and "particles" in r.stdout


def test_compare_mls_figure(tmp_path):
    out = tmp_path / "cmp"
    r = run("run", "dambreak", "--dx", "0.05", "--end-time", "0.1", "--out", str(out),
            "--compare-mls", "--image-times", "0.05,0.1", "--no-progress")
    assert r.returncode == 0, r.stderr
    assert (out / "mls_comparison.png").stat().st_size > 10_000
    assert len(list((out / "mls" / "images").glob("*.png"))) == 2
    assert len(list((out / "no_filter" / "images").glob("*.png"))) == 2
    # the default image times lie after 0.1 s: a one-line error, nothing written
    r = run("run", "dambreak", "--dx", "0.05", "--end-time", "0.1", "--out", str(tmp_path / "n"),
            "--compare-mls", "--no-progress")
    assert r.returncode == 2 and "images.times" in r.stderr and len(r.stderr.splitlines()) == 1
    assert not (tmp_path / "n").exists()


@pytest.mark.parametrize("args, key", [
    (["--dx", "0"], "spacing (--dx)"),
    (["--dx", "-0.01"], "spacing (--dx)"),
    (["--end-time", "0"], "end_time (--end-time)"),
    (["--end-time", "-1"], "end_time (--end-time)"),
    (["--dx", "nan"], "spacing (--dx)"),
    (["--fixed-dt", "-1e-5"], "time.dt (--fixed-dt)"),
    (["--set", "flume.lenght=3"], "did you mean 'length'"),
    (["--set", "nonsense"], "expected key=value"),
])
def test_bad_input_is_one_line_exit_2_and_writes_nothing(tmp_path, args, key):
    out = tmp_path / "never"
    r = run("run", "dambreak", *args, "--out", str(out), "--no-progress")
    assert r.returncode == 2
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, r.stderr
    assert key in lines[0] and "Traceback" not in r.stderr
    assert not out.exists()


def test_unknown_case_suggests(tmp_path):
    r = run("run", "dambrek", "--out", str(tmp_path / "x"))
    assert r.returncode == 2 and "did you mean 'dambreak'" in r.stderr
    assert not (tmp_path / "x").exists()


def test_cases_lists_dambreak():
    r = run("cases")
    assert r.returncode == 0 and "dambreak" in r.stdout and "4 m x 3 m" in r.stdout


def test_plot_rejects_a_folder_that_is_not_a_run(tmp_path):
    r = run("plot", str(tmp_path))
    assert r.returncode == 2 and "not a coastsph run folder" in r.stderr
