"""Checkpoints, kill-and-resume, fault handling.

Deterministic mode: coastsph's loops gather (no racy scatter-adds), so a run gives the same bits
for any thread count; a checkpoint holds every array in its current order, the lagged SPS
stress, the dt limits, schedule and probe states.  So a run killed at any moment and resumed
from its newest checkpoint must end exactly where the uninterrupted run ends."""

import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

CMD = [sys.executable, "-m", "coastsph"]
ARGS = ["dambreak", "--dx", "0.05", "--end-time", "0.5", "--set", "output.checkpoint.every=0.04",
        "--set", "output.vtk.every=0.1", "--set", "output.images={}", "--no-progress"]


def _final(out: Path):
    import meshio
    csv = (out / "probes.csv").read_text()
    vtus = sorted((out / "vtk").glob("particles_*.vtu"))
    m = meshio.read(vtus[-1])
    pvd = (out / "vtk" / "particles.pvd").read_text()
    return csv, len(vtus), m.points.copy(), {k: np.asarray(v).copy() for k, v in m.point_data.items()}, pvd


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("ref") / "run"
    r = subprocess.run(CMD + ["run", *ARGS, "--out", str(out)], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return _final(out)


def _same(a, b):
    csv_a, n_a, pts_a, data_a, pvd_a = a
    csv_b, n_b, pts_b, data_b, pvd_b = b
    assert csv_a == csv_b                      # every probe sample, none missing or repeated
    assert n_a == n_b and pvd_a == pvd_b
    assert np.array_equal(pts_a, pts_b)         # bit for bit
    for k in data_a:
        assert np.array_equal(data_a[k], data_b[k]), k


def test_sigkill_at_random_moments_then_resume_gives_the_same_run(reference, tmp_path):
    rng = random.Random(20261214)
    killed_mid_run = 0
    for trial in range(3):
        out = tmp_path / f"t{trial}"
        proc = subprocess.Popen(CMD + ["run", *ARGS, "--out", str(out)], stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)
        deadline = time.time() + 300
        while time.time() < deadline and not list((out / "checkpoints").glob("ckpt_*.npz")):
            if proc.poll() is not None:
                break
            time.sleep(0.02)
        time.sleep(rng.uniform(0.0, 0.8))
        if proc.poll() is None:
            proc.send_signal(signal.SIGKILL)
            killed_mid_run += 1
        proc.wait()
        r = subprocess.run(CMD + ["run", "--resume", str(out), "--no-progress"], capture_output=True,
                           text=True, timeout=600)
        assert r.returncode == 0, r.stderr
        _same(reference, _final(out))
    assert killed_mid_run >= 2


def test_verlet_resumes_bit_for_bit_from_a_checkpoint_between_its_euler_steps(tmp_path):
    # the leap needs the step before's velocities and densities: the checkpoint carries them
    args = [a.replace("0.04", "0.05") for a in ARGS] + ["--set", 'time.scheme="verlet"',
                                                         "--set", "time.verlet_steps=13"]
    ref = tmp_path / "ref"
    r = subprocess.run(CMD + ["run", *args, "--out", str(ref)], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "cut"
    r = subprocess.run(CMD + ["run", *[a.replace("0.5", "0.27") if a == "0.5" else a for a in args],
                              "--out", str(out)], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    import json
    steps = json.loads((out / "summary.json").read_text())["steps"]
    ck = sorted((out / "checkpoints").glob("ckpt_*.npz"))
    assert ck and int(ck[-1].stem.split("_")[1]) % 13 != 0, (steps, ck[-1].name)
    r = subprocess.run(CMD + ["run", "--resume", str(out), "--set", "end_time=0.5", "--no-progress"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    _same(_final(ref), _final(out))


def test_a_second_order_sea_with_absorption_resumes_bit_for_bit(tmp_path):
    # the second-order paddle reads lazily tabulated blocks, and the absorption carries its
    # correction across steps: a run cut at a checkpoint and resumed ends where the straight
    # run ends
    case = Path(__file__).parents[1] / "data" / "cases" / "irregular_flat.toml"
    args = [str(case), "--dx", "0.05", "--end-time", "0.6", "--set", "wavemaker.order=2",
            "--set", "wavemaker.active_absorption=true", "--set", "output.checkpoint.every=0.1",
            "--set", "output.vtk.every=0.2", "--no-progress"]
    ref = tmp_path / "ref"
    r = subprocess.run(CMD + ["run", *args, "--out", str(ref)], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "cut"
    r = subprocess.run(CMD + ["run", *[("0.33" if a == "0.6" else a) for a in args], "--out",
                              str(out)], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    r = subprocess.run(CMD + ["run", "--resume", str(out), "--set", "end_time=0.6",
                              "--no-progress"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    _same(_final(ref), _final(out))


def test_sigterm_writes_a_checkpoint_and_says_how_to_resume(reference, tmp_path):
    out = tmp_path / "term"
    proc = subprocess.Popen(CMD + ["run", *ARGS, "--out", str(out)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    while not list((out / "checkpoints").glob("ckpt_*.npz")) and proc.poll() is None:
        time.sleep(0.02)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=300)
    if proc.returncode == 0:
        pytest.skip("the run finished before the signal arrived")
    assert proc.returncode == 130 and "--resume" in err and len(err.strip().splitlines()) == 1
    r = subprocess.run(CMD + ["run", "--resume", str(out), "--no-progress"], capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    _same(reference, _final(out))


def test_corrupt_newest_checkpoint_falls_back_to_the_previous(reference, tmp_path):
    out = tmp_path / "corrupt"
    r = subprocess.run(CMD + ["run", *ARGS, "--set", "end_time=0.2", "--out", str(out)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    ck = sorted((out / "checkpoints").glob("ckpt_*.npz"))
    assert len(ck) == 3                                     # keep = 3
    raw = bytearray(ck[-1].read_bytes())
    raw[len(raw) // 2] ^= 0xFF                              # flip one byte: checksum mismatch
    ck[-1].write_bytes(bytes(raw))
    ck[-2].write_bytes(ck[-2].read_bytes()[:1000])          # and truncate the one before
    r = subprocess.run(CMD + ["run", "--resume", str(out), "--set", "end_time=0.5", "--no-progress"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert f"{ck[-1].name} is not usable" in r.stderr and f"{ck[-2].name} is not usable" in r.stderr
    _same(reference, _final(out))


def test_resume_without_checkpoint_is_a_one_line_error(tmp_path):
    (tmp_path / "case.toml").write_text('name = "x"\n')
    r = subprocess.run(CMD + ["run", "--resume", str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1


def test_disk_full_is_a_clear_error_and_keeps_the_last_checkpoint(tmp_path, monkeypatch):
    """A write that fails with ENOSPC mid-run: one line naming the folder and the reason; the
    checkpoints written before are intact and a resume (with space again) continues."""
    import errno
    from typer.testing import CliRunner
    from coastsph.output import checkpoint
    from coastsph.app.cli import app
    real = checkpoint.write
    calls = {"n": 0}

    def flaky(folder, sim, extra, keep=3):
        calls["n"] += 1
        if calls["n"] == 3:
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(folder, sim, extra, keep)

    monkeypatch.setattr(checkpoint, "write", flaky)
    out = tmp_path / "full"
    r = CliRunner().invoke(app, ["run", *ARGS, "--out", str(out)])
    assert r.exit_code == 2 and "No space left on device" in r.stderr and str(out) in r.stderr
    ck = sorted((out / "checkpoints").glob("ckpt_*.npz"))
    assert len(ck) == 2 and not list((out / "checkpoints").glob("*.tmp"))
    for f in ck:
        checkpoint.read(f)                                  # intact
    monkeypatch.setattr(checkpoint, "write", real)
    r = CliRunner().invoke(app, ["run", "--resume", str(out), "--no-progress"])
    assert r.exit_code == 0, r.output


def test_blow_up_stops_with_one_line_and_keeps_checkpoint_and_state_before(tmp_path):
    """A fixed dt far above the stability limit: exit code 3, one line naming step, time and
    particle; the t = 0 checkpoint is intact and the state before the failing step is in VTK."""
    out = tmp_path / "boom"
    r = subprocess.run(CMD + ["run", *ARGS, "--fixed-dt", "0.004", "--out", str(out)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 3, r.stderr
    line = r.stderr.strip()
    assert len(line.splitlines()) == 1 and "numerical blow-up at step" in line and "particle" in line
    from coastsph.output import checkpoint
    ck = sorted((out / "checkpoints").glob("ckpt_*.npz"))
    assert ck and checkpoint.read(ck[0])
    assert (out / "vtk" / "before_blowup_00000.vtu").is_file()
    assert "blow-up" in (out / "run.log").read_text()


def test_resume_may_turn_on_density_removal_but_not_change_the_physics(tmp_path):
    """The density-removal guard (time.remove_density_outside) may be set on a resumed run; it
    is written to case.toml and run.log.  Any other key is a one-line error."""
    from typer.testing import CliRunner
    from coastsph.app.cli import app
    out = tmp_path / "guard"
    r = CliRunner().invoke(app, ["run", *ARGS, "--set", "end_time=0.1", "--out", str(out)])
    assert r.exit_code == 0, r.output
    r = CliRunner().invoke(app, ["run", "--resume", str(out), "--set", "physics.xsph_eps=0.0"])
    assert r.exit_code == 2 and "physics.xsph_eps" in r.stderr and "end_time" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    r = CliRunner().invoke(app, ["run", "--resume", str(out), "--no-progress", "--set", "end_time=0.15",
                                 "--set", "time.remove_density_outside=[700.0, 1300.0]"])
    assert r.exit_code == 0, r.output
    import tomllib
    assert tomllib.loads((out / "case.toml").read_text())["time"]["remove_density_outside"] == [700.0, 1300.0]
    log = (out / "run.log").read_text()
    assert "case changed on resume" in log and "(700.0, 1300.0)" in log
    assert "fluid outside (700.0, 1300.0) kg/m^3 removed" in log
    # the wall time carries over the resume: the checkpoint holds the loop's time so far
    import json
    from coastsph.output import checkpoint
    first = checkpoint.read(sorted((out / "checkpoints").glob("ckpt_*.npz"))[0])["scalars"][2]
    summary = json.loads((out / "summary.json").read_text())
    assert 0 < first and summary["wall_s"] > summary["wall_s_this_session"] > 0
