"""Thread count and wait policy (coastsph.sph.threads): the cores the process may use, the
--threads option and COASTSPH_THREADS, and the OpenMP wait default set before Numba starts."""

import os
import subprocess
import sys

import numba
import pytest

from coastsph.sph import threads


def test_usable_cores_follow_the_affinity_mask_and_the_cgroup_quota(monkeypatch):
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {0, 1, 2, 3})
    monkeypatch.setattr(threads, "_cgroup_quota", lambda: None)
    assert threads.usable_cores() == 4
    monkeypatch.setattr(threads, "_cgroup_quota", lambda: 1.5)   # docker --cpus 1.5
    assert threads.usable_cores() == 2
    monkeypatch.setattr(threads, "_cgroup_quota", lambda: 0.2)
    assert threads.usable_cores() == 1


def test_requested_threads_from_the_option_or_the_environment(monkeypatch):
    monkeypatch.delenv(threads.ENV, raising=False)
    assert threads.requested() is None
    assert threads.requested("3") == 3
    monkeypatch.setenv(threads.ENV, "2")
    assert threads.requested() == 2
    monkeypatch.setenv(threads.ENV, "two")
    with pytest.raises(ValueError, match=threads.ENV):
        threads.requested()
    with pytest.raises(ValueError, match="--threads"):
        threads.requested("0")


def test_configure_sets_numbas_threads_and_never_more_than_its_pool(monkeypatch):
    monkeypatch.delenv(threads.ENV, raising=False)
    before = numba.get_num_threads()
    try:
        assert threads.configure(1) == 1 and numba.get_num_threads() == 1
        assert threads.configure(10_000) == numba.config.NUMBA_NUM_THREADS
    finally:
        numba.set_num_threads(before)


def test_the_wait_default_is_set_before_numba_starts_unless_the_user_chose():
    code = ("import os, coastsph; print(os.environ.get('GOMP_SPINCOUNT'), "
            "os.environ.get('NUMBA_NUM_THREADS'))")
    env = {k: v for k, v in os.environ.items()
           if k not in ("GOMP_SPINCOUNT", "OMP_WAIT_POLICY", "NUMBA_NUM_THREADS", threads.ENV)}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == [threads.SPINCOUNT, str(threads.usable_cores())]
    env["OMP_WAIT_POLICY"] = "active"
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True).stdout.split()
    assert out[0] == "None"


def test_a_bad_thread_count_is_one_line_and_exit_2(tmp_path):
    from typer.testing import CliRunner
    from coastsph.app.cli import app
    for args in (["--threads", "x", "cases"], ["--threads", "0", "cases"]):
        r = CliRunner().invoke(app, args)
        assert r.exit_code == 2, r.output[-300:]
        lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
        assert len(lines) == 1 and "--threads" in lines[0], r.stderr
    before = numba.get_num_threads()
    try:
        r = CliRunner().invoke(app, ["--threads", "1", "cases"])
        assert r.exit_code == 0 and "dambreak" in r.stdout and numba.get_num_threads() == 1
    finally:
        numba.set_num_threads(before)
