"""Does the dike's overtopping change with the spacing? The focused group at three spacings.

The built-in ``eurotop_dike`` runs at Δ = 0.025 m, about 2.5 particles per Hm0 (0.07 m) and
3.2 per freeboard (0.08 m), where the fidelity study's regular-wave target asks for ten per
wave height; its 150 s record at Δ = 0.0125 m would take about five hours on two cores. The
focused group (``eurotop_dike_focused``: the sea's NewWave crest of 1000 waves aimed at the toe
at t = 14 s) puts its water over the crest in a few events at 13.4-17 s, so it can be run at
finer spacings in an hour and compared without the sampling error of an irregular record.

Every run is the case with ``--set spacing=DX``, and with the density filter every 0.01 s of
simulated time (``physics.filter_interval``; about the 30 steps of the case at 0.025 m) so
that halving Δ, which halves dt, does not double how often the filter acts. The run ends at
20 s, after the group's overtopping; VTK every 1 s.

    python studies/focused_resolution_study.py run DX [DX ...] --out runs/focres \
        [--filter-interval S]
    python studies/focused_resolution_study.py table RUN_DIR [RUN_DIR ...] [--no-save]

``run`` runs each spacing into ``OUT/d<DX>`` one at a time (two Numba runs on two cores slow
each other), then tables them. ``table`` writes each finished run's report
(``coastsph report RUN --out RUN/report``), reads its design answers and probes, prints one row
per run, appends the rows to docs/validation/fidelity_data/focused_resolution.jsonl and
draws the runs' toe, run-up and overtopped-volume series to focused_resolution.png.

Page: docs/validation/dike_resolution.md (rows in
docs/validation/fidelity_data/focused_resolution.jsonl, figure focused_resolution.png).
Regenerate (from the project root): ``python studies/focused_resolution_study.py run DX [DX ...]
--out runs/focres, then ... table RUN_DIR ...``.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import tomllib
from pathlib import Path

import numpy as np
import pandas as pd

from study_io import PAGES, append_rows, design_report, print_rows, probe_column as _col   # (this folder: scripts run from it)

OUT = PAGES / "fidelity_data" / "focused_resolution.jsonl"
FIGURE = PAGES / "focused_resolution.png"
END = 20.0              # s: after the group's overtopping (13.4-17 s at 0.025 m)
FILTER_INTERVAL = 0.01  # s
HM0, RC = 0.07, 0.08    # m: the case's target Hm0 and nominal freeboard


def measure(run: Path) -> dict:
    """One row: the spacing, the group at the gauges, its overtopping and run-up, the cost."""
    design = design_report(run, run / "report")
    case = tomllib.loads((run / "case.toml").read_text())
    dx = float(case["spacing"])
    d = pd.read_csv(run / "probes.csv")
    t = d["time_s"].to_numpy()
    ru = _col(d, "R_slope", "runup_m")
    vol = _col(d, "Q_crest", "overtopped_volume")
    summary = json.loads((run / "summary.json").read_text())    # a finished run has one
    ot = design["overtopping"]
    row = {
        "run": run.name, "spacing": dx,
        "filter_interval": case.get("physics", {}).get("filter_interval"),
        "hm0_per_dx": HM0 / dx, "rc_per_dx": RC / dx,
        "t_end": float(t[-1]),
        **{f"{g}_crest": design["gauges"][g]["crest"] for g in ("S1", "T")},
        "T_crest_time": design["gauges"]["T"]["crest_time"],
        "volume": ot["volume"], "events": ot["events"], "largest_event": ot["largest_event"],
        "largest_over_vmax": ot["largest_event"] / ot["eurotop_vmax"],
        "volume_peak": float(np.nanmax(vol)),
        "runup_max": float(np.nanmax(ru)),
        "runup_time": float(t[int(np.nanargmax(ru))]),
        "wall_s": summary.get("wall_s"), "steps": summary.get("steps"),
        "particles": summary.get("particles"), "fluid": summary.get("fluid"),
    }
    return row


KEYS = ["spacing", "filter_interval", "hm0_per_dx", "S1_crest", "T_crest", "T_crest_time",
        "volume", "events", "largest_event", "largest_over_vmax", "runup_max", "wall_s"]


def figure(runs: list[Path], path: Path = FIGURE) -> None:
    """The toe gauge, the run-up gauge and the overtopped volume, 12-20 s: a colour per spacing,
    a line style per filter period."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 7.5), sharex=True)
    cases = {run: tomllib.loads((run / "case.toml").read_text()) for run in runs}
    spacings = sorted({c["spacing"] for c in cases.values()}, reverse=True)
    drawn: dict[float, int] = {}
    for run, case in cases.items():
        d = pd.read_csv(run / "probes.csv")
        t = d["time_s"].to_numpy()
        dx = case["spacing"]
        fi = case.get("physics", {}).get("filter_interval")
        k = drawn.get(dx, 0)
        drawn[dx] = k + 1
        style = dict(lw=1.2 if k == 0 else 0.8, ls=("-", "--", ":", "-.")[k % 4],
                     color=f"C{spacings.index(dx)}",
                     label=f"\u0394 = {dx:g} m, filter every {fi:g} s")
        for ax, (probe, q) in zip(axes, (("T", "eta"), ("R_slope", "runup_m"),
                                         ("Q_crest", "overtopped_volume"))):
            ax.plot(t, _col(d, probe, q), **style)
    for ax, lab in zip(axes, ("toe gauge T: eta (m)", "run-up R_slope (m)",
                              "overtopped volume (m$^3$/m)")):
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    axes[1].axhline(RC, color="k", lw=0.6, ls="--")
    axes[0].legend(fontsize=8)
    axes[-1].set_xlim(12.0, END)
    axes[-1].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def table(runs: list[Path], save: bool = True) -> list[dict]:
    rows = [measure(r) for r in runs]
    print_rows(rows, KEYS)
    if save:
        append_rows(OUT, [dict(r, study="focused_resolution") for r in rows])
        figure(runs)
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("spacings", nargs="+", type=float)
    r.add_argument("--out", type=Path, default=Path("runs/focres"))
    r.add_argument("--filter-interval", type=float, default=FILTER_INTERVAL,
                   help="s; another value gives the same spacing's spread (folder d<DX>_f<S>)")
    tb = sub.add_parser("table")
    tb.add_argument("runs", nargs="+", type=Path)
    tb.add_argument("--no-save", action="store_true")
    a = ap.parse_args()
    if a.cmd == "table":
        table(a.runs, save=not a.no_save)
        return
    done = []
    for dx in a.spacings:
        fi = a.filter_interval
        out = a.out / (f"d{dx:g}" if fi == FILTER_INTERVAL else f"d{dx:g}_f{fi:g}")
        subprocess.run(["coastsph", "run", "eurotop_dike_focused", "--end-time", f"{END:g}",
                        "--set", f"spacing={dx:g}", "--set", f"physics.filter_interval={fi:g}",
                        "--set", "output.vtk.every=1.0", "--out", str(out), "--no-progress"],
                       check=True)
        done.append(out)
    table(done)


if __name__ == "__main__":
    main()
