"""The design answers of a sea-state run, for its report (``coastsph report``, and ``coastsph
validate`` for irregular and focused waves; regular and solitary waves:
:mod:`coastsph.app.wave_answers`): what a coastal engineer reads off a flume test
and sets beside the design manuals.

- **The record** (``[design]`` start and end): by default from the end of the wave maker's ramp
  plus the time the peak period's wave group needs to reach the structure's toe, to the end of
  the run.  Its length and the number of waves in it are stated, since they set how far a mean
  discharge or a 2 % run-up can be trusted.
- **The sea state** at every surface gauge (Hm0, Tp, Tm-1,0 from the spectrum; H1/3, Hmax and
  the number of waves from the zero up-crossings, :func:`coastsph.waves.sea_state`), and the
  incident and reflected seas from two or three gauges (``design.separation``; Goda & Suzuki
  1976, Mansard & Funke 1980, :func:`coastsph.waves.separate`).  The manuals' formulas take the
  *incident* Hm0 and Tm-1,0 at the toe.
- **The mean water level** at the toe gauge over the record against its first second: a closed
  flume loses the overtopped water, and the freeboard it leaves is the one the waves meet (the
  manual's prediction is given for the nominal and for that freeboard).
- **Mean overtopping discharge** q = (V(end) - V(start)) / record from the overtopping section,
  in l/s per m, with its sampling standard error sqrt(sum V_i^2) / record from the individual
  overtopping events V_i (:func:`overtopping_events`), beside EurOtop (2018) Eq. 5.10-5.11 for a
  smooth slope or Eq. 7.1 for a vertical wall, with its 90 % band and range of validity.
- **Run-up** R2%, the level exceeded by 2 % of the incident waves, from the run-up gauge's
  wave-by-wave maxima (:func:`exceedance_level`), beside EurOtop Eq. 5.1-5.2.
- **Forces and overturning moment** from the force probe, as time series and their wave-by-wave
  peaks (:func:`wave_peaks`) above the still-water load: the largest and the 1/N maximum (the mean
  of the highest 1/N of the peaks, Goda's 1/250 by default; from a Weibull fit to the peaks
  where the record has fewer than N waves, :func:`one_in_n_maximum`), beside Goda (2000) for a
  vertical wall with Hmax = 1.8 H1/3 of the incident sea.
- **A focused group** (``wave = "focused"``) is one event, not a sea state: its overtopped
  volume, largest run-up and peak load are set beside EurOtop's largest individual volume and
  the Rayleigh run-up of the largest of ``storm_waves`` waves of the target sea.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..wavemakers.placement import arrival_time, peak_period
from ..design import eurotop
from ..design.goda import goda_wall


# --------------------------------------------------------------------------- statistics of series

def wave_peaks(t, y, min_period: float = 0.0, hysteresis: float = 0.2) -> np.ndarray:
    """The wave-by-wave maxima of a series (one per wave): the largest y between successive
    up-crossings of its median.  An up-crossing counts only once the series has been below the
    median by ``hysteresis`` standard deviations since the last one, and not within
    ``min_period`` seconds of it, so that noise about the median within a wave does not split
    it (NaN samples ignored; empty if it never crosses twice)."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    ok = np.isfinite(y)
    if ok.sum() < 3:
        return np.zeros(0)
    yy = np.where(ok, y, np.nanmin(y[ok]))
    m = float(np.median(yy))
    low = m - hysteresis * float(np.std(yy))
    up = []
    armed = False
    for i in range(1, yy.size):
        if yy[i] < low:
            armed = True
        elif armed and yy[i] >= m and yy[i - 1] < m and (not up or t[i] - t[up[-1]] >= min_period):
            up.append(i)
            armed = False
    return np.array([float(yy[a:b].max()) for a, b in zip(up[:-1], up[1:])])


def up_crossings(t, eta) -> np.ndarray:
    """Times (s) of the zero up-crossings of a surface record about its mean (interpolated)."""
    t = np.asarray(t, float)
    e = np.asarray(eta, float) - np.nanmean(eta)
    up = np.nonzero((e[:-1] < 0) & (e[1:] >= 0))[0]
    return t[up] - e[up] * (t[up + 1] - t[up]) / (e[up + 1] - e[up])


def response_lag(t, eta, y, max_lag: float) -> float:
    """The lag (s, 0 to ``max_lag``) at which a structure's response y (a force, a run-up)
    best correlates with the surface record eta seaward of it: the waves' travel time."""
    t = np.asarray(t, float)
    e = np.asarray(eta, float) - np.nanmean(eta)
    yy = np.nan_to_num(np.asarray(y, float) - np.nanmean(y))
    dt = float(np.median(np.diff(t)))
    best, lag = -np.inf, 0.0
    for k in range(0, max(1, int(max_lag / dt)) + 1):
        if k >= t.size - 2:
            break
        a, b = e[: t.size - k], yy[k:]
        if a.std() == 0 or b.std() == 0:
            continue
        r = float(np.corrcoef(a, b)[0, 1])
        if r > best:
            best, lag = r, k * dt
    return lag


def window_peaks(t, y, starts) -> np.ndarray:
    """The largest y in each window [starts[i], starts[i + 1]) (s): one peak per incident wave,
    NaN where the window holds no finite value."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    out = []
    for a, b in zip(starts[:-1], starts[1:]):
        seg = y[(t >= a) & (t < b)]
        seg = seg[np.isfinite(seg)]
        out.append(float(seg.max()) if seg.size else math.nan)
    return np.array(out)


def one_in_n_maximum(peaks, n: int) -> tuple[float, str]:
    """The 1/n maximum of wave-by-wave peaks (the mean of the highest 1/n of them) and how it
    was found: counted ('empirical') when there are at least n peaks; otherwise the mean of the
    highest 1/n of a two-parameter Weibull distribution fitted to the positive peaks ('Weibull
    fit of k peaks'), an extrapolation the report labels as such.  NaN without peaks."""
    p = np.sort(np.asarray(peaks, float))[::-1]
    if p.size == 0:
        return math.nan, "no waves"
    if p.size >= n:
        return float(p[: p.size // n].mean()), "empirical"
    pos = p[p > 0]
    if pos.size < 5:
        return float(p[0]), f"the largest of {p.size} peaks (too few to fit)"
    from scipy import special, stats
    k, _, lam = stats.weibull_min.fit(pos, floc=0.0)
    # E[X | X > x_n] with P(X > x_n) = 1/n: n lam Gamma(1 + 1/k, ln n) (upper incomplete gamma)
    a = 1.0 + 1.0 / k
    mean_top = n * lam * special.gammaincc(a, math.log(n)) * special.gamma(a)
    # the fit covers the positive peaks only: scale 1/n of all waves to 1/n' of the positive ones
    frac = pos.size / p.size
    if frac < 1.0:
        n_pos = max(2.0, n * frac)
        mean_top = n_pos * lam * special.gammaincc(a, math.log(n_pos)) * special.gamma(a)
    return float(mean_top), f"Weibull fit of {pos.size} peaks (k = {k:.2f})"


def exceedance_level(peaks, waves: int, share: float = 0.02) -> float:
    """The level exceeded by ``share`` of ``waves`` waves, from the wave-by-wave maxima ``peaks``
    (waves that left no peak count as lower than all of them); NaN without peaks."""
    p = np.sort(np.asarray(peaks, float))[::-1]
    if p.size == 0 or waves <= 0:
        return math.nan
    k = share * max(waves, p.size)           # the number of waves above the level
    if k < 1.0:
        return float(p[0])
    i = min(int(math.floor(k)), p.size - 1)
    j = max(i - 1, 0)
    f = k - math.floor(k)
    return float(p[j] + f * (p[i] - p[j])) if i != j else float(p[i])


def overtopping_events(t, volume, gap: float, floor: float) -> list[tuple[float, float, float]]:
    """Individual overtopping events from a cumulative overtopped volume V(t) (m^3/m): (start,
    end, volume) of each run of rises of its running maximum (V jitters with the particles'
    density) not separated by more than ``gap`` seconds, keeping those larger than ``floor``
    (m^3/m)."""
    t = np.asarray(t, float)
    v = np.maximum.accumulate(np.nan_to_num(np.asarray(volume, float), nan=-np.inf))
    dv = np.diff(v)
    rise = np.nonzero(dv > 1e-12)[0]
    events = []
    if rise.size == 0:
        return events
    start = prev = rise[0]
    for i in list(rise[1:]) + [None]:
        if i is not None and t[i] - t[prev + 1] <= gap:
            prev = i
            continue
        vol = float(v[prev + 1] - v[start])
        if vol > floor:
            events.append((float(t[start]), float(t[prev + 1]), vol))
        if i is not None:
            start = prev = i
    return events


# --------------------------------------------------------------------------- the answers

@dataclass
class Incident:
    Hm0: float
    Tp: float
    Tm10: float
    Hm0_reflected: float
    Kr: float
    how: str


def _structure(case):
    d = case.design
    if not case.structures:
        return None
    s = next((s for s in case.structures if s.name == d.structure), case.structures[0])
    return s


def depth_at(case, x: float, level: float) -> float:
    """Water depth (m) at ``x`` (m) under the still-water ``level`` (m)."""
    from ..config.bed import bed_z
    return level - float(bed_z(case, np.array([x]))[0])


def crest_level(case) -> float | None:
    """The crest level z (m) the answers are for: ``design.crest``, else the design structure's
    (a sea wall's crest_height above the bed at its toe, added to that bed); None without."""
    if case.design.crest is not None:
        return float(case.design.crest)
    s = _structure(case)
    top = getattr(s, "crest_height", None)
    if top is None:
        return None
    from ..config.bed import bed_z
    return float(bed_z(case, np.array([s.toe]))[0]) + float(top)


def record_window(case, t) -> tuple[float, float, str]:
    """(start, end, how the start was chosen) of the record analysed (s)."""
    d = case.design
    t = np.asarray(t, float)
    end = min(float(t[-1]), d.end) if d.end is not None else float(t[-1])
    if d.start is not None:
        return float(d.start), end, "design.start"
    wm = case.wavemaker
    s = _structure(case)
    x = s.toe if s is not None and s.type != "polygon" else case.flume.length
    start = arrival_time(case, x)
    if start is None or getattr(wm, "wave", None) == "focused":
        return float(t[0]), end, "the whole run"
    return min(start, end), end, (f"the start and ramp + the peak group's travel to x = "
                                  f"{x:.3g} m")


def _incident(case, t, eta, names, xs, depth) -> Incident | None:
    from ..waves import separate
    sep = case.design.separation
    if sep:
        idx = [names.index(n) for n in sep]
        band = _band_of(case.wavemaker) or (None, None)
        sp = separate(t, eta[:, idx].T, [xs[i] for i in idx], depth, fmin=band[0], fmax=band[1])
        if sp.f.size == 0:
            return None
        e = 0.5 * np.abs(sp.incident) ** 2
        m0 = float(e.sum())
        m_1 = float((e / sp.f).sum())
        w = 9 if e.size > 20 else 1
        smooth = np.convolve(e, np.ones(w) / w, mode="same")
        return Incident(float(sp.Hm0_incident), float(1.0 / sp.f[int(np.argmax(smooth))]),
                        m_1 / m0 if m0 > 0 else math.nan, sp.Hm0_reflected, sp.Kr,
                        f"incident sea separated at {', '.join(sep)}")
    return None


def _band_of(wm) -> tuple[float, float] | None:
    """The band (Hz) of a sea state's spectral moments: from half the wave maker's lowest
    component frequency to twice its highest (None for other makers)."""
    if getattr(wm, "f_min", None) is None or getattr(wm, "tp", None) is None:
        return None
    return 0.5 * wm.f_min / wm.tp, 2.0 * wm.f_max / wm.tp


def _toe_gauge(case, names, xs):
    d = case.design
    if d.toe_gauge is not None:
        return d.toe_gauge
    s = _structure(case)
    if s is None or not names:
        return names[-1] if names else None
    toe = s.toe if s.type != "polygon" else min(p[0] for p in s.points)
    seaward = [(toe - x, n) for n, x in zip(names, xs) if x <= toe + 1e-9]
    return min(seaward)[1] if seaward else names[0]


def _f(x, fmt="{:.4g}"):
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else fmt.format(x)


def _band(p: eurotop.Prediction, scale=1.0, fmt="{:.3g}"):
    if p.low == p.high:          # the run-up's surging maximum (Eq. 5.2): no coefficient band here
        out = f"{fmt.format(p.value * scale)} (the surging maximum, Eq. 5.2: no band given)"
    else:
        out = f"{fmt.format(p.value * scale)} ({fmt.format(p.low * scale)}-{fmt.format(p.high * scale)})"
    return out + (" - outside validity: " + "; ".join(p.outside_validity) if p.outside_validity else "")


def design_answers(case, ds, report_dir, rho: float | None = None) -> tuple[list[str], dict]:
    """Markdown lines of the design answers for the probes' dataset ``ds`` of a run of
    ``case``, with their figures written into ``report_dir``; and the numbers as a dict (for
    sweeps and tests)."""
    from ..waves import sea_state
    from ..waves import spectra as wspec
    rho = case.physics.rho0 if rho is None else rho
    g = case.physics.gravity
    t_all = ds.time.values.astype(float)
    t0, t1, how = record_window(case, t_all)
    w = (t_all >= t0 - 1e-9) & (t_all <= t1 + 1e-9)
    t = t_all[w]
    out: dict = {"record_start_s": t0, "record_end_s": t1, "record_s": t1 - t0}
    wm = case.wavemaker
    focused = getattr(wm, "wave", None) == "focused"
    lines = ["## Design answers", ""]
    if t.size < 10:
        return lines + [f"The record ({t0:.3g}-{t1:.3g} s) is too short for the design answers.", ""], out
    lines += [f"Record: {t0:.2f}-{t1:.2f} s ({t1 - t0:.1f} s; start: {how})."]
    band = _band_of(wm)
    s = _structure(case)
    level = case.water.level
    names = [str(n) for n in ds["surface_gauge"].values] if "eta" in ds else []
    xs = [float(v) for v in ds["surface_gauge_x"].values] if names else []
    eta_all = ds["eta"].values if names else None
    # ---- sea states at the gauges
    states = {}
    if names and focused:
        lines += ["", f"The focused group at the gauges (aimed at x = {wm.focus_x:g} m, t = "
                  f"{wm.focus_time:g} s):", "", "| gauge | x (m) | largest crest (m) | its time (s) | "
                  "deepest trough (m) |", "|---|---|---|---|---|"]
        out["gauges"] = {}
        for j, (n, x) in enumerate(zip(names, xs)):
            e = eta_all[w, j]
            if not np.isfinite(e).any():
                continue
            k = int(np.nanargmax(e))
            out["gauges"][n] = {"crest": float(e[k]), "crest_time": float(t[k]),
                                "trough": float(np.nanmin(e))}
            lines.append(f"| {n} | {x:.3f} | {e[k]:.4f} | {t[k]:.2f} | {np.nanmin(e):.4f} |")
    elif names:
        target = ""
        if getattr(wm, "hm0", None) is not None and wm.tp is not None:
            target = f" The wave maker's target: Hm0 = {wm.hm0:g} m, Tp = {wm.tp:g} s."
        within = f" between {band[0]:.3g} and {band[1]:.3g} Hz" if band else ""
        lines += ["", "Sea state at the gauges over the record (Hm0, Tp, Tm-1,0 from the "
                  f"spectrum{within}; H1/3, Hmax and the number of waves from the zero "
                  "up-crossings)." + target, "",
                  "| gauge | x (m) | Hm0 (m) | Tp (s) | Tm-1,0 (s) | H1/3 (m) | Hmax (m) | waves | mean level change (m) |",
                  "|---|---|---|---|---|---|---|---|---|"]
        first = t_all <= min(1.0, t_all[-1])
        for j, (n, x) in enumerate(zip(names, xs)):
            e = eta_all[w, j]
            if not np.all(np.isfinite(e)) or np.ptp(e) == 0:
                continue
            st = sea_state(t, e, band=band)
            dl = float(np.mean(e) - np.mean(eta_all[first, j]))
            states[n] = (st, dl)
            st.Tp = float(st.Tp)
            lines.append(f"| {n} | {x:.3f} | {st.Hm0:.4f} | {st.Tp:.3f} | {st.Tm10:.3f} | "
                         f"{st.H_third:.4f} | {st.H_max:.4f} | {st.waves} | {dl:+.4f} |")
        out["gauges"] = {n: {"Hm0": st.Hm0, "Tp": st.Tp, "Tm10": st.Tm10, "H_third": st.H_third,
                             "H_max": st.H_max, "waves": st.waves, "level_change": dl}
                         for n, (st, dl) in states.items()}
    depth_toe = None
    toe_name = _toe_gauge(case, names, xs) if names else None
    if s is not None and s.type != "polygon":
        depth_toe = depth_at(case, s.toe, level)
    inc = None
    if focused:
        inc = Incident(wm.hm0, wm.tp, _target_tm10(wm), math.nan, math.nan,
                       "the target sea: a focused group has no sea state of its own")
    elif names:
        d_sep = depth_at(case, xs[names.index(case.design.separation[0])], level) \
            if case.design.separation else None
        inc = _incident(case, t, eta_all[w], names, xs, d_sep) if d_sep else None
    if inc is None and toe_name in states:
        st = states[toe_name][0]
        inc = Incident(st.Hm0, st.Tp, st.Tm10, math.nan, math.nan,
                       f"the total sea at the toe gauge {toe_name} (no separation gauges)")
    if inc is not None:
        out["incident"] = {"Hm0": inc.Hm0, "Tp": inc.Tp, "Tm10": inc.Tm10, "Kr": inc.Kr}
        lines += ["", f"Incident sea ({inc.how}): Hm0 = {inc.Hm0:.4f} m, Tp = {inc.Tp:.3f} s, "
                  f"Tm-1,0 = {inc.Tm10:.3f} s; reflected Hm0 = {_f(inc.Hm0_reflected)} m, "
                  f"reflection coefficient Kr = {_f(inc.Kr, '{:.3f}')}."]
        if getattr(wm, "hm0", None) is not None and not focused:
            out["incident"]["Hm0_over_target"] = inc.Hm0 / wm.hm0
            lines.append(f"The incident Hm0 is {inc.Hm0 / wm.hm0:.1%} of the target, its Tp "
                         f"{inc.Tp / wm.tp:.1%} of the target's.")
    waves = states[toe_name][0].waves if toe_name in states else 0
    level_change = states[toe_name][1] if toe_name in states else 0.0
    out["waves"] = waves
    toe_eta = eta_all[w, names.index(toe_name)] if toe_name in states else None
    ups = up_crossings(t, toe_eta) if toe_eta is not None else None
    tp_wave = peak_period(wm) or 1.0

    def per_wave(y):
        """Wave-by-wave peaks of a response: in the toe gauge's waves, lagged by the travel
        time that best correlates the two; without a toe gauge, between the series' own
        up-crossings."""
        if ups is None or ups.size < 3:
            return wave_peaks(t, y, 0.5 * tm_wave), None
        lag = response_lag(t, toe_eta, y, 1.5 * tp_wave)
        pk = window_peaks(t, y, ups + lag)
        return pk[np.isfinite(pk)], lag
    tm_wave = states[toe_name][0].T_mean if toe_name in states and waves else \
        tp_wave / 1.2
    out["level_change"] = level_change
    lines += [""]
    # ---- the structure
    crest = crest_level(case)
    cot = case.design.slope if case.design.slope is not None else getattr(s, "seaward_slope", None)
    if s is None or crest is None or cot is None:
        lines += ["No structure with a crest and a seaward slope (set design.crest and "
                  "design.slope): no manual predictions.", ""]
    rc = crest - level if crest is not None else None
    rc_eff = rc - level_change if rc is not None else None
    vertical = cot is not None and cot == 0.0
    if rc is not None:
        lines += [f"Structure {s.name!r}: crest z = {crest:g} m, freeboard Rc = {rc:.4f} m "
                  f"(over the record's mean level at {toe_name}: {rc_eff:.4f} m); "
                  + ("vertical seaward face" if vertical else f"seaward slope 1:{cot:g}")
                  + (f"; depth at the toe {depth_toe:.3f} m." if depth_toe is not None else "."), ""]
    if rc is not None:
        out["structure"] = {"crest": crest, "Rc": rc, "Rc_mean_level": rc_eff, "slope": cot,
                            "depth_toe": depth_toe}
    can_predict = inc is not None and rc is not None and cot is not None and rc >= 0 \
        and inc.Hm0 > 0 and math.isfinite(inc.Tm10)
    # ---- overtopping
    series_panels = []
    if "overtopped_volume" in ds:
        sec = str(ds["overtopping_section"].values[0])
        V = ds["overtopped_volume"].sel(overtopping_section=sec).values.astype(float)
        Vw = V[w]
        dx = case.spacing
        ev = overtopping_events(t, Vw, gap=0.4 * tm_wave, floor=0.25 * dx * dx)
        total = float(Vw[-1] - Vw[0])
        rec = t1 - t0
        q = total / rec
        se = eurotop.discharge_uncertainty([e[2] for e in ev], rec) if ev else 0.0
        out["overtopping"] = {"section": sec, "volume": total, "q": q, "q_se": se,
                              "events": len(ev), "largest_event": max((e[2] for e in ev), default=0.0),
                              "event_volumes": [e[2] for e in ev]}
        series_panels.append(("overtopped volume at " + sec + " (m$^3$/m)", t, Vw - Vw[0], ev))
        if focused:
            lines += [f"Overtopping at {sec}: the group put {total:.5f} m^3/m over the crest in "
                      f"{len(ev)} event(s), the largest {out['overtopping']['largest_event']:.5f} m^3/m."]
        elif not ev:
            out["overtopping"]["q_resolution"] = dx * dx / rec
            lines += [f"Overtopping at {sec}: no overtopping event in {rec:.1f} s ({waves} waves): "
                      f"q is below what the particles resolve, one particle's volume over the "
                      f"record, {1000 * dx * dx / rec:.4f} l/s per m."]
        else:
            out["overtopping"]["q_resolution"] = dx * dx / rec
            lines += [f"Overtopping at {sec}: {total:.5f} m^3/m in {rec:.1f} s"
                      + (f" ({total / waves:.3g} m^3/m per wave)" if waves else "")
                      + f", mean discharge "
                      f"q = {1000 * q:.4f} l/s per m (one particle's volume over the record is "
                      f"{1000 * dx * dx / rec:.3g} l/s per m), sampling standard error {1000 * se:.4f} l/s per m "
                      f"({len(ev)} overtopping events in {waves} waves; the error treats the events "
                      f"as independent, sqrt(sum V_i^2) / record)."]
        if can_predict:
            pred = _q_prediction(inc.Hm0, inc.Tm10, rc, cot, depth_toe, g)
            pred_eff = _q_prediction(inc.Hm0, inc.Tm10, max(rc_eff, 0.0), cot, depth_toe, g)
            out["overtopping"].update({"eurotop": pred.value, "eurotop_low": pred.low,
                                       "eurotop_high": pred.high, "eurotop_valid": pred.valid,
                                       "eurotop_effective": pred_eff.value,
                                       "eurotop_effective_low": pred_eff.low,
                                       "eurotop_effective_high": pred_eff.high})
            if not focused:
                inside = pred_eff.low <= q <= pred_eff.high or pred.low <= q <= pred.high
                floor = out["overtopping"].get("q_resolution")
                # no event, and the band reaches below one particle per record: no verdict
                unresolved = floor is not None and min(pred.low, pred_eff.low) < floor
                out["overtopping"]["inside_band"] = bool(inside)
                out["overtopping"]["unresolved"] = bool(unresolved)
                lines += ["", "| mean discharge q (l/s per m) | value (90 % band) |", "|---|---|",
                          f"| coastsph | {1000 * q:.4f} +- {1000 * se:.4f} |",
                          f"| {pred.equation}, Rc = {rc:.4f} m | {_band(pred, 1000)} |",
                          f"| {pred.equation}, Rc = {rc_eff:.4f} m (mean level) | {_band(pred_eff, 1000)} |",
                          "", f"coastsph / EurOtop: {q / pred.value:.2f} (nominal Rc), "
                          f"{q / pred_eff.value:.2f} (mean-level Rc); "
                          + ("no verdict: the band reaches below one particle's volume per "
                             "record, what the particles resolve" if unresolved else
                             ("inside" if inside else "outside") + " the manual's 90 % band") + ".", ""]
    # ---- run-up
    ru2_pred = None
    if can_predict and not vertical:
        ru2_pred = eurotop.runup_smooth_slope(inc.Hm0, inc.Tm10, 1.0 / cot, g=g)
    if "runup" in ds:
        gname = str(ds["runup_gauge"].values[0])
        R = ds["runup"].sel(runup_gauge=gname).values.astype(float)[w]
        peaks, _ = per_wave(R)
        series_panels.insert(0, (f"run-up {gname} (m)", t, R, None))
        top = float(np.nanmax(R)) if np.isfinite(R).any() else math.nan
        capped = rc is not None and top >= rc - 0.5 * case.spacing
        if focused:
            out["runup"] = {"max": top}
            lines += [f"Run-up at {gname}: the group's largest {top:.4f} m above still water"
                      + (" (at or above the crest level; the gauge takes water within its layer of the slope)" if capped else "") + "."]
            if ru2_pred is not None:
                n = case.wavemaker.storm_waves
                ru_n = ru2_pred.value * math.sqrt(math.log(n) / -math.log(0.02))
                out["runup"]["eurotop_largest"] = ru_n
                lines += [f"EurOtop's Ru2% for the target sea at the toe is {ru2_pred.value:.4f} m; with "
                          f"Rayleigh run-up the largest of {n:g} waves is {ru_n:.4f} m"
                          + (" (the slope ends at the crest, so the run-up is cut there)" if capped else "") + "."]
        else:
            r2 = exceedance_level(peaks, waves)
            out["runup"] = {"R2": r2, "max": top, "peaks": int(peaks.size), "capped": bool(capped),
                            "peak_list": [float(v) for v in peaks]}
            lines += [f"Run-up at {gname}: R2% = {_f(r2)} m above still water ({peaks.size} run-up "
                      f"maxima in {waves} waves; the largest {_f(top)} m)"
                      + (". The run-up reached the crest level, where the slope ends and the gauge with it, so R2% "
                         "cannot exceed it by more than the gauge's layer" if capped and r2 >= rc - 0.5 * case.spacing else "")
                      + "."]
            if ru2_pred is not None:
                out["runup"]["eurotop"] = ru2_pred.value
                lines += [f"EurOtop Ru2%: {_band(ru2_pred, 1.0, '{:.4f}')} m ({ru2_pred.equation}; "
                          f"the fictitious run-up on the slope continued above the crest)."]
            elif vertical:
                lines += ["EurOtop's run-up equations are for slopes: a vertical face has none to "
                          "set beside it."]
        if np.isfinite(top) and top < 0:
            lines += [f"The gauge never saw water above the still-water level (its highest reading "
                      f"{top:.4f} m): its segment lies under water or misses the structure's face."]
        lines += [""]
    # ---- forces
    if "fx" in ds:
        fname = str(ds["force_probe"].values[0])
        fx_all = ds["fx"].sel(force_probe=fname).values.astype(float)
        m_all = ds["moment"].sel(force_probe=fname).values.astype(float) if "moment" in ds else None
        still = t_all <= min(1.0, t_all[-1])
        f0 = float(np.nanmean(fx_all[still]))
        fx = fx_all[w]
        pk, lag = per_wave(fx - f0)
        nmax = case.design.storm_waves
        f_n, f_how = one_in_n_maximum(pk, nmax)
        out["force"] = {"static": f0, "peak": float(np.nanmax(fx - f0)),
                        "peak_total": float(np.nanmax(fx)), f"F1_{nmax}": f_n,
                        "method": f_how, "peaks": int(pk.size), "lag_s": lag,
                        "peak_list": [float(v) for v in pk]}
        series_panels.append((f"fx {fname} (N/m)", t, fx, None))
        if focused:                      # one event: its largest, no 1/N statistics
            f_n, f_how = math.nan, "one event"
            out["force"][f"F1_{nmax}"] = math.nan
        rows = [f"| horizontal force fx (N/m) | {f0:.1f} | {np.nanmax(fx):.1f} | {np.nanmax(fx - f0):.1f} | {_f(f_n, '{:.1f}')} ({f_how}) |"]
        if m_all is not None:
            m0 = float(np.nanmean(m_all[still]))
            mw = m_all[w]
            mp, _ = per_wave(mw - m0)
            m_n, m_how = one_in_n_maximum(mp, nmax) if not focused else (math.nan, "one event")
            out["moment"] = {"static": m0, "peak": float(np.nanmax(mw - m0)), f"M1_{nmax}": m_n,
                             "method": m_how, "peak_list": [float(v) for v in mp]}
            rows.append(f"| overturning moment (N m/m) | {m0:.1f} | {np.nanmax(mw):.1f} | {np.nanmax(mw - m0):.1f} | {_f(m_n, '{:.1f}')} ({m_how}) |")
            series_panels.append((f"moment {fname} (N m/m)", t, mw, None))
        how_waves = (f"one per wave at {toe_name}, {lag:.2f} s later" if lag is not None
                     else "between the series' own up-crossings")
        lines += [f"Load on {fname}: the still-water load (the first second's mean) and, above it, the "
                  f"largest and the 1/{nmax} maximum of the {pk.size} wave-by-wave peaks ({how_waves}; "
                  "the moment about the structure's heel, positive landward).", "",
                  f"| | still water | largest total | largest above still water | 1/{nmax} maximum above it |",
                  "|---|---|---|---|---|"] + rows + [""]
        if vertical and inc is not None and depth_toe is not None and rc is not None:
            t13 = _t_third(t, eta_all[w, names.index(toe_name)]) if toe_name in names else inc.Tp
            # hb, Goda's depth 5 H1/3 seaward of the wall (H1/3 taken as the incident Hm0)
            x5 = max(s.toe - 5.0 * inc.Hm0, 0.0)
            hb = max(depth_at(case, x5, level), depth_toe)
            gl = goda_wall(1.8 * inc.Hm0, t13, depth_toe, max(rc, 0.0), depth_5h=hb, rho=rho, g=g)
            out["goda"] = {"force": gl.force, "moment": gl.moment, "hmax": 1.8 * inc.Hm0, "period": t13,
                           "hb": hb,
                           "alpha2": gl.alpha2, "alpha_impulsive": gl.alpha_impulsive}
            lines += [f"Goda (2000), Hmax = 1.8 H1/3 = {1.8 * inc.Hm0:.4f} m (H1/3 taken as the incident "
                      f"Hm0), T1/3 = {t13:.3f} s, h = {depth_toe:.3f} m, hb = {hb:.3f} m (5 H1/3 "
                      f"seaward), hc = {rc:.4f} m, rho = {rho:g} kg/m^3 (the run's rho0): force "
                      f"{gl.force:.1f} N/m, moment {gl.moment:.1f} N m/m about the base (the wave "
                      f"pressure above the still-water load; a plain wall on the bed, so a2 = "
                      f"{gl.alpha2:.3f} and Takahashi's impulsive coefficient aI = "
                      f"{gl.alpha_impulsive:.3f}: a* = max(a2, aI) = {gl.alpha_star:.3f})."
                      f" coastsph's 1/{nmax} maximum / Goda: force {f_n / gl.force:.2f}"
                      + (f", moment {out['moment'][f'M1_{nmax}'] / gl.moment:.2f}" if m_all is not None else "")
                      + ".", ""]
        elif not vertical and s is not None:
            lines += ["Goda's and Takahashi's wall loads are for vertical and composite walls; for a "
                      "sloping face the report gives the load only.", ""]
    # ---- the focused group against EurOtop's largest individual volume
    if focused and can_predict and "overtopping" in out and ru2_pred is not None:
        hm0, tm10 = wm.hm0, _target_tm10(wm)
        qp = _q_prediction(hm0, tm10, rc, cot, depth_toe, g)
        ru = eurotop.runup_smooth_slope(hm0, tm10, 1.0 / cot, g=g)
        vd = eurotop.overtopping_volumes(qp.value, hm0, tm10, rc, ru.value, wm.storm_waves)
        out["overtopping"]["eurotop_vmax"] = vd.v_max
        lines += [f"EurOtop for the target sea (Hm0 = {hm0:g} m, Tm-1,0 = {tm10:.3f} s at the toe, "
                  f"Rc = {rc:.4f} m): q = {1000 * qp.value:.4f} l/s per m, a share Pov = {vd.p_ov:.3f} "
                  f"of the waves overtops, Weibull shape b = {vd.b:.3f}; the largest individual volume "
                  f"of {wm.storm_waves:g} waves is Vmax = {vd.v_max:.5f} m^3/m, against the group's "
                  f"{out['overtopping']['largest_event']:.5f} m^3/m "
                  f"({out['overtopping']['largest_event'] / vd.v_max if vd.v_max > 0 else math.nan:.2f} times).", ""]
    # ---- figures
    if series_panels:
        _series_figure(report_dir, series_panels, names, t, eta_all[w] if names else None, toe_name)
        lines += ["![design series](design_series.png)", ""]
    if names and getattr(wm, "hm0", None) is not None and not focused:
        _spectra_figure(report_dir, case, t, eta_all[w], names, xs, wspec)
        lines += ["![spectra](design_spectra.png)", ""]
    lines += [f"The numbers rest on {waves} waves in {t1 - t0:.0f} s; EurOtop asks for 500-1000 "
              "waves for a mean discharge within about 10 % (and the 2 % run-up is set by the "
              f"highest {max(1, int(0.02 * max(waves, 1)))} of them).", ""] if not focused else []
    return lines, out


def _q_prediction(hm0, tm10, rc, cot, depth, g):
    if cot == 0.0:
        return eurotop.overtopping_vertical_wall(hm0, rc, g=g, depth=depth, tm10=tm10)
    return eurotop.overtopping_smooth_slope(hm0, tm10, rc, 1.0 / cot, g=g)


def _target_tm10(wm) -> float:
    from ..waves import spectra as wspec
    fp = 1.0 / wm.tp
    f = np.linspace(wm.f_min * fp, wm.f_max * fp, 4000)
    S = wspec.density(wm.spectrum, f, wm.hm0, wm.tp, wm.gamma)
    return wspec.spectral_moment(f, S, -1) / wspec.spectral_moment(f, S, 0)


def _t_third(t, eta) -> float:
    from ..waves import zero_crossing
    z = zero_crossing(t, eta)
    if z.heights.size == 0:
        return math.nan
    k = np.argsort(z.heights)[::-1][: max(1, z.heights.size // 3)]
    return float(z.periods[k].mean())


def _series_figure(report_dir, panels, names, t, eta, toe_name):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from ..output.plotting import save_report_figure
    rows = len(panels) + (1 if eta is not None and toe_name in names else 0)
    fig, axes = plt.subplots(rows, 1, figsize=(9, 1.6 * rows + 0.6), sharex=True, squeeze=False, dpi=90)
    k = 0
    if eta is not None and toe_name in names:
        axes[0, 0].plot(t, eta[:, names.index(toe_name)], lw=0.5)
        axes[0, 0].set_ylabel(f"eta {toe_name} (m)", fontsize=7)
        k = 1
    for ax, (label, tt, y, ev) in zip(axes[k:, 0], panels):
        ax.plot(tt, y, lw=0.6)
        if ev:
            for a, b, _ in ev:
                ax.axvspan(a, b, color="tab:orange", alpha=0.3, lw=0)
        ax.set_ylabel(label, fontsize=7)
    for ax in axes[:, 0]:
        ax.tick_params(labelsize=7)
    axes[-1, 0].set_xlabel("t (s)")
    fig.tight_layout()
    save_report_figure(fig, report_dir / "design_series.png")
    plt.close(fig)


def _spectra_figure(report_dir, case, t, eta, names, xs, wspec):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from ..output.plotting import save_report_figure
    from ..waves import spectrum
    wm = case.wavemaker
    fig, ax = plt.subplots(figsize=(7, 3.2), dpi=90)
    n = t.size
    seg = max(64, n // 8)
    for j, name in enumerate(names):
        sp = spectrum(t, eta[:, j], nperseg=seg)
        ax.plot(sp.f, sp.S, lw=0.9, label=f"{name} (x = {xs[j]:.2f} m)")
    fp = 1.0 / wm.tp
    f = np.linspace(wm.f_min * fp, wm.f_max * fp, 500)
    S = wspec.density(wm.spectrum, f, wm.hm0, wm.tp, wm.gamma)
    ax.plot(f, S, "k--", lw=1.0, label="target")
    ax.set_xlim(0, wm.f_max * fp)
    ax.set_xlabel("f (Hz)")
    ax.set_ylabel("S (m$^2$/Hz)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_report_figure(fig, report_dir / "design_spectra.png")
    plt.close(fig)
