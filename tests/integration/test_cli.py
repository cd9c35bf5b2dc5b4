"""The command line end to end (issue 2)."""

import json
import subprocess
import sys

import pytest

CMD = [sys.executable, "-m", "coastsph.cli"]


def run(*args, cwd=None):
    return subprocess.run(CMD + list(args), capture_output=True, text=True, cwd=cwd, timeout=600)


def test_run_dambreak_writes_outputs(tmp_path):
    out = tmp_path / "db"
    r = run("run", "dambreak", "--dx", "0.05", "--end-time", "0.1", "--output-every", "0.05",
            "--out", str(out), "--no-progress")
    assert r.returncode == 0, r.stderr
    vtus = sorted((out / "vtk").glob("particles_*.vtu"))
    assert len(vtus) == 3  # t = 0, 0.05, 0.1
    pvd = (out / "vtk" / "particles.pvd").read_text()
    assert pvd.count("<DataSet") == 3 and 'timestep="0.1"' in pvd
    front = (out / "front.csv").read_text().splitlines()
    assert front[0] == "time_s,front_m" and len(front) == 4
    s = json.loads((out / "summary.json").read_text())
    assert s["stop_reason"] == "stop_time" and abs(s["time_s"] - 0.1) < 1e-12
    assert s["steps"] > 0 and s["dt_max_s"] <= s["h"] / s["c0"]
    dt_lines = (out / "dt.csv").read_text().splitlines()
    assert len(dt_lines) == s["steps"] + 1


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
    assert r.returncode == 2 and "image_times" in r.stderr and len(r.stderr.splitlines()) == 1
    assert not (tmp_path / "n").exists()


@pytest.mark.parametrize("args, key", [
    (["--dx", "0"], "spacing (--dx)"),
    (["--dx", "-0.01"], "spacing (--dx)"),
    (["--end-time", "0"], "end_time (--end-time)"),
    (["--end-time", "-1"], "end_time (--end-time)"),
    (["--dx", "nan"], "spacing (--dx)"),
    (["--fixed-dt", "-1e-5"], "time.dt"),
])
def test_bad_input_is_one_line_exit_2_and_writes_nothing(tmp_path, args, key):
    out = tmp_path / "never"
    r = run("run", "dambreak", *args, "--out", str(out), "--no-progress")
    assert r.returncode == 2
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, r.stderr
    assert key in lines[0] and "Traceback" not in r.stderr
    assert not out.exists()


def test_column_taller_than_tank(tmp_path):
    from coastsph.cli import _case_from_options
    from coastsph.errors import ConfigError
    with pytest.raises(ConfigError, match="column_height"):
        _case_from_options("dambreak", column_height=4.0, tank_height=3.0)


def test_unknown_case_suggests(tmp_path):
    r = run("run", "dambrek", "--out", str(tmp_path / "x"))
    assert r.returncode == 2 and "did you mean 'dambreak'" in r.stderr
    assert not (tmp_path / "x").exists()


def test_cases_lists_dambreak():
    r = run("cases")
    assert r.returncode == 0 and "dambreak" in r.stdout
