"""The design answers of a regular wave train or a solitary wave, for ``coastsph report`` and
``coastsph validate`` (sea states and focused groups: :mod:`coastsph.app.report`): overtopping,
force and wave height beside the design formulas, each with its range of validity or a line
saying why it does not apply.

- **The record.** Regular waves: the last ``validation.periods`` whole periods of the run, but
  none before the waves reach the structure (the wave maker's start, its ramp and the linear
  group's travel, :func:`coastsph.wavemakers.placement.arrival_time`); when fewer whole periods
  are left the report says so and why.  A solitary wave: the whole run, one wave.
- **The wave at the structure.** The incident height at the toe: separated from the reflected
  wave at ``design.separation`` gauges (Goda & Suzuki 1976) and shoaled linearly (Green's law
  of energy flux, H cg^0.5 constant) from their depth to the toe's; without separation gauges
  the wave maker's height shoaled from the paddle.  A gauge in front of a wall reads the
  incident and reflected waves together, so its own height is not the design height.
- **Freeboard and depth** are those of the run: the crest over the still-water level the
  particles represent (whole lattice rows, :attr:`FlumeGeometry.represented_level`), with the
  case's nominal values beside them.
- **Overtopping**: the volume over the record and per wave, the mean discharge q in l/s per m,
  and the smallest discharge the run resolves, one particle's volume (spacing^2 per metre) over
  the record.  EurOtop (2018) is fitted to irregular seas and does not apply to regular waves;
  for orientation it is evaluated for the irregular sea of the same energy (Hm0 = sqrt(2) H,
  Tm-1,0 = T) and labelled so.  It has nothing for one solitary wave.
- **Force and moment**: the still-water load (the mean before the first wave can reach the
  structure, :func:`coastsph.app.results.still_end`), and above it the peak of each wave (one
  window of one period each, started at the series' lowest point in the first period), their
  mean and largest, and the series' sample noise.  Goda (2000) for an upright wall, with
  H as Hmax and T as T1/3 (Goda's method applied to a regular train, as in model tests), hb
  the depth 5 H seaward, rho the run's rho0.  Goda has no form for a solitary wave (no period).
"""

from __future__ import annotations

import math

import numpy as np

from ..design.goda import goda_wall
from ..probes.structures import series_noise
from .report import _q_prediction, _structure, crest_level, depth_at


# --------------------------------------------------------------------------- the record

def regular_record(case, t) -> tuple[float, int, str]:
    """(start s, whole periods, why fewer than asked or '') of a regular train's record: the
    last ``validation.periods`` whole periods, none before the waves reach the structure."""
    from ..wavemakers.placement import arrival_time
    from .results import structure_x
    T = case.wavemaker.period
    t = np.asarray(t, float)
    end = float(t[-1])
    arrive = arrival_time(case, structure_x(case)) or 0.0
    have = int(math.floor((end - arrive) / T + 1e-9)) if end > arrive else 0
    want = case.validation.periods
    n = max(0, min(want, have))
    why = ""
    if n < want:
        why = (f"validation.periods = {want} asks for {want}, but only {have} whole period(s) "
               f"follow the waves' arrival at the structure at {arrive:.2f} s (the wave "
               f"maker's start, its {getattr(case.wavemaker, 'ramp_periods', 0):g}-period ramp "
               f"and the travel of the group) before the run ends at {end:.2f} s")
    return end - n * T, n, why


# --------------------------------------------------------------------------- helpers

def _shoal(H: float, T: float, d_from: float, d_to: float, g: float) -> float:
    """Linear shoaling of a height H from depth d_from to d_to (H^2 cg constant)."""
    from ..waves import group_velocity
    return H * math.sqrt(group_velocity(T, d_from, g) / group_velocity(T, d_to, g))


def wave_windows(t, y, t0: float, T: float, n: int) -> np.ndarray:
    """The largest y of each of ``n`` windows one period ``T`` long, the first starting at the
    lowest y within one period after ``t0`` (or one period before that, where the n windows
    would run past the record's end), so that each window holds one wave's peak."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    first = (t >= t0 - 1e-9) & (t < t0 + T)
    if not first.any() or not np.isfinite(y[first]).any():
        return np.zeros(0)
    a = float(t[first][int(np.nanargmin(y[first]))])
    if a + n * T > t[-1] + 1e-9 and a - T >= t[0] - 1e-9:
        a -= T          # the n windows end with the record: start one period earlier
    out = []
    for k in range(n):
        w = (t >= a + k * T) & (t < a + (k + 1) * T)
        if w.sum() >= 3 and a + (k + 1) * T <= t[-1] + 1e-9:
            out.append(float(np.nanmax(y[w])))
    return np.asarray(out)


def _f(x, fmt="{:.4g}"):
    return "-" if x is None or not math.isfinite(x) else fmt.format(x)


# --------------------------------------------------------------------------- the answers

def wave_answers(case, ds, report_dir, level: float | None = None) -> tuple[list[str], dict]:
    """Markdown lines of the design answers of a regular or solitary run, and their numbers;
    ``level`` the still-water level the particles represented (default ``water.level``)."""
    wm = case.wavemaker
    solitary = wm.wave == "solitary"
    g = case.physics.gravity
    rho = case.physics.rho0
    dx = case.spacing
    level = case.water.level if level is None else level
    t_all = ds.time.values.astype(float)
    lines = ["## Design answers", ""]
    out: dict = {"wave": wm.wave}
    if t_all.size < 10:
        return lines + ["The run is too short for the design answers.", ""], out
    if solitary:
        t0, n, why, T = float(t_all[0]), 1, "", math.nan
        lines.append(f"Record: the whole run, {t_all[0]:.2f}-{t_all[-1]:.2f} s: one solitary "
                     f"wave, H = {wm.height:g} m at the paddle.")
    else:
        T = wm.period
        t0, n, why = regular_record(case, t_all)
        if n < 1:
            return lines + [f"No whole wave period at the structure: {why}.", ""], out
        lines.append(f"Record: the last {n} whole periods, {t0:.2f}-{t_all[-1]:.2f} s "
                     f"(T = {T:g} s)." + (f" Fewer than asked: {why}." if why else ""))
    t1 = float(t_all[-1])
    w = t_all >= t0 - 1e-9
    t = t_all[w]
    rec = t1 - t0
    out.update({"record_start_s": t0, "record_end_s": t1, "waves": n})
    # ---- the structure, and the freeboard and depth the run had
    s = _structure(case)
    crest = crest_level(case)
    cot = case.design.slope if case.design.slope is not None else getattr(s, "seaward_slope", None)
    vertical = cot == 0.0
    toe_x = (s.toe if s.type != "polygon" else min(p[0] for p in s.points)) if s is not None else None
    depth_toe = depth_at(case, toe_x, level) if toe_x is not None else None
    rc = crest - level if crest is not None else None
    if rc is not None:
        nominal = crest - case.water.level
        lines += ["", f"Structure {s.name!r}: crest z = {crest:.4g} m, "
                  + ("vertical seaward face" if vertical else f"seaward slope 1:{cot:g}")
                  + f"; in the run freeboard Rc = {rc:.4f} m and depth at the toe "
                  f"{depth_toe:.4f} m over the still-water level the particles represent, "
                  f"{level:.4g} m" + (f" (the case's water.level {case.water.level:g} m gives "
                                      f"Rc = {nominal:.4f} m)" if abs(level - case.water.level) > 1e-9
                                      else "") + "."]
        out["structure"] = {"name": s.name, "crest": crest, "Rc": rc, "Rc_nominal": nominal,
                            "depth_toe": depth_toe, "slope": cot}
    else:
        lines += ["", "No sea wall with a crest (set design.crest and design.slope): no design "
                  "formulas."]
    # ---- the wave at the structure
    names = [str(v) for v in ds["surface_gauge"].values] if "eta" in ds else []
    xs = [float(v) for v in ds["surface_gauge_x"].values] if names else []
    eta = ds["eta"].values[w].astype(float) if names else None
    H_inc, how = None, ""
    if names:
        lines += ["", "| gauge | x (m) | largest crest (m) | " +
                  ("its time (s) |" if solitary else "H mean (m) | H largest (m) | waves |"),
                  "|---|---|---|" + ("---|" if solitary else "---|---|---|")]
        from ..waves import zero_crossing
        out["gauges"] = {}
        for j, (nm, x) in enumerate(zip(names, xs)):
            e = eta[:, j]
            if not np.isfinite(e).any():
                continue
            k = int(np.nanargmax(e))
            if solitary:
                out["gauges"][nm] = {"crest": float(e[k]), "crest_time": float(t[k])}
                lines.append(f"| {nm} | {x:.3f} | {e[k]:.4f} | {t[k]:.2f} |")
            else:
                z = zero_crossing(t, e)
                out["gauges"][nm] = {"crest": float(e[k]), "H": z.H_mean, "H_max": z.H_max,
                                     "waves": int(z.heights.size)}
                lines.append(f"| {nm} | {x:.3f} | {e[k]:.4f} | {_f(z.H_mean)} | {_f(z.H_max)} | "
                             f"{z.heights.size} |")
    if not solitary and depth_toe is not None and depth_toe > 0:
        sep = case.design.separation
        if len(sep) >= 2 and all(n_ in names for n_ in sep):
            from ..waves import separate
            idx = [names.index(n_) for n_ in sep]
            d_sep = depth_at(case, xs[idx[0]], level)
            sp = separate(t, eta[:, idx].T, [xs[i] for i in idx], d_sep, fmin=0.5 / T, fmax=1.5 / T)
            H_inc = _shoal(sp.H_incident, T, d_sep, depth_toe, g)
            how = (f"separated from the reflected wave at {', '.join(sep)} (H = "
                   f"{sp.H_incident:.4f} m, Kr = {sp.Kr:.3f} in {d_sep:.3g} m of water) and "
                   f"shoaled linearly to the toe")
            out["incident"] = {"H_separated": sp.H_incident, "Kr": sp.Kr, "H_toe": H_inc}
        else:
            d_p = depth_at(case, wm.x or 0.0, level)
            H_inc = _shoal(wm.height, T, d_p, depth_toe, g)
            how = ("the wave maker's H shoaled linearly from the paddle to the toe: there are no "
                   "design.separation gauges, and a gauge in front of a wall reads the incident "
                   "and reflected waves together")
            out["incident"] = {"H_toe": H_inc}
        lines += ["", f"Incident wave at the toe: H = {H_inc:.4f} m, T = {T:g} s ({how}); "
                  f"H / Δ = {H_inc / dx:.1f} particle spacings."]
    # ---- overtopping
    lines += [""]
    if "overtopped_volume" in ds:
        front = None
        if names and toe_x is not None:
            seaward = [(x, nm) for nm, x in zip(names, xs) if x <= toe_x + 1e-9]
            front = max(seaward)[1] if seaward else None
        out["overtopping"] = {}
        for jj, sec in enumerate(ds["overtopping_section"].values):
            v = np.nan_to_num(ds["overtopped_volume"].values[:, jj].astype(float))
            V = float(v[-1] - np.interp(t0, t_all, v))
            floor = dx * dx / rec
            q = V / rec
            row = {"volume": V, "per_wave": V / n, "q": q, "q_resolution": floor}
            out["overtopping"][str(sec)] = row
            if solitary:
                rise = np.nonzero(np.diff(np.maximum.accumulate(v)) > 1e-12)[0]
                dur = float(t_all[rise[-1] + 1] - t_all[rise[0]]) if rise.size else 0.0
                row["duration"] = dur
                msg = (f"Overtopping at {sec}: the wave put {V:.3g} m^3/m over the crest"
                       + (f" in {dur:.2f} s (a mean {1000 * V / dur:.3g} l/s per m while it "
                          f"lasted)" if dur > 0 else "")
                       + f"; one particle is {dx * dx:.2g} m^3/m, the smallest volume the run "
                       f"counts.")
            elif V < 0.5 * dx * dx:
                msg = (f"Overtopping at {sec}: no water crossed in the record ({V:.2g} m^3/m): q "
                       f"is below what the particles resolve, one particle's volume over the "
                       f"record, {1000 * floor:.3g} l/s per m (one particle is "
                       f"{1000 * dx * dx:.3g} l per m; over {n} waves, {1000 * dx * dx / n:.3g} "
                       f"l per m per wave).")
            else:
                msg = (f"Overtopping at {sec}: {V:.3g} m^3/m in {rec:.1f} s, {V / n:.3g} m^3/m per "
                       f"wave: mean discharge q = {1000 * q:.3g} l/s per m (one particle over the "
                       f"record is {1000 * floor:.3g} l/s per m, the smallest q the run "
                       f"resolves; {V / (dx * dx):.0f} particles' volume crossed).")
            lines.append(msg)
            if front is not None and rc is not None and V < 0.5 * dx * dx:
                top = float(np.nanmax(eta[:, names.index(front)]))
                if top > rc:
                    lines.append(f"The surface at {front} reached {top:.4f} m above still water, "
                                 f"above the freeboard {rc:.4f} m, yet no water crossed: "
                                 + ("physics.boundary = 'dbc' holds water about h off the "
                                    "crest, so thin sheets stop there." if case.physics.boundary == "dbc"
                                    else "the crest of the reflected wave was too thin or short "
                                    "to carry a particle over."))
        lines += [""]
    if rc is not None and cot is not None and rc >= 0:
        if solitary:
            lines += ["EurOtop (2018): its overtopping formulas are for sea states (Hm0, "
                      "Tm-1,0 at the toe); a solitary wave is one wave, so it does not apply.", ""]
        elif H_inc is not None and H_inc > 0:
            hm0 = math.sqrt(2.0) * H_inc
            pred = _q_prediction(hm0, T, rc, cot, depth_toe, g)
            out["eurotop_orientation"] = {"Hm0": hm0, "q": pred.value, "low": pred.low,
                                          "high": pred.high, "valid": pred.valid}
            lines += [f"EurOtop (2018) does not apply to regular waves: its formulas are fitted "
                      f"to irregular seas, in which a few high waves bring most of the water, "
                      f"while a regular train overtops wave by wave or not at all. For "
                      f"orientation only, {pred.equation} for the irregular sea of the same "
                      f"energy (Hm0 = sqrt(2) H = {hm0:.4f} m, Tm-1,0 = T, Rc = {rc:.4f} m, toe "
                      f"depth {depth_toe:.3f} m) gives q = {1000 * pred.value:.3g} l/s per m "
                      f"(90 % band {1000 * pred.low:.3g}-{1000 * pred.high:.3g})"
                      + (" - outside its validity: " + "; ".join(pred.outside_validity)
                         if pred.outside_validity else "") + ".", ""]
    # ---- forces
    if "fx" in ds:
        from ..probes.base import Record
        from .results import still_end
        t_still = still_end(case)
        still = Record(t0, t1, t_still, dx * dx).still(t_all)    # the samples before it
        out["force"] = {}
        for jj, fname in enumerate(ds["force_probe"].values):
            f_all = ds["fx"].values[:, jj].astype(float)
            f0 = float(np.nanmean(f_all[still]))
            f = f_all[w]
            k = int(np.nanargmax(f))
            pk = wave_windows(t_all, f_all - f0, t0, T, n) if not solitary else np.array([f[k] - f0])
            noise = series_noise(f_all)
            row = {"still": f0, "peak": float(f[k]), "peak_above_still": float(f[k] - f0),
                   "per_wave_mean": float(pk.mean()) if pk.size else math.nan,
                   "per_wave_largest": float(pk.max()) if pk.size else math.nan,
                   "waves": int(pk.size), "noise": noise}
            out["force"][str(fname)] = row
            lines += [f"Load on {fname} (horizontal, positive landward): still water "
                      f"{f0:.1f} N/m (the mean before {t_still:.2f} s, when the first "
                      f"wave can reach the structure); peak {f[k]:.1f} N/m at {t[k]:.2f} s, "
                      f"{f[k] - f0:.1f} N/m above the still-water load"
                      + ("" if solitary else f"; per wave above it: mean {row['per_wave_mean']:.1f}, "
                         f"largest {row['per_wave_largest']:.1f} N/m over {pk.size} waves")
                      + f". The series' sample noise is {_f(noise, '{:.1f}')} N/m (standard "
                      f"deviation about its 11-sample running mean), which the peaks carry."]
            if "moment" in ds:
                m_all = ds["moment"].values[:, jj].astype(float)
                m0 = float(np.nanmean(m_all[still]))
                mp = wave_windows(t_all, m_all - m0, t0, T, n) if not solitary \
                    else np.array([np.nanmax(m_all[w]) - m0])
                row["moment_still"] = m0
                row["moment_per_wave_mean"] = float(mp.mean()) if mp.size else math.nan
                row["moment_per_wave_largest"] = float(mp.max()) if mp.size else math.nan
                lines[-1] += (f" Overturning moment about the heel: still water {m0:.1f} N m/m, "
                              f"above it {'per wave mean ' + _f(row['moment_per_wave_mean'], '{:.1f}') + ', largest ' if not solitary else ''}"
                              f"{_f(row['moment_per_wave_largest'], '{:.1f}')} N m/m.")
        lines += [""]
        first = next(iter(out["force"].values()), None)
        if solitary:
            lines += ["Goda (2000): his wall pressures are for periodic waves (a design Hmax "
                      "with its period T1/3); a solitary wave has no period, so it does not "
                      "apply.", ""]
        elif not vertical or rc is None:
            lines += ["Goda (2000) and Takahashi are for upright (vertical or composite) walls"
                      + ("" if rc is None else f"; this face is 1:{cot:g}") + ": no formula load.", ""]
        elif rc < 0:
            lines += ["Goda (2000) needs the crest at or above the still-water level.", ""]
        elif H_inc is not None and first is not None:
            x5 = toe_x - 5.0 * H_inc
            hb = depth_at(case, max(x5, 0.0), level)
            gl = goda_wall(H_inc, T, depth_toe, rc, depth_5h=max(hb, depth_toe), rho=rho, g=g)
            why = []
            if H_inc / depth_toe > 0.6:
                why.append(f"H/h = {H_inc / depth_toe:.2f} at the toe: the waves break at or "
                           "before the wall, where impulsive loads exceed Goda's")
            out["goda"] = {"force": gl.force, "moment": gl.moment, "hmax": H_inc, "period": T,
                           "hb": hb, "rho": rho, "alpha2": gl.alpha2, "notes": why}
            ratio_m = ""
            if "moment_per_wave_mean" in first and gl.moment > 0:
                ratio_m = (f", moment {first['moment_per_wave_mean'] / gl.moment:.2f} / "
                           f"{first['moment_per_wave_largest'] / gl.moment:.2f}")
            lines += [f"Goda (2000) for an upright wall on the bed, with the incident H = "
                      f"{H_inc:.4f} m as Hmax and T = {T:g} s as T1/3 (his method applied to a "
                      f"regular train), h = {depth_toe:.3f} m, hb = {hb:.3f} m (5 H seaward), "
                      f"hc = {rc:.4f} m, rho = {rho:g} kg/m^3 (the run's rho0): force "
                      f"{gl.force:.1f} N/m and moment {gl.moment:.1f} N m/m above the "
                      f"still-water load (a1 = {gl.alpha1:.3f}, a2 = {gl.alpha2:.3f}, "
                      f"a3 = {gl.alpha3:.3f}). The run's per-wave mean / largest over Goda: "
                      f"force {first['per_wave_mean'] / gl.force:.2f} / "
                      f"{first['per_wave_largest'] / gl.force:.2f}{ratio_m}. Goda's method is a "
                      f"design envelope calibrated on prototype walls (non-breaking and breaking "
                      f"waves outside the surf zone), not a prediction of a laboratory "
                      f"train's mean load" + ("; " + "; ".join(why) if why else "") + ".", ""]
    _figure(report_dir, ds, t_all, t0, rc, names, out)
    lines += ["![design series](design_series.png)", ""]
    # ---- run-up
    if "runup" in ds:
        out["runup"] = {}
        for jj, gname in enumerate(ds["runup_gauge"].values):
            R_all = ds["runup"].values[:, jj].astype(float)
            R = R_all[w]
            pk = wave_windows(t_all, R_all, t0, T, n) if not solitary else np.array([np.nanmax(R)])
            pk = pk[np.isfinite(pk)]
            top = float(np.nanmax(R)) if np.isfinite(R).any() else math.nan
            out["runup"][str(gname)] = {"max": top, "per_wave_mean": float(pk.mean()) if pk.size
                                        else math.nan}
            lines.append(f"Run-up at {gname}: largest {_f(top)} m above still water"
                         + ("" if solitary or not pk.size else f", per-wave mean {pk.mean():.4f} m")
                         + ". EurOtop's run-up formulas are for sea states (Ru2%); none is set "
                         "beside it here.")
            if math.isfinite(top) and top < 0:
                lines.append(f"The gauge never saw water above still water: its segment lies "
                             f"under water or misses the face (see the warnings before the run).")
        lines += [""]
    return lines, out


def _figure(report_dir, ds, t_all, t0: float, rc, names, out: dict) -> None:
    """``design_series.png``: the surface at each gauge with the freeboard, the overtopped
    volume and the horizontal force with its still-water load, the record shaded."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from pathlib import Path
    from ..output.plotting import save_report_figure
    panels = (["eta"] if names else []) + (["overtopped_volume"] if "overtopped_volume" in ds else []) \
        + (["fx"] if "fx" in ds else [])
    if not panels:
        return
    fig, axes = plt.subplots(len(panels), 1, figsize=(9, 1.9 * len(panels) + 0.6), sharex=True,
                             squeeze=False, dpi=90)
    for ax, var in zip(axes[:, 0], panels):
        fam = ds[var].dims[1]
        for j, n in enumerate(ds[fam].values):
            ax.plot(t_all, ds[var].values[:, j], lw=0.7, label=str(n))
        if var == "eta" and rc is not None:
            ax.axhline(rc, color="k", ls="--", lw=0.7, label="freeboard Rc")
        if var == "fx":
            for n, row in out.get("force", {}).items():
                ax.axhline(row["still"], color="0.4", ls=":", lw=0.8, label=f"{n} still water")
        ax.axvspan(t0, t_all[-1], color="tab:orange", alpha=0.12, lw=0)
        units = ds[var].attrs.get("units", "")
        ax.set_ylabel(f"{var} ({units})" if units else var, fontsize=8)
        ax.legend(fontsize=6, ncol=3, loc="upper left")
        ax.tick_params(labelsize=7)
    axes[-1, 0].set_xlabel("t (s); the record shaded")
    fig.tight_layout()
    save_report_figure(fig, Path(report_dir) / "design_series.png")
    plt.close(fig)
