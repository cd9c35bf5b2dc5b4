"""Does the dike's mean overtopping change with the spacing? The irregular record at two spacings.

The built-in ``eurotop_dike`` (JONSWAP Hm0 = 0.07 m, Tp = 1.5 s on a smooth 1:3 dike, freeboard
0.08 m) runs at Δ = 0.025 m, 2.8 particles per Hm0; its 150 s record gives q = 0.28 of
EurOtop's. The focused group at half the spacing (focused_resolution_study.py) put 1.5 times the
coarse mean over, but within one event's scatter. This study runs the irregular record itself
at Δ = 0.0125 m, beside the same case at 0.025 m, and compares the design answers of the report
(q and its sampling error, the overtopping events, R2%, the incident sea) on the record both
have, and the share of waves whose run-up reaches the crest beside EurOtop's Pov. At
0.0125 m the record costs 112-126 s of wall time per simulated second on two cores (measured
over its first 56.5 s on two machines), so it is meant to be run over several sessions: each ``run`` resumes from the newest checkpoint and stops
itself, writing a checkpoint, after ``--for`` seconds of wall time.

Every run is the case with ``--set spacing=DX`` and the density filter every 0.01 s of
simulated time (``physics.filter_interval``; about the case's 30 steps at 0.025 m), so that
halving Δ does not double how often the filter acts; VTK every 2 s, a checkpoint every 10 s.

    python studies/dike_record_study.py run DX --out runs/dike_res [--end 150] [--for S] [--crest-sections]
    python studies/dike_record_study.py table RUN_DIR [RUN_DIR ...] [--until T] [--no-save]
    python studies/dike_record_study.py crest RUN_DIR --until T [--start S] [--no-save]

``run`` starts ``OUT/d<DX>`` or, if it has a checkpoint, resumes it (one run at a time: two
Numba runs on two cores slow each other); with ``--crest-sections`` it runs, in
``OUT/d<DX>_crest``, the case with two more overtopping sections, at the crest's seaward edge
and middle (probes are passive: at 0.025 m the run's probes and particles are bit for bit the
case's, checked to 4 s). ``table`` writes each run's report on the record to
``--until`` (default: the shortest run's end) into ``RUN/report_<T>``, prints one row per run,
appends the rows to docs/validation/fidelity_data/dike_record_resolution.jsonl and draws the
runs' toe, run-up and overtopped-volume series to dike_record_resolution.png. ``crest`` tables,
for a run with overtopping sections on the crest (``run --crest-sections``), the net
and gross volume past each section, and appends those rows to the same file.

Page: docs/validation/dike_resolution.md (rows in
docs/validation/fidelity_data/dike_record_resolution.jsonl, figure dike_record_resolution.png).
Regenerate (from the project root): ``python studies/dike_record_study.py run DX --out
runs/dike_res, then python studies/dike_record_study.py table RUN_DIR ...``.
"""

from __future__ import annotations

import argparse
import json
import signal
import subprocess
import tomllib
from pathlib import Path

import pandas as pd

from coastsph.design import eurotop
from coastsph.app.report import up_crossings, wave_peaks
from study_io import (PAGES, append_rows, design_report, print_rows, probe_column as _col,
                      record_start)   # (scripts run from here)

OUT = PAGES / "fidelity_data" / "dike_record_resolution.jsonl"
FIGURE = PAGES / "dike_record_resolution.png"
FILTER_INTERVAL = 0.01  # s
HM0 = 0.07              # m: the case's target Hm0
RC = 0.08               # m: the case's nominal freeboard


CREST_SECTIONS = ({"type": "overtopping", "name": "Q_edge", "x": 5.35},   # the crest's seaward edge
                  {"type": "overtopping", "name": "Q_mid", "x": 5.42})    # its middle (Q_crest: 5.49)


def crest_case(out: Path) -> Path:
    """The built-in case with the two ``CREST_SECTIONS`` after its ``Q_crest`` (probes are
    passive: the run is bit for bit the case's), written to ``out/eurotop_dike_crest.toml``."""
    import tomli_w
    from coastsph.case.load import read_case_file
    data, _ = read_case_file("eurotop_dike")
    probes = data["probes"]
    i = next(k for k, p in enumerate(probes) if p["name"] == "Q_crest")
    data["probes"] = probes[: i + 1] + [dict(p) for p in CREST_SECTIONS] + probes[i + 1:]
    path = out / "eurotop_dike_crest.toml"
    out.mkdir(parents=True, exist_ok=True)
    path.write_text(tomli_w.dumps(data))
    return path


def run(dx: float, out: Path, end: float, wall: float | None, sections: bool = False) -> Path:
    """Start or resume the case at spacing ``dx`` in ``out/d<dx>`` (with ``sections``: the case
    with the crest sections, in ``out/d<dx>_crest``); after ``wall`` s of wall time send it
    SIGTERM (it stops after the step and writes a checkpoint)."""
    folder = out / (f"d{dx:g}_crest" if sections else f"d{dx:g}")
    if any((folder / "checkpoints").glob("*")):
        cmd = ["coastsph", "run", "--resume", str(folder), "--set", f"end_time={end:g}"]
    else:
        case = str(crest_case(out)) if sections else "eurotop_dike"
        cmd = ["coastsph", "run", case, "--end-time", f"{end:g}",
               "--set", f"spacing={dx:g}", "--set", f"physics.filter_interval={FILTER_INTERVAL:g}",
               "--set", "output.vtk.every=2.0", "--set", "output.checkpoint.every=10.0",
               "--out", str(folder)]
    p = subprocess.Popen(cmd + ["--no-progress"])
    try:
        p.wait(timeout=wall)
    except subprocess.TimeoutExpired:
        p.send_signal(signal.SIGTERM)
        p.wait()
    return folder


def measure(run: Path, until: float) -> dict:
    """One row: the design answers of ``run``'s report on the record to ``until`` s."""
    tag = f"report_{until:g}"
    design = design_report(run, run / tag, sets=[f"design.end={until:g}"], unfinished=True)
    case = tomllib.loads((run / "case.toml").read_text())
    dx = float(case["spacing"])
    summary = json.loads((run / "summary.json").read_text())
    ot, ru, inc = design["overtopping"], design["runup"], design["incident"]
    toe = design["gauges"]["T"]
    q_ref = ot["eurotop_effective"]
    # one run-up peak per wave (the report's R2% is capped at the crest over a short record):
    # the share of waves whose tongue reaches the crest's seaward edge, beside EurOtop's Pov
    d = pd.read_csv(run / "probes.csv")
    t = d["time_s"].to_numpy()
    m = (t >= design["record_start_s"] - 1e-9) & (t <= until + 1e-9)
    peaks = wave_peaks(t[m], _col(d, "R_slope", "runup_m")[m])
    p_ov = eurotop.overtopping_volumes(ot["eurotop"], inc["Hm0"], inc["Tm10"], RC, ru["eurotop"],
                                       design["waves"]).p_ov
    return {
        "run": run.name, "spacing": dx, "hm0_per_dx": HM0 / dx,
        "filter_interval": case.get("physics", {}).get("filter_interval"),
        "record_start": design["record_start_s"], "record_end": design["record_end_s"],
        "waves": design["waves"],
        "incident_hm0": inc["Hm0"], "incident_over_target": inc["Hm0_over_target"],
        "toe_hm0": toe["Hm0"], "toe_tm10": toe["Tm10"],
        "volume": ot["volume"], "events": ot["events"], "largest_event": ot["largest_event"],
        "q": ot["q"], "q_se": ot["q_se"], "q_eurotop": q_ref,
        "q_over_eurotop": ot["q"] / q_ref,
        "R2": ru["R2"], "R2_over_eurotop": ru["R2"] / ru["eurotop"], "runup_max": ru["max"],
        "runup_peaks": int(peaks.size), "crest_reached": int((peaks >= RC).sum()),
        "crest_share": float((peaks >= RC).mean()) if peaks.size else None, "p_ov_eurotop": p_ov,
        "F1_250": design.get("force", {}).get("F1_250"),
        "wall_s": summary.get("wall_s"), "t_run": summary.get("time_s"),
    }


KEYS = ["spacing", "record_end", "waves", "incident_hm0", "incident_over_target", "toe_hm0",
        "volume", "events", "largest_event", "q", "q_se", "q_over_eurotop", "R2",
        "R2_over_eurotop", "runup_peaks", "crest_reached", "crest_share", "p_ov_eurotop", "wall_s"]


def figure(runs: list[Path], until: float, path: Path = FIGURE) -> None:
    """The toe gauge, the run-up gauge and the overtopped volume to ``until`` s, a colour per
    spacing."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(3, 1, figsize=(9, 7.5), sharex=True)
    for k, run in enumerate(runs):
        case = tomllib.loads((run / "case.toml").read_text())
        d = pd.read_csv(run / "probes.csv")
        t = d["time_s"].to_numpy()
        m = t <= until + 1e-9
        for ax, (probe, q) in zip(axes, (("T", "eta"), ("R_slope", "runup_m"),
                                         ("Q_crest", "overtopped_volume"))):
            ax.plot(t[m], _col(d, probe, q)[m], color=f"C{k}", lw=0.9 if k == 0 else 0.7,
                    label=f"\u0394 = {case['spacing']:g} m")
    for ax, lab in zip(axes, ("toe gauge T: eta (m)", "run-up R_slope (m)",
                              "overtopped volume (m$^3$/m)")):
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    axes[1].axhline(0.08, color="k", lw=0.6, ls="--")
    axes[0].legend(fontsize=8, loc="upper left")
    axes[-1].set_xlim(0.0, until)
    axes[-1].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def crest(run: Path, until: float, start: float | None = None) -> list[dict]:
    """What happens on the crest, for a run with more than one overtopping section (the case
    file's ``Q_crest`` at the landward edge, and sections on the crest): per section, the net
    volume landward of it over the record, and the gross volume that came past it, summed over
    the waves (one window per zero up-crossing at the toe gauge: the rise of V from the window's
    start to its largest value), and how many waves brought more than half a particle past
    (x in m, volumes in m³ per m). The record starts where the report's does, unless ``start``
    is given."""
    case = tomllib.loads((run / "case.toml").read_text())
    dx = float(case["spacing"])
    d = pd.read_csv(run / "probes.csv")
    t = d["time_s"].to_numpy()
    if start is None:
        start = record_start(run, t)
    m = (t >= start - 1e-9) & (t <= until + 1e-9)
    t = t[m]
    edges = list(up_crossings(t, _col(d, "T", "eta")[m])) + [t[-1]]
    rows = []
    for p in case["probes"]:
        if p["type"] != "overtopping":
            continue
        v = _col(d, p["name"], "overtopped_volume")[m]
        rises = []
        for a, b in zip(edges[:-1], edges[1:]):
            w = (t >= a) & (t < b)
            if w.sum() > 1:
                rises.append(max(0.0, float(v[w].max() - v[w][0])))
        rises = [r for r in rises if r > 0.5 * dx * dx]
        rows.append({"run": run.name, "section": p["name"], "x": p["x"],
                     "net": float(v[-1] - v[0]), "gross": float(sum(rises)),
                     "waves_past": len(rises), "waves": len(edges) - 1})
    print_rows(sorted(rows, key=lambda r: r["x"]), ["x", "net", "gross", "waves_past", "waves"],
               label="section")
    return rows


def table(runs: list[Path], until: float | None = None, save: bool = True) -> list[dict]:
    if until is None:
        until = min(float(pd.read_csv(r / "probes.csv")["time_s"].iloc[-1]) for r in runs)
    rows = [measure(r, until) for r in runs]
    print(f"record to {until:g} s")
    print_rows(rows, KEYS)
    if save:
        append_rows(OUT, [dict(r, study="dike_record_resolution") for r in rows])
        figure(runs, until)
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("spacing", type=float)
    r.add_argument("--out", type=Path, default=Path("runs/dike_res"))
    r.add_argument("--end", type=float, default=150.0, help="end of the run (s)")
    r.add_argument("--for", dest="wall", type=float, default=None,
                   help="stop (with a checkpoint) after this many seconds of wall time")
    r.add_argument("--crest-sections", action="store_true",
                   help="add overtopping sections at the crest's seaward edge and middle")
    tb = sub.add_parser("table")
    tb.add_argument("runs", nargs="+", type=Path)
    tb.add_argument("--until", type=float, default=None, help="end of the record compared (s)")
    tb.add_argument("--no-save", action="store_true")
    cr = sub.add_parser("crest")
    cr.add_argument("run", type=Path)
    cr.add_argument("--start", type=float, default=None,
                    help="record start (s; default: the report's)")
    cr.add_argument("--until", type=float, required=True)
    cr.add_argument("--no-save", action="store_true")
    a = ap.parse_args()
    if a.cmd == "table":
        table(a.runs, a.until, save=not a.no_save)
        return
    if a.cmd == "crest":
        rows = crest(a.run, a.until, a.start)
        if not a.no_save:
            append_rows(OUT, [dict(r, study="dike_record_crest") for r in rows])
        return
    run(a.spacing, a.out, a.end, a.wall, a.crest_sections)


if __name__ == "__main__":
    main()
