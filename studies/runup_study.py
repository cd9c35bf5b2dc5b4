"""Solitary-wave run-up on the dike's 1:3 slope against the run-up law (docs/validation/runup.md).

    python studies/runup_study.py --spacing 0.025 [--ratio 0.15] [--set KEY=VALUE ...]
                                          [--tag NAME] [--no-save]
    python studies/runup_study.py report      # the table of runup.md

Which wall velocity mDBC's continuity should see (the mirrored flow's, English et al. 2022, or
the wall's own) changes how far the dike's sea runs up and so its overtopping
(docs/validation/packing.md), and nothing on the dike itself can say which is right: it has no
measurements.  A non-breaking solitary wave running up a plane slope has a law that does.
Synolakis (1987, J. Fluid Mech. 185) solved the linear shallow-water equations for the wave
climbing a plane beach, matched to the constant-depth region, and found the largest run-up

    R / d = 2.831 (cot beta)^(1/2) (H / d)^(5/4),

with d the depth in front of the slope and H the wave height there.  His laboratory runs on a
1:19.85 beach and Hall & Watts' (1953) on steeper ones follow it for waves that do not break,
H / d < 0.818 (cot beta)^(-10/9) (0.24 on 1:3).  Li & Raichlen (2002, J. Fluid Mech. 456) added
the nonlinear shallow-water correction, 0.293 (cot beta)^(3/2) (H / d)^(9/4) on the right-hand
side (about 4 % at H/d = 0.15 on 1:3); both are reported.  The law is inviscid: at laboratory
scale friction on the slope lowers the run-up by some per cent, more for thin run-up tongues.

The flume: the dike's still water (d = 0.3 m) and its 1:3 face (up to z = 0.52 m), and in front
a flat bed long enough for the exact solitary wave (``[initial_wave]``, the Fourier solution)
to sit on it at t = 0: its crest 2.5 m from the flume's left wall, and the toe far enough
ahead that the water there is within 1e-3 H of still.  No paddle.  The run-up gauge is the
one the dike's case uses (the highest fluid particle within 2.5 spacings of the slope, its
top).  Surface gauges: 1.5 m landward of the crest's start, the height that arrives (its
largest elevation as the crest passes, before anything comes back from the slope); 0.5 m in
front of the toe, the largest elevation there (lifted by the reflection of the wave's leading
face); at the crest's start, the height the particles represent at t = 0.  Each run writes one
JSON line to docs/validation/fidelity_data/runup.jsonl, with its run-up series.

Page: docs/validation/runup.md (rows in docs/validation/fidelity_data/runup.jsonl, figure
runup.png).
Regenerate (from the project root): ``python studies/runup_study.py --spacing 0.025, then python
studies/runup_study.py report``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from study_io import PAGES, append_rows      # (this folder: the scripts run from it)

OUT = PAGES / "fidelity_data" / "runup.jsonl"
DEPTH = 0.3          # m, the dike's still water
COT = 3.0            # the dike's seaward slope
TOP = 0.52           # m, the slope's top (0.22 m above the still water)
BACK = 2.5           # m, the crest's distance from the left wall at t = 0
OFF = 1.5            # m, the offshore gauge's distance ahead of the crest's start
G = 9.81


def law(ratio: float, cot: float = COT) -> tuple[float, float]:
    """(Synolakis 1987, with Li & Raichlen's 2002 correction): R/d for H/d = ``ratio``."""
    lin = 2.831 * math.sqrt(cot) * ratio ** 1.25
    return lin, lin + 0.293 * cot ** 1.5 * ratio ** 2.25


def breaking_limit(cot: float = COT) -> float:
    """Synolakis' (1987) H/d above which a solitary wave breaks on a slope 1:cot."""
    return 0.818 * cot ** (-10.0 / 9.0)


def toe_x(ratio: float) -> float:
    """The slope's toe (m): far enough ahead of the crest's start that the wave of H/d =
    ``ratio`` is within 1e-3 H of still water there (``coastsph.case.initial_wave.extent``)."""
    from coastsph.case.initial_wave import extent
    return round(BACK + extent(ratio * DEPTH, DEPTH) + 0.05, 3)


def celerity(ratio: float) -> float:
    """The long-wave speed sqrt(g (d + H)) of the wave of H/d = ``ratio`` (m/s)."""
    return math.sqrt(G * DEPTH * (1.0 + ratio))


def series(r: dict) -> np.ndarray:
    """A row's stored run-up series (m), NaN where no water touched the slope."""
    return np.array([np.nan if v is None else v for v in r["series_R"]])


def runup_case(spacing: float, ratio: float, sets=()):
    from coastsph.case.load import apply_override, validate_case
    H = ratio * DEPTH
    toe = toe_x(ratio)
    crest = toe + COT * TOP
    c = celerity(ratio)
    data = {"name": f"runup_r{ratio}_dx{spacing}", "spacing": spacing,
            "end_time": round((toe - BACK + COT * DEPTH) / c + 1.4, 2),
            "flume": {"length": round(crest + 0.3, 3), "height": TOP + 0.1},
            "water": {"level": DEPTH},
            "structures": [{"type": "seawall", "name": "slope", "toe": toe,
                            "crest_height": TOP, "crest_width": 0.2,
                            "seaward_slope": COT, "landward_slope": 0.0}],
            "initial_wave": {"height": H, "x": BACK},
            "probes": [{"type": "surface", "name": "off", "x": BACK + OFF},
                       {"type": "surface", "name": "toe", "x": round(toe - 0.5, 3)},
                       {"type": "surface", "name": "start", "x": BACK},
                       {"type": "runup", "name": "R", "x0": toe, "x1": round(crest, 3)}],
            "output": {"probes": {"every": 0.005}}}
    for s in sets:
        apply_override(data, s)
    return validate_case(data), toe, c


def run(args) -> dict:
    from coastsph.case.build import build
    from coastsph.probes import ProbeRecorder, make_probes
    from coastsph.simulation.schedules import TimeInterval
    from coastsph.simulation.loop import Simulation
    case, toe, c = runup_case(args.spacing, args.ratio, args.set)
    H = args.ratio * DEPTH
    built = build(case)
    model = built.model
    rec = ProbeRecorder(make_probes(built), built)
    sim = Simulation(model, stop_time=case.end_time)
    sim.add_callback(rec, TimeInterval(0.005), "probes")
    t0 = time.perf_counter()
    sim.run()
    wall = time.perf_counter() - t0
    ds = rec.dataset()
    t = ds.time.values
    ru = ds["runup"].values.reshape(t.size, -1)[:, 0]
    eta = ds["eta"].values.reshape(t.size, -1)
    # the arriving height: the offshore gauge's largest elevation within 0.3 s of the crest's
    # passing (the slope's reflection is 2 m and more away then); the toe gauge's largest
    # elevation, which the leading face's reflection already lifts
    t_pass = OFF / c
    near = np.abs(t - t_pass) < 0.3
    h_arrive = float(np.nanmax(eta[near, 0]))
    h_toe = float(np.nanmax(eta[:, 1]))
    # the surface gauge's still-water offset: the toe gauge's reading at t = 0, less the wave's
    # own elevation there (under 0.4 % of H)
    from coastsph.case.initial_wave import PlacedWave
    x_toe_gauge = float(case.probes[1].x)
    offset = float(eta[0, 1] - PlacedWave(case, case.water.level).elevation(x_toe_gauge))
    k = int(np.nanargmax(ru))
    lin, nl = law(args.ratio)
    lin_a, nl_a = law(h_arrive / DEPTH)
    level_edge0 = float(ru[0])
    return {"study": "runup", "tag": args.tag or ",".join(args.set) or "default",
            "sets": list(args.set), "spacing": args.spacing, "ratio": args.ratio, "H": H,
            "depth": DEPTH, "cot": COT, "toe": toe, "boundary": model.physics.boundary,
            "shifting": case.physics.shifting,
            "wall_continuity": case.physics.wall_continuity,
            "H_start": float(eta[0, 2]), "H_arrive": h_arrive, "H_toe": h_toe, "gauge_offset": offset, "R": float(ru[k]), "t_R": float(t[k]),
            "R_over_d": float(ru[k]) / DEPTH, "edge_t0": level_edge0,
            "law_R_over_d": lin, "law_nl_R_over_d": nl,
            "law_arrive_R_over_d": lin_a, "law_nl_arrive_R_over_d": nl_a,
            "R_over_law_nl": float(ru[k]) / DEPTH / nl,
            "R_over_law_nl_arrive": float(ru[k]) / DEPTH / nl_a,
            "end_time": case.end_time, "particles": model.n, "steps": model.iteration,
            "wall_s": round(wall, 1),
            "series_t": t[::4].round(3).tolist(),
            "series_R": [None if not math.isfinite(v) else round(float(v), 5)
                         for v in ru[::4]]}


def edge_before(r: dict) -> float:
    """The water's edge on the slope before the wave gets there: the run-up gauge's median over
    0.2-0.75 of the time the crest takes to the toe (m above the still level).  Under mDBC the
    edge climbs the face by itself in the first half second (docs/validation/runup.md)."""
    t_toe = (toe_x(r["ratio"]) - BACK) / celerity(r["ratio"])
    t = np.array(r["series_t"])
    R = series(r)
    sel = (t > 0.2 * t_toe) & (t < 0.75 * t_toe)
    return float(np.nanmedian(R[sel]))


def smoothed_peak(r: dict, width: int = 5) -> float:
    """The largest run-up of the series' running median over ``width`` stored samples (0.08 s
    for 5): the water's tongue without the single particles that jump a spacing or two above
    it for a sample or two (m)."""
    R = series(r)
    h = width // 2
    return float(np.nanmax([np.nanmedian(R[max(0, i - h):i + h + 1]) for i in range(R.size)]))


def report(path: Path = OUT) -> None:
    rows = [json.loads(s) for s in path.read_text().splitlines() if s.strip()]
    print("| numerics | spacing (m) | H/d | H arriving / H (gauge offset, mm) | edge before the "
          "wave (m) | R (m) | R/d | R / law | R / law, running median | (R - edge before) / law | "
          "R / law at the arriving H | wall (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in sorted(rows, key=lambda r: (r["ratio"], r["tag"], -r["spacing"])):
        e0 = edge_before(r)
        nl = law(r["ratio"])[1]
        off = f" ({1e3 * r['gauge_offset']:+.1f})" if "gauge_offset" in r else ""
        print(f"| {r['tag']} | {r['spacing']} | {r['ratio']} | {r['H_arrive'] / r['H']:.3f}{off} "
              f"| {e0:.4f} | {r['R']:.4f} | {r['R_over_d']:.3f} | {r['R_over_law_nl']:.3f} "
              f"| {smoothed_peak(r) / r['depth'] / nl:.3f} "
              f"| {(r['R'] - e0) / r['depth'] / nl:.3f} "
              f"| {r['R_over_law_nl_arrive']:.3f} | {r['wall_s']:.0f} |")
    for ratio in sorted({r["ratio"] for r in rows}):
        lin, nl = law(ratio)
        print(f"\nH/d = {ratio}: law R/d = {lin:.3f} (linear), {nl:.3f} (with the nonlinear "
              f"correction); breaking above H/d = {breaking_limit():.3f}")
    figure(rows, path.parent.parent / "runup.png")


def figure(rows, png: Path, ratio: float = 0.15) -> None:
    """The run-up gauge's R(t)/d of the runs at H/d = ``ratio`` beside the law's largest R/d:
    a colour for each set of numerics, a line style for each spacing."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = [r for r in rows if r["ratio"] == ratio]
    tags = sorted({r["tag"] for r in rows})
    styles = {0.025: ":", 0.016667: "--", 0.0125: "-"}
    fig, ax = plt.subplots(figsize=(7.5, 4.4))
    for r in sorted(rows, key=lambda r: (r["tag"], -r["spacing"])):
        t = np.array(r["series_t"])
        R = series(r) / r["depth"]
        ax.plot(t, R, color=f"C{tags.index(r['tag'])}", ls=styles.get(r["spacing"], "-."),
                lw=1.4, label=f"{r['tag']}, spacing {r['spacing']:.4g} m")
    ax.axhline(law(ratio)[1], color="k", lw=1.2)
    ax.text(0.1, law(ratio)[1] + 0.01, f"Synolakis (1987) with Li & Raichlen (2002), H/d = {ratio}",
            fontsize=8)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("run-up R / d (the highest water on the slope)")
    ax.set_ylim(-0.05, 0.75)
    ax.legend(fontsize=6.5, loc="upper left", ncol=2)
    ax.set_title("Solitary wave H/d = %g on the dike's 1:3 slope (d = 0.3 m)" % ratio,
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
    print(f"\nwrote {png}")


def main(argv=None) -> None:
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] == "report":
        report()
        return
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacing", type=float, default=0.025)
    ap.add_argument("--ratio", type=float, default=0.15)
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--tag", default="")
    ap.add_argument("--no-save", action="store_true")
    args = ap.parse_args(argv)
    out = run(args)
    print(json.dumps({k: v for k, v in out.items() if not k.startswith("series")}))
    if not args.no_save:
        append_rows(OUT, [out])


if __name__ == "__main__":
    main()
