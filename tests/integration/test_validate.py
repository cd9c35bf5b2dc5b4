"""coastsph validate (issue 6): a report from a run and the measurements named in the case."""

import subprocess
import sys

CMD = [sys.executable, "-m", "coastsph.cli"]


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
    assert (rep / "gauges.png").stat().st_size > 10_000 and (rep / "snapshots.png").is_file()
    mtime = (run_dir / "probes.nc").stat().st_mtime
    r = subprocess.run(CMD + args, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0 and (run_dir / "probes.nc").stat().st_mtime == mtime   # reused


def test_every_builtin_case_builds_and_runs_a_few_steps():
    from coastsph import Simulation, build, load_case
    from coastsph.casefile import builtin_cases
    for name in builtin_cases():
        c = load_case(name, ["spacing=0.04" if name != "dambreak" else "spacing=0.1"])
        b = build(c, settle=False)
        sim = Simulation(b.model, stop_iteration=3)
        sim.run()
        assert b.model.iteration == 3, name
