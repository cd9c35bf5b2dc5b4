"""Run a case with its standard outputs (the layer the command line and the README API use)."""

from __future__ import annotations

import json
import math
import shutil
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .cases.dambreak import build_model, surge_front
from .params import DamBreakCase
from .schedules import SpecifiedTimes, TimeInterval
from .simulation import Simulation
from .writers import PressureImageWriter, SeriesCSVWriter, VTKWriter, scatter_particles


@dataclass
class RunResult:
    simulation: Simulation
    folder: Path | None
    front: np.ndarray          # columns: time (s), front position (m)
    snapshots: dict            # image time -> (x, z, p, kind) copies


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
    return out


def hydrostatic_scale(case: DamBreakCase) -> float:
    """Colour-scale top for pressure pictures: rho0 g H of the initial column (Pa)."""
    return case.physics.rho0 * case.physics.gravity * case.column_height


def run_dambreak(case: DamBreakCase, out: Path | None = None, progress: bool = False,
                 vtk: bool = True) -> RunResult:
    """Run the dam break; with ``out`` write VTK series, pressure PNGs, front CSV, dt log, summary."""
    model = build_model(case)
    dt = case.time.dt if case.time.dt_mode == "fixed" else None
    sim = Simulation(model, stop_time=case.end_time, dt=dt, progress=progress)
    front = SeriesCSVWriter(None if out is None else Path(out) / "front.csv",
                            {"front": surge_front}, {"front": "m"})
    snapshots: dict = {}

    def grab(s):
        m = s.model
        p = m.particles
        snapshots[round(m.time, 9)] = (p.x.copy(), p.z.copy(), m.pressure(), p.kind.copy())

    image_times = [t for t in case.image_times if t <= case.end_time + 1e-12]
    sim.add_callback(grab, SpecifiedTimes(list(image_times)), "snapshots")
    sim.add_callback(front, TimeInterval(case.output_every), "front")
    if out is not None:
        out = prepare_folder(out)
        (out / "vtk").mkdir()
        (out / "images").mkdir()
        if vtk:
            sim.add_callback(VTKWriter(out / "vtk"), TimeInterval(case.output_every), "vtk")
        sim.add_callback(PressureImageWriter(out / "images", vmax=hydrostatic_scale(case)),
                         SpecifiedTimes(list(image_times)), "images")
        (out / "case.json").write_text(case.model_dump_json(indent=2))
    t0 = time.perf_counter()
    try:
        sim.run()
    finally:
        if out is not None:
            _write_logs(sim, out, time.perf_counter() - t0)
    return RunResult(sim, out, front.array(), snapshots)


def _write_logs(sim: Simulation, out: Path, wall: float) -> None:
    m = sim.model
    dts = np.asarray(sim.dt_history)
    np.savetxt(out / "dt.csv", np.column_stack([np.cumsum(dts), dts]) if dts.size else np.zeros((0, 2)),
               delimiter=",", header="time_s,dt_s", comments="", fmt="%.9g")
    summary = {
        "time_s": m.time, "steps": m.iteration, "wall_s": wall, "particles": m.n,
        **{k: v for k, v in m.summary().items()},
        "dt_min_s": float(dts.min()) if dts.size else math.nan,
        "dt_median_s": float(np.median(dts)) if dts.size else math.nan,
        "dt_max_s": float(dts.max()) if dts.size else math.nan,
        "particle_steps_per_s": m.n * m.iteration / wall if wall > 0 else math.nan,
        "density_filter_applications": m.filter_applications,
        "removed_particles": m.removed,
        "stop_reason": sim.stop_reason,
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
