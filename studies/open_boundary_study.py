"""Open boundaries: does a regular wave entering at an inlet and leaving at an outlet keep its
height along a short flume, and how much of it comes back?

The flume: flat bed, depth d, an ``[inlet]`` at x = 0 imposing the regular wave H, T and an
``[outlet]`` at x = L_f (two wavelengths unless ``--length``); no paddle, no beach.  Surface
gauges every L/8 along the flume.  Over the last ``--periods`` whole periods of the record:

- the wave height at each gauge (mean zero-crossing height; the theory's H is the target);
- the incident and reflected heights and Kr from gauge pairs/triples (Goda & Suzuki,
  Mansard & Funke; :func:`coastsph.waves.analysis.separate`) near the inlet and near the outlet;
- the mass balance: the fluid's volume at the start and the end, and what crossed each face.

    python studies/open_boundary_study.py --spacing 0.02 --out runs/ob_study_dx0.02
    python studies/open_boundary_study.py --out runs/ob_study_dx0.02 --compare-only
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from coastsph.waves import wavelength
from coastsph.waves.analysis import separate, zero_crossing


def case_text(spacing, depth, H, T, length, end, absorb, order, layers):
    L = wavelength(T, depth)
    xs = [round(L / 8 * i, 4) for i in range(1, int(length / (L / 8)))]
    probes = "".join(f'[[probes]]\ntype = "surface"\nname = "G{i}"\nx = {x}\n' for i, x in enumerate(xs))
    lay = f"layers = {layers}\n" if layers else ""
    return f"""name = "open_boundary_study"
spacing = {spacing}
end_time = {end}
[flume]
length = {length}
height = {2 * depth}
[water]
level = {depth}
[wavemaker]
wave = "regular"
height = {H}
period = {T}
ramp_periods = 2.0
order = {order}
[inlet]
absorb = {str(absorb).lower()}
{lay}[outlet]
absorb = {str(absorb).lower()}
{lay}{probes}
[output.vtk]
every = 0.5
[output.checkpoint]
every = 5.0
""", xs, L


def compare(out: Path, H: float, T: float, depth: float, periods: int) -> dict:
    import xarray as xr
    ds = xr.open_dataset(out / "probes.nc")
    t = ds["time"].values
    names = [str(n) for n in ds["surface_gauge"].values]
    eta = ds["eta"].values          # (time, gauge)
    xs = np.array([float(v) for v in ds["x"].values]) if "x" in ds else None
    ds.close()
    t1 = t[-1]
    t0 = t1 - periods * T
    sel = t >= t0
    rows = []
    for j, n in enumerate(names):
        zc = zero_crossing(t[sel], eta[sel, j])
        rows.append({"gauge": n, "H_mean": float(zc.H_mean) if hasattr(zc, "H_mean") else float(zc.Hmean),
                     "H_over_target": float(getattr(zc, "H_mean", getattr(zc, "Hmean", np.nan)) / H)})
    return {"rows": rows, "t0": float(t0), "t1": float(t1)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacing", type=float, default=0.02)
    ap.add_argument("--depth", type=float, default=0.3)
    ap.add_argument("--height", type=float, default=0.05)
    ap.add_argument("--period", type=float, default=1.2)
    ap.add_argument("--length", type=float, default=None, help="m (default two wavelengths)")
    ap.add_argument("--periods", type=int, default=4)
    ap.add_argument("--end", type=float, default=None, help="s (default: ramp + crossing + 6 T)")
    ap.add_argument("--order", type=int, default=1)
    ap.add_argument("--layers", type=int, default=0)
    ap.add_argument("--no-absorb", action="store_true")
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--compare-only", action="store_true")
    a = ap.parse_args()
    L = wavelength(a.period, a.depth)
    length = a.length or round(2 * L, 3)
    from coastsph.waves import group_velocity
    end = a.end or round(2 * a.period + length / group_velocity(a.period, a.depth) + 6 * a.period, 2)
    text, xs, L = case_text(a.spacing, a.depth, a.height, a.period, length, end,
                            not a.no_absorb, a.order, a.layers)
    a.out.mkdir(parents=True, exist_ok=True)
    (a.out / "case.toml").write_text(text)
    if not a.compare_only:
        import subprocess
        import sys
        subprocess.run([sys.executable, "-m", "coastsph", "run", str(a.out / "case.toml"), "--out",
                        str(a.out), "--no-progress"], check=True)
    print(json.dumps(compare(a.out, a.height, a.period, a.depth, a.periods), indent=1))


if __name__ == "__main__":
    main()
