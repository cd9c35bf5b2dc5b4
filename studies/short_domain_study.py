"""Short domains: does Hsiao & Lin case 1 started from the exact solitary wave in a flume cut
to what the wave needs ahead of the slope give the full flume's gauges?

The full case makes the wave with the paddle at x = 0 and lets it run 8.9 m to WG1 (the crest
passes it at about 6.6 s).  The short case cuts the first ``--cut`` metres of the flat bed off
and places the exact solitary wave (``[initial_wave]``, Rienecker & Fenton) with its crest
``--ahead`` metres seaward of WG1 at t = 0, so that its front (to 1e-3 H) starts behind WG1.
Gauges, structures and bed move with the cut; the run stops at the same time after the crest
passes WG1.  The comparison: every gauge's series of the short run against the full run's on
the clock that puts their WG1 crests together, as A_r / P_d (the paper's statistics, the full
run as the reference), and each gauge's crest arrival (the time of its largest elevation).

    python studies/short_domain_study.py --full runs/hl02_coastal --out runs/hl02_short
    python studies/short_domain_study.py --full runs/hl02_coastal --out runs/hl02_short --compare-only

Issue 38 asks for this at 0.01 m before the short case becomes the built-in one; this session's
figures are at 0.02 m against the committed coastal-preset run at 0.02 m.
"""

from __future__ import annotations

import argparse
import json
import math
import tomllib
from pathlib import Path

import numpy as np

from coastsph import load_case
from coastsph.case.initial_wave import extent
from coastsph.case.load import case_to_toml

ROOT = Path(__file__).resolve().parents[1]


def short_case(full, cut: float, ahead: float, out: Path) -> Path:
    """The short case file: ``full`` (a Case) with its first ``cut`` m removed and the exact
    solitary wave placed ``ahead`` m seaward of WG1, written to ``out``/case_short.toml; and
    the time (s) its crest passes WG1."""
    d = tomllib.loads(case_to_toml(full))
    d["name"] = full.name + "_short"
    d["description"] = f"{full.description} (short: the first {cut:g} m cut, the exact wave at t = 0)"
    d["flume"]["length"] = full.flume.length - cut
    pts = [[x - cut, z] for x, z in full.bathymetry.points]
    keep = [p for p in pts if p[0] >= 0]
    if not keep or keep[0][0] > 0:
        keep.insert(0, [0.0, float(np.interp(0.0, [p[0] for p in pts], [p[1] for p in pts]))])
    d["bathymetry"]["points"] = keep
    for s in d["structures"]:
        if "toe" in s:
            s["toe"] -= cut
        if "points" in s:
            s["points"] = [[x - cut, z] for x, z in s["points"]]
    for p in d["probes"]:
        p.pop("data", None)               # the comparison is with the full run, not the data
        for k in ("x", "x0", "x1"):
            if k in p:
                p[k] -= cut
    wg1 = next(p for p in full.probes if p.name == "WG1").x - cut
    H = full.wavemaker.height
    depth = full.water.level
    d.pop("wavemaker", None)
    d["initial_wave"] = {"type": "solitary", "height": H, "x": wg1 - ahead}
    out.mkdir(parents=True, exist_ok=True)
    path = out / "case_short.toml"
    import tomli_w
    path.write_text(tomli_w.dumps(d))
    # when the crest passes WG1: ahead / c after t = 0 (the full run's is measured)
    return path, ahead / math.sqrt(full.physics.gravity * (depth + H))


def crest_time(t, e) -> float:
    k = int(np.nanargmax(e))
    if 0 < k < t.size - 1:          # a parabola through the three samples at the top
        y0, y1, y2 = e[k - 1], e[k], e[k + 1]
        den = y0 - 2 * y1 + y2
        if den != 0:
            return float(t[k] + 0.5 * (y0 - y2) / den * (t[1] - t[0]))
    return float(t[k])


def compare(full_dir: Path, short_dir: Path) -> list[dict]:
    import xarray as xr
    from coastsph.waves import agreement
    with xr.open_dataset(full_dir / "probes.nc") as a, xr.open_dataset(short_dir / "probes.nc") as b:
        a, b = a.load(), b.load()
    rows = []
    fam = {"surface_gauge": "eta", "inundation_gauge": "depth"}
    ta, tb = a.time.values, b.time.values
    j = list(a["surface_gauge"].values).index("WG1")
    shift = crest_time(ta, a["eta"].values[:, j]) - crest_time(tb, b["eta"].values[:, j])
    for dim, var in fam.items():
        if dim not in a:
            continue
        for n in a[dim].values:
            ya = a[var].sel({dim: n}).values
            yb = b[var].sel({dim: n}).values
            tt = tb + shift
            ag = agreement(tt, yb, ta, ya)          # the full run as the reference
            # over the wave alone: 1 s either side of the full run's crest at the gauge
            tc = crest_time(ta, ya)
            near = (ta >= tc - 1.0) & (ta <= tc + 1.0)
            aw = agreement(tt, yb, ta[near], ya[near])
            rows.append({"gauge": str(n), "A_r": ag.A_r, "P_d": ag.P_d,
                         "A_r_wave": aw.A_r, "P_d_wave": aw.P_d,
                         "arrival_full": crest_time(ta, ya), "arrival_short": crest_time(tt, yb),
                         "max_full": float(np.nanmax(ya)), "max_short": float(np.nanmax(yb))})
    for r in rows:
        r["arrival_diff"] = r["arrival_short"] - r["arrival_full"]
    return rows, shift


def figure(full_dir: Path, short_dir: Path, shift: float, path: Path) -> None:
    """Each gauge of the short run over the full run's, on the full run's clock."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import xarray as xr
    from coastsph.output.plotting import save_report_figure
    with xr.open_dataset(full_dir / "probes.nc") as a, xr.open_dataset(short_dir / "probes.nc") as b:
        a, b = a.load(), b.load()
    panels = [("surface_gauge", "eta", str(n)) for n in a["surface_gauge"].values] + \
        [("inundation_gauge", "depth", str(n)) for n in a.get("inundation_gauge", xr.DataArray([])).values]
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 1.3 * len(panels) + 0.6), sharex=True,
                             squeeze=False, dpi=90)
    for ax, (dim, var, n) in zip(axes[:, 0], panels):
        ax.plot(a.time, a[var].sel({dim: n}), lw=1.0, label="full flume, paddle")
        ax.plot(b.time + shift, b[var].sel({dim: n}), lw=0.9, ls="--", label="short, exact wave at t = 0")
        ax.set_ylabel(f"{n} {var} (m)", fontsize=7)
        ax.tick_params(labelsize=7)
    axes[0, 0].legend(fontsize=7)
    axes[-1, 0].set_xlabel("t (s), the full run's clock")
    axes[-1, 0].set_xlim(shift, float(a.time[-1]))
    fig.tight_layout()
    save_report_figure(fig, path)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--full", type=Path, required=True, help="the full flume's finished run")
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--cut", type=float, default=4.5, help="m of flat bed cut off (default 4.5)")
    ap.add_argument("--ahead", type=float, default=1.9, help="crest seaward of WG1 at t = 0 (m)")
    ap.add_argument("--compare-only", action="store_true")
    a = ap.parse_args()
    full = load_case(a.full / "case.toml", [], trusted=True)
    path, t_wg1 = short_case(full, a.cut, a.ahead, a.out)
    H, d = full.wavemaker.height, full.water.level
    print(f"front of the placed wave: {extent(H, d):.2f} m ahead of its crest; crest {a.ahead} m "
          f"seaward of WG1")
    if not a.compare_only:
        import xarray as xr
        from coastsph.app.runner import run_case
        with xr.open_dataset(a.full / "probes.nc") as ds:
            j = list(ds["surface_gauge"].values).index("WG1")
            t_full = crest_time(ds.time.values, ds["eta"].values[:, j])
        end = full.end_time - t_full + t_wg1
        c = load_case(path, [f"end_time={end:.3f}"])
        run_case(c, a.out / "run", report=print)
    rows, shift = compare(a.full, a.out / "run")
    s_full = json.loads((a.full / "summary.json").read_text())
    s_short = json.loads((a.out / "run" / "summary.json").read_text())
    print(f"clock shift (full WG1 crest - short): {shift:.3f} s")
    cost = {k: v["particles"] * v["steps"] for k, v in (("full", s_full), ("short", s_short))}
    print(f"particle-steps: short / full = {cost['short'] / cost['full']:.3f}")
    print(f"full: {s_full['particles']} particles, {s_full['time_s']:.2f} s, {s_full['steps']} steps, "
          f"wall {s_full['wall_s']:.0f} s; short: {s_short['particles']} particles, "
          f"{s_short['time_s']:.2f} s, {s_short['steps']} steps, wall {s_short['wall_s']:.0f} s")
    print("| gauge | A_r | P_d | A_r, P_d over the crest +- 1 s | crest arrival, short - full (s) "
          "| max full / short (m) |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['gauge']} | {r['A_r']:.3f} | {r['P_d']:.3f} | {r['A_r_wave']:.3f}, "
              f"{r['P_d_wave']:.3f} | {r['arrival_diff']:+.3f} | "
              f"{r['max_full']:.4f} / {r['max_short']:.4f} |")
    figure(a.full, a.out / "run", shift, a.out / "short_vs_full.png")
    (a.out / "compare.json").write_text(json.dumps({"rows": rows, "shift": shift,
                                                    "full": {k: s_full[k] for k in ("particles", "steps", "time_s", "wall_s")},
                                                    "short": {k: s_short[k] for k in ("particles", "steps", "time_s", "wall_s")}}, indent=1))


if __name__ == "__main__":
    main()
