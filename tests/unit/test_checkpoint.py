"""Checkpoints: a write/read round trip, the SHA-256 that catches a damaged file, pruning to the
``keep`` highest steps, load_latest falling back past a corrupt newest file, and restore_model
putting the state back so that the run continues bit for bit."""

import json

import numpy as np
import pytest

from coastsph import Simulation
from coastsph.output import checkpoint as ckpt


@pytest.fixture
def ran(dambreak_model):
    """A coarse dam break (spacing 0.1 m) after 30 steps, with a schedule in the extra state."""
    m = dambreak_model(0.1)
    sim = Simulation(m, stop_iteration=30)
    sim.run()
    return sim


EXTRA = {"schedules": {"vtk": {"last": 4}}, "probes": {"samples": [[0.0, 1.5]]}, "case": "x"}


def _resave(path, arrays, sha):
    """Write ``arrays`` back as a checkpoint file, with the given (stale) checksum."""
    np.savez(path, **arrays, sha256=np.array(sha))


def test_round_trip_keeps_every_array_and_the_extra_state(ran, tmp_path):
    m = ran.model
    path = ckpt.write(tmp_path, ran, EXTRA)
    assert path.name == f"ckpt_{m.iteration:010d}.npz"
    assert not list(tmp_path.glob("*.tmp"))                    # the temporary name is gone
    a = ckpt.read(path)
    for k in ckpt.FIELDS:
        got, want = a[f"p_{k}"], getattr(m.particles, k)
        assert got.dtype == want.dtype and np.array_equal(got, want), k
    assert np.array_equal(a["tau"], np.stack([m.F.txx, m.F.txz, m.F.tzz, m.F.nut]))
    s = a["scalars"]
    assert s[0] == m.time and int(s[1]) == m.iteration == 30
    assert tuple(s[5:8]) == tuple(m.dt_limits)
    assert np.array_equal(a["dt_history"], ran.dt_history)
    assert json.loads(str(a["json"])) == EXTRA


def test_a_changed_array_fails_the_checksum(ran, tmp_path):
    path = ckpt.write(tmp_path, ran, EXTRA)
    with np.load(path, allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    sha = str(arrays.pop("sha256"))
    arrays["p_x"] = arrays["p_x"].copy()
    arrays["p_x"][3] += 1e-12                                  # one particle, one ulp-ish nudge
    _resave(path, arrays, sha)
    with pytest.raises(ValueError, match="checksum mismatch"):
        ckpt.read(path)


def test_a_truncated_or_garbled_file_is_unreadable(ran, tmp_path):
    path = ckpt.write(tmp_path, ran, EXTRA)
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(ValueError, match="unreadable"):
        ckpt.read(path)
    path.write_bytes(b"not a zip file at all")
    with pytest.raises(ValueError, match="unreadable"):
        ckpt.read(path)


def test_another_format_version_is_refused(ran, tmp_path, monkeypatch):
    with monkeypatch.context() as mp:                          # a file from a future coastsph
        mp.setattr(ckpt, "FORMAT_VERSION", ckpt.FORMAT_VERSION + 1)
        path = ckpt.write(tmp_path, ran, EXTRA)                # with a valid checksum
    with pytest.raises(ValueError, match="format version"):
        ckpt.read(path)


def test_keep_prunes_to_the_newest_files(ran, tmp_path):
    m = ran.model
    for it in (5, 40, 900, 12_000):        # zero-padded names: the text order is the step order
        m.iteration = it
        ckpt.write(tmp_path, ran, EXTRA, keep=2)
    assert sorted(p.name for p in tmp_path.glob("ckpt_*.npz")) == \
        ["ckpt_0000000900.npz", "ckpt_0000012000.npz"]
    m.iteration = 12_001
    ckpt.write(tmp_path, ran, EXTRA, keep=1)
    assert [p.name for p in tmp_path.glob("ckpt_*.npz")] == ["ckpt_0000012001.npz"]


def test_load_latest_skips_a_corrupt_newest_file_and_says_so(ran, tmp_path):
    m = ran.model
    m.iteration = 10
    older = ckpt.write(tmp_path, ran, EXTRA)
    m.iteration = 20
    newest = ckpt.write(tmp_path, ran, EXTRA)
    newest.write_bytes(newest.read_bytes()[:100])
    said = []
    path, arrays = ckpt.load_latest(tmp_path, report=said.append)
    assert path == older and int(arrays["scalars"][1]) == 10
    assert len(said) == 1 and newest.name in said[0] and "not usable" in said[0]
    assert newest.is_file()                                   # reported, not deleted


def test_load_latest_with_nothing_usable_is_none(ran, tmp_path):
    assert ckpt.load_latest(tmp_path, report=lambda s: None) is None
    ckpt.write(tmp_path, ran, EXTRA).write_bytes(b"")
    said = []
    assert ckpt.load_latest(tmp_path, report=said.append) is None and len(said) == 1


def test_restore_model_puts_the_state_back_and_the_run_continues_bit_for_bit(ran, tmp_path,
                                                                            dambreak_model):
    m = ran.model
    path = ckpt.write(tmp_path, ran, EXTRA)
    fresh = dambreak_model(0.1)
    assert not np.array_equal(fresh.particles.x, m.particles.x)   # it really starts elsewhere
    ckpt.restore_model(fresh, ckpt.read(path))
    for k in ckpt.FIELDS:
        assert np.array_equal(getattr(fresh.particles, k), getattr(m.particles, k)), k
    for k in ("txx", "txz", "tzz", "nut"):
        assert np.array_equal(getattr(fresh.F, k), getattr(m.F, k)), k
    assert (fresh.time, fresh.iteration, fresh.dt_limits) == (m.time, m.iteration, m.dt_limits)
    assert fresh.filter_applications == m.filter_applications and fresh.removed == m.removed
    for model in (m, fresh):                                   # 40 more steps, past a filter step
        Simulation(model, stop_iteration=70).run()
    assert fresh.iteration == m.iteration == 70 and fresh.time == m.time
    for k in ("x", "z", "u", "w", "rho"):
        assert np.array_equal(getattr(fresh.particles, k), getattr(m.particles, k)), k


def test_a_version_1_file_without_ghost_offsets_is_restored(ran, tmp_path, dambreak_model):
    # files written before mDBC (format 1) have no p_gx, p_gz: they restore with zero offsets
    path = ckpt.write(tmp_path, ran, EXTRA)
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files if k not in ("sha256", "p_gx", "p_gz")}
    arrays["format_version"] = np.array(1)
    _resave(path, arrays, ckpt._digest(arrays))
    a = ckpt.read(path)
    fresh = dambreak_model(0.1)
    ckpt.restore_model(fresh, a)
    assert np.array_equal(fresh.particles.x, ran.model.particles.x)
    assert np.all(fresh.particles.gx == 0) and np.all(fresh.particles.gz == 0)
