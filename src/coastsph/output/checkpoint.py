"""Checkpoints: the whole state of a run in one ``.npz`` file, written atomically.

Format (``FORMAT_VERSION`` = 2; version 1 files, from before mDBC, are read too), NumPy ``.npz``
read with ``allow_pickle=False``; every entry is a plain array:

- ``p_<field>``: particle arrays (x, z, u, w, rho, mass, kind, group, xref, zref, and from
  version 2 the ghost offsets gx, gz) in their current order (the order matters for bit-for-bit
  continuation);
- ``tau``: the lagged SPS stress (txx, txz, tzz, nut) of the last force evaluation;
- ``sort_ref``: the positions at the last cell sort (2 x N; the cell lists are rebuilt from them);
- ``density_removals``: one row (step, time, count, x, z, rho) per removal of fluid for its
  density (``time.remove_density_outside``; K x 6, absent in files of older versions);
- ``scalars``: time, iteration, wall time so far, filter applications, removed count, and the
  three dt limits of the last step; ``dt_history``; ``removed_x``, ``removed_volume``;
- ``json``: a JSON text with the schedule states, probe-recorder samples and per-probe state,
  writer file lists, wave-maker state and the resolved case;
- ``sha256``: the SHA-256 of all the other entries' bytes, checked on load.

A file is written to ``<name>.tmp``, flushed and fsynced, renamed, and the folder fsynced; the
newest ``keep`` files are kept.  :func:`load_latest` returns the newest file whose checksum
matches, reporting each corrupt or truncated one it skips.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
from pathlib import Path

import numpy as np

FORMAT_VERSION = 2        # 2 added the ghost offsets p_gx, p_gz (mDBC)
READABLE_VERSIONS = (1, 2)
FIELDS = ("x", "z", "u", "w", "rho", "mass", "kind", "group", "xref", "zref", "gx", "gz")
OPTIONAL_FIELDS = ("gx", "gz")   # absent from version 1 (before mDBC): zero there


def _digest(arrays: dict) -> str:
    h = hashlib.sha256()
    for k in sorted(arrays):
        a = np.ascontiguousarray(arrays[k])
        h.update(k.encode())
        h.update(str(a.dtype).encode())
        h.update(str(a.shape).encode())
        h.update(a.tobytes())
    return h.hexdigest()


def state_arrays(sim, extra: dict) -> dict:
    m = sim.model
    p = m.particles
    F = m.F
    arrays = {f"p_{k}": getattr(p, k) for k in FIELDS}
    arrays["tau"] = np.stack([F.txx, F.txz, F.tzz, F.nut])
    arrays["scalars"] = np.array([m.time, m.iteration, sim.elapsed_wall(), m.filter_applications,
                                  m.removed, *m.dt_limits], dtype=np.float64)
    arrays["dt_history"] = np.asarray(sim.dt_history, dtype=np.float64)
    arrays["removed_x"] = np.concatenate(m.removed_x) if m.removed_x else np.zeros(0)
    arrays["removed_volume"] = np.concatenate(m.removed_volume) if m.removed_volume else np.zeros(0)
    arrays["sort_ref"] = (np.stack([m.sort_x, m.sort_z]) if m.sort_x is not None
                          else np.zeros((2, 0)))
    arrays["density_removals"] = np.asarray(m.density_removals, dtype=np.float64).reshape(-1, 6)
    arrays["no_penetration_corrections"] = np.array(m.no_penetration_corrections)
    if m.time_params.scheme == "verlet":
        # the velocities and densities of the step before, and whether the next step is the
        # Euler-like one (for a bit-for-bit resume)
        arrays["verlet_prev"] = np.stack([m.half.u, m.half.w, m.half.rho])
        arrays["verlet_euler"] = np.array(int(m._verlet_euler))
    arrays["format_version"] = np.array(FORMAT_VERSION)
    arrays["json"] = np.array(json.dumps(extra))
    return arrays


def write(folder: Path, sim, extra: dict, keep: int = 3) -> Path:
    """Write ``ckpt_<iteration>.npz`` into ``folder`` atomically and prune to ``keep`` files."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    arrays = state_arrays(sim, extra)
    arrays["sha256"] = np.array(_digest(arrays))
    path = folder / f"ckpt_{sim.model.iteration:010d}.npz"
    tmp = path.with_name(path.name + ".tmp")
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    with open(tmp, "wb") as fh:
        fh.write(buf.getbuffer())
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)
    try:
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
    except OSError:  # pragma: no cover - platforms without directory fsync
        pass
    for old in sorted(folder.glob("ckpt_*.npz"))[:-keep]:
        old.unlink()
    return path


def read(path: Path) -> dict:
    """The arrays of one checkpoint; ValueError if it is truncated, corrupt or of another version."""
    try:
        with np.load(path, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
    except Exception as e:  # noqa: BLE001 - zip/format errors of a damaged file
        raise ValueError(f"unreadable ({type(e).__name__})") from None
    want = str(arrays.pop("sha256", np.array("")))
    if not want or _digest(arrays) != want:
        raise ValueError("checksum mismatch")
    if int(arrays.get("format_version", -1)) not in READABLE_VERSIONS:
        raise ValueError(f"format version {arrays.get('format_version')} (this coastsph reads "
                         f"{', '.join(map(str, READABLE_VERSIONS))})")
    return arrays


def load_latest(folder: Path, report=print) -> tuple[Path, dict] | None:
    """The newest valid checkpoint in ``folder`` (path, arrays), or None; each skipped file is
    reported with why."""
    for path in sorted(Path(folder).glob("ckpt_*.npz"), reverse=True):
        try:
            return path, read(path)
        except ValueError as e:
            report(f"checkpoint {path.name} is not usable ({e}); trying the previous one")
    return None


def restore_model(model, arrays: dict) -> None:
    """Put a checkpoint's state into a freshly built model of the same case."""
    from ..sph.particles import Particles
    n = arrays["p_x"].shape[0]
    p = Particles(**{k: np.ascontiguousarray(arrays[f"p_{k}"]) if f"p_{k}" in arrays
                     or k not in OPTIONAL_FIELDS else np.zeros(n) for k in FIELDS})
    model.particles = p
    model.allocate_work_arrays()
    tau = arrays["tau"]
    model.F.txx, model.F.txz, model.F.tzz, model.F.nut = (np.ascontiguousarray(a) for a in tau)
    s = arrays["scalars"]
    model.time = float(s[0])
    model.iteration = int(s[1])
    model.filter_applications = int(s[3])
    model.removed = int(s[4])
    model.dt_limits = (float(s[5]), float(s[6]), float(s[7]))
    model.removed_x = [arrays["removed_x"]] if arrays["removed_x"].size else []
    model.removed_volume = [arrays["removed_volume"]] if arrays["removed_volume"].size else []
    vp = arrays.get("verlet_prev")
    if vp is not None and vp.shape == (3, n) and model.time_params.scheme == "verlet":
        # (a checkpoint of the predictor-corrector has none: the next step is Euler-like)
        model.half.u, model.half.w, model.half.rho = (np.ascontiguousarray(a) for a in vp)
        model._verlet_euler = bool(int(arrays.get("verlet_euler", 1)))
    npc = arrays.get("no_penetration_corrections")
    model.no_penetration_corrections = int(npc) if npc is not None else 0
    dr = arrays.get("density_removals")
    model.density_removals = [(int(r[0]), float(r[1]), int(r[2]), float(r[3]), float(r[4]), float(r[5]))
                              for r in (dr if dr is not None else ())]
    ref = arrays.get("sort_ref")
    if ref is not None and ref.shape == (2, len(p)):
        # the cell lists of the last sort, so the run continues bit for bit
        from ..sph.neighbours import sort_by_cell
        order, cs = sort_by_cell(ref[0], ref[1], model.grid)
        if np.array_equal(order, np.arange(len(p))):
            model.sort_x, model.sort_z = (np.ascontiguousarray(a) for a in ref)
            model.set_cells(cs)
