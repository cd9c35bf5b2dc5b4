"""Which part of the numerics damps a solitary wave (docs/validation/damping.md).

Two studies, each a set of runs that differ only in the density filter, XSPH and SPS:
1. ``flat``: tests/data/cases/solitary_flat.toml (H0 = 0.07 m in h0 = 0.2 m, flat 6 m flume,
   dx = 0.02 m): the highest crest at 10 h0 and 20 h0 from the paddle over H0 (about 35 s each).
2. ``hsiao_lin``: the built-in hsiao_lin_2010_case1 at dx = 0.02 m run to 9.3 s: the highest
   crest at WG1, WG3 and WG10 over the measured one (about 2.5 min each).

    python studies/damping_study.py flat
    python studies/damping_study.py hsiao_lin

Page: docs/validation/damping.md.
Regenerate (from the project root): ``python studies/damping_study.py flat; python
studies/damping_study.py hsiao_lin``.
"""

from __future__ import annotations

import sys
import time


from coastsph import load_case
from coastsph.probes.base import read_measurements
from coastsph.app.runner import run_case
from study_io import ROOT   # (this folder: the scripts run from it)

NONE = 'physics.density_filter="none"'
VARIANTS = {
    "paper (MLS every 30, XSPH 0.5, SPS)": [],
    "no filter": [NONE],
    "no filter, no XSPH": [NONE, "physics.xsph_eps=0.0"],
    "no filter, no SPS": [NONE, "physics.sps=false"],
    "no filter, no XSPH, no SPS": [NONE, "physics.sps=false", "physics.xsph_eps=0.0"],
    "MLS, no XSPH": ["physics.xsph_eps=0.0"],
    "MLS, XSPH 0.1": ["physics.xsph_eps=0.1"],
    "no filter, XSPH 0.1": [NONE, "physics.xsph_eps=0.1"],
    "delta-SPH 0.1, no filter": [NONE, "physics.density_diffusion=0.1"],
}


def flat(sets):
    case = load_case(ROOT / "tests" / "data" / "cases" / "solitary_flat.toml", sets)
    e = run_case(case).probes.dataset()["eta"].values
    return [float(e[:, k].max()) / 0.07 for k in (0, 1)]


def hsiao_lin(sets):
    case = load_case("hsiao_lin_2010_case1", sets + ["end_time=9.3", "output.vtk={}",
                                                     "output.images={}", "output.checkpoint={}"])
    keep = ("WG1", "WG3", "WG10")
    probes = [p for p in case.probes if p.name in keep]
    rec = run_case(case.model_copy(update={"probes": probes})).probes
    return [float(rec.series(p.name, "eta")[:, 1].max()) / float(read_measurements(p.data)[:, 1].max())
            for p in probes]


def main(which: str) -> None:
    fn, cols = {"flat": (flat, ["10 h0", "20 h0"]),
                "hsiao_lin": (hsiao_lin, ["WG1", "WG3", "WG10"])}[which]
    print("| variant | " + " | ".join(cols) + " | wall s |")
    print("|---|" + "---|" * (len(cols) + 1))
    for name, sets in VARIANTS.items():
        t0 = time.time()
        vals = fn(sets)
        print(f"| {name} | " + " | ".join(f"{v:.2f}" for v in vals) + f" | {time.time() - t0:.0f} |",
              flush=True)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "flat")
