"""What the study scripts of this folder share: where their pages live, appending their rows to
a JSON-lines file, reading one probe quantity from a run's probes.csv, a run's record window,
writing its report, and printing rows as a table.

The scripts run from this folder (``python studies/<name>.py`` from the project root finds this
module beside them); each names in its docstring the page of ``docs/validation/`` it writes.
"""

from __future__ import annotations

import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]      # the project root
PAGES = ROOT / "docs" / "validation"            # the findings pages, their data and figures


def append_rows(path: Path, rows) -> None:
    """Append each row (a JSON-able dict) as one line of ``path``, its folder made if need be."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("a") as f:
        for r in rows:
            f.write(json.dumps(r) + "\n")


def probe_column(d, probe: str, quantity: str):
    """The column of a run's probes.csv (a DataFrame ``d``) for ``probe``'s ``quantity``, as an
    array; the column's name also carries the unit (``Q_crest.overtopped_volume_m^3/m``)."""
    name = next(c for c in d.columns if c.startswith(f"{probe}.{quantity}"))
    return d[name].to_numpy()


def record_start(run: Path, t) -> float:
    """The start (s) of the record the report analyses for ``run`` (its case.toml), given the
    run's probe times ``t``: :func:`coastsph.app.report.record_window`, so that a study's
    windows begin where the report's do (samples at ``t >= start - 1e-9``)."""
    from coastsph.case.load import load_case
    from coastsph.app.report import record_window
    return record_window(load_case(Path(run) / "case.toml", trusted=True), t)[0]


def design_report(run: Path, out: Path, sets=(), unfinished: bool = False) -> dict:
    """Write ``coastsph report RUN --out OUT`` (with ``--set`` each of ``sets``, and
    ``--unfinished`` for a run stopped early) and return its design answers (design.json)."""
    import subprocess
    cmd = ["coastsph", "report", str(run), "--out", str(out)]
    cmd += [x for s in sets for x in ("--set", s)] + (["--unfinished"] if unfinished else [])
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return json.loads((Path(out) / "design.json").read_text())


def print_rows(rows, keys, label: str = "run") -> None:
    """Print ``rows`` (dicts) as a markdown table of ``keys``, numbers to 4 figures, one row per
    dict headed by its ``label`` entry."""
    print(f"| {label} | " + " | ".join(keys) + " |")
    print("|---|" + "---|" * len(keys))
    for r in rows:
        cells = [f"{r[k]:.4g}" if isinstance(r.get(k), (int, float)) else str(r.get(k))
                 for k in keys]
        print(f"| {r[label]} | " + " | ".join(cells) + " |")
