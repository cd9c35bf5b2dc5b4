"""Dam-break surge front against Koshizuka & Oka (1996) and Martin & Moyce (1952).

Runs the built-in dam break at a chosen spacing under the coastal preset (the default), and
under the paper preset with and without its MLS filter (the paper's Fig. 2), and writes
``docs/validation/dambreak_front.png`` and ``dambreak_front.md`` (RMS errors, unshifted and after
one fitted release delay; the laboratory gate takes a finite time to lift).

    python studies/dambreak_front.py --dx 0.02
    python studies/dambreak_front.py --runs "coastal (default)" "coastal, Verlet" --out runs/front_verlet

Page: docs/validation/dambreak_front.md (with its figure dambreak_front.png), and the
dambreak table of docs/validation.md.
Regenerate (from the project root): ``python studies/dambreak_front.py --dx 0.02``.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from coastsph import load_case
from coastsph.app.runner import run_case
from study_io import PAGES, ROOT   # (this folder: the scripts run from it)

DATA = ROOT / "tests" / "data" / "dam_break"
G = 9.81


def datasets(L: float = 1.0) -> dict:
    ko = np.loadtxt(DATA / "dualsphysics_EXP_X-DamTipPosition_Koshizuka_Oka1996.txt", skiprows=2)
    mm = np.loadtxt(DATA / "pysph_martin_moyce_n2_2_a2.25in.txt")
    return {"Koshizuka & Oka 1996": ko,
            "Martin & Moyce 1952 (n^2 = 2)": np.c_[mm[:, 0] / np.sqrt(2 * G / L), mm[:, 1] * L]}


def rms(front, data, delay=0.0, xmax=3.8):
    sel = (data[:, 1] < xmax) & (data[:, 0] - delay > 0) & (data[:, 0] - delay <= front[-1, 0])
    return float(np.sqrt(np.mean((np.interp(data[sel, 0] - delay, front[:, 0], front[:, 1])
                                  - data[sel, 1]) ** 2)))


RUNS = {"coastal (default)": [],
        "paper, MLS": ["physics.preset=paper"],
        "paper, no filter": ["physics.preset=paper", 'physics.density_filter="none"'],
        "coastal, Verlet": ['time.scheme="verlet"']}
DEFAULT_RUNS = ["coastal (default)", "paper, MLS", "paper, no filter"]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.02)
    ap.add_argument("--end-time", type=float, default=0.7)
    ap.add_argument("--out", type=Path, default=PAGES)
    ap.add_argument("--runs", nargs="*", default=DEFAULT_RUNS, choices=list(RUNS),
                    help="which numerical sets to run (the page's: the first three)")
    a = ap.parse_args(argv)
    a.out.mkdir(parents=True, exist_ok=True)
    fronts, walls = {}, {}
    for label in a.runs:
        sets = RUNS[label]
        t0 = time.perf_counter()
        res = run_case(load_case("dambreak", [f"spacing={a.dx}", f"end_time={a.end_time}",
                                              "output.probes={every=0.005}", "output.images={}",
                                              "output.vtk={}", *sets]))
        fronts[label] = res.probes.series("front")
        walls[label] = (time.perf_counter() - t0, res.simulation.model.iteration,
                        res.simulation.model.n)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=110)
    for label, f in fronts.items():
        ax.plot(f[:, 0], f[:, 1], label=f"coastsph, {label}")
    for (name, d), mk in zip(datasets().items(), "os"):
        ax.plot(d[:, 0], d[:, 1], mk, mfc="none", label=name)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("front position (m)")
    ax.set_ylim(0.9, 4.1)
    ax.set_xlim(0.0, a.end_time + 0.05)
    ax.set_title(f"Dam break 1 m x 2 m, dx = {a.dx} m")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.out / "dambreak_front.png")
    lines = [f"# Dam-break surge front, dx = {a.dx} m\n",
             "| run | particles | steps | wall s |", "|---|---|---|---|"]
    lines += [f"| {k} | {v[2]} | {v[1]} | {v[0]:.1f} |" for k, v in walls.items()]
    lines += ["", "| data | run | RMS unshifted (m) | fitted delay (s) | RMS after delay (m) |",
              "|---|---|---|---|---|"]
    for name, d in datasets().items():
        for label, f in fronts.items():
            delays = np.linspace(0, 0.1, 101)
            errs = [rms(f, d, dl) for dl in delays]
            k = int(np.argmin(errs))
            lines.append(f"| {name} | {label} | {rms(f, d):.3f} | {delays[k]:.3f} | {errs[k]:.3f} |")
    lines += ["", "Column width L = 1 m, so errors in metres are also in units of L.",
              "The fitted delay stands for the laboratory gate's opening time.",
              "", "![front](dambreak_front.png)"]
    (a.out / "dambreak_front.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
