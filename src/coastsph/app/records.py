"""One design answer from many records of the same sea: ``coastsph report SWEEP_DIR`` on a sweep
over ``wavemaker.seed`` only (``coastsph sweep CASE --vary wavemaker.seed=1,2,3,...``).

EurOtop asks for 500-1000 waves for a mean discharge within about 10 %; one record in a flume
holds about a hundred.  Independent records of the same spectrum (other random phases) are
independent samples of the same sea state, so their answers pool:

- **q** = the sum of the records' overtopped volumes over the sum of their lengths (each record
  as :func:`coastsph.app.report.design_answers` takes it), with the sampling standard error
  sqrt(sum V_i^2) / total length over every overtopping event of every record; beside it the
  spread of the records' own q (their standard deviation over sqrt(K)), an independent check;
- **Ru2%** from the pooled wave-by-wave run-up maxima and the total number of waves;
- **the 1/N load** (Goda's 1/250) from the pooled wave-by-wave force and moment peaks, counted
  where the records hold N waves together;
- **the incident sea** as the energy mean of the records' Hm0 (sqrt of the mean Hm0^2) and the
  mean Tm-1,0 and Tp, set beside EurOtop (2018) and, for a vertical wall, Goda (2000) as one
  record's report does.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from ..config.errors import ConfigError
from ..design import eurotop
from .report import _band, _q_prediction, exceedance_level, one_in_n_maximum

SEED_KEY = "wavemaker.seed"


def is_sweep(folder: Path) -> bool:
    return (Path(folder) / "sweep.nc").is_file() or any(Path(folder).glob("member_*/member.json"))


def seed_members(folder: Path) -> list[Path]:
    """The finished members of a sweep folder over ``wavemaker.seed`` only (ConfigError naming
    the key otherwise, or when none has finished)."""
    folder = Path(folder)
    members = sorted(folder.glob("member_*"))
    done = []
    for m in members:
        f = m / "member.json"
        if not f.is_file():
            continue
        keys = set(json.loads(f.read_text()))
        if keys != {SEED_KEY}:
            other = sorted(keys - {SEED_KEY}) or ["(none)"]
            raise ConfigError(f"sweep {str(folder)!r}: {m.name} varies {', '.join(other)}; a "
                              f"sweep report pools records of one sea, varying {SEED_KEY} only")
        s = m / "summary.json"
        if s.is_file() and json.loads(s.read_text()).get("stop_reason") == "stop_time" \
                and (m / "probes.nc").is_file():
            done.append(m)
    if not done:
        raise ConfigError(f"sweep {str(folder)!r}: no finished member to report")
    return done


def member_answers(folder: Path) -> tuple[object, dict]:
    """(case, design numbers) of one finished member: its own report, written in
    ``member_NNN/report``."""
    import xarray as xr
    from ..case.load import load_case
    from .report import design_answers
    case = load_case(folder / "case.toml", [], trusted=True)
    with xr.open_dataset(folder / "probes.nc") as ds:
        ds = ds.load()
    out = folder / "report"
    out.mkdir(exist_ok=True)
    _, numbers = design_answers(case, ds, out)
    return case, numbers


def pool(case, per: list[dict]) -> tuple[list[str], dict]:
    """Markdown lines and numbers of the answers pooled over the records ``per`` (each one
    member's design numbers) of one case's sea."""
    g = case.physics.gravity
    K = len(per)
    rec = np.array([p.get("record_s", 0.0) for p in per])
    waves = int(sum(p.get("waves", 0) for p in per))
    R = float(rec.sum())
    out: dict = {"records": K, "record_s": R, "waves": waves}
    lines = ["## Design answers from pooled records", "",
             f"{K} records of the same sea ({SEED_KEY} varied): {waves} waves in {R:.0f} s "
             f"(each record as its own report takes it: the ramp and the group's travel left "
             f"out). EurOtop asks for 500-1000 waves for a mean discharge within about 10 %.", ""]
    inc = [p["incident"] for p in per if "incident" in p]
    hm0 = math.sqrt(float(np.mean([i["Hm0"] ** 2 for i in inc]))) if inc else math.nan
    tm10 = float(np.mean([i["Tm10"] for i in inc])) if inc else math.nan
    tp = float(np.mean([i["Tp"] for i in inc])) if inc else math.nan
    out["incident"] = {"Hm0": hm0, "Tm10": tm10, "Tp": tp,
                       "Hm0_records": [i["Hm0"] for i in inc]}
    if inc:
        spread = np.std([i["Hm0"] for i in inc])
        lines += [f"Incident sea (the energy mean of the records): Hm0 = {hm0:.4f} m (records "
                  f"{min(i['Hm0'] for i in inc):.4f}-{max(i['Hm0'] for i in inc):.4f} m, spread "
                  f"{spread:.4f} m), Tm-1,0 = {tm10:.3f} s, Tp = {tp:.3f} s.", ""]
    st = next((p["structure"] for p in per if "structure" in p), None)
    rc = st["Rc"] if st else None
    cot = st["slope"] if st else None
    depth = st["depth_toe"] if st else None
    can = st is not None and rc is not None and cot is not None and rc >= 0 and hm0 > 0 \
        and math.isfinite(tm10)
    # ---- overtopping
    ov = [p["overtopping"] for p in per if "overtopping" in p]
    if ov:
        V = float(sum(o["volume"] for o in ov))
        q = V / R
        ev = [v for o in ov for v in o.get("event_volumes", [])]
        se = eurotop.discharge_uncertainty(ev, R) if ev else 0.0
        qs = np.array([o["q"] for o in ov])
        se_between = float(qs.std(ddof=1) / math.sqrt(qs.size)) if qs.size > 1 else math.nan
        dx = case.spacing
        out["overtopping"] = {"q": q, "q_se": se, "q_se_between_records": se_between,
                              "q_records": qs.tolist(), "events": len(ev),
                              "q_resolution": dx * dx / R}
        lines += [f"Mean overtopping discharge q = {1000 * q:.4f} l/s per m from {len(ev)} "
                  f"events ({V / max(waves, 1):.3g} m^3/m per wave): sampling standard error "
                  f"{1000 * se:.4f} l/s per m (the events as independent); the records' own q "
                  f"{', '.join(f'{1000 * v:.3f}' for v in qs)} l/s per m give "
                  f"{1000 * se_between:.4f} l/s per m between records. One particle's volume over "
                  f"the pooled record is {1000 * dx * dx / R:.3g} l/s per m."]
        if can:
            pred = _q_prediction(hm0, tm10, rc, cot, depth, g)
            out["overtopping"].update({"eurotop": pred.value, "eurotop_low": pred.low,
                                       "eurotop_high": pred.high})
            inside = pred.low <= q <= pred.high
            out["overtopping"]["inside_band"] = bool(inside)
            lines += ["", f"{pred.equation} at Rc = {rc:.4f} m: q = {_band(pred, 1000)} l/s per m; "
                      f"coastsph / EurOtop {q / pred.value:.2f}, "
                      + ("inside" if inside else "outside") + " the manual's 90 % band."]
        lines += [""]
    # ---- run-up
    ru = [p["runup"] for p in per if "runup" in p and "peak_list" in p["runup"]]
    if ru:
        peaks = [v for r in ru for v in r["peak_list"]]
        r2 = exceedance_level(peaks, waves)
        out["runup"] = {"R2": r2, "peaks": len(peaks)}
        lines += [f"Run-up R2% = {r2:.4f} m from {len(peaks)} wave-by-wave maxima in {waves} waves."]
        if can and cot and cot > 0:
            pr = eurotop.runup_smooth_slope(hm0, tm10, 1.0 / cot, g=g)
            out["runup"]["eurotop"] = pr.value
            lines.append(f"EurOtop Ru2%: {_band(pr, 1.0, '{:.4f}')} m ({pr.equation}).")
        lines += [""]
    # ---- loads
    fo = [p["force"] for p in per if "force" in p and "peak_list" in p["force"]]
    if fo:
        n = case.design.storm_waves
        pk = [v for f in fo for v in f["peak_list"]]
        f_n, how = one_in_n_maximum(pk, n)
        out["force"] = {f"F1_{n}": f_n, "method": how, "peaks": len(pk),
                        "largest": float(max(pk)) if pk else math.nan}
        row = f"horizontal force above the still-water load: the 1/{n} maximum {f_n:.1f} N/m ({how}), the largest {max(pk):.1f} N/m"
        mo = [p["moment"] for p in per if "moment" in p and "peak_list" in p["moment"]]
        if mo:
            mp = [v for m in mo for v in m["peak_list"]]
            m_n, m_how = one_in_n_maximum(mp, n)
            out["moment"] = {f"M1_{n}": m_n, "method": m_how}
            row += f"; overturning moment 1/{n} maximum {m_n:.1f} N m/m ({m_how})"
        lines += [f"Loads from {len(pk)} wave-by-wave peaks: {row}."]
        gd = [p["goda"] for p in per if "goda" in p]
        if gd and cot == 0.0 and rc is not None and rc >= 0 and depth:
            from ..design.goda import goda_wall
            t13 = float(np.mean([x["period"] for x in gd]))
            hb = float(np.mean([x.get("hb", depth) for x in gd]))
            gl = goda_wall(1.8 * hm0, t13, depth, rc, depth_5h=max(hb, depth),
                           rho=case.physics.rho0, g=g)
            out["goda"] = {"force": gl.force, "moment": gl.moment, "hmax": 1.8 * hm0, "period": t13}
            lines += [f"Goda (2000), Hmax = 1.8 Hm0 = {1.8 * hm0:.4f} m, T1/3 = {t13:.3f} s, "
                      f"h = {depth:.3f} m, hc = {rc:.4f} m, rho = {case.physics.rho0:g} kg/m^3: "
                      f"force {gl.force:.1f} N/m; the pooled 1/{n} maximum over Goda "
                      f"{f_n / gl.force:.2f}."]
        lines += [""]
    return lines, out


def report_records(folder: Path, report_dir: Path) -> Path:
    """Write ``report_dir/report.md`` and ``design.json``: each record's q, Hm0 and waves, and
    the pooled answers (:func:`pool`)."""
    folder = Path(folder)
    members = seed_members(folder)
    per, case = [], None
    rows = ["| member | seed | waves | record (s) | incident Hm0 (m) | q (l/s per m) |",
            "|---|---|---|---|---|---|"]
    for m in members:
        case, a = member_answers(m)
        per.append(a)
        seed = json.loads((m / "member.json").read_text())[SEED_KEY]
        q = a.get("overtopping", {}).get("q", math.nan)
        rows.append(f"| {m.name} | {seed} | {a.get('waves', 0)} | {a.get('record_s', 0):.1f} | "
                    f"{a.get('incident', {}).get('Hm0', math.nan):.4f} | {1000 * q:.4f} |")
    lines, numbers = pool(case, per)
    report_dir = Path(report_dir)
    report_dir.mkdir(parents=True, exist_ok=True)
    text = [f"# Sweep report: {case.name}", "", f"{len(members)} finished records in "
            f"{folder}; each member's own report is in member_NNN/report.", ""] + rows + [""] + lines
    (report_dir / "report.md").write_text("\n".join(text) + "\n")
    (report_dir / "design.json").write_text(json.dumps(numbers, indent=1, default=float) + "\n")
    return report_dir / "report.md"
