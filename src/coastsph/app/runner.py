"""Run a case with its standard outputs (the layer the command line and the README API use)."""

from __future__ import annotations

import json
import math
import shutil
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..case.build import Built, build
from ..case.schema import Case, ScheduleConfig
from ..probes import ProbeRecorder, make_probes
from ..simulation.schedules import IterationInterval, SpecifiedTimes, TimeInterval
from ..simulation.loop import BlowUpError
from ..sph.particles import FLUID
from ..simulation.loop import Simulation
from ..output.plotting import scatter_particles
from ..output.writers import ImageWriter, VTKWriter


@dataclass
class RunResult:
    built: Built
    simulation: Simulation
    folder: Path | None
    probes: ProbeRecorder
    snapshots: dict            # image time -> (x, z, p, kind) copies
    walls: dict = field(default_factory=dict)   # fluid inside walls (WallWatch.summary)
    results: dict = field(default_factory=dict)  # the probes' summary (coastsph.app.results)
    warnings: list = field(default_factory=list)  # the warnings printed before the run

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
        from ..config.errors import ConfigError
        raise ConfigError(f"output folder = {str(out)!r}: exists and is not a folder")
    out.mkdir(parents=True, exist_ok=True)
    for sub in ("vtk", "images"):
        if (out / sub).is_dir():
            shutil.rmtree(out / sub)
    if (out / "checkpoints").is_dir():
        shutil.rmtree(out / "checkpoints")
    for f in ("probes.csv", "probes.nc", "dt.csv", "summary.json", "case.toml", "run.log"):
        if (out / f).exists():
            (out / f).unlink()
    return out


def hydrostatic_scale(built: Built) -> float:
    """Colour-scale top for pressure pictures: rho0 g h0 (Pa)."""
    ph = built.case.physics
    return ph.rho0 * ph.gravity * built.depth


class WallWatch:
    """Counts, at every output, the fluid particles found inside a wall
    (:meth:`coastsph.case.geometry.FlumeGeometry.fluid_inside_walls`): nothing puts water back
    out of a wall, so this must stay 0.  The run summary keeps the most at one output, the
    number of outputs with any, the deepest behind a wall surface (m) and the first found
    (time s, x m, z m); run.log a line for the first output with any."""

    def __init__(self, geometry, log=None):
        self.geometry = geometry
        self.log = log
        self.most = 0
        self.outputs = 0
        self.deepest = 0.0
        self.first: list | None = None

    def __call__(self, sim) -> None:
        m = sim.model
        idx = self.geometry.fluid_inside_walls(m.particles)
        if idx.size == 0:
            return
        self.most = max(self.most, int(idx.size))
        self.outputs += 1
        self.deepest = max(self.deepest, float(self.geometry.depth_inside_walls(m.particles,
                                                                                idx).max()))
        if self.first is None:
            p = m.particles
            i = idx[0]
            self.first = [m.time, float(p.x[i]), float(p.z[i])]
            if self.log is not None:
                self.log.write(f"fluid inside a wall: {idx.size} particle(s) at t = {m.time:.6g} "
                               f"s, the first at x = {p.x[i]:.4g} m, z = {p.z[i]:.4g} m\n")

    def summary(self) -> dict:
        return {"fluid_inside_walls_max": self.most, "fluid_inside_walls_outputs": self.outputs,
                "fluid_inside_walls_deepest_m": self.deepest,
                "fluid_inside_walls_first": self.first}

    def get_state(self) -> dict:
        return self.summary()

    def set_state(self, st: dict) -> None:
        self.most = int(st.get("fluid_inside_walls_max", 0))
        self.outputs = int(st.get("fluid_inside_walls_outputs", 0))
        self.deepest = float(st.get("fluid_inside_walls_deepest_m", 0.0))
        self.first = st.get("fluid_inside_walls_first")


class FlowWatch:
    """The largest fluid speed |u| (m/s) seen at the particle outputs, and when: set against
    the speed of sound c0 it says how far the weak compressibility is from Monaghan's limit
    (c0 at least 10 times the largest speed keeps density changes near 1 %)."""

    def __init__(self):
        self.vmax = 0.0
        self.when = 0.0

    def __call__(self, sim) -> None:
        p = sim.model.particles
        fl = p.kind == FLUID
        if fl.any():
            v = float(np.sqrt(p.u[fl] ** 2 + p.w[fl] ** 2).max())
            if v > self.vmax:
                self.vmax, self.when = v, sim.model.time

    def summary(self, c0: float, depth: float | None = None, g: float = 9.81) -> dict:
        """The largest speed and when; c0 over it; with the ``depth`` h0 (m) that set c0, the
        smallest ``physics.sound_speed_factor`` k (c0 = k sqrt(g h0)) this run's flow allows
        by Monaghan's two limits, c0 >= 10 |u|max and c0 >= 10 sqrt(g h0) (the hydrostatic
        pressure's density change under 1 %): the step is k_used / k_allowed times shorter
        than it need be."""
        out = {"max_fluid_speed_m_s": self.vmax, "max_fluid_speed_time_s": self.when,
               "c0_over_max_fluid_speed": c0 / self.vmax if self.vmax > 0 else None}
        if depth:
            out["sound_speed_factor_allowed"] = max(10.0, 10.0 * self.vmax / math.sqrt(g * depth))
        return out

    def get_state(self) -> dict:
        return {"vmax": self.vmax, "when": self.when}

    def set_state(self, st: dict) -> None:
        self.vmax = float(st.get("vmax", 0.0))
        self.when = float(st.get("when", 0.0))


def run_case(case: Case, out: Path | None = None, progress: bool = False, vtk: bool = True,
             built: Built | None = None, resume: bool = False, handle_signals: bool = False,
             report=None, notice=None) -> RunResult:
    """Build and run a case.  With ``out``: probes.nc / probes.csv, VTK series (vtk/*.vtu and
    particles.pvd), PNG snapshots, checkpoints, dt.csv, summary.json (the run log: code version,
    dt statistics, wall time, counts), case.toml (the resolved case) and run.log.

    Before the run (and before settling) ``notice`` is given each warning of
    :func:`coastsph.case.advice.advise` and the cost estimate (:mod:`coastsph.app.estimate`),
    also written to run.log; at its end the probes' summary (:mod:`coastsph.app.results`) goes
    into summary.json and run.log.

    ``resume``: continue the run in ``out`` from its newest valid checkpoint (the outputs then
    continue with no sample missing or repeated).  ``handle_signals``: SIGINT/SIGTERM stop the run
    after the current step and write a checkpoint (stop_reason 'signal')."""
    import signal
    from .._version import __version__
    from ..output import checkpoint as ckpt
    from ..case.load import case_to_toml
    report = report or (lambda msg: None)
    notice = notice or report          # the warnings and the estimate printed before the run
    restored = None
    if resume:
        found = ckpt.load_latest(Path(out) / "checkpoints", report)
        if found is None:
            from ..config.errors import ConfigError
            raise ConfigError(f"--resume {str(out)!r}: no usable checkpoint in {out}/checkpoints")
        restored = found
    settle_now = built is None and not resume
    built = built or build(case, settle=False)
    # the compromises the case makes, and its cost, before anything runs (and before settling)
    from ..case.advice import advise
    from .estimate import estimate
    warnings = advise(built)
    cost = estimate(built)
    if not resume:
        for w in warnings:
            notice(f"warning: {w}")
        notice(cost.line())
    if settle_now:
        from ..sph.settle import settle as relax
        from ..case.build import settle_time
        built.settled = relax(built.model, settle_time(case))
    model = built.model
    extra = {}
    if restored is not None:
        ckpt.restore_model(model, restored[1])
        extra = json.loads(str(restored[1]["json"]))
        for gid, st in extra.get("motions", {}).items():
            mo = model.motions.get(int(gid))
            if mo is not None:
                mo.set_state(st)
        for ob in model.open_boundaries:
            if ob.name in extra.get("open_boundaries", {}):
                ob.set_state(extra["open_boundaries"][ob.name])
    dt = case.time.dt if case.time.dt_mode == "fixed" else None
    sim = Simulation(model, stop_time=case.end_time, dt=dt, progress=progress,
                     keep_previous=out is not None)
    if case.time.remove_density_outside is not None:
        sim.remove_density = tuple(case.time.remove_density_outside)
        fluid0 = int((model.particles.kind == FLUID).sum()) + model.removed
        sim.remove_density_limit = int(case.time.remove_density_limit * fluid0)
    if restored is not None:
        sim.dt_history = list(restored[1]["dt_history"])
        sim.wall_time = float(restored[1]["scalars"][2])
    snapshots: dict = {}
    oc = case.output

    def grab(s):
        m = s.model
        p = m.particles
        snapshots[round(m.time, 9)] = (p.x.copy(), p.z.copy(), m.pressure(), p.kind.copy())

    if out is not None and not resume:
        out = prepare_folder(out)
        (out / "case.toml").write_text(case_to_toml(case))
    recorder = ProbeRecorder(make_probes(built), built, out)
    named = {}
    sched = schedule_of(oc.probes)
    if sched is not None:
        sim.add_callback(recorder, sched, "probes", finalize=recorder.finalize)
        named["probes"] = (sched, recorder)
    watch = WallWatch(built.geometry)
    ws = schedule_of(oc.vtk) or schedule_of(oc.probes)      # at every particle output
    flow = FlowWatch()
    if ws is not None:
        sim.add_callback(watch, ws, "walls")
        named["walls"] = (ws, watch)
        fs = schedule_of(oc.vtk) or schedule_of(oc.probes)
        sim.add_callback(flow, fs, "flow")
        named["flow"] = (fs, flow)
    img = schedule_of(oc.images)
    if img is not None:
        sim.add_callback(grab, img, "snapshots")
        named["snapshots"] = (img, None)
    vtk_writer = None
    if out is not None:
        vs = schedule_of(oc.vtk)
        if vtk and vs is not None:
            (out / "vtk").mkdir(exist_ok=True)
            vtk_writer = VTKWriter(out / "vtk")
            sim.add_callback(vtk_writer, vs, "vtk")
            named["vtk"] = (vs, vtk_writer)
        if img is not None:
            (out / "images").mkdir(exist_ok=True)
            vmax = hydrostatic_scale(built) if oc.images.field == "pressure" else None
            iw_sched = schedule_of(oc.images)
            iw = ImageWriter(out / "images", colour_by=oc.images.field, vmax=vmax)
            sim.add_callback(iw, iw_sched, "images")
            named["images"] = (iw_sched, iw)

    def state_for_checkpoint():
        st = {"schedules": {k: v[0].get_state() for k, v in named.items()},
              "probes": recorder.get_state(), "walls": watch.get_state(),
              "flow": flow.get_state(),
              "vtk_entries": vtk_writer.entries if vtk_writer is not None else [],
              "motions": {str(g): s for g, m in model.motions.items() if (s := m.get_state())},
              "open_boundaries": {ob.name: ob.get_state() for ob in model.open_boundaries},
              "case": json.loads(case.model_dump_json()), "coastsph_version": __version__}
        return st

    cs = schedule_of(oc.checkpoint) if out is not None else None

    def write_checkpoint(s):
        ckpt.write(out / "checkpoints", s, state_for_checkpoint(), keep=oc.checkpoint.keep)

    if cs is not None:
        sim.add_callback(write_checkpoint, cs, "checkpoint")     # last: after every writer
        named["checkpoint"] = (cs, None)
    if restored is not None:
        for k, (sc, _) in named.items():
            if k in extra.get("schedules", {}):
                sc.set_state(extra["schedules"][k])
        recorder.set_state(extra["probes"])
        watch.set_state(extra.get("walls", {}))
        flow.set_state(extra.get("flow", {}))
        if vtk_writer is not None:
            vtk_writer.entries = [tuple(e) for e in extra.get("vtk_entries", [])]
            vtk_writer.write_index()
    if out is not None:
        log = (out / "run.log").open("a" if resume else "w")
        if resume:
            log.write(f"resumed from {restored[0].name} at t = {model.time:.6g} s, step "
                      f"{model.iteration}\n")
            text = case_to_toml(case)
            if (out / "case.toml").read_text() != text:
                (out / "case.toml").write_text(text)
                log.write(f"case changed on resume: end_time = {case.end_time} s, "
                          f"time.remove_density_outside = {case.time.remove_density_outside}, "
                          f"time.remove_density_limit = {case.time.remove_density_limit}\n")
        else:
            log.write(f"coastsph {__version__}: case {case.name!r}, {model.n} particles "
                      f"({model.summary()['fluid']} fluid), spacing {case.spacing} m, h0 = "
                      f"{built.depth:.4g} m, c0 = {model.c0:.4g} m/s\n")
            geo = built.geometry
            if geo.represented_level is not None:
                log.write(f"still-water level: water.level = {case.water.level} m, represented by "
                          f"the particles as {geo.represented_level:.6g} m\n")
            for w in warnings:
                log.write(f"warning: {w}\n")
            log.write(cost.line() + "\n")
            if built.settled.get("steps"):
                log.write(f"settled before t = 0: {built.settled['steps']} damped steps, residual "
                          f"speed {built.settled['vmax']:.3g} m/s set to 0\n")
        log.write(f"{sim!r}\n")
        log.flush()
        watch.log = log
    old_handlers = {}
    if handle_signals:
        def _stop(signum, frame):
            sim.stop_requested = True
        for sig in (signal.SIGINT, signal.SIGTERM):
            old_handlers[sig] = signal.signal(sig, _stop)
    results: dict = {}
    n_dr0 = len(model.density_removals)
    t0 = time.perf_counter()
    try:
        sim.run()
        if sim.stop_reason == "signal" and out is not None:
            write_checkpoint(sim)
    except BlowUpError as e:
        if out is not None and sim.previous is not None:
            # the state just before the failing step, for ParaView; the checkpoints stay as they were
            w = VTKWriter(out / "vtk", prefix="before_blowup")
            (out / "vtk").mkdir(exist_ok=True)
            w.write_particles(sim.previous, model, sim.previous_time)
            log.write(f"blow-up: {e}; state before it in vtk/before_blowup_00000.vtu\n")
        raise
    except BaseException as e:
        if out is not None:
            log.write(f"stopped: {type(e).__name__}: {e}\n")
        raise
    finally:
        for sig, h in old_handlers.items():
            signal.signal(sig, h)
        results = _results(case, recorder, log if out is not None else None)
        if out is not None:
            wall = time.perf_counter() - t0
            _write_logs(sim, out, wall, __version__, case,
                        {**watch.summary(),
                         **flow.summary(model.c0, built.depth, case.physics.gravity)}, results,
                        built.geometry.represented_level, warnings)
            for st, tt, k, xx, zz, rr in model.density_removals[n_dr0:]:
                log.write(f"removed {k} fluid particle(s) for density at step {st}, t = {tt:.6g} s "
                          f"(worst x = {xx:.4g} m, z = {zz:.4g} m, rho = {rr:.5g} kg/m^3)\n")
            from .results import result_lines
            for line in result_lines(results):
                log.write(f"result: {line}\n")
            fs = flow.summary(model.c0, built.depth, case.physics.gravity)
            if fs["max_fluid_speed_m_s"] > 0:
                log.write(f"sound speed: the largest fluid speed {fs['max_fluid_speed_m_s']:.3g} m/s "
                          f"allows physics.sound_speed_factor down to "
                          f"{fs['sound_speed_factor_allowed']:.3g} (Monaghan: c0 >= 10 |u|max and "
                          f">= 10 sqrt(g h0)); this run used {case.physics.sound_speed_factor:g}\n")
            for ob in model.open_boundaries:
                log.write(f"open end {ob.name!r}: {ob.volume_in:.6g} m^3/m came in, "
                          f"{ob.volume_out:.6g} m^3/m went out; {ob.created} buffer particles "
                          f"made, {ob.removed} removed\n")
            log.write(f"t = {model.time:.6g} s, {model.iteration} steps, wall {wall:.1f} s, "
                      f"removed particles {model.removed} ({model.removed_density} for density), "
                      f"stop: {sim.stop_reason or 'error'}\n")
            log.close()
    if sim.stop_reason == "stop_time":
        from .estimate import record_rate, threads_now
        record_rate(case.physics.boundary, case.physics.h_factor, threads_now(),
                    model.n * model.iteration / sim.wall_time if sim.wall_time > 0 else 0.0,
                    model.iteration, model.n)
    return RunResult(built, sim, out, recorder, snapshots, watch.summary(), results, warnings)


def _results(case, recorder, log) -> dict:
    """The end-of-run summary of the probes (:mod:`coastsph.app.results`); a failure to make it
    is logged, never lost with the run's outputs."""
    from .results import run_results
    try:
        return run_results(case, recorder.dataset())
    except Exception as e:       # the summary must not cost the run its outputs
        if log is not None:
            log.write(f"results: could not summarise the probes ({type(e).__name__}: {e})\n")
        return {}


def _write_logs(sim: Simulation, out: Path, wall: float, version: str, case: Case,
                walls: dict, results: dict | None = None, level: float | None = None,
                warnings=()) -> None:
    m = sim.model
    dts = np.asarray(sim.dt_history)
    np.savetxt(out / "dt.csv", np.column_stack([np.cumsum(dts), dts]) if dts.size else np.zeros((0, 2)),
               delimiter=",", header="time_s,dt_s", comments="", fmt="%.9g")
    summary = {
        "coastsph_version": version, "case": case.name,
        "time_s": m.time, "steps": m.iteration, "particles": m.n,
        # the time loop's wall time summed over a run and its resumes; and this process's part
        "wall_s": sim.wall_time, "wall_s_this_session": wall,
        **{k: v for k, v in m.summary().items()},
        "dt_min_s": float(dts.min()) if dts.size else math.nan,
        "dt_median_s": float(np.median(dts)) if dts.size else math.nan,
        "dt_max_s": float(dts.max()) if dts.size else math.nan,
        "particle_steps_per_s": m.n * m.iteration / sim.wall_time if sim.wall_time > 0 else math.nan,
        "density_filter_applications": m.filter_applications,
        "removed_particles": m.removed,
        "removed_for_density": m.removed_density,
        "no_penetration_corrections": m.no_penetration_corrections,
        # open ends: the volumes (m^3 per m) that crossed each face, the buffer particles made
        # and removed, the last measured surface elevation there (m)
        "open_boundaries": {ob.name: ob.get_state() for ob in m.open_boundaries},
        **walls,
        "density_removals": [list(r) for r in m.density_removals],   # (step, t, count, x, z, rho)
        "stop_reason": sim.stop_reason,
        # the still-water level the particles represent (m; water.level moved to whole rows)
        "water_level_represented_m": level,
        "warnings": list(warnings),
        "results": results or {},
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
        allp = np.concatenate([r.snapshots[t][2][r.snapshots[t][3] == FLUID]
                               for r in results.values() for t in times])
        vmax = float(np.percentile(allp, 99))
    # one frame for every panel: the walls' extent (the tank), so panels compare directly
    x0, z0, _, k0 = next(iter(results.values())).snapshots[times[0]]
    xlim = (x0[k0 != FLUID].min(), x0[k0 != FLUID].max())
    zlim = (z0[k0 != FLUID].min(), z0[k0 != FLUID].max())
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
