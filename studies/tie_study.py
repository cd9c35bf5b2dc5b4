"""What unties the density the particles carry from the kernel sum of their positions?

    python studies/tie_study.py RUN_DIR CHECKPOINT [--steps 900] [--changes dbc|mdbc]
                                        [--no-save]

The continuity equation (Eq. 12) is the time derivative of the kernel sum
rho^K_a = sum_b m_b W_ab (fluid and walls), so with it alone each particle's offset
rho_a - rho^K_a stays what it was, and particles that crowd carry a higher density and a higher
pressure that pushes them apart.  packing.md found the kernel sum rising over long runs while
the carried density stayed put.  This script takes one checkpoint of a run, continues it for
``--steps`` steps under each of a list of one-key changes (the density filter on or off, XSPH
on or off, and the two remedies, ``physics.xsph_continuity`` and
``physics.filter_mean_preserving``), following every fluid particle through the cell sorts, and
reports the change of the offset.  ``--changes mdbc`` takes a checkpoint of a run under mDBC,
shifting and the two remedies (the dike case as tied) and changes the wall's continuity
velocity and the shifting's share of continuity, ``physics.wall_continuity`` and
``physics.shifting_continuity``, instead.  For each change:

- its mean over the interior fluid (particles whose kernel sum is at least 0.97 of their
  density: the free surface left out), negative where the particles crowd more than their
  density says;
- its rms and median there;
- the change of the mean kernel sum and of the mean carried density in the box of
  packing_study.py (x = 2-3 m, z = 0.08-0.17 m).

It also applies the density filter once to the checkpoint's state and reports the mean change
of the interior density per application, plain and mean-preserving.  Each change appends a line
to docs/validation/fidelity_data/tie.jsonl.  Run it alone: it runs the model.

Page: docs/validation/packing.md (rows in docs/validation/fidelity_data/tie.jsonl).
Regenerate (from the project root): ``python studies/tie_study.py RUN_DIR CHECKPOINT``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from coastsph.output import checkpoint
from coastsph.case.build import build
from coastsph.case.load import load_case
from coastsph.sph.kernels import kernel_sum
from coastsph.sph.particles import FLUID
from study_io import PAGES, append_rows      # (this folder: the scripts run from it)

OUT = PAGES / "fidelity_data" / "tie.jsonl"
BOX = (2.0, 3.0, 0.08, 0.17)

# (label, overrides): one key at a time from the run's own numerics, then the remedies
CHANGES = {"dbc": [
    ("filter off, XSPH off", ["physics.density_filter=none", "physics.xsph_eps=0"]),
    ("filter off, XSPH on", ["physics.density_filter=none", "physics.xsph_eps=0.5"]),
    ("filter on, XSPH off", ["physics.density_filter=mls", "physics.xsph_eps=0"]),
    ("filter on, XSPH on (the paper's)", ["physics.density_filter=mls", "physics.xsph_eps=0.5"]),
    ("filter off, XSPH on, xsph_continuity",
     ["physics.density_filter=none", "physics.xsph_eps=0.5", "physics.xsph_continuity=true"]),
    ("filter on (mean-preserving), XSPH off",
     ["physics.density_filter=mls", "physics.xsph_eps=0", "physics.filter_mean_preserving=true"]),
    ("filter on (mean-preserving), XSPH on, xsph_continuity",
     ["physics.density_filter=mls", "physics.xsph_eps=0.5", "physics.xsph_continuity=true",
      "physics.filter_mean_preserving=true"]),
], "mdbc": [
    ("mDBC + shifting, xsph_continuity, mean-preserving filter (the run's)", []),
    ("the same, shifting off", ["physics.shifting=none"]),
    ("shifting off, wall_continuity = wall", ["physics.shifting=none",
                                              "physics.wall_continuity=wall"]),
    ("shifting on, shifting_continuity", ["physics.shifting_continuity=true"]),
    ("shifting on, wall_continuity = wall", ["physics.wall_continuity=wall"]),
    ("shifting on, shifting_continuity, wall_continuity = wall",
     ["physics.shifting_continuity=true", "physics.wall_continuity=wall"]),
]}


def restored(run: Path, ckpt: Path, overrides):
    """The run's model at the checkpoint, under ``overrides``, its motions' state restored."""
    case = load_case(run / "case.toml", overrides, trusted=True)
    model = build(case, check=False, settle=False).model
    arrays = checkpoint.read(ckpt)
    checkpoint.restore_model(model, arrays)
    for gid, st in json.loads(str(arrays["json"])).get("motions", {}).items():
        model.motions[int(gid)].set_state(st)
    return model


def offset_drift(model, steps: int) -> dict:
    p = model.particles
    fl = p.kind == FLUID
    p.xref[fl] = np.arange(fl.sum())      # a label that the cell sorts carry along
    k0 = kernel_sum(p.x, p.z, p.mass, model.h)[fl]
    r0 = p.rho[fl].copy()
    x0, z0 = p.x[fl].copy(), p.z[fl].copy()
    t0 = model.time
    for _ in range(steps):
        model.step(model.stable_dt())
    p = model.particles
    fl1 = p.kind == FLUID
    order = p.xref[fl1].astype(int)
    k1 = np.empty_like(k0)
    r1 = np.empty_like(r0)
    k1[order] = kernel_sum(p.x, p.z, p.mass, model.h)[fl1]
    r1[order] = p.rho[fl1]
    interior = k0 > 0.97 * r0
    box = interior & (x0 > BOX[0]) & (x0 < BOX[1]) & (z0 > BOX[2]) & (z0 < BOX[3])
    d = (r1 - r0) - (k1 - k0)
    return {"t0": t0, "t1": model.time, "steps": steps, "interior_n": int(interior.sum()),
            "offset_mean": float(d[interior].mean()),
            "offset_rms": float(np.sqrt((d[interior] ** 2).mean())),
            "offset_median": float(np.median(d[interior])),
            "box_kernel_change": float((k1 - k0)[box].mean()),
            "box_carried_change": float((r1 - r0)[box].mean())}


def filter_bias(run: Path, ckpt: Path) -> dict:
    """Mean change of the interior density by one application of the MLS filter to the
    checkpoint's state, plain and mean-preserving (kg/m^3)."""
    out = {}
    for label, flag in (("plain", "false"), ("mean_preserving", "true")):
        model = restored(run, ckpt, ["physics.density_filter=mls",
                                     f"physics.filter_mean_preserving={flag}"])
        model._sort()                       # the cell lists the filter walks
        p = model.particles
        r0 = p.rho.copy()
        interior = (p.kind == FLUID) & (kernel_sum(p.x, p.z, p.mass, model.h) > 0.97 * r0)
        model.apply_density_filter()
        out[label] = float((model.particles.rho - r0)[interior].mean())
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path)
    ap.add_argument("checkpoint", type=Path)
    ap.add_argument("--steps", type=int, default=900)
    ap.add_argument("--changes", choices=list(CHANGES), default="dbc")
    ap.add_argument("--no-save", action="store_true")
    args = ap.parse_args()
    rows = []
    if args.changes == "dbc":
        fb = filter_bias(args.run, args.checkpoint)
        print(f"one MLS filter application, mean change of the interior density: plain "
              f"{fb['plain']:+.4f} kg/m^3, mean-preserving {fb['mean_preserving']:+.4f} kg/m^3")
        rows.append({"study": "tie", "run": args.run.name, "checkpoint": args.checkpoint.name,
                     "measure": "filter_bias", **fb})
    print(f"\n{args.steps} steps from {args.checkpoint.name} of {args.run.name}; offset = carried "
          "density - kernel sum (kg/m^3), its change:\n")
    print("| numerics | t (s) | offset mean | offset rms | offset median | box kernel sum "
          "| box carried |")
    print("|---|---|---|---|---|---|---|")
    for label, ov in CHANGES[args.changes]:
        r = offset_drift(restored(args.run, args.checkpoint, ov), args.steps)
        print(f"| {label} | {r['t0']:.2f}-{r['t1']:.2f} | {r['offset_mean']:+.3f} | "
              f"{r['offset_rms']:.3f} | {r['offset_median']:+.3f} | {r['box_kernel_change']:+.3f} "
              f"| {r['box_carried_change']:+.3f} |")
        rows.append({"study": "tie", "run": args.run.name, "checkpoint": args.checkpoint.name,
                     "measure": "offset_drift", "numerics": label, "overrides": ov, **r})
    if not args.no_save:
        append_rows(OUT, rows)


if __name__ == "__main__":
    main()
