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


REGULAR = """wave = "regular"
height = {H}
period = {T}
ramp_periods = 2.0
order = {order}
"""
SEA = """wave = "irregular"
spectrum = "jonswap"
hm0 = {H}
tp = {T}
gamma = 3.3
seed = 5
components = 30
ramp_periods = 2
"""


def case_text(spacing, depth, H, T, length, end, absorb, order, layers, sea=False):
    L = wavelength(T, depth)
    xs = [round(L / 8 * i, 4) for i in range(1, int(length / (L / 8)))]
    probes = "".join(f'[[probes]]\ntype = "surface"\nname = "G{i}"\nx = {x}\n' for i, x in enumerate(xs))
    lay = f"layers = {layers}\n" if layers else ""
    maker = SEA.format(H=H, T=T) if sea else REGULAR.format(H=H, T=T, order=order)
    return f"""name = "open_boundary_study"
spacing = {spacing}
end_time = {end}
[flume]
length = {length}
height = {2 * depth}
[water]
level = {depth}
[wavemaker]
{maker}[inlet]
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
    """Heights, reflection and mass balance of a finished run in ``out``."""
    import xarray as xr
    ds = xr.open_dataset(out / "probes.nc")
    t = ds["time"].values
    names = [str(n) for n in ds["surface_gauge"].values]
    xs = ds["surface_gauge_x"].values.astype(float)
    eta = ds["eta"].values.T          # (gauge, time)
    ds.close()
    t1 = float(t[-1])
    t0 = t1 - periods * T
    sel = t >= t0 - 1e-9
    rows = []
    for j, n in enumerate(names):
        zc = zero_crossing(t[sel], eta[j, sel])
        rows.append({"gauge": n, "x_m": float(xs[j]), "H_m": zc.H_mean,
                     "H_over_target": zc.H_mean / H, "mean_level_m": float(eta[j, sel].mean())})
    L = wavelength(T, depth)
    # incident and reflected waves from three gauges L/8 apart around the middle (Mansard &
    # Funke): what the outlet sends back
    mid = int(np.argmin(np.abs(xs - 0.5 * xs.max())))
    trio = [k for k in (mid - 1, mid, mid + 1) if 0 <= k < len(xs)]
    sep = separate(t[sel], eta[trio][:, sel], xs[trio], depth, fmin=0.5 / T, fmax=1.5 / T)
    s = json.loads((out / "summary.json").read_text())
    hs = np.array([r["H_over_target"] for r in rows])
    return {"record_s": [round(t0, 3), round(t1, 3)], "wavelength_m": L, "gauges": rows,
            "H_over_target_min": float(hs.min()), "H_over_target_max": float(hs.max()),
            "H_last_over_first": float(hs[-1] / hs[0]),
            "separation_gauges": [names[k] for k in trio], "H_incident_m": sep.H_incident,
            "H_reflected_m": sep.H_reflected, "Kr": sep.Kr,
            "fluid_particles_end": s["fluid"], "open_boundaries": s["open_boundaries"],
            "steps": s["steps"], "particles": s["particles"], "wall_s": s["wall_s"]}


def compare_sea(out: Path, hm0: float, tp: float, depth: float, repeat: float) -> dict:
    """The incident sea at the flume's middle over the last ``repeat`` seconds (one repeat of
    the signal, over which the target's Hm0 is exact): Hm0 from three gauges (Mansard & Funke),
    Tp from the middle gauge's spectrum, against the target's."""
    import xarray as xr
    from coastsph.waves.analysis import spectrum
    ds = xr.open_dataset(out / "probes.nc")
    t = ds["time"].values
    names = [str(n) for n in ds["surface_gauge"].values]
    xs = ds["surface_gauge_x"].values.astype(float)
    eta = ds["eta"].values.T
    ds.close()
    sel = t >= t[-1] - repeat - 1e-9
    band = (0.4 / tp, 3.2 / tp)
    rows = []
    for mid in (len(xs) // 4, len(xs) // 2, 3 * len(xs) // 4):
        trio = [k for k in (mid - 1, mid, mid + 1) if 0 <= k < len(xs)]
        sep = separate(t[sel], eta[trio][:, sel], xs[trio], depth, fmin=band[0], fmax=band[1])
        sp = spectrum(t[sel], eta[mid, sel], band=band)
        rows.append({"gauges": [names[k] for k in trio], "x_m": float(xs[mid]),
                     "Hm0_incident_m": sep.Hm0_incident, "Hm0_incident_over_target": sep.Hm0_incident / hm0,
                     "Kr": sep.Kr, "Tp_s": sp.Tp, "Tp_over_target": sp.Tp / tp,
                     "Hm0_total_m": sp.Hm0})
    s = json.loads((out / "summary.json").read_text())
    return {"record_s": [round(float(t[-1] - repeat), 3), round(float(t[-1]), 3)], "rows": rows,
            "fluid_particles_end": s["fluid"], "open_boundaries": s["open_boundaries"],
            "steps": s["steps"], "particles": s["particles"], "wall_s": s["wall_s"]}


def figure(out: Path, res: dict, H: float) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import xarray as xr
    ds = xr.open_dataset(out / "probes.nc")
    t = ds["time"].values
    eta = ds["eta"].values
    names = [str(n) for n in ds["surface_gauge"].values]
    ds.close()
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 6), dpi=100)
    for j in (0, len(names) // 2, len(names) - 1):
        a.plot(t, eta[:, j], lw=0.8, label=names[j])
    a.set_xlabel("t (s)")
    a.set_ylabel("eta (m)")
    a.legend(fontsize=8)
    x = [g["x_m"] for g in res["gauges"]]
    b.plot(x, [g["H_over_target"] for g in res["gauges"]], "o-")
    b.axhline(1.0, color="k", lw=0.5)
    b.axhline(0.97, color="r", lw=0.5, ls="--")
    b.set_xlabel("x (m)")
    b.set_ylabel("H / H target")
    b.set_title(f"record {res['record_s'][0]}-{res['record_s'][1]} s, Kr = {res['Kr']:.3f}",
                fontsize=9)
    fig.tight_layout()
    path = out / "open_boundary.png"
    fig.savefig(path)
    plt.close(fig)
    return path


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
    ap.add_argument("--sea", action="store_true", help="a JONSWAP sea Hm0 = --height, Tp = --period "
                    "(30 components, seed 5) instead of regular waves")
    ap.add_argument("--set", action="append", default=[], help="a case key for coastsph run --set")
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--compare-only", action="store_true")
    a = ap.parse_args()
    L = wavelength(a.period, a.depth)
    length = a.length or round(2 * L, 3)
    from coastsph.waves import group_velocity
    travel = 2 * a.period + length / group_velocity(a.period, a.depth)
    # a sea's 30 components are whole multiples of df: it repeats after 1/df
    repeat = None
    if a.sea:
        from coastsph.waves.spectra import component_frequencies
        _, df = component_frequencies(0.5 / a.period, 3.0 / a.period, 30)
        repeat = round(1.0 / df, 6)
    end = a.end or round(travel + (repeat if a.sea else 6 * a.period), 2)
    text, xs, L = case_text(a.spacing, a.depth, a.height, a.period, length, end,
                            not a.no_absorb, a.order, a.layers, sea=a.sea)
    a.out.mkdir(parents=True, exist_ok=True)
    (a.out / "case.toml").write_text(text)
    if not a.compare_only:
        import subprocess
        import sys
        sets = [x for kv in a.set for x in ("--set", kv)]
        subprocess.run([sys.executable, "-m", "coastsph", "run", str(a.out / "case.toml"), "--out",
                        str(a.out), "--no-progress", *sets], check=True)
    if a.sea:
        res = compare_sea(a.out, a.height, a.period, a.depth, repeat)
        res["spacing_m"] = a.spacing
        (a.out / "open_boundary_sea.json").write_text(json.dumps(res, indent=1))
        print(json.dumps(res, indent=1))
        return
    res = compare(a.out, a.height, a.period, a.depth, a.periods)
    res["spacing_m"] = a.spacing
    res["case"] = {"depth_m": a.depth, "H_m": a.height, "T_s": a.period, "length_m": length,
                   "order": a.order, "absorb": not a.no_absorb}
    (a.out / "open_boundary.json").write_text(json.dumps(res, indent=1))
    figure(a.out, res, a.height)
    print(json.dumps(res, indent=1))


if __name__ == "__main__":
    main()
