"""Cost per simulated second of the coastal preset against the numerics it replaced (version
0.3.0's defaults: dynamic boundaries, MLS every 30 steps, XSPH 0.5, no diffusion, no shifting),
and against the paper preset, on the dam break at 0.01 m and Hsiao & Lin case 1 at 0.02 m.

Each measurement builds the case, runs one short warm-up (compilation excluded), then times
``--window`` simulated seconds from t = 0; the sets are interleaved (A B C A B C ...) so that a
change in the machine's load hits them alike, and the medians of ``--repeat`` rounds are
printed with their ratio to the 0.3.0 set.  Nothing else should run meanwhile.

    python benchmarks/preset_cost.py                       # both cases, 3 rounds
    python benchmarks/preset_cost.py --cases dambreak --repeat 5 --json
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

OLD = ["physics.boundary=dbc", "physics.density_filter=mls", "physics.xsph_eps=0.5",
       "physics.density_diffusion=0", "physics.shifting=none", "physics.shifting_continuity=false"]
SETS = {"0.3.0 default": OLD, "coastal": [], "paper": ["physics.preset=paper"]}
CASES = {"dambreak": ("dambreak", ["spacing=0.01"], 0.1),
         "hsiao_lin": ("hsiao_lin_2010_case1", ["spacing=0.02"], 0.5)}


def _case(name, sets, label):
    from coastsph import load_case
    base, own, _ = CASES[name]
    extra = list(SETS[label])
    if name == "hsiao_lin" and label == "0.3.0 default":
        extra.append("wavemaker.motion=eq17-18")
    return load_case(base, [*own, *extra, "output.vtk={}", "output.images={}",
                            "output.checkpoint={}"])


def measure(name: str, label: str, window: float) -> dict:
    from coastsph import Simulation, build
    case = _case(name, [], label)
    model = build(case).model
    Simulation(model, stop_iteration=3).run()          # compile and warm the caches
    t0, i0 = model.time, model.iteration
    start = time.perf_counter()
    Simulation(model, stop_time=t0 + window).run()
    wall = time.perf_counter() - start
    sim = model.time - t0
    return {"case": name, "set": label, "particles": model.n, "steps": model.iteration - i0,
            "sim_s": sim, "wall_s": wall, "wall_per_sim_s": wall / sim}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", nargs="*", default=list(CASES), choices=list(CASES))
    ap.add_argument("--sets", nargs="*", default=list(SETS), choices=list(SETS))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    rows = []
    for name in a.cases:
        window = CASES[name][2]
        for _ in range(a.repeat):
            for label in a.sets:
                rows.append(measure(name, label, window))
                if a.json:
                    print(json.dumps(rows[-1]), flush=True)
    print(f"{'case':<10} {'set':<14} {'particles':>9} {'steps':>6} {'s per sim s':>12} {'ratio':>6}")
    for name in a.cases:
        med = {lab: statistics.median(r["wall_per_sim_s"] for r in rows
                                      if r["case"] == name and r["set"] == lab) for lab in a.sets}
        ref = med.get("0.3.0 default")
        for lab in a.sets:
            r = next(r for r in rows if r["case"] == name and r["set"] == lab)
            ratio = f"{med[lab] / ref:6.2f}" if ref else "     -"
            print(f"{name:<10} {lab:<14} {r['particles']:>9} {r['steps']:>6} {med[lab]:>12.1f} "
                  f"{ratio}")


if __name__ == "__main__":
    main()
