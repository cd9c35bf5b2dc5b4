"""What limits the slope and sea-wall part of Hsiao & Lin case 1 (docs/validation/fidelity.md,
"Shoaling, breaking and overtopping"): one change at a time against the default numerics.

Each variant runs ``hsiao_lin_2010_case1`` with ``--set`` changes only (default Delta = 0.02 m
unless the variant sets it), through ``coastsph.app.validate`` (so each leaves a full report in
``<out>/<variant>/report``), and appends one JSON line to ``<out>/overtopping.jsonl``: A_r and
P_d at every gauge against the measurements (on the clock validate uses), the overtopped volume,
the peak horizontal force on the wall, the wall time and the particles removed.  Runs already in
the file are skipped.

    python studies/overtopping_study.py run [VARIANT ...] --out runs/overtopping
    python studies/overtopping_study.py report --out docs/validation/fidelity_data

Page: docs/validation/fidelity.md and docs/validation/packing.md (rows in
docs/validation/fidelity_data/).
Regenerate (from the project root): ``python studies/overtopping_study.py run --out
runs/overtopping, then ... report --out docs/validation/fidelity_data``.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

VARIANTS = {
    "default": [],
    "shifting": ['physics.shifting="fickian"'],   # run with the surface row only (see below)
    "shifting, surface region": ['physics.shifting="fickian"'],
    "no SPS": ["physics.sps=false"],
    "artificial viscosity 0.01, no SPS": ['physics.viscosity="artificial"', "physics.sps=false",
                                          "physics.alpha_visc=0.01"],
    "delta-SPH 0.1, no MLS": ['physics.density_filter="none"', "physics.density_diffusion=0.1"],
    "h = 1.4 dx": ["physics.h_factor=1.4"],
    "mDBC (experimental)": ['physics.boundary="mdbc"'],
}
GAUGES = ("WG1", "WG3", "WG10", "WG22", "WG28", "WG37", "WG40")


def _slug(name: str) -> str:
    return "".join(c if c.isalnum() else "_" for c in name).strip("_")


def run(variant: str, out: Path, spacing: float) -> dict:
    import xarray as xr
    from coastsph import load_case
    from coastsph.app.validate import _data, _series, clock_shift, validate
    from coastsph.waves import agreement
    # the inundation gauges read the column volume (method = "volume") in every variant, so that
    # the thin sheet is not lost to the 0.5-fraction rule (probes 4-6: WG28, WG37, WG40)
    sets = [f"spacing={spacing}", *VARIANTS[variant],
            *(f'probes.{i}.method="volume"' for i in (4, 5, 6))]
    case = load_case("hsiao_lin_2010_case1", sets)
    run_dir = out / f"{_slug(variant)}_dx{spacing}"
    t0 = time.perf_counter()
    validate(case, run_dir, run_dir / "report", run_if_needed=True)
    wall = time.perf_counter() - t0
    with xr.open_dataset(run_dir / "probes.nc") as ds:
        ds = ds.load()
    shift, _ = clock_shift(case, ds)
    res = {"variant": variant, "sets": sets, "spacing": spacing, "wall_s": wall}
    for p in case.probes:
        if p.name not in GAUGES or not p.data:
            continue
        d = _data(p)
        t, y, var, _ = _series(ds, p)
        td = d[:, 0] + (shift if shift is not None else p.data_time_shift)
        a = agreement(t, y, td, d[:, 1])
        res[p.name] = {"A_r": a.A_r, "P_d": a.P_d, "r": a.correlation,
                       "max": float(np.nanmax(y)), "max_measured": float(d[:, 1].max())}
    summary = json.loads((run_dir / "summary.json").read_text())
    res.update(_report_values(run_dir))
    res["summary"] = {k: summary.get(k) for k in ("particles", "steps", "removed_particles",
                                                  "stop_reason", "wall_s")}
    return res


def _report_values(run_dir: Path) -> dict:
    """The overtopped volume (m^3/m) and peak horizontal wall force (N/m) from the run's report."""
    import re
    out = {}
    md = run_dir / "report" / "report.md"
    if md.is_file():
        text = md.read_text()
        m = re.search(r"overtopped volume at \S+ \| ([-\d.e+]+) m\^3/m", text)
        if m:
            out["overtopped_m3_per_m"] = float(m.group(1))
        m = re.search(r"peak horizontal force \S+ \| ([-\d.e+]+) N/m", text)
        if m:
            out["peak_force_N_per_m"] = float(m.group(1))
    return out


def report(out: Path) -> None:
    p = out / "overtopping.jsonl"
    rows = [json.loads(ln) for ln in p.read_text().splitlines()] if p.is_file() else []
    print("| variant | Delta (m) | " + " | ".join(GAUGES) + " | overtopped (m³/m) | "
          "peak force (N/m) | wall (s) |")
    print("|---|---|" + "---|" * len(GAUGES) + "---|---|---|")
    for r in rows:
        if "error" in r:
            print(f"| {r['variant']} | {r['spacing']} | {r['error'][:70]} |")
            continue
        if r.get("overtopped_m3_per_m") is None:
            r.update(_report_values(out / f"{_slug(r['variant'])}_dx{r['spacing']}"))
        cells = [f"{r[g]['A_r']:.2f} / {r[g]['P_d']:.2f}" if g in r else "-" for g in GAUGES]
        ov, fo = r.get("overtopped_m3_per_m"), r.get("peak_force_N_per_m")
        print(f"| {r['variant']} | {r['spacing']} | " + " | ".join(cells) +
              f" | {'-' if ov is None else f'{ov:.4f}'} | {'-' if fo is None else f'{fo:.1f}'} "
              f"| {r['wall_s']:.0f} |")


def main(argv=None) -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("what", choices=["run", "report"])
    ap.add_argument("variants", nargs="*")
    ap.add_argument("--out", type=Path, default=Path("runs/overtopping"))
    ap.add_argument("--spacing", type=float, default=0.02)
    a = ap.parse_args(argv)
    if a.what == "report":
        report(a.out)
        return
    a.out.mkdir(parents=True, exist_ok=True)
    path = a.out / "overtopping.jsonl"
    done = set()
    if path.is_file():
        done = {(json.loads(ln)["variant"], json.loads(ln)["spacing"])
                for ln in path.read_text().splitlines()}
    for v in a.variants or list(VARIANTS):
        if (v, a.spacing) in done:
            continue
        t0 = time.time()
        try:
            r = run(v, a.out, a.spacing)
        except Exception as e:       # a blow-up is a result too
            r = {"variant": v, "spacing": a.spacing, "error": f"{type(e).__name__}: {e}"}
        with open(path, "a") as fh:
            fh.write(json.dumps(r) + "\n")
        print(f"{v}: {time.time() - t0:.0f} s", flush=True)


if __name__ == "__main__":
    main()
