"""Run a case with its standard outputs (the layer the command line and the README API use)."""

from __future__ import annotations

import json
import math
import shutil
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .build import Built, build
from .params import Case, ScheduleConfig
from .probes import ProbeRecorder, make_probes
from .schedules import IterationInterval, SpecifiedTimes, TimeInterval
from .simulation import Simulation
from .writers import ImageWriter, VTKWriter, scatter_particles


@dataclass
class RunResult:
    built: Built
    simulation: Simulation
    folder: Path | None
    probes: ProbeRecorder
    snapshots: dict            # image time -> (x, z, p, kind) copies

    @property
    def model(self):
        return self.simulation.model


def schedule_of(cfg: ScheduleConfig):
    """The schedule object of a schedule table (None when the table is empty)."""
    if cfg.every is not None:
        return TimeInterval(cfg.every)
    if cfg.iterations is not None:
        return IterationInterval(cfg.iterations)
    if cfg.times is not None:
        return SpecifiedTimes(list(cfg.times))
    return None


def prepare_folder(out: Path) -> Path:
    """Create ``out`` (after validation has passed), clearing earlier coastsph outputs."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        from .errors import ConfigError
        raise ConfigError(f"output folder = {str(out)!r}: exists and is not a folder")
    out.mkdir(parents=True, exist_ok=True)
    for sub in ("vtk", "images"):
        if (out / sub).is_dir():
            shutil.rmtree(out / sub)
    for f in ("probes.csv", "probes.nc", "dt.csv", "summary.json", "case.toml", "run.log"):
        if (out / f).exists():
            (out / f).unlink()
    return out


def hydrostatic_scale(built: Built) -> float:
    """Colour-scale top for pressure pictures: rho0 g h0 (Pa)."""
    ph = built.case.physics
    return ph.rho0 * ph.gravity * built.depth


def run_case(case: Case, out: Path | None = None, progress: bool = False, vtk: bool = True,
             built: Built | None = None) -> RunResult:
    """Build and run a case.  With ``out``: probes.nc / probes.csv, VTK series (vtk/*.vtu and
    particles.pvd), PNG snapshots, dt.csv, summary.json (the run log: code version, dt
    statistics, wall time, counts), case.toml (the resolved case) and run.log."""
    from . import __version__
    from .casefile import case_to_toml
    built = built or build(case)
    model = built.model
    dt = case.time.dt if case.time.dt_mode == "fixed" else None
    sim = Simulation(model, stop_time=case.end_time, dt=dt, progress=progress)
    snapshots: dict = {}
    oc = case.output

    def grab(s):
        m = s.model
        p = m.particles
        snapshots[round(m.time, 9)] = (p.x.copy(), p.z.copy(), m.pressure(), p.kind.copy())

    if out is not None:
        out = prepare_folder(out)
        (out / "case.toml").write_text(case_to_toml(case))
    recorder = ProbeRecorder(make_probes(built), built, out)
    sched = schedule_of(oc.probes)
    if sched is not None:
        sim.add_callback(recorder, sched, "probes", finalize=recorder.finalize)
    img = schedule_of(oc.images)
    if img is not None:
        sim.add_callback(grab, schedule_of(oc.images), "snapshots")
    if out is not None:
        if vtk and schedule_of(oc.vtk) is not None:
            (out / "vtk").mkdir()
            sim.add_callback(VTKWriter(out / "vtk"), schedule_of(oc.vtk), "vtk")
        if img is not None:
            (out / "images").mkdir()
            vmax = hydrostatic_scale(built) if oc.images.field == "pressure" else None
            sim.add_callback(ImageWriter(out / "images", colour_by=oc.images.field, vmax=vmax,
                                         geometry=built.geometry), img, "images")
        log = (out / "run.log").open("w")
        log.write(f"coastsph {__version__}: case {case.name!r}, {model.n} particles "
                  f"({model.summary()['fluid']} fluid), spacing {case.spacing} m, h0 = "
                  f"{built.depth:.4g} m, c0 = {model.c0:.4g} m/s\n")
        geo = built.geometry
        if geo.represented_level is not None:
            log.write(f"still-water level: water.level = {case.water.level} m, represented by the "
                      f"particles as {geo.represented_level:.6g} m\n")
        if built.settled.get("steps"):
            log.write(f"settled before t = 0: {built.settled['steps']} damped steps, residual speed "
                      f"{built.settled['vmax']:.3g} m/s set to 0\n")
        log.write(f"{sim!r}\n")
        log.flush()
    t0 = time.perf_counter()
    try:
        sim.run()
    except BaseException as e:
        if out is not None:
            log.write(f"stopped: {type(e).__name__}: {e}\n")
        raise
    finally:
        if out is not None:
            wall = time.perf_counter() - t0
            _write_logs(sim, out, wall, __version__, case)
            log.write(f"t = {model.time:.6g} s, {model.iteration} steps, wall {wall:.1f} s, "
                      f"stop: {sim.stop_reason or 'error'}\n")
            log.close()
    return RunResult(built, sim, out, recorder, snapshots)


def _write_logs(sim: Simulation, out: Path, wall: float, version: str, case: Case) -> None:
    m = sim.model
    dts = np.asarray(sim.dt_history)
    np.savetxt(out / "dt.csv", np.column_stack([np.cumsum(dts), dts]) if dts.size else np.zeros((0, 2)),
               delimiter=",", header="time_s,dt_s", comments="", fmt="%.9g")
    summary = {
        "coastsph_version": version, "case": case.name,
        "time_s": m.time, "steps": m.iteration, "wall_s": wall, "particles": m.n,
        **{k: v for k, v in m.summary().items()},
        "dt_min_s": float(dts.min()) if dts.size else math.nan,
        "dt_median_s": float(np.median(dts)) if dts.size else math.nan,
        "dt_max_s": float(dts.max()) if dts.size else math.nan,
        "particle_steps_per_s": m.n * m.iteration / wall if wall > 0 else math.nan,
        "density_filter_applications": m.filter_applications,
        "removed_particles": m.removed,
        "stop_reason": sim.stop_reason,
        "resolved_case": json.loads(case.model_dump_json()),
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2))


def comparison_figure(results: dict, path: Path, vmax: float | None = None) -> Path:
    """The paper's Fig. 2 layout: one column per variant (e.g. no filter | MLS), one row per time."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    labels = list(results)
    times = sorted(set.intersection(*(set(r.snapshots) for r in results.values())))
    if not times:
        raise ValueError("no common snapshot times to compare")
    fig, axes = plt.subplots(len(times), len(labels), figsize=(5.5 * len(labels), 2.9 * len(times)),
                             squeeze=False, dpi=100)
    if vmax is None:
        allp = np.concatenate([r.snapshots[t][2][r.snapshots[t][3] == 0]
                               for r in results.values() for t in times])
        vmax = float(np.percentile(allp, 99))
    # one frame for every panel: the walls' extent (the tank), so panels compare directly
    x0, z0, _, k0 = next(iter(results.values())).snapshots[times[0]]
    xlim = (x0[k0 != 0].min(), x0[k0 != 0].max())
    zlim = (z0[k0 != 0].min(), z0[k0 != 0].max())
    for j, lab in enumerate(labels):
        for i, t in enumerate(times):
            x, z, p, k = results[lab].snapshots[t]
            ax = axes[i, j]
            ax.set_xlim(*xlim)
            ax.set_ylim(*zlim)
            sc = scatter_particles(ax, x, z, p, k, results[lab].simulation.model.spacing, vmax,
                                   xlim[1] - xlim[0], zlim[1] - zlim[0])
            ax.set_aspect("equal")
            ax.set_title(f"{lab}, t = {t:.2f} s", fontsize=9)
            ax.tick_params(labelsize=7)
    fig.colorbar(sc, ax=axes, label="pressure (Pa)", shrink=0.6)
    fig.savefig(path)
    plt.close(fig)
    return path
