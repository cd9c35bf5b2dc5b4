"""``coastsph validate CASE``: run a case (or reuse a finished run) and write a report folder -
Markdown and PNG figures - comparing its probes with the measurements named in the case.

Clocks: laboratory series rarely start when the simulation does.  ``validation.align`` chooses
how the data are put on the run's clock: by each probe's ``data_time_shift`` ('none'), by
matching the time of the highest crest at ``validation.align_probe`` ('crest', for a solitary
wave), or by the lag that best correlates the two signals there ('phase', for regular waves).
The one shift found is applied to every probe; the report states it.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from ..output.plotting import save_report_figure
from ..sph.particles import FLUID


def _data(p) -> np.ndarray | None:
    """The probe's measurements on the data's own clock (scaled to SI)."""
    from ..probes.base import read_measurements
    return read_measurements(p.data, p.data_scale) if p.data else None


def _series(ds, probe) -> tuple[np.ndarray, np.ndarray, str, str]:
    for var in ds.data_vars:
        if ds[var].ndim == 2 and probe.name in list(ds[ds[var].dims[1]].values):
            fam = ds[var].dims[1]
            from ..probes import REGISTRY
            pref = REGISTRY[probe.type].data_variable
            if pref is not None and pref in ds and fam in ds[pref].dims:
                var = pref
            return ds.time.values, ds[var].sel({fam: probe.name}).values, var, ds[var].attrs.get("units", "")
    raise KeyError(probe.name)


def clock_shift(case, ds) -> tuple[float | None, str]:
    """Seconds to add to data times to put them on the run's clock, and how it was found."""
    v = case.validation
    if v.align == "none" or v.align_probe is None:
        return None, "each probe's data_time_shift"
    probe = next(p for p in case.probes if p.name == v.align_probe)
    d = _data(probe)
    t, y, _, _ = _series(ds, probe)
    if v.align == "crest":
        shift = float(t[np.argmax(y)] - d[np.argmax(d[:, 1]), 0])
        return shift, f"highest crest at {probe.name} matched"
    # phase: the lag in [-T, T] (T the data record) of best correlation on a common grid
    dt = float(np.median(np.diff(t)))
    best = (-np.inf, 0.0)
    span = d[-1, 0] - d[0, 0]
    for lag in np.arange(t[0] - d[0, 0] - span, t[-1] - d[0, 0] + dt, dt):
        tt = d[:, 0] + lag
        m = (tt >= t[0]) & (tt <= t[-1])
        if m.sum() < 0.5 * len(d):
            continue
        ys = np.interp(tt[m], t, y)
        if ys.std() == 0:
            continue
        r = float(np.corrcoef(ys, d[m, 1])[0, 1])
        if r > best[0]:
            best = (r, float(lag))
    return best[1], f"lag of best correlation at {probe.name} (r = {best[0]:.3f})"


def impact(t, p, H: float, rho: float = 1000.0, g: float = 9.81) -> dict:
    """The first impact of a wall-pressure series (t in s, p in Pa) in dam-break units: the
    arrival (the first time p exceeds 0.05 rho g H), the impact peak (the largest p within one
    time unit sqrt(H/g) of the arrival) over rho g H and its time in t sqrt(g/H); the plateau,
    the mean over 1 to 3 time units after the arrival; and the noise, the standard deviation of
    p minus its 5 ms running mean from a quarter time unit after the peak (past the spike) to the
    end (both over rho g H; NaN where the series never arrives, is too short, or is too coarse
    for a 5 ms mean)."""
    t = np.asarray(t, float)
    p = np.asarray(p, float)
    T = math.sqrt(H / g)
    P = rho * g * H
    nan = {"arrival": math.nan, "peak": math.nan, "peak_time": math.nan, "plateau": math.nan,
           "noise": math.nan}
    hit = np.nonzero(p > 0.05 * P)[0]
    if hit.size == 0:
        return {**nan, "peak": 0.0}
    ta = t[hit[0]]
    first = (t >= ta) & (t <= ta + T)
    k = int(np.nonzero(first)[0][np.nanargmax(p[first])])
    tp = t[k]
    win = (t >= ta + 1.0 * T) & (t <= ta + 3.0 * T)
    plateau = float(np.nanmean(p[win])) / P if win.sum() >= 3 else math.nan
    after = t > tp + 0.25 * T          # after the impact spike itself
    noise = math.nan
    if after.sum() > 10:
        dt = float(np.median(np.diff(t)))
        n = max(1, int(round(0.005 / dt)))
        if n > 1 and after.sum() > 2 * n:
            q = p[after]
            mean = np.convolve(q, np.ones(n) / n, mode="same")
            core = slice(n, q.size - n)
            noise = float(np.std((q - mean)[core])) / P
    return {"arrival": ta / T, "peak": float(p[k]) / P, "peak_time": tp / T, "plateau": plateau,
            "noise": noise}


def _inside_walls(s: dict) -> str:
    """The run summary's count of fluid found inside walls (checked at every output), as a
    table cell."""
    if "fluid_inside_walls_max" not in s:
        return "not counted (a run of coastsph before 0.3)"
    if not s["fluid_inside_walls_max"]:
        return "none at any output"
    t, x, z = s["fluid_inside_walls_first"]
    deep = s.get("fluid_inside_walls_deepest_m")
    depth = f", at most {deep * 1000:.1f} mm behind the surface" if deep is not None else ""
    return (f"**up to {s['fluid_inside_walls_max']} particles, at {s['fluid_inside_walls_outputs']}"
            f" outputs**{depth}; first at t = {t:.3f} s, x = {x:.3f} m, z = {z:.3f} m")


def numerics(ph) -> str:
    """One line on the numerical set of a run: the keys a reader needs to reproduce it."""
    walls = f"{ph.boundary} walls"
    if ph.boundary == "mdbc":
        walls += f" ({ph.wall_pressure} pressure)"
    parts = [f"preset {ph.preset}", f"h = {ph.h_factor:g} spacings", walls]
    if ph.density_filter != "none":
        every = (f"every {ph.filter_interval:g} s" if ph.filter_interval is not None
                 else f"every {ph.filter_every} steps")
        parts.append(f"{ph.density_filter.upper()} filter {every}")
    if ph.density_diffusion > 0:
        parts.append(f"density diffusion {ph.density_diffusion:g}")
    parts.append(f"{ph.viscosity} viscosity" + (" + SPS" if ph.sps else ""))
    if ph.xsph_eps > 0:
        parts.append(f"XSPH {ph.xsph_eps:g}")
    if ph.boundary == "mdbc" and ph.wall_continuity != "wall":
        parts.append("continuity with the mirrored flow")
    if ph.shifting != "none":
        parts.append(f"{ph.shifting} shifting" + (" (in continuity too)" if ph.shifting_continuity else ""))
    if ph.artificial_pressure > 0:
        parts.append(f"artificial pressure {ph.artificial_pressure:g}")
    return ", ".join(parts)


def free_surface(x, z, kind, spacing, x0, x1):
    """Top of the water (m) in bins of 2 spacings across [x0, x1]."""
    fl = kind == FLUID
    edges = np.arange(x0, x1 + 2 * spacing, 2 * spacing)
    idx = np.digitize(x[fl], edges)
    top = np.full(edges.size - 1, np.nan)
    zf = z[fl]
    for i in range(1, edges.size):
        s = idx == i
        if s.any():
            top[i - 1] = zf[s].max() + 0.5 * spacing
    return 0.5 * (edges[:-1] + edges[1:]), top


def built_structures(case):
    from ..config.bed import structure_polygon
    return [structure_polygon(s_, case) for s_ in case.structures]


def validate(case, run_dir: Path, report_dir: Path, run_if_needed: bool = True, progress=False,
             unfinished: bool = False, title: str = "Validation", answers: dict | None = None):
    """Write ``report_dir/report.md`` and its figures; returns the table rows.  ``unfinished``:
    report a run that stopped early (a blow-up, a signal) as far as it got, saying so at the top.
    The report ends with the design answers (:mod:`coastsph.app.report` for irregular and
    focused waves, :mod:`coastsph.app.wave_answers` for regular and solitary ones), whose
    numbers are put into ``answers`` when given."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import xarray as xr
    from ..output.plotting import read_frame, scatter_particles, vtk_frames
    from ..waves import agreement
    run_dir = Path(run_dir)
    summary = run_dir / "summary.json"
    s = json.loads(summary.read_text()) if summary.is_file() else None
    stop = s.get("stop_reason") if s is not None else None
    partial = unfinished and s is not None and stop != "stop_time" and (run_dir / "probes.nc").is_file()
    if stop != "stop_time" and not partial:
        if not run_if_needed:
            raise FileNotFoundError(f"{run_dir}: no finished run")
        if s is not None or (run_dir / "checkpoints").is_dir():
            # a stopped, interrupted or blown-up run: never start it again over its checkpoints
            from ..config.errors import ConfigError
            why = (stop or "error") if s is not None else "interrupted"
            raise ConfigError(f"--run-dir {str(run_dir)!r} holds an unfinished run (stop: {why}); "
                              f"continue it with 'coastsph run --resume {run_dir}', report it as "
                              f"far as it got with --unfinished, or give another --run-dir")
        from .runner import run_case
        run_case(case, run_dir, progress=progress)
        s = json.loads(summary.read_text())
    log = run_dir / "run.log"
    text = log.read_text().splitlines() if log.is_file() else []
    report_dir = Path(report_dir)
    report_dir.mkdir(parents=True, exist_ok=True)
    rows = []
    lines = [f"# {title}: {case.name}", ""] + ([case.description, ""] if case.description else []) \
        + ([f"Source: {case.source}", ""] if case.source else [])
    if partial:
        last = [ln for ln in text if ln.startswith(("blow-up:", "stopped:"))]
        lines += [f"**Unfinished run: it stopped at t = {s['time_s']:.4g} s of "
                  f"{case.end_time:g} s (stop: {stop or 'error'}).** "
                  f"Everything below covers the simulated time only." + (f" {last[-1]}" if last else ""), ""]
    lines += [
             "| run | value |", "|---|---|",
             f"| spacing | {case.spacing} m |", f"| numerics | {numerics(case.physics)} |",
             f"| particles | {s['particles']} ({s['fluid']} fluid) |",
             f"| simulated time | {s['time_s']:.4g} s |", f"| steps | {s['steps']} |",
             f"| wall time | {s['wall_s']:.0f} s |", f"| coastsph | {s['coastsph_version']} |",
             f"| fluid removed | {s.get('removed_particles', 0)} particles, "
             f"{s.get('removed_for_density', 0)} of them for their density |",
             f"| fluid inside walls | {_inside_walls(s)} |"]
    if s.get("max_fluid_speed_m_s"):
        lines.append(f"| largest fluid speed | {s['max_fluid_speed_m_s']:.3g} m/s at t = "
                     f"{s['max_fluid_speed_time_s']:.3g} s: c0 = {s['c0']:.3g} m/s is "
                     f"{s['c0_over_max_fluid_speed']:.3g} times it (Monaghan's limit: 10)"
                     + (f"; the flow allows physics.sound_speed_factor down to "
                        f"{s['sound_speed_factor_allowed']:.3g} (used: "
                        f"{case.physics.sound_speed_factor:g})"
                        if s.get("sound_speed_factor_allowed") else "") + " |")
    if case.physics.boundary == "mdbc" and "no_penetration_corrections" in s:
        n = s["no_penetration_corrections"]
        lines.append(f"| no-penetration corrections | {n} ({n / max(s['steps'], 1):.2f} a step) |")
    lines.append("")
    if s.get("warnings"):
        lines += ["Warnings before the run (the compromises it made; each also in run.log):", ""] \
            + [f"- {w}" for w in s["warnings"]] + [""]
    changes = [ln for ln in text if ln.startswith(("resumed from", "case changed on resume"))]
    removals = s.get("density_removals", [])     # (step, time, count, x, z, rho) per removal
    if removals:
        xs_r = [r[3] for r in removals]
        changes.append(f"{sum(r[2] for r in removals)} fluid particles removed for their density in "
                       f"{len(removals)} events, t = {removals[0][1]:.3f}-{removals[-1][1]:.3f} s, "
                       f"x = {min(xs_r):.2f}-{max(xs_r):.2f} m (each in run.log)")
    if changes:
        lines += ["From the run log:", ""] + [f"- {ln}" for ln in changes] + [""]
    with xr.open_dataset(run_dir / "probes.nc") as ds:
        ds = ds.load()
    shift, how = clock_shift(case, ds)
    with_data = [p for p in case.probes if p.data]
    if with_data and shift is None:
        lines += ["Clock: data times are shifted by each probe's data_time_shift.", ""]
    elif with_data:
        lines += [f"Clock: data times are shifted by {shift:+.3f} s ({how}).", ""]
    if with_data:
        fig, axes = plt.subplots(len(with_data), 1, figsize=(8, 2.0 * len(with_data) + 0.6),
                                 squeeze=False, dpi=100)
        for ax, p in zip(axes[:, 0], with_data):
            d = _data(p)
            sh = p.data_time_shift if shift is None else shift
            td = d[:, 0] + sh
            t, y, var, units = _series(ds, p)
            ax.plot(t, y, lw=1.0, label="coastsph")
            ax.plot(td, d[:, 1], "k.", ms=2.5, label="measured")
            w = case.validation.window
            sel = np.ones(td.size, bool) if w is None else (d[:, 0] >= w[0]) & (d[:, 0] <= w[1])
            try:
                a = agreement(t, y, td[sel], d[sel, 1])
                rows.append((p.name, var, a))
                ax.set_title(f"{p.name}: A_r = {a.A_r:.2f}, P_d = {a.P_d:.2f}", fontsize=8)
            except ValueError:
                rows.append((p.name, var, None))
            ax.set_ylabel(f"{p.name} {var} ({units})", fontsize=8)
            ax.legend(fontsize=7)
            ax.set_xlim(max(t[0], td[0]), min(t[-1], td[-1]) if td[-1] > t[0] else t[-1])
        axes[-1, 0].set_xlabel("t (s), run clock")
        fig.tight_layout()
        save_report_figure(fig, report_dir / "gauges.png")
        plt.close(fig)
        lines += ["![gauges](gauges.png)", "", "| probe | quantity | A_r | P_d | RMSE | r | samples |",
                  "|---|---|---|---|---|---|---|"]
        for name, var, a in rows:
            if a is None:
                lines.append(f"| {name} | {var} | - | - | - | - | no overlap |")
            else:
                lines.append(f"| {name} | {var} | {a.A_r:.3f} | {a.P_d:.3f} | {a.rmse:.4f} | "
                             f"{a.correlation:.3f} | {a.n} |")
        lines.append("")
    H = case.validation.reference_height
    pressures = [p for p in case.probes if p.data and p.type == "pressure"]
    if H is not None and pressures:
        ph = case.physics
        lines += [f"Wall pressure impacts (H = {H:g} m; times t sqrt(g/H), pressures over rho g H; "
                  "the arrival is when p first exceeds 0.05, the impact peak the largest p within "
                  "one time unit of it, the plateau the mean from 1 to 3 time units after the "
                  "arrival, the noise the standard deviation of the series minus its 5 ms running "
                  "mean from 0.25 after the peak):",
                  "", "| probe | arrival, run / measured | impact peak, run / measured | peak time, "
                  "run / measured | plateau, run / measured | noise, run |",
                  "|---|---|---|---|---|---|"]
        for p in pressures:
            d = _data(p)
            sh = p.data_time_shift if shift is None else shift
            t, y, _, _ = _series(ds, p)
            run = impact(t, y, H, ph.rho0, ph.gravity)
            lab = impact(d[:, 0] + sh, d[:, 1], H, ph.rho0, ph.gravity)
            lines.append(f"| {p.name} | {run['arrival']:.2f} / {lab['arrival']:.2f} | "
                         f"{run['peak']:.3f} / {lab['peak']:.3f} | "
                         f"{run['peak_time']:.2f} / {lab['peak_time']:.2f} | "
                         f"{run['plateau']:.3f} / {lab['plateau']:.3f} | {run['noise']:.3f} |")
        lines.append("")
    no_data = [p for p in case.probes if not p.data]
    if no_data:
        # probes with nothing to compare against: their series as they are
        fig, axes = plt.subplots(len(no_data), 1, figsize=(8, 1.5 * len(no_data) + 0.6),
                                 squeeze=False, sharex=True, dpi=90)
        for ax, p in zip(axes[:, 0], no_data):
            try:
                t, y, var, units = _series(ds, p)
            except KeyError:
                continue
            ax.plot(t, y, lw=0.8)
            ax.set_ylabel(f"{p.name}\n{var} ({units})", fontsize=7)
            ax.tick_params(labelsize=7)
        axes[-1, 0].set_xlabel("t (s), run clock")
        fig.tight_layout()
        save_report_figure(fig, report_dir / "series.png")
        plt.close(fig)
        lines += ["Probes without measurements (run clock):", "", "![series](series.png)", ""]
    # regular waves: heights, harmonics, reflection and transmission over the last whole periods
    wm = case.wavemaker
    if wm is not None and wm.wave == "regular" and "eta" in ds:
        from ..waves import separate, zero_crossing
        from .wave_answers import regular_record
        T = wm.period
        t = ds.time.values
        t0, nper, why = regular_record(case, t)
        if nper < 2:
            lines += [f"No regular-wave statistics: fewer than 2 whole periods at the structure "
                      f"({why or 'the run is too short'}).", ""]
        if nper >= 2:
            w = t >= t0 - 1e-9
            lines += [f"Regular-wave statistics over the last {nper} periods ({t0:.2f}-{t[-1]:.2f} s)"
                      + (f"; fewer than asked: {why}" if why else "") + ":", "",
                      "| gauge | x (m) | H mean (m) | a1 (m) | a2 (m) | a3 (m) |", "|---|---|---|---|---|---|"]
            names = [str(n) for n in ds["surface_gauge"].values]
            xs = [float(v) for v in ds["surface_gauge_x"].values]
            for j, name in enumerate(names):
                e = ds["eta"].values[w, j]
                tt = t[w]
                z = zero_crossing(tt, e)
                amps = []
                for k in (1, 2, 3):
                    om = 2 * math.pi * k / T
                    amps.append(2 * abs(np.mean((e - e.mean()) * np.exp(-1j * om * tt))))
                lines.append(f"| {name} | {xs[j]:.3f} | {z.H_mean:.4f} | {amps[0]:.4f} | {amps[1]:.4f} | "
                             f"{amps[2]:.4f} |")
            lines.append("")
            sep = [n for n in ("S1", "S2", "S3") if n in names]
            if len(sep) >= 2:
                idx = [names.index(n) for n in sep]
                depth = case.water.level - float(np.interp(xs[idx[0]], *np.asarray(case.bathymetry.points).T))
                sp = separate(t[w], ds["eta"].values[w][:, idx].T, [xs[i] for i in idx], depth,
                              fmin=0.5 / T, fmax=1.5 / T)
                lines += [f"Incident/reflected separation at {', '.join(sep)}: incident H = "
                          f"{sp.H_incident:.4f} m, reflection coefficient Kr = {sp.Kr:.3f}.", ""]
                for n in ("T1", "T2"):
                    if n in names:
                        z = zero_crossing(t[w], ds["eta"].values[w, names.index(n)])
                        lines.append(f"Transmission coefficient at {n}: Kt = H({n}) / H_incident = "
                                     f"{z.H_mean / sp.H_incident:.3f}.")
                lines.append("")
            lines += _per_wave_table(ds, t, t0, T, nper)
    # sea states: the design answers (overtopping, run-up and loads beside the manuals)
    kind = getattr(wm, "wave", None) if wm is not None else None
    if kind in ("irregular", "focused", "regular", "solitary"):
        if kind in ("regular", "solitary"):
            from .wave_answers import wave_answers
            dl, numbers = wave_answers(case, ds, report_dir, s.get("water_level_represented_m"))
        else:
            from .report import design_answers
            dl, numbers = design_answers(case, ds, report_dir)
        lines += dl
        (report_dir / "design.json").write_text(json.dumps(numbers, indent=1, default=float) + "\n")
        if answers is not None:
            answers.update(numbers)
    # every probe's summary, as the run printed it at its end
    from .results import result_lines, run_results
    summary_lines = result_lines(run_results(case, ds))
    if len(summary_lines) > 1:
        lines += ["The run's summary (as printed at its end; forces are total, with the "
                  "still-water load and the peak above it):", ""] \
            + [f"- {ln}" for ln in summary_lines] + [""]
    # snapshots and free-surface profiles
    frames = vtk_frames(run_dir)
    snaps = case.validation.snapshot_times
    if frames and snaps:
        off = shift if shift is not None else 0.0
        ft = np.array([f[0] for f in frames])
        fig, axes = plt.subplots(len(snaps), 2, figsize=(13, 2.3 * len(snaps) + 0.5), squeeze=False,
                                 dpi=90, gridspec_kw={"width_ratios": [2, 1]})
        L = case.flume.length
        # frame the structures (and 2.5 m in front of them) when there are any
        xa = max(0.0, min(float(p.bounds[0]) for p in (built_structures(case))) - 2.5) \
            if case.structures else 0.0
        for i, ts in enumerate(snaps):
            k = int(np.argmin(np.abs(ft - (ts + off))))
            x, z, dat = read_frame(frames[k][1])
            ax = axes[i, 0]
            fl = dat["kind"] == FLUID
            view = x >= xa - 1e-9
            zt = float(z[view & fl].max()) + 0.05 if (view & fl).any() else float(z.max())
            zb = float(z[view].min())
            ax.set_xlim(xa, L + 0.05)
            ax.set_ylim(zb, zt)
            scatter_particles(ax, x[view], z[view], dat["pressure"][view], dat["kind"][view],
                              case.spacing, max(float(np.percentile(dat["pressure"][fl], 99)), 1.0),
                              L - xa, zt - zb)
            ax.set_aspect("auto")
            ax.set_title(f"t = {ts:.2f} s (data clock) = {ft[k]:.2f} s (run)", fontsize=8)
            xc, top = free_surface(x, z, dat["kind"], case.spacing, xa, L)
            axes[i, 1].plot(xc, top, "b-", lw=0.8)
            axes[i, 1].set_title("free surface (top of the water)", fontsize=8)
        fig.tight_layout()
        save_report_figure(fig, report_dir / "snapshots.png")
        plt.close(fig)
        lines += ["![snapshots](snapshots.png)", ""]
    (report_dir / "report.md").write_text("\n".join(lines) + "\n")
    return rows


def _per_wave_table(ds, t, t0: float, T: float, nper: int) -> list[str]:
    """Markdown lines: wave by wave over the last ``nper`` whole periods (from ``t0``, s), the
    volume each overtopping section passed and the largest |fx| of each force probe, then
    their mean and largest (a design reads the per-wave maximum, not the run's one spike)."""
    sections = [str(n) for n in ds["overtopping_section"].values] if "overtopped_volume" in ds else []
    forces = [str(n) for n in ds["force_probe"].values] if "fx" in ds else []
    if not (sections or forces):
        return []
    head = ["wave", "t (s)"] + [f"V {n} (m^3/m)" for n in sections] + [f"peak F {n} (N/m)" for n in forces]
    rows = []
    vals = []
    for k in range(nper):
        a, b = t0 + k * T, t0 + (k + 1) * T
        row = []
        for n in sections:
            v = ds["overtopped_volume"].sel(overtopping_section=n).values
            row.append(float(np.interp(b, t, v)) - float(np.interp(a, t, v)))
        w = (t >= a - 1e-9) & (t <= b + 1e-9)
        for n in forces:
            fx = ds["fx"].sel(force_probe=n).values[w]
            row.append(float(np.nanmax(np.abs(fx))) if fx.size else math.nan)
        vals.append(row)
        cells = [f"{x:.5f}" for x in row[:len(sections)]] + [f"{x:.1f}" for x in row[len(sections):]]
        rows.append(f"| {k + 1} | {a:.2f}-{b:.2f} | " + " | ".join(cells) + " |")
    arr = np.array(vals)
    fmt = ["{:.5f}"] * len(sections) + ["{:.1f}"] * len(forces)
    mean = " | ".join(f.format(x) for f, x in zip(fmt, arr.mean(axis=0)))
    top = " | ".join(f.format(x) for f, x in zip(fmt, arr.max(axis=0)))
    return ([f"Wave by wave over the last {nper} whole periods:", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)] + rows +
            [f"| mean | | {mean} |", f"| largest | | {top} |", ""])
