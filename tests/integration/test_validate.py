"""coastsph validate: a report from a run and the measurements named in the case."""

import subprocess
import sys

CMD = [sys.executable, "-m", "coastsph"]


def test_validate_dambreak_writes_a_report_and_reuses_the_run(tmp_path):
    run_dir, rep = tmp_path / "run", tmp_path / "rep"
    args = ["validate", "dambreak", "--set", "spacing=0.05", "--set", "end_time=0.5",
            "--set", "validation.snapshot_times=[0.2, 0.4]", "--run-dir", str(run_dir),
            "--out", str(rep), "--no-progress"]
    r = subprocess.run(CMD + args, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert "front" in r.stdout and "A_r" in r.stdout
    md = (rep / "report.md").read_text()
    assert "| front | front |" in md and "peak horizontal force" in md and "| particles |" in md
    assert "| numerics | preset coastal, h = 2 spacings, mdbc walls (carried pressure), density diffusion 0.1" in md
    assert (rep / "gauges.png").stat().st_size > 3_000 and (rep / "snapshots.png").is_file()
    assert (rep / "series.png").stat().st_size > 3_000 and "![series](series.png)" in md  # the force
    mtime = (run_dir / "probes.nc").stat().st_mtime
    r = subprocess.run(CMD + args, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0 and (run_dir / "probes.nc").stat().st_mtime == mtime   # reused


def test_validate_never_restarts_an_unfinished_run_over_its_checkpoints(tmp_path):
    run_dir = tmp_path / "run"
    (run_dir / "checkpoints").mkdir(parents=True)
    (run_dir / "checkpoints" / "ckpt_0000000100.npz").write_bytes(b"state")
    (run_dir / "summary.json").write_text('{"stop_reason": ""}')
    r = subprocess.run(CMD + ["validate", "dambreak", "--run-dir", str(run_dir), "--no-progress"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
    assert "unfinished run (stop: error)" in r.stderr and "--resume" in r.stderr
    assert (run_dir / "checkpoints" / "ckpt_0000000100.npz").read_bytes() == b"state"
    assert sorted(f.name for f in run_dir.iterdir()) == ["checkpoints", "summary.json"]


def test_validate_unfinished_reports_a_blown_up_run_as_far_as_it_got(tmp_path):
    run_dir, rep = tmp_path / "run", tmp_path / "rep"
    r = subprocess.run(CMD + ["run", "dambreak", "--set", "spacing=0.05", "--set", "end_time=0.5",
                              "--fixed-dt", "0.004", "--out", str(run_dir), "--no-progress"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 3, r.stderr                    # a fixed dt far above the limit
    args = ["validate", "dambreak", "--set", "spacing=0.05", "--set", "end_time=0.5",
            "--run-dir", str(run_dir), "--out", str(rep), "--no-progress"]
    r = subprocess.run(CMD + args, capture_output=True, text=True, timeout=600)
    assert r.returncode == 2 and "--unfinished" in r.stderr
    r = subprocess.run(CMD + args + ["--unfinished"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    md = (rep / "report.md").read_text()
    assert "**Unfinished run: it stopped at t =" in md and "blow-up: numerical blow-up at step" in md


def test_every_builtin_case_builds_and_runs_a_few_steps():
    from coastsph import Simulation, build, load_case
    from coastsph.case.load import builtin_cases
    for name in builtin_cases():
        c = load_case(name, ["spacing=0.04" if name != "dambreak" else "spacing=0.1"])
        b = build(c, settle=False)
        sim = Simulation(b.model, stop_iteration=3)
        sim.run()
        assert b.model.iteration == 3, name


def test_clock_alignment_by_crest_and_by_phase(tmp_path):
    import numpy as np
    import xarray as xr
    from coastsph.case.load import validate_case
    from coastsph.app.validate import clock_shift
    t = np.arange(0, 20, 0.01)
    sim = 0.05 / np.cosh(2.0 * (t - 9.0)) ** 2
    f = tmp_path / "g.txt"
    td = np.arange(-3, 5, 0.05)
    np.savetxt(f, np.c_[td, 0.05 / np.cosh(2.0 * (td - 0.7)) ** 2])
    ds = xr.Dataset({"elevation": (("time", "surface_gauge"), sim[:, None]),
                     "eta": (("time", "surface_gauge"), sim[:, None])},
                    coords={"time": t, "surface_gauge": ["G"]})
    base = {"spacing": 0.05, "flume": {"length": 10.0, "height": 1.0}, "water": {"level": 0.5},
            "probes": [{"type": "surface", "name": "G", "x": 5.0, "data": str(f)}]}
    c = validate_case({**base, "validation": {"align": "crest", "align_probe": "G"}})
    shift, how = clock_shift(c, ds)
    assert abs(shift - 8.3) < 0.03 and "crest" in how
    # phase: a sine recorded on a clock 2.3 s ahead
    sim = 0.01 * np.sin(2 * np.pi * t / 2.0)
    ds["eta"] = (("time", "surface_gauge"), sim[:, None])
    td = np.arange(30, 36, 0.05)
    np.savetxt(f, np.c_[td, 0.01 * np.sin(2 * np.pi * (td - 30 + 2.3 - 10.0) / 2.0)])
    c = validate_case({**base, "validation": {"align": "phase", "align_probe": "G"}})
    shift, how = clock_shift(c, ds)
    lag = (td[0] + shift - (td[0] - 30 + 2.3 - 10.0 + 30)) % 2.0
    assert min(lag, 2.0 - lag) < 0.03 and "correlation" in how
