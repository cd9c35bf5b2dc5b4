"""Design studies: parameter sweeps on dask.distributed.

``coastsph sweep CASE --vary waves.height=0.05:0.15:5 --vary wavemaker.period=1.5,2.0`` runs the
Cartesian product of the varied keys (``a:b:n`` is n values from a to b; ``v1,v2,...`` a list;
any case key), each member an independent simulation in ``<out>/member_NNN`` submitted as a dask
task: to a ``LocalCluster`` (by default one single-threaded worker per core) or to an existing
cluster (``--scheduler tcp://host:8786``; start one with ``dask scheduler`` and, on each
machine, ``dask worker tcp://host:8786 --nthreads 1``).

Without dask.distributed (a plain ``pip install .``; ``pip install "coastsph[sweep]"`` brings
it) the members run one after another in this process, and ``--scheduler`` is an error raised
before anything is written.  ``--dry-run`` lists the members with each one's particles, steps
and wall time (:mod:`coastsph.app.estimate`) and runs and writes nothing.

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

from ..config.errors import ConfigError


@dataclass
class Axis:
    key: str
    values: list


def parse_vary(spec: str) -> Axis:
    """``key=a:b:n`` (n values from a to b) or ``key=v1,v2,...`` (TOML values)."""
    from ..case.load import parse_value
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
        from ..case.load import load_case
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
    from ..probes import PROBE_TYPES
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

    from ..probes import PROBE_TYPES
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


DESIGN_VARIABLES = {
    "q": ("m^3/s/m", "simulated mean overtopping discharge over the record"),
    "q_se": ("m^3/s/m", "its sampling standard error"),
    "q_eurotop": ("m^3/s/m", "EurOtop (2018) mean-value prediction for the incident sea at the toe"),
    "q_eurotop_low": ("m^3/s/m", "lower end of EurOtop's 90 % band"),
    "q_eurotop_high": ("m^3/s/m", "upper end of EurOtop's 90 % band"),
    "Hm0_incident": ("m", "incident spectral wave height at the toe"),
    "Tm10_incident": ("s", "incident spectral period Tm-1,0"),
    "Rc": ("m", "crest freeboard above the still-water level"),
    "waves": ("-", "waves in the record at the toe gauge"),
}


def add_design_answers(ds, folders: list[Path], statuses: list[str], out: Path) -> bool:
    """For a sweep of sea states (irregular waves on a structure with an overtopping section):
    each finished member's design answers (:func:`coastsph.app.report.design_answers`) as
    variables of ``ds``, a table ``sweep_overtopping.md`` of the simulated q against EurOtop's
    and the figure ``sweep_overtopping.png`` (q / sqrt(g Hm0^3) against Rc / Hm0, with the
    manual's curve and band).  False, adding nothing, where no member is such a sea state."""
    import xarray as xr

    from ..case.load import load_case
    from .report import design_answers
    rows = []
    for f, st in zip(folders, statuses):
        r = None
        if st == "done" and (f / "case.toml").is_file() and (f / "probes.nc").is_file():
            c = load_case(f / "case.toml", [], trusted=True)
            if getattr(c.wavemaker, "wave", None) == "irregular":
                with xr.open_dataset(f / "probes.nc") as pds:
                    pds = pds.load()
                _, a = design_answers(c, pds, f)
                ov, inc = a.get("overtopping", {}), a.get("incident", {})
                from .report import crest_level
                crest = crest_level(c)
                if "eurotop" in ov and crest is not None:
                    r = {"q": ov["q"], "q_se": ov["q_se"], "q_eurotop": ov["eurotop"],
                         "q_eurotop_low": ov["eurotop_low"], "q_eurotop_high": ov["eurotop_high"],
                         "Hm0_incident": inc["Hm0"], "Tm10_incident": inc["Tm10"],
                         "Rc": crest - c.water.level, "waves": a.get("waves", 0),
                         "tan_alpha": _tan_alpha(c)}
        rows.append(r)
    if not any(rows):
        return False
    dims = list(ds["status"].dims)
    shape = ds["status"].shape
    for name, (units, long_name) in DESIGN_VARIABLES.items():
        ds[name] = (dims, np.array([r[name] if r else math.nan for r in rows], float).reshape(shape),
                    {"units": units, "long_name": long_name})
    _overtopping_table(rows, folders, out)
    _overtopping_figure(rows, out)
    return True


def _tan_alpha(c):
    cot = c.design.slope if c.design.slope is not None else getattr(c.structures[0], "seaward_slope", None)
    return (1.0 / cot) if cot else 0.0


def _overtopping_table(rows, folders, out: Path) -> None:
    lines = ["# Mean overtopping discharge against EurOtop (2018)", "",
             "q in l/s per m; EurOtop's mean value and 90 % band for each member's incident Hm0 and "
             "Tm-1,0 at the toe and its nominal freeboard.", "",
             "| member | Hm0 (m) | Tm-1,0 (s) | Rc (m) | Rc/Hm0 | waves | q coastsph | +- | q EurOtop | band | coastsph / EurOtop | inside |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for f, r in zip(folders, rows):
        if not r:
            lines.append(f"| {f.name} | - | - | - | - | - | - | - | - | - | - | not run or no overtopping section |")
            continue
        inside = r["q_eurotop_low"] <= r["q"] <= r["q_eurotop_high"]
        lines.append(f"| {f.name} | {r['Hm0_incident']:.4f} | {r['Tm10_incident']:.3f} | {r['Rc']:.3f} | "
                     f"{r['Rc'] / r['Hm0_incident']:.2f} | {r['waves']} | {1000 * r['q']:.4f} | "
                     f"{1000 * r['q_se']:.4f} | {1000 * r['q_eurotop']:.4f} | "
                     f"{1000 * r['q_eurotop_low']:.4f}-{1000 * r['q_eurotop_high']:.4f} | "
                     f"{r['q'] / r['q_eurotop']:.2f} | {'yes' if inside else 'no'} |")
    (out / "sweep_overtopping.md").write_text("\n".join(lines) + "\n")


def _overtopping_figure(rows, out: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..design import eurotop
    ok = [r for r in rows if r]
    g = 9.81
    fig, ax = plt.subplots(figsize=(6, 4), dpi=100)
    x = np.array([r["Rc"] / r["Hm0_incident"] for r in ok])
    for r, xi in zip(ok, x):
        s = math.sqrt(g * r["Hm0_incident"] ** 3)
        y = max(r["q"], 1e-12) / s
        ax.errorbar(xi, y, yerr=r["q_se"] / s, fmt="o", color="tab:blue", ms=5, capsize=2)
        ax.plot([xi, xi], [r["q_eurotop_low"] / s, r["q_eurotop_high"] / s], color="0.6", lw=4,
                alpha=0.6, solid_capstyle="butt")
        ax.plot(xi, r["q_eurotop"] / s, "k_", ms=12)
    # the manual's curve for the members' median sea and slope
    hm0 = float(np.median([r["Hm0_incident"] for r in ok]))
    tm = float(np.median([r["Tm10_incident"] for r in ok]))
    ta = float(np.median([r["tan_alpha"] for r in ok]))
    rr = np.linspace(0.0, max(3.0, float(x.max()) * 1.1), 200)
    if ta > 0:
        pr = [eurotop.overtopping_smooth_slope(hm0, tm, v * hm0, ta) for v in rr]
    else:
        pr = [eurotop.overtopping_vertical_wall(hm0, v * hm0) for v in rr]
    s = math.sqrt(g * hm0 ** 3)
    ax.semilogy(rr, [p.value / s for p in pr], "k-", lw=1, label=f"EurOtop, Hm0 = {hm0:.3g} m, Tm-1,0 = {tm:.3g} s")
    ax.fill_between(rr, [p.low / s for p in pr], [p.high / s for p in pr], color="0.85", label="its 90 % band")
    ax.plot([], [], "o", color="tab:blue", label="coastsph (+- sampling error)")
    ax.plot([], [], color="0.6", lw=4, label="EurOtop for each member (band)")
    ax.set_xlabel("Rc / Hm0")
    ax.set_ylabel("q / sqrt(g Hm0$^3$)")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(out / "sweep_overtopping.png")
    plt.close(fig)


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


def have_dask() -> bool:
    """Whether dask.distributed can be imported (it comes with ``pip install "coastsph[sweep]"``)."""
    try:
        import dask.distributed  # noqa: F401
    except ImportError:
        return False
    return True


def member_sets(m: dict) -> list[str]:
    """A member's overrides as ``--set`` strings."""
    return [f"{k}={_toml_value(v)}" for k, v in m.items()]


def dry_run(case: str, vary: list[str], threads_per_worker: int = 1) -> list[dict]:
    """The members of a sweep and each one's cost (:mod:`coastsph.app.estimate`), built but
    not settled or run; nothing is written.  A member whose overrides make no valid case has
    its error instead of a cost."""
    from ..case.build import build
    from ..case.load import load_case
    from .estimate import estimate
    axes = [parse_vary(v) for v in vary]
    if not axes:
        raise ConfigError("--vary: give at least one key to vary")
    load_case(case)
    rows = []
    for i, m in enumerate(members(axes)):
        row = {"member": i, "values": m}
        try:
            b = build(load_case(case, member_sets(m)), settle=False)
            e = estimate(b, threads_per_worker)
            row.update({"particles": e.particles, "steps": e.steps, "wall_s": e.wall_s,
                        "how": e.how})
        except ConfigError as err:
            row["error"] = str(err)
        rows.append(row)
    return rows


def run_sweep(case: str, vary: list[str], out: Path, scheduler: str | None = None,
              workers: int | None = None, threads_per_worker: int = 1, retry_failed: bool = False,
              progress=None, notice=None):
    """Run (or continue) a sweep; returns the Dataset (also written to ``out/sweep.nc``).
    Without dask.distributed installed the members run one after another in this process
    (``notice`` is told so); a ``scheduler`` then is an error, raised before anything is
    written."""
    from ..case.load import load_case
    axes = [parse_vary(v) for v in vary]
    if not axes:
        raise ConfigError("--vary: give at least one key to vary")
    mem = members(axes)
    load_case(case)                          # the base case itself must be valid
    serial = not have_dask()
    if serial and scheduler:
        raise ConfigError(f"--scheduler {scheduler!r}: dask.distributed is not installed; "
                          f"install it with: pip install \"coastsph[sweep]\"")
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
    if todo and serial:
        from .estimate import threads_now
        if notice:
            notice(f"dask.distributed is not installed: running the {len(todo)} member(s) one "
                   f"after another here (pip install \"coastsph[sweep]\" runs them in parallel)")
        done = failed = 0
        for i in todo:
            r = run_member(str(case), member_sets(mem[i]), str(folders[i]), threads_now())
            results[i] = r
            done += r["status"] == "done"
            failed += r["status"] == "failed"
            if progress:
                progress(done, len(todo) - done - failed, failed, len(todo))
    elif todo:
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
                sets = member_sets(mem[i])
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
    add_design_answers(ds, folders, statuses, out)
    tmp = out / "sweep.nc.tmp"
    ds.to_netcdf(tmp)
    os.replace(tmp, out / "sweep.nc")
    plot_summaries(ds, out)
    return ds, todo
