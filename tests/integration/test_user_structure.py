"""A user's own structure from the command line: the warnings and the cost before a run, the
summary after it, the design answers of its report, sweeps without dask, plot-geometry without
settling, the probe figure."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import xarray as xr

CMD = [sys.executable, "-m", "coastsph"]
CASE = Path(__file__).parents[2] / "examples" / "vertical_wall_regular.toml"
# the command line with dask.distributed made unimportable, as after a plain 'pip install .'
NO_DASK = [sys.executable, "-c", "import sys; sys.modules['dask'] = None; "
           "sys.modules['distributed'] = None; sys.argv = ['coastsph'] + sys.argv[1:]; "
           "from coastsph.app.cli import main; main()"]


def run(*args, cmd=CMD):
    return subprocess.run(cmd + list(args), capture_output=True, text=True, timeout=600)


def test_warnings_and_cost_before_the_run_a_summary_after_it_and_a_report(tmp_path):
    out = tmp_path / "wall"
    r = run("run", str(CASE), "--dx", "0.03", "--end-time", "0.3", "--set", "water.settle_time=0",
            "--set", "output.vtk={every = 0.1}", "--out", str(out), "--no-progress")
    assert r.returncode == 0, r.stderr
    err = r.stdout.splitlines()     # the warnings and the estimate: stdout, before the run
    warn = [i for i, ln in enumerate(err) if ln.startswith("warning: ")]
    cost = [i for i, ln in enumerate(err) if ln.startswith("estimate: ")]
    assert len(warn) == 2 and len(cost) == 1 and max(warn) < cost[0]
    assert any("wavemaker.height = 0.08 m is 2.7 particle spacings" in err[i] for i in warn)
    assert any("water.level = 0.4 m is represented by the particles as 0.39 m" in err[i] for i in warn)
    assert "particles, about" in err[cost[0]] and "thread(s)" in err[cost[0]]
    assert "done: t = 0.3 s" in r.stdout
    assert "F_wall (force): peak horizontal force fx" in r.stdout and "of which still water" in r.stdout
    assert "crest (overtopping): overtopped volume" in r.stdout and "l/s per m" in r.stdout
    assert "WG1 (surface): max" in r.stdout
    s = json.loads((out / "summary.json").read_text())
    f = s["results"]["force"]["F_wall"]
    hydro = 0.5 * 1000 * 9.81 * 0.29 ** 2          # rho g d^2 / 2 at the represented level
    assert f["peak_above_still"] == f["peak"] - f["still"] and 0.8 < f["still"] / hydro < 1.1
    assert len(s["warnings"]) == 2 and abs(s["water_level_represented_m"] - 0.39) < 1e-9
    # the largest fluid speed at the outputs, against c0 (Monaghan's limit)
    assert 0 < s["max_fluid_speed_m_s"] < 1.0
    assert abs(s["c0_over_max_fluid_speed"] - s["c0"] / s["max_fluid_speed_m_s"]) < 1e-9
    log = (out / "run.log").read_text()
    assert log.count("warning: ") == 2 and "estimate: " in log and "result: F_wall (force)" in log
    r = run("report", str(out))
    assert r.returncode == 0, r.stderr
    rep = (out / "report" / "report.md").read_text()
    assert "Warnings before the run" in rep and "## Design answers" in rep
    assert "Source: a user's design check" in rep
    assert "The run's summary" in rep and "above the still-water load" in rep
    assert "| largest fluid speed |" in rep and "Monaghan's limit: 10" in rep


def test_a_sweep_without_dask_runs_its_members_one_after_another(tmp_path):
    out = tmp_path / "sw"
    vary = ["--vary", "spacing=0.1,0.12", "--vary", "end_time=0.05"]
    r = run("sweep", "dambreak", *vary, "--out", str(out), "--scheduler", "tcp://x:8786", cmd=NO_DASK)
    assert r.returncode == 2 and len(r.stderr.splitlines()) == 1
    assert 'pip install "coastsph[sweep]"' in r.stderr and not out.exists()
    r = run("sweep", "dambreak", *vary, "--out", str(out), cmd=NO_DASK)
    assert r.returncode == 0, r.stderr
    assert "dask.distributed is not installed: running the 2 member(s) one after another" in r.stderr
    assert "2 members (2 run now): 2 done, 0 failed" in r.stdout
    with xr.open_dataset(out / "sweep.nc") as ds:
        assert list(ds["status"].values.ravel()) == ["done", "done"]


def test_a_dry_run_lists_the_members_and_their_cost_and_writes_nothing(tmp_path):
    out = tmp_path / "dry"
    r = run("sweep", "dambreak", "--vary", "spacing=0.02,0.03,-1", "--out", str(out), "--dry-run")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0].startswith("member_000  spacing = 0.02: ") and "particles, about" in lines[0]
    assert "member_002  spacing = -1: invalid: spacing" in lines[2]
    assert "3 members" in lines[3] and "nothing was run or written" in lines[3]
    assert not out.exists()
    n = [int(ln.split(": ")[1].split()[0]) for ln in lines[:2]]
    assert n[0] > 2 * n[1]                          # (0.03 / 0.02)^2 = 2.25 times the particles


def test_help_texts_are_rendered_as_written():
    r = run("sweep", "--help")
    assert r.returncode == 0 and "key=A:B:N" in r.stdout and "\U0001f171" not in r.stdout


def test_plot_geometry_draws_the_particles_as_placed_with_the_warnings(tmp_path):
    png = tmp_path / "g.png"
    r = run("plot-geometry", str(CASE), "--set", "spacing=0.03", "-o", str(png))
    assert r.returncode == 0, r.stderr
    assert "as placed" in r.stdout and png.stat().st_size > 20_000
    assert "warning: water.level" in r.stdout and "estimate: " in r.stdout


def test_the_probe_figure_has_one_panel_per_quantity_and_no_duplicates():
    from coastsph.output.plotting import probe_panels
    t = np.arange(5.0)
    two = np.zeros((5, 2))
    ds = xr.Dataset({"elevation": (("time", "surface_gauge"), two),
                     "eta": (("time", "surface_gauge"), two),
                     "overtopped_volume": (("time", "overtopping_section"), two[:, :1]),
                     "overtopping_rate": (("time", "overtopping_section"), two[:, :1]),
                     "fx": (("time", "force_probe"), two[:, :1]),
                     "fz": (("time", "force_probe"), two[:, :1]),
                     "moment": (("time", "force_probe"), two[:, :1])},
                    coords={"time": t, "surface_gauge": ["A", "B"], "overtopping_section": ["Q"],
                            "force_probe": ["F"]})
    assert probe_panels(ds) == [("surface_gauge", "A", ["eta"]), ("surface_gauge", "B", ["eta"]),
                                ("overtopping_section", "Q", ["overtopped_volume"]),
                                ("force_probe", "F", ["fx", "fz"]), ("force_probe", "F", ["moment"])]
