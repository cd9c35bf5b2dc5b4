"""Particle packing over a long run: does the fluid keep its volume?

    python studies/packing_study.py RUN_DIR [RUN_DIR ...] [--every 25] [--box X0 X1 Z0 Z1]
                                            [--tag NAME] [--no-save]

Post-processing only: it reads a finished (or running) run folder's VTK frames (or, where a
run wrote none, its checkpoints) and prints, for frames ``--every`` seconds apart:

- the paddle face's x (the wave maker's particles, where there is one), at the frame and, from
  the VTK frames, its mean over the 10 s before it (the strokes averaged out: the drift);
- the nearest-neighbour distance between fluid particles, as quantiles in spacings (a lattice
  is 1.0; 0.5 or less is two particles on top of each other), and the share closer than
  0.5 spacing;
- in an interior box of the water (``--box``, default x = 2-3 m, z = 0.08-0.17 m: the flat
  approach, below the troughs and above the bed's rows), the number of fluid particles, and
  the density that their positions imply, the kernel sum rho_i = sum_j m_j W_ij over fluid and
  wall particles (Wendland C2, h = h_factor spacings), beside the density the particles carry.

A fluid that keeps its volume keeps the kernel sum at the carried density, about rho0. Where
the kernel sum rises above it, the particles have packed closer than their mass says; the
water they represent has shrunk by the same ratio, and the pressure does not know. Each frame
adds a line to docs/validation/fidelity_data/packing.jsonl.

Page: docs/validation/packing.md (rows in docs/validation/fidelity_data/packing.jsonl).
Regenerate (from the project root): ``python studies/packing_study.py RUN_DIR [RUN_DIR ...]``.
"""

from __future__ import annotations

import argparse
import glob
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from coastsph.case.load import load_case
from coastsph.case.geometry import PADDLE_GROUP
from coastsph.sph.kernels import kernel_sum
from coastsph.sph.particles import FLUID
from study_io import PAGES, append_rows      # (this folder: the scripts run from it)

OUT = PAGES / "fidelity_data" / "packing.jsonl"


def _pvd(run: Path) -> list[tuple[float, Path]]:
    """(time, file) of a run's VTK frames, from its particles.pvd; [] where it wrote none."""
    import re
    pvd = run / "vtk" / "particles.pvd"
    if not pvd.exists():
        return []
    return [(float(t), run / "vtk" / f)
            for t, f in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', pvd.read_text())]


def _frames(run: Path, every: float):
    """(time, x, z, rho, mass or None, kind, group) of frames about ``every`` s apart."""
    items = _pvd(run)
    if items:
        import meshio
        chosen, nxt = [], -1e9
        for t, f in items:
            if t >= nxt - 1e-9 or (t, f) == items[-1]:
                chosen.append((t, f))
                nxt = t + every
        for t, f in chosen:
            m = meshio.read(f)
            d = m.point_data
            yield (t, m.points[:, 0], m.points[:, 2], np.asarray(d["density"]), None,
                   np.asarray(d["kind"]), np.asarray(d["group"]))
    else:
        for f in sorted(glob.glob(str(run / "checkpoints" / "*.npz"))):
            z = np.load(f, allow_pickle=True)
            t = float(z["scalars"][0])                    # the checkpoint's simulated time
            yield (t, z["p_x"], z["p_z"], z["p_rho"], z["p_mass"], z["p_kind"], z["p_group"])


def paddle_track(run: Path):
    """(times, paddle face x) of every VTK frame, or None where the run wrote no VTK."""
    import meshio
    ts, xs = [], []
    for t, f in _pvd(run):
        m = meshio.read(f)
        pad = np.asarray(m.point_data["group"]) == PADDLE_GROUP
        if pad.any():
            ts.append(t)
            xs.append(float(m.points[pad, 0].max()))
    return (np.array(ts), np.array(xs)) if ts else None


def packing(run: Path, every: float, box, tag: str = "") -> list[dict]:
    case = load_case(run / "case.toml", trusted=True)
    dx, rho0 = case.spacing, case.physics.rho0
    h = case.physics.h_factor * dx
    track = paddle_track(run)
    rows = []
    for t, x, z, rho, mass, kind, group in _frames(run, every):
        if mass is None:
            mass = np.full(len(x), rho0 * dx * dx)   # every particle's mass (kg per m width)
        fl = kind == FLUID
        P = np.c_[x[fl], z[fl]]
        dd, _ = cKDTree(P).query(P, k=2)
        nn = dd[:, 1] / dx
        inb = np.where(fl & (x > box[0]) & (x < box[1]) & (z > box[2]) & (z < box[3]))[0]
        ks = kernel_sum(x, z, mass, h)[inb]
        pad = group == PADDLE_GROUP
        rows.append({
            "study": "packing", "run": run.name, "tag": tag or run.name, "case": case.name,
            "boundary": case.physics.boundary, "shifting": case.physics.shifting,
            "spacing": dx, "t": t,
            "paddle_x": float(x[pad].max()) if pad.any() else None,
            # the face's mean over the 10 s before the frame (the waves' strokes averaged out)
            "paddle_mean_x": (float(track[1][(track[0] > t - 10.0 - 1e-9) & (track[0] <= t + 1e-9)]
                                    .mean()) if track is not None else None),
            "nn_q01": float(np.quantile(nn, 0.01)), "nn_q10": float(np.quantile(nn, 0.10)),
            "nn_q50": float(np.quantile(nn, 0.50)), "nn_below_half": float((nn < 0.5).mean()),
            "box_n": int(len(inb)),
            "kernel_rho": float(np.mean(ks)) if len(ks) else None,
            "carried_rho": float(rho[inb].mean()) if len(inb) else None,
        })
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", type=Path)
    ap.add_argument("--every", type=float, default=25.0, help="seconds between frames")
    ap.add_argument("--box", type=float, nargs=4, default=[2.0, 3.0, 0.08, 0.17],
                    metavar=("X0", "X1", "Z0", "Z1"))
    ap.add_argument("--tag", default="")
    ap.add_argument("--no-save", action="store_true")
    args = ap.parse_args()
    print("| run | t (s) | paddle x (m) | nn q01, q10, q50 (spacings) | nn < 0.5 | box n "
          "| kernel-sum rho | carried rho | paddle's mean x, 10 s (m) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for run in args.runs:
        rows = packing(run, args.every, args.box, args.tag)
        for r in rows:
            px = "-" if r["paddle_x"] is None else f"{r['paddle_x']:.3f}"
            kr = "-" if r["kernel_rho"] is None else f"{r['kernel_rho']:.1f}"
            cr = "-" if r["carried_rho"] is None else f"{r['carried_rho']:.1f}"
            pm = "-" if r["paddle_mean_x"] is None else f"{r['paddle_mean_x']:.3f}"
            print(f"| {r['run']} | {r['t']:.1f} | {px} | {r['nn_q01']:.2f}, {r['nn_q10']:.2f}, "
                  f"{r['nn_q50']:.2f} | {r['nn_below_half']:.3f} | {r['box_n']} | {kr} | {cr} "
                  f"| {pm} |")
        if not args.no_save:
            append_rows(OUT, rows)


if __name__ == "__main__":
    main()
