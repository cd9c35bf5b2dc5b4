"""The ``coastsph`` command line.

Bad input gives one line on stderr naming the key (and the flag, for the shorthand flags), exit
code 2, no traceback, and no output folder is created or overwritten; a numerical blow-up gives
one line and exit code 3.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import List, Optional

import typer

from ..simulation.loop import BlowUpError
from ..config.errors import ConfigError

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False,
                  rich_markup_mode=None,   # help texts as written (":b:" is not an emoji)
                  help="coastsph: WCSPH-LES simulation of waves over coastal structures (2-D).")

# shorthand flags of 'coastsph run' and the case keys they set
FLAG_KEYS = {"--dx": "spacing", "--end-time": "end_time", "--filter-every": "physics.filter_every",
             "--output-every": "output.vtk.every", "--image-times": "output.images.times",
             "--fixed-dt": "time.dt", "--mls/--no-mls": "physics.density_filter"}

SET_HELP = "override a case key, e.g. --set spacing=0.01 --set probes.0.x=3.5 (repeatable)"
CASE_HELP = "built-in case name (see 'coastsph cases') or path to a TOML case file"


@app.callback()
def _options(threads: Optional[str] = typer.Option(
        None, "--threads", help="Numba threads (default: $COASTSPH_THREADS, else the cores this "
        "process may use: its affinity and cgroup quota)")) -> None:
    """coastsph: WCSPH-LES simulation of waves over coastal structures (2-D)."""
    from ..sph.threads import configure
    try:
        configure(threads)
    except ValueError as e:
        _fail(str(e))


def _fail(msg: str, code: int = 2) -> None:
    typer.echo(f"coastsph: error: {msg}", err=True)
    raise typer.Exit(code)


def _annotate(msg: str, used=()) -> str:
    """Name the shorthand flag next to the key it set ('spacing (--dx) = ...')."""
    for flag, key in FLAG_KEYS.items():
        if flag not in used:
            continue
        if msg.startswith(key + " ") or msg.startswith(key + ":"):
            return f"{key} ({flag}){msg[len(key):]}"
    return msg


def _load(case: str, sets: list[str], flags=()):
    from ..case.load import load_case
    try:
        return load_case(case, sets)
    except ConfigError as e:
        _fail(_annotate(str(e), flags))
    except (RecursionError, MemoryError) as e:   # load_case turns these into ConfigError; a net
        _fail(f"case = {case[:200]!r}: cannot load it ({type(e).__name__})")


def _build(c, settle: bool = True):
    from ..case.build import build
    try:
        return build(c, settle=settle)
    except ConfigError as e:
        _fail(str(e))


@app.command()
def cases() -> None:
    """List the built-in cases."""
    from ..case.load import builtin_cases
    for k, v in builtin_cases().items():
        typer.echo(f"{k:24s} {v}")


@app.command()
def params() -> None:
    """Print every case key with its default, unit and meaning (Markdown)."""
    from ..case.schema import parameter_table
    typer.echo(parameter_table())


@app.command()
def show(case: str = typer.Argument(..., help=CASE_HELP),
         set_: List[str] = typer.Option([], "--set", help=SET_HELP)) -> None:
    """Print the fully resolved case (defaults filled in, overrides applied) as TOML."""
    from ..case.load import case_to_toml
    typer.echo(case_to_toml(_load(case, set_)), nl=False)


@app.command("plot-geometry")
def plot_geometry(case: str = typer.Argument(..., help=CASE_HELP),
                  set_: List[str] = typer.Option([], "--set", help=SET_HELP),
                  out: Optional[Path] = typer.Option(None, "--out", "-o",
                                                     help="PNG path (default <name>_geometry.png)"),
                  xlim: Optional[str] = typer.Option(None, "--xlim", help="zoom: x0,x1 (m)"),
                  settle: bool = typer.Option(False, "--settle/--no-settle", help="draw the "
                                              "still water after its settling run, as the run "
                                              "starts from it (slower: a short simulation)"),
                  ) -> None:
    """Draw the set-up (particles by kind, structures, gauges) to a PNG before anything runs,
    with the warnings and the cost estimate a run would print."""
    from ..output.plotting import plot_geometry as draw
    c = _load(case, set_)
    zoom = None
    if xlim is not None:
        try:
            zoom = tuple(float(v) for v in xlim.split(","))
            assert len(zoom) == 2 and zoom[1] > zoom[0]
        except (ValueError, AssertionError):
            _fail(f"--xlim = {xlim!r}: expected x0,x1 with x1 > x0")
    b = _build(c, settle=settle)
    from ..case.advice import advise
    from .estimate import estimate
    for w in advise(b):
        typer.echo(f"warning: {w}")
    typer.echo(estimate(b).line())
    path = out or Path(f"{c.name}_geometry.png")
    try:
        draw(b, path, zoom)
    except OSError as e:
        _fail(f"--out = {str(path)!r}: {e.strerror or e}")
    typer.echo(f"wrote {path} ({b.model.n} particles: {b.model.summary()['fluid']} fluid"
               + (", settled" if settle and b.settled.get("steps") else
                  ", as placed (--settle draws them settled)") + ")")


@app.command()
def run(
    case: Optional[str] = typer.Argument(None, help=CASE_HELP),
    resume: Optional[Path] = typer.Option(None, "--resume", help="continue the run in this folder "
                                          "from its newest valid checkpoint"),
    set_: List[str] = typer.Option([], "--set", help=SET_HELP),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="output folder (default runs/<name>)"),
    end_time: Optional[float] = typer.Option(None, "--end-time", help="= --set end_time=... (s)"),
    dx: Optional[float] = typer.Option(None, "--dx", help="= --set spacing=... (m)"),
    mls: Optional[bool] = typer.Option(None, "--mls/--no-mls", help="MLS density filter on/off"),
    filter_every: Optional[int] = typer.Option(None, "--filter-every", help="filter every N steps"),
    fixed_dt: Optional[float] = typer.Option(None, "--fixed-dt", help="fixed time step (s); default adaptive"),
    output_every: Optional[float] = typer.Option(None, "--output-every", help="VTK interval (s)"),
    image_times: Optional[str] = typer.Option(None, "--image-times",
                                              help="comma-separated times of PNG snapshots (s)"),
    compare_mls: bool = typer.Option(False, "--compare-mls",
                                     help="run with and without MLS and draw them side by side"),
    progress: bool = typer.Option(True, "--progress/--no-progress", help="show a progress bar"),
) -> None:
    """Run a case: probes.nc/probes.csv, VTK series, PNG snapshots, checkpoints, dt log and
    summary.  SIGINT/SIGTERM stop it after a checkpoint; --resume RUN_DIR continues it."""
    from .runner import comparison_figure, hydrostatic_scale, run_case
    if resume is not None:
        _resume(resume, set_, progress)
        return
    if case is None:
        _fail("case: give a case name or file (or --resume RUN_DIR)")
    sets = list(set_)
    flags = [f for f, v in (("--dx", dx), ("--end-time", end_time), ("--filter-every", filter_every),
                            ("--output-every", output_every), ("--image-times", image_times),
                            ("--fixed-dt", fixed_dt), ("--mls/--no-mls", mls)) if v is not None]
    for val, key in ((end_time, "end_time"), (dx, "spacing"), (filter_every, "physics.filter_every"),
                     (output_every, "output.vtk.every")):
        if val is not None:
            sets.append(f"{key}={val!r}" if not isinstance(val, float) or val == val else f"{key}=nan")
    if mls is not None:
        sets.append(f'physics.density_filter="{"mls" if mls else "none"}"')
    if fixed_dt is not None:
        sets += ['time.dt_mode="fixed"', f"time.dt={fixed_dt!r}"]
    if image_times is not None:
        try:
            times = [float(t) for t in image_times.split(",") if t.strip()]
        except ValueError:
            _fail(f"output.images.times (--image-times) = {image_times!r}: not a list of numbers")
        sets.append(f"output.images.times={times!r}")
    c = _load(case, sets, flags)
    if compare_mls and not [t for t in (c.output.images.times or []) if t <= c.end_time]:
        _fail(f"output.images.times (--image-times) = {c.output.images.times}: --compare-mls needs "
              f"at least one time <= end_time = {c.end_time} s")
    out = out or Path("runs") / c.name
    try:
        if compare_mls:
            results = {}
            for lab, filt in (("no filter", "none"), ("MLS", "mls")):
                cc = c.model_copy(update={"physics": c.physics.model_copy(update={"density_filter": filt})})
                sub = out / ("no_filter" if filt == "none" else "mls")
                b = _build(cc)
                typer.echo(f"running {lab} -> {sub}")
                results[lab] = run_case(cc, sub, progress=progress, built=b)
            path = comparison_figure(results, out / "mls_comparison.png",
                                     vmax=hydrostatic_scale(results["MLS"].built))
            typer.echo(f"wrote {path}")
        else:
            res = run_case(c, out, progress=progress, handle_signals=True,
                           report=lambda m: typer.echo(m, err=True), notice=typer.echo)
            _done(res, out)
    except BlowUpError as e:
        _fail(str(e), 3)
    except ConfigError as e:
        _fail(str(e))
    except OSError as e:
        _fail(f"output folder = {str(out)!r}: {e.strerror or e}")


@app.command()
def sweep(case: str = typer.Argument(..., help=CASE_HELP),
          vary: List[str] = typer.Option([], "--vary", help="key=A:B:N (N values from A to "
                                        "B) or key=V1,V2 (repeatable; the Cartesian product is run)"),
          out: Optional[Path] = typer.Option(None, "--out", "-o", help="sweep folder (default "
                                             "runs/sweep_<name>)"),
          scheduler: Optional[str] = typer.Option(None, "--scheduler", help="address of a running "
                                                  "Dask scheduler (default: a LocalCluster)"),
          workers: Optional[int] = typer.Option(None, "--workers", help="LocalCluster workers "
                                                "(default: cores / threads per worker)"),
          threads_per_worker: int = typer.Option(1, "--threads-per-worker",
                                                 help="Numba threads per member"),
          retry_failed: bool = typer.Option(False, "--retry-failed", help="run failed members again"),
          dry_run: bool = typer.Option(False, "--dry-run", help="list the members and each one's "
                                       "particles, steps and wall time; run and write nothing"),
          ) -> None:
    """Run a parameter sweep as Dask tasks (one after another where dask is not installed);
    gather per-member summaries into sweep.nc."""
    from .sweep import run_sweep
    c = _load(case, [])
    out = out or Path("runs") / f"sweep_{c.name}"
    if dry_run:
        _dry_run(case, vary, threads_per_worker)
        return

    def progress(done, running, failed, total):
        typer.echo(f"members: {done} done, {running} running, {failed} failed of {total}", err=True)
    try:
        ds, todo = run_sweep(case, vary, out, scheduler, workers, threads_per_worker, retry_failed,
                             progress, notice=lambda m: typer.echo(f"coastsph: {m}", err=True))
    except ConfigError as e:
        _fail(str(e))
    except OSError as e:
        _fail(f"--out = {str(out)!r}: {e.strerror or e}")
    st = list(ds["status"].values.ravel())
    typer.echo(f"sweep: {len(st)} members ({len(todo)} run now): {st.count('done')} done, "
               f"{st.count('failed')} failed -> {out / 'sweep.nc'}")


def _dry_run(case: str, vary, threads: int) -> None:
    from .estimate import _duration
    from .sweep import dry_run
    try:
        rows = dry_run(case, vary, threads)
    except ConfigError as e:
        _fail(str(e))
    total = 0.0
    for r in rows:
        vals = ", ".join(f"{k} = {v!r}" for k, v in r["values"].items())
        if "error" in r:
            typer.echo(f"member_{r['member']:03d}  {vals}: invalid: {r['error']}")
            continue
        total += r["wall_s"]
        typer.echo(f"member_{r['member']:03d}  {vals}: {r['particles']} particles, about "
                   f"{r['steps']} steps, about {_duration(r['wall_s'])} on {threads} thread(s)")
    how = rows[0].get("how", "") if rows else ""
    typer.echo(f"{len(rows)} members, about {_duration(total)} of one worker's time in all ({how}); "
               "nothing was run or written")


@app.command()
def validate(case: str = typer.Argument(..., help=CASE_HELP),
             set_: List[str] = typer.Option([], "--set", help=SET_HELP),
             run_dir: Optional[Path] = typer.Option(None, "--run-dir", help="run folder to use or "
                                                    "create (default runs/<name>)"),
             out: Optional[Path] = typer.Option(None, "--out", "-o", help="report folder (default "
                                                "RUN_DIR/report)"),
             unfinished: bool = typer.Option(False, "--unfinished", help="report a run that "
                                             "stopped early (blow-up, signal) as far as it got"),
             progress: bool = typer.Option(True, "--progress/--no-progress")) -> None:
    """Run a case (or reuse a finished run) and write a report against its measured data."""
    from .validate import validate as do
    c = _load(case, set_)
    run_dir = run_dir or Path("runs") / c.name
    out = out or run_dir / "report"
    try:
        rows = do(c, run_dir, out, progress=progress, unfinished=unfinished)
    except BlowUpError as e:
        _fail(str(e), 3)
    except (ConfigError, FileNotFoundError) as e:
        _fail(str(e))
    for name, var, a in rows:
        if a is not None:
            typer.echo(f"{name:10s} {var:10s} A_r = {a.A_r:.3f}  P_d = {a.P_d:.3f}")
    typer.echo(f"wrote {out / 'report.md'}")


@app.command()
def report(run_dir: Path = typer.Argument(..., help="a finished run folder (coastsph run --out), "
                                      "or a sweep folder over wavemaker.seed"),
           set_: List[str] = typer.Option([], "--set", help="design.* or validation.* keys to "
                                          "change for the report (the run is not repeated)"),
           out: Optional[Path] = typer.Option(None, "--out", "-o", help="report folder (default "
                                              "RUN_DIR/report)"),
           unfinished: bool = typer.Option(False, "--unfinished", help="report a run that "
                                           "stopped early as far as it got")) -> None:
    """Write the report of a finished run, measurements or not: its probes and the design
    answers (overtopping, run-up, wave loads) beside EurOtop (2018) and Goda (2000).  On a
    sweep folder over wavemaker.seed only: the records pooled into one answer."""
    from ..case.load import load_case
    from .validate import validate as do
    from .records import is_sweep, report_records
    if not (run_dir / "case.toml").is_file() and is_sweep(run_dir):
        # a sweep over wavemaker.seed: its records pooled into one design answer
        if set_:
            _fail(f"--set {set_[0]!r}: a sweep report takes no --set")
        try:
            path = report_records(run_dir, out or run_dir / "report")
        except (ConfigError, FileNotFoundError) as e:
            _fail(str(e))
        typer.echo(f"wrote {path}")
        return
    if not (run_dir / "case.toml").is_file():
        _fail(f"run folder {str(run_dir)!r}: not a coastsph run folder (no case.toml)")
    bad = [s for s in set_ if not s.startswith(("design.", "validation."))]
    if bad:
        _fail(f"--set {bad[0]!r}: a report can only change design.* and validation.* keys")
    out = out or run_dir / "report"
    try:
        c = load_case(run_dir / "case.toml", set_, trusted=True)
        do(c, run_dir, out, run_if_needed=False, unfinished=unfinished, title="Report")
    except (ConfigError, FileNotFoundError) as e:
        _fail(str(e))
    typer.echo(f"wrote {out / 'report.md'}")


@app.command()
def calibrate(run_dir: Path = typer.Argument(..., help="a finished run of an irregular sea, "
                                             "best in the empty flume"),
              gauge: str = typer.Option(..., "--gauge", help="the surface gauge to match (the "
                                        "first one past the paddle)"),
              bands: int = typer.Option(8, "--bands", min=1, max=100, help="frequency bands "
                                        "across the components"),
              start: Optional[float] = typer.Option(None, "--start", help="start of the record "
                                                    "(s; default: the ramp plus the travel to "
                                                    "the gauge)")) -> None:
    """Compare the sea a run made at a gauge with its target, band by band, and print the
    wavemaker.correction that asks the paddle for the missing height (written to
    RUN_DIR/correction.toml)."""
    import xarray as xr

    from ..case.load import load_case
    from ..wavemakers.calibration import paddle_correction
    if not (run_dir / "case.toml").is_file() or not (run_dir / "probes.nc").is_file():
        _fail(f"run folder {str(run_dir)!r}: not a finished coastsph run (no case.toml, probes.nc)")
    try:
        c = load_case(run_dir / "case.toml", [], trusted=True)
        with xr.open_dataset(run_dir / "probes.nc") as ds:
            pairs, rows = paddle_correction(c, ds.load(), gauge, bands, start)
    except (ConfigError, ValueError) as e:
        _fail(str(e))
    typer.echo("| band (Hz) | target Hm0 part (m) | measured (m) | factor |")
    typer.echo("|---|---|---|---|")
    for r in rows:
        note = "" if r["measured_band"] else " (weak: nearest band's)"
        typer.echo(f"| {r['f0']:.3f}-{r['f1']:.3f} | {4 * r['target'] ** 0.5:.4f} | "
                   f"{4 * r['measured'] ** 0.5:.4f} | {r['factor']:.3f}{note} |")
    value = "[" + ", ".join(f"[{f:g}, {k:g}]" for f, k in pairs) + "]"
    (run_dir / "correction.toml").write_text(f"# coastsph calibrate {run_dir} --gauge {gauge}\n"
                                             f"[wavemaker]\ncorrection = {value}\n")
    typer.echo(f"--set 'wavemaker.correction={value}'")
    typer.echo(f"wrote {run_dir / 'correction.toml'}")


def _done(res, out) -> None:
    sim = res.simulation
    if sim.stop_reason == "signal":
        typer.echo(f"coastsph: interrupted at t = {sim.model.time:.6g} s, step "
                   f"{sim.model.iteration}; checkpoint written; continue with "
                   f"'coastsph run --resume {out}'", err=True)
        raise typer.Exit(130)
    from .results import result_lines
    m = sim.model
    typer.echo(f"done: t = {m.time:.4g} s, {m.iteration} steps, {m.n} particles, wall "
               f"{sim.wall_time:.1f} s ({m.n * m.iteration / max(sim.wall_time, 1e-9):.3g} "
               f"particle-steps/s), fluid removed {m.removed} -> {out}")
    for line in result_lines(res.results):
        typer.echo(f"  {line}")
    if res.warnings:
        typer.echo(f"  {len(res.warnings)} warning(s) before the run: see {out / 'run.log'}")


# keys a resumed run may change: the stop time and the density-removal guard (logged in run.log)
RESUMABLE_KEYS = ("end_time=", "time.remove_density_outside=", "time.remove_density_limit=")


def _resume(run_dir: Path, sets, progress: bool) -> None:
    from ..case.load import load_case
    from .runner import run_case
    if not (run_dir / "case.toml").is_file():
        _fail(f"--resume {str(run_dir)!r}: not a coastsph run folder (no case.toml)")
    bad = [s for s in sets if not s.startswith(RESUMABLE_KEYS)]
    if bad:
        _fail(f"--set {bad[0]!r}: a resumed run can only change "
              + ", ".join(k.rstrip('=') for k in RESUMABLE_KEYS))
    try:
        c = load_case(run_dir / "case.toml", sets, trusted=True)
        res = run_case(c, run_dir, progress=progress, resume=True, handle_signals=True,
                       report=lambda m: typer.echo(f"coastsph: {m}", err=True))
    except ConfigError as e:
        _fail(str(e))
    except BlowUpError as e:
        _fail(str(e), 3)
    except OSError as e:
        _fail(f"output folder = {str(run_dir)!r}: {e.strerror or e}")
    _done(res, run_dir)


@app.command()
def plot(run_dir: Path = typer.Argument(..., help="a finished (or interrupted) run folder"),
         animate: bool = typer.Option(True, "--animate/--no-animate",
                                      help="also write an animation (GIF, or MP4 with ffmpeg)"),
         out: Optional[Path] = typer.Option(None, "--out", "-o", help="folder (default RUN_DIR/plots)")) -> None:
    """Draw a run: probe series (against measured data named in the case), snapshots, animation."""
    from ..output.plotting import plot_run
    if not (run_dir / "summary.json").is_file():
        _fail(f"run_dir = {str(run_dir)!r}: not a coastsph run folder (no summary.json)")
    for p in plot_run(run_dir, animate=animate, out=out):
        typer.echo(f"wrote {p}")


def main() -> None:
    try:
        app()
    except KeyboardInterrupt:
        typer.echo("coastsph: interrupted", err=True)
        sys.exit(130)


if __name__ == "__main__":
    main()
