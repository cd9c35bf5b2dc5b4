"""The ``coastsph`` command line.

Bad input gives one line on stderr naming the parameter, exit code 2, no traceback, and no
output folder is created; a numerical blow-up gives one line and exit code 3.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Optional

import typer
from pydantic import ValidationError

from .errors import BlowUpError, ConfigError, format_validation_error

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="coastsph: WCSPH-LES simulation of waves over coastal structures (2-D).")

CASES = {"dambreak": "the paper's dam break: 1 m x 2 m column in a 4 m tank (Fig. 1-2)"}
CLI_NAMES = {"spacing": "--dx", "end_time": "--end-time", "filter_every": "--filter-every",
             "output_every": "--output-every", "image_times": "--image-times"}


def _fail(msg: str, code: int = 2) -> None:
    typer.echo(f"coastsph: error: {msg}", err=True)
    raise typer.Exit(code)


def _case_from_options(name: str, **opts):
    from .params import DamBreakCase
    if name not in CASES:
        import difflib
        near = difflib.get_close_matches(name, list(CASES), n=1)
        hint = f" (did you mean {near[0]!r}?)" if near else ""
        raise ConfigError(f"case = {name!r}: unknown case{hint}; see 'coastsph cases'")
    data: dict = {k: v for k, v in opts.items() if v is not None and k not in ("physics", "time")}
    data["physics"] = {k: v for k, v in opts.get("physics", {}).items() if v is not None}
    data["time"] = {k: v for k, v in opts.get("time", {}).items() if v is not None}
    try:
        return DamBreakCase(**data)
    except ValidationError as e:
        msg = format_validation_error(e)
        for key, flag in CLI_NAMES.items():
            if msg.startswith(key + " ") or msg.startswith(key + ":"):
                msg = f"{key} ({flag}){msg[len(key):]}"
        raise ConfigError(msg) from None


@app.command()
def cases() -> None:
    """List the built-in cases."""
    for k, v in CASES.items():
        typer.echo(f"{k:12s} {v}")


@app.command()
def params() -> None:
    """Print every parameter with its default, unit and meaning (Markdown)."""
    from .params import parameter_table
    typer.echo(parameter_table())


@app.command()
def run(
    case: str = typer.Argument(..., help="built-in case name (see 'coastsph cases')"),
    end_time: Optional[float] = typer.Option(None, "--end-time", help="simulated end time (s)"),
    dx: Optional[float] = typer.Option(None, "--dx", help="particle spacing (m)"),
    mls: Optional[bool] = typer.Option(None, "--mls/--no-mls", help="MLS density filter on/off"),
    filter_every: Optional[int] = typer.Option(None, "--filter-every", help="filter every N steps"),
    fixed_dt: Optional[float] = typer.Option(None, "--fixed-dt", help="fixed time step (s); default adaptive"),
    output_every: Optional[float] = typer.Option(None, "--output-every", help="VTK/front interval (s)"),
    image_times: Optional[str] = typer.Option(None, "--image-times",
                                              help="comma-separated times of pressure PNGs (s)"),
    out: Path = typer.Option(Path("runs/dambreak"), "--out", "-o", help="output folder"),
    compare_mls: bool = typer.Option(False, "--compare-mls",
                                     help="run with and without MLS and draw them side by side"),
    progress: bool = typer.Option(True, "--progress/--no-progress", help="show a progress bar"),
) -> None:
    """Run a case and write VTK (ParaView), pressure PNGs, the surge front CSV and a summary."""
    from .runner import comparison_figure, hydrostatic_scale, run_dambreak
    physics = {"density_filter": None if mls is None else ("mls" if mls else "none"),
               "filter_every": filter_every}
    timep = {"dt_mode": "fixed" if fixed_dt is not None else None, "dt": fixed_dt}
    try:
        times = None
        if image_times is not None:
            try:
                times = [float(t) for t in image_times.split(",") if t.strip()]
            except ValueError:
                raise ConfigError(f"image_times (--image-times) = {image_times!r}: not a list of numbers")
        c = _case_from_options(case, end_time=end_time, spacing=dx, output_every=output_every,
                               image_times=times, physics=physics, time=timep)
        if compare_mls and not [t for t in c.image_times if t <= c.end_time]:
            raise ConfigError(f"image_times (--image-times) = {c.image_times}: --compare-mls needs "
                              f"at least one time <= end_time = {c.end_time} s")
    except ConfigError as e:
        _fail(str(e))
    try:
        if compare_mls:
            results = {}
            for lab, filt in (("no filter", "none"), ("MLS", "mls")):
                cc = c.model_copy(update={"physics": c.physics.model_copy(update={"density_filter": filt})})
                sub = out / ("no_filter" if filt == "none" else "mls")
                typer.echo(f"running {lab} -> {sub}")
                results[lab] = run_dambreak(cc, sub, progress=progress)
            path = comparison_figure(results, out / "mls_comparison.png", vmax=hydrostatic_scale(c))
            typer.echo(f"wrote {path}")
        else:
            res = run_dambreak(c, out, progress=progress)
            sim = res.simulation
            typer.echo(f"done: t = {sim.model.time:.4g} s, {sim.model.iteration} steps, "
                       f"{sim.model.n} particles, wall {sim.wall_time:.1f} s -> {out}")
    except BlowUpError as e:
        _fail(str(e), 3)
    except ConfigError as e:
        _fail(str(e))
    except OSError as e:
        _fail(f"output folder = {str(out)!r}: {e.strerror or e}")


def main() -> None:
    try:
        app()
    except KeyboardInterrupt:
        typer.echo("coastsph: interrupted", err=True)
        sys.exit(130)


if __name__ == "__main__":
    main()
