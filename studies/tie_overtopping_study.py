"""Which density tie lowers the dike's overtopping? (docs/validation/packing.md)

With all four ties (``physics.xsph_continuity``, ``physics.filter_mean_preserving``,
``physics.wall_continuity = "wall"``, ``physics.shifting_continuity``) the built-in
``eurotop_dike`` keeps its volume over 150 s, but its mean discharge falls to 0.3 of EurOtop's
while the incident sea gets closer to its target. This study adds one tie at a time to the
case's own numerics (mDBC + Fickian shifting) over the start of the record, where the untied
case already overtops (the group at 16-20 s) and before any packing, and compares the water at
the structure: the overtopped volume, the run-up gauge's series, and the sea at the toe gauge.

    python studies/tie_overtopping_study.py run [VARIANT ...] --out runs/tie_ot --end 25
    python studies/tie_overtopping_study.py table RUN_DIR[=LABEL] ... [--until T] [--no-save]

``run`` runs each variant as ``coastsph run eurotop_dike --end-time END --set ...`` into
``OUT/<variant>`` (one at a time: two Numba runs on two cores slow each other), then tables them.
``table`` reads finished (or running) run folders' probes.csv, prints one row per run, and
appends the rows to docs/validation/fidelity_data/tie_overtopping.jsonl.

Page: docs/validation/packing.md (rows in docs/validation/fidelity_data/tie_overtopping.jsonl).
Regenerate (from the project root): ``python studies/tie_overtopping_study.py run --out runs/tie_ot
--end 25, then ... table RUN_DIR ...``.
"""

from __future__ import annotations

import argparse
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd

from study_io import PAGES, append_rows, probe_column as _col, record_start   # (this folder: scripts run from it)

OUT = PAGES / "fidelity_data" / "tie_overtopping.jsonl"
TIES = {
    "wall": "physics.wall_continuity=wall",
    "xsphc": "physics.xsph_continuity=true",
    "mp": "physics.filter_mean_preserving=true",
    "shiftc": "physics.shifting_continuity=true",
}
VARIANTS = {"base": [], **{k: [v] for k, v in TIES.items()}, "all": list(TIES.values())}
WINDOW_ENDS = (20.0, 25.0, 50.0)   # s: each window runs from the report's record start to these


def measure(run: Path, until: float | None = None) -> dict:
    """The water at the structure over the record so far (to ``until`` s): one row."""
    d = pd.read_csv(run / "probes.csv")
    t = d["time_s"].to_numpy()
    vol = _col(d, "Q_crest", "overtopped_volume")
    ru = _col(d, "R_slope", "runup_m")
    eta = _col(d, "T", "eta")
    eta1 = _col(d, "S1", "eta")
    if until is not None:
        keep = t <= until + 1e-9
        t, vol, ru, eta, eta1 = t[keep], vol[keep], ru[keep], eta[keep], eta1[keep]
    start = record_start(run, t)      # the report's (ramp + the group's travel: 6.22 s here)
    row = {"run": run.name, "t_end": float(t[-1]), "record_start": start}
    for b in WINDOW_ENDS:
        if t[-1] >= b - 1e-6:
            m = (t >= start - 1e-9) & (t <= b)
            row[f"volume_to_{b:g}"] = float(vol[m][-1] - vol[m][0])
    m = t >= start - 1e-9
    row["runup_max"] = float(np.nanmax(ru[m]))
    row["runup_q98"] = float(np.nanquantile(ru[m], 0.98))
    row["runup_q90"] = float(np.nanquantile(ru[m], 0.90))
    row["s1_hm0"] = float(4.0 * np.nanstd(eta1[m]))     # incident + reflected, 4 std
    row["toe_hm0"] = float(4.0 * np.nanstd(eta[m]))
    row["toe_mean"] = float(np.nanmean(eta[m]))
    return row


def table(runs: list[str], save: bool = True, until: float | None = None) -> list[dict]:
    rows = []
    for spec in runs:
        path, _, label = spec.partition("=")
        r = measure(Path(path), until)
        r["label"] = label or Path(path).name
        rows.append(r)
    keys = ["t_end", "volume_to_20", "volume_to_25", "volume_to_50", "runup_max", "runup_q98",
            "runup_q90", "s1_hm0", "toe_hm0", "toe_mean"]
    print("| run | " + " | ".join(keys) + " |")
    print("|---|" + "---|" * len(keys))
    for r in rows:
        cells = [f"{r[k]:.5g}" if k in r else "" for k in keys]
        print(f"| {r['label']} | " + " | ".join(cells) + " |")
    if save:
        append_rows(OUT, [dict(r, study="tie_overtopping") for r in rows])
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("variants", nargs="*", default=list(VARIANTS))
    r.add_argument("--out", type=Path, default=Path("runs/tie_ot"))
    r.add_argument("--end", type=float, default=25.0)
    tb = sub.add_parser("table")
    tb.add_argument("runs", nargs="+")
    tb.add_argument("--no-save", action="store_true")
    tb.add_argument("--until", type=float, default=None, help="end of the record read (s)")
    a = ap.parse_args()
    if a.cmd == "table":
        table(a.runs, save=not a.no_save, until=a.until)
        return
    done = []
    for v in a.variants:
        sets = [x for s in VARIANTS[v] for x in ("--set", s)]
        out = a.out / v
        subprocess.run(["coastsph", "run", "eurotop_dike", "--end-time", f"{a.end:g}", *sets,
                        "--out", str(out), "--no-progress"], check=True)
        done.append(f"{out}={v}")
    table(done)


if __name__ == "__main__":
    main()
