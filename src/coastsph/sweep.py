"""Design studies: parameter sweeps on dask.distributed.

``coastsph sweep CASE --vary waves.height=0.05:0.15:5 --vary wavemaker.period=1.5,2.0`` runs the
Cartesian product of the varied keys (``a:b:n`` is n values from a to b; ``v1,v2,...`` a list;
any case key), each member an independent simulation in ``<out>/member_NNN`` submitted as a dask
task: to a ``LocalCluster`` (by default one single-threaded worker per core) or to an existing
cluster (``--scheduler tcp://host:8786``; start one with ``dask scheduler`` and, on each
machine, ``dask worker tcp://host:8786 --nthreads 1``).

Rerunning the same sweep skips finished members, resumes interrupted ones from their checkpoints
and does not retry members that failed (``--retry-failed`` does).  A failing member records its
error and does not stop the others.  The results are one xarray Dataset indexed by the varied
keys - the wall time, the status and the probes' summaries (each probe type declares its own in
``summaries`` and computes them in ``summarize``, see :mod:`coastsph.probes`: per gauge the
maximum elevation and Hm0, the overtopped volume, the peak force, the largest front position
(run-up)) - written to ``sweep.nc`` with a figure per summary (``sweep_<name>.png``).
"""

from __future__ import annotations

import itertools
import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import ConfigError


@dataclass
class Axis:
    key: str
    values: list


def parse_vary(spec: str) -> Axis:
    """``key=a:b:n`` (n values from a to b) or ``key=v1,v2,...`` (TOML values)."""
    from .casefile import parse_value
    if "=" not in spec:
        raise ConfigError(f"--vary {spec!r}: expected key=a:b:n or key=v1,v2")
    key, _, rhs = spec.partition("=")
    key = key.strip()
    rhs = rhs.strip()
    if not key or not rhs:
        raise ConfigError(f"--vary {spec!r}: expected key=a:b:n or key=v1,v2")
    if rhs.count(":") == 2 and "," not in rhs:
        try:
            a, b, n = rhs.split(":")
            a, b, n = float(a), float(b), int(n)
        except ValueError:
            raise ConfigError(f"--vary {spec!r}: a:b:n needs two numbers and a count") from None
        if n < 1 or n > 10_000 or not (math.isfinite(a) and math.isfinite(b)):
            raise ConfigError(f"--vary {spec!r}: the count must be 1 to 10000, the ends finite")
        return Axis(key, [float(v) for v in np.linspace(a, b, n)])
    vals = [parse_value(v.strip()) for v in rhs.split(",") if v.strip()]
    if not vals:
        raise ConfigError(f"--vary {spec!r}: no values")
    return Axis(key, vals)


def members(axes: list[Axis]) -> list[dict]:
    """The Cartesian product: one {key: value} per member, in a stable order."""
    return [dict(zip([a.key for a in axes], combo)) for combo in
            itertools.product(*[a.values for a in axes])]


def _toml_value(v) -> str:
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    return repr(v)


def member_status(folder: Path) -> str:
    """'done', 'failed', 'partial' (checkpoints to resume from) or 'new'."""
    s = folder / "summary.json"
    if (folder / "error.txt").is_file():
        return "failed"
    if s.is_file():
        try:
            if json.loads(s.read_text()).get("stop_reason") == "stop_time":
                return "done"
        except ValueError:
            pass
    if list((folder / "checkpoints").glob("ckpt_*.npz")):
        return "partial"
    return "new"


def run_member(case: str, sets: list[str], folder: str, threads: int = 1) -> dict:
    """One member, on a dask worker: run (or resume) the case with the member's overrides in
    ``folder``; never raises: errors are recorded in error.txt and returned."""
    import time
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    try:
        import numba
        numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))
        from .casefile import load_case
        from .runner import run_case
        status = member_status(folder)
        if status == "done":
            return {"folder": str(folder), "status": "done", "error": ""}
        if status == "partial":
            c = load_case(folder / "case.toml", [], trusted=True)
            run_case(c, folder, resume=True)
        else:
            c = load_case(case, sets)
            run_case(c, folder)
        return {"folder": str(folder), "status": "done", "error": "",
                "wall_s": time.perf_counter() - t0}
    except Exception as e:  # noqa: BLE001 - a member's failure is data, not a crash
        msg = f"{type(e).__name__}: {e}".splitlines()[0]
        (folder / "error.txt").write_text(msg + "\n")
        return {"folder": str(folder), "status": "failed", "error": msg}


def _summaries():
    """Every probe type's declared sweep summaries, in registry order (one per name)."""
    from .probes import PROBE_TYPES
    out = {}
    for cls in PROBE_TYPES:
        for sm in cls.summaries:
            out.setdefault(sm.name, sm)
    return out


def summarize_member(folder: Path) -> dict:
    """Summary numbers of one finished member from its probes.nc (each probe type's
    ``summarize``: name -> float, or probe name -> float for a per-probe summary) and its
    summary.json (``wall_s``)."""
    import xarray as xr

    from .probes import PROBE_TYPES
    out: dict = {}
    s = folder / "summary.json"
    if s.is_file():
        sj = json.loads(s.read_text())
        out["wall_s"] = sj.get("wall_s", math.nan)
    nc = folder / "probes.nc"
    if not nc.is_file():
        return out
    with xr.open_dataset(nc) as ds:
        if ds.sizes.get("time", 0) == 0:      # stopped before the first sample
            return out
        for cls in PROBE_TYPES:
            out.update(cls.summarize(ds))
    return out


def gather(axes: list[Axis], folders: list[Path], statuses: list[str], errors: list[str]):
    """The sweep's xarray Dataset: dimensions = the varied keys (and those of the per-probe
    summaries, e.g. ``gauge``)."""
    import xarray as xr
    shape = tuple(len(a.values) for a in axes)
    dims = [a.key for a in axes]
    sums = [summarize_member(f) for f in folders]
    def grid(fn):
        return np.array([fn(s) for s in sums], dtype=float).reshape(shape)
    coords = {}
    for a in axes:
        v = np.array(a.values)
        coords[a.key] = v if v.dtype.kind in "fiub" else v.astype(str)
    ds = xr.Dataset(coords=coords)
    ds["status"] = (dims, np.array(statuses, dtype=object).reshape(shape))
    ds["error"] = (dims, np.array(errors, dtype=object).reshape(shape))
    ds["wall_time"] = (dims, grid(lambda s: s.get("wall_s", math.nan)), {"units": "s"})
    summaries = _summaries()
    on_dim: dict = {}                    # per-probe summaries: dimension -> the probe names
    for name, sm in summaries.items():
        if sm.dim is not None:
            on_dim.setdefault(sm.dim, set()).update(k for s in sums for k in s.get(name, {}))
    for name, sm in summaries.items():
        attrs = {"units": sm.units, "long_name": sm.long_name}
        if sm.dim is None:               # one number per member (NaN where it has no such probe)
            ds[name] = (dims, grid(lambda s, n=name: s.get(n, math.nan)), attrs)
            continue
        probes = sorted(on_dim[sm.dim])
        if not probes:                   # no member has such a probe
            continue
        if sm.dim not in ds.coords:
            ds.coords[sm.dim] = (sm.dim, np.array(probes, dtype=object))
        arr = np.array([[s.get(name, {}).get(k, math.nan) for k in probes] for s in sums],
                       dtype=float).reshape(shape + (len(probes),))
        ds[name] = (dims + [sm.dim], arr, attrs)
    ds["member"] = (dims, np.array([f.name for f in folders], dtype=object).reshape(shape))
    return ds


def plot_summaries(ds, out: Path) -> list[Path]:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    dims = [d for d in ds["status"].dims]
    x = dims[0]
    paths = []
    for var in [*_summaries(), "wall_time"]:
        if var not in ds or not np.isfinite(ds[var].values.astype(float)).any():
            continue
        da = ds[var]
        extra = [d for d in da.dims if d not in dims]    # a per-probe summary: the largest
        if extra:
            da = da.max(extra)
        fig, ax = plt.subplots(figsize=(6, 4), dpi=100)
        if len(dims) == 1:
            ax.plot(ds[x].values, da.values, "o-")
        else:
            other = [d for d in dims[1:]]
            flat = da.stack(_o=other) if len(other) > 1 else da.rename({other[0]: "_o"})
            for i in range(flat.sizes["_o"]):
                ax.plot(ds[x].values, flat.isel(_o=i).values, "o-", label=str(flat["_o"].values[i]))
            ax.legend(title=", ".join(other), fontsize=7)
        ax.set_xlabel(x)
        ax.set_ylabel(f"{var} ({da.attrs.get('units', '')})")
        ax.grid(alpha=0.3)
        fig.tight_layout()
        p = out / f"sweep_{var}.png"
        fig.savefig(p)
        plt.close(fig)
        paths.append(p)
    return paths


def run_sweep(case: str, vary: list[str], out: Path, scheduler: str | None = None,
              workers: int | None = None, threads_per_worker: int = 1, retry_failed: bool = False,
              progress=None):
    """Run (or continue) a sweep; returns the Dataset (also written to ``out/sweep.nc``)."""
    from .casefile import load_case
    axes = [parse_vary(v) for v in vary]
    if not axes:
        raise ConfigError("--vary: give at least one key to vary")
    mem = members(axes)
    load_case(case)                          # the base case itself must be valid
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    folders = [out / f"member_{i:03d}" for i in range(len(mem))]
    for f, m in zip(folders, mem):
        f.mkdir(exist_ok=True)
        (f / "member.json").write_text(json.dumps(m))
        if retry_failed and (f / "error.txt").is_file():
            (f / "error.txt").unlink()
    todo = [i for i, f in enumerate(folders) if member_status(f) in ("new", "partial")]
    results = {}
    if todo:
        from dask.distributed import Client, LocalCluster, as_completed
        cluster = None
        if scheduler:
            client = Client(scheduler)
        else:
            n = workers or max(1, (os.cpu_count() or 1) // threads_per_worker)
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                   dashboard_address=None)
            client = Client(cluster)
        try:
            futs = {}
            for i in todo:
                sets = [f"{k}={_toml_value(v)}" for k, v in mem[i].items()]
                fu = client.submit(run_member, str(case), sets, str(folders[i]), threads_per_worker,
                                   key=f"coastsph-member-{out.name}-{i}", pure=False)
                futs[fu] = i
            done = failed = 0
            for fu in as_completed(futs):
                r = fu.result()
                results[futs[fu]] = r
                done += r["status"] == "done"
                failed += r["status"] == "failed"
                if progress:
                    progress(done, len(todo) - done - failed, failed, len(todo))
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    statuses, errors = [], []
    for f in folders:
        st = member_status(f)
        statuses.append(st)
        errors.append((f / "error.txt").read_text().strip() if st == "failed" else "")
    ds = gather(axes, folders, statuses, errors)
    tmp = out / "sweep.nc.tmp"
    ds.to_netcdf(tmp)
    os.replace(tmp, out / "sweep.nc")
    plot_summaries(ds, out)
    return ds, todo
