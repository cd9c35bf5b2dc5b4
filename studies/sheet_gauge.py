"""How the inundation gauge reads the overtopping sheet of a finished run (docs/validation/fidelity.md,
"Shoaling, breaking and overtopping").

The flow is fixed (a run's VTK snapshots); only the gauge changes.  At every snapshot and every
inundation gauge of the case it reads the depth both ways of :mod:`coastsph.probes.gauges`:
``surface`` (the 0.5 fluid-fraction surface above the ground, the old rule) and ``volume`` (the
column's water volume), plus the sheet as the particles have it: the highest fluid particle
within half a spacing of the gauge's x that is connected to the ground (its lowest particle
within 2h of the ground, no vertical gap over 1.5 spacings), plus half a spacing, and the height
of the lowest one above the ground (the gap the boundary holds open).
Writes ``sheet_gauge.csv``, ``sheet_gauge.png`` (with the measurements on the run's clock) and a
markdown table of the mean depth over the measured inundation and the fraction of that time each
reads dry.

    python studies/sheet_gauge.py runs/hl1_dx0.01_h2 --case hsiao_lin_2010_case1 \
        --set spacing=0.01 --out docs/validation/hsiao_lin_2010_case1_dx0.01_h2.0

Page: the sheet rows of docs/validation/fidelity.md and the report
docs/validation/hsiao_lin_2010_case1_dx0.01_h2.0_sheet.
Regenerate (from the project root): ``python studies/sheet_gauge.py RUN_DIR --case
hsiao_lin_2010_case1 --set spacing=0.01 --out
docs/validation/hsiao_lin_2010_case1_dx0.01_h2.0_sheet``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np


def _ap(agreement, t, y, dat, shift, g) -> str:
    """A_r / P_d of a snapshot series against the measurements, as validate computes them."""
    if dat is None:
        return "-"
    try:
        a = agreement(t, y, dat[:, 0] + (shift if shift is not None else g.data_time_shift),
                      dat[:, 1])
    except ValueError:
        return "-"
    return f"{a.A_r:.2f} / {a.P_d:.2f}"


def main(argv=None) -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--case", default=None, help="built-in case or file (default: the run's "
                    "case.toml)")
    ap.add_argument("--set", action="append", default=[], help="override, as coastsph --set")
    a = ap.parse_args(argv)
    import xarray as xr
    from coastsph import build, load_case
    from coastsph.sph.particles import FLUID
    from coastsph.output.plotting import read_frame, vtk_frames
    from coastsph.probes import ProbeContext
    from coastsph.probes.gauges import surface_elevation, water_column
    from coastsph.app.validate import _data, clock_shift
    case = load_case(a.case or (a.run_dir / "case.toml"), a.set)
    built = build(case, check=False, settle=False)
    m = built.model
    geo = built.geometry
    gauges = [p for p in case.probes if p.type == "inundation"]
    ground = {g.name: float(geo.ground(g.x)) for g in gauges}
    frames = vtk_frames(a.run_dir)
    rows = []
    for t, path in frames:
        x, z, d = read_frame(path)
        p = m.particles
        if len(x) != len(p):
            from coastsph.sph.particles import Particles
            m.particles = Particles.new(x, z, FLUID)
            m.particles.mass[:] = case.physics.rho0 * case.spacing ** 2
            p = m.particles
        p.x[:], p.z[:], p.rho[:] = x, z, d["density"]
        p.kind[:] = d["kind"]
        p.mass[:] = case.physics.rho0 * case.spacing ** 2
        ctx = ProbeContext(m, geo)
        fl = p.kind == FLUID
        for g in gauges:
            zg = ground[g.name]
            surf = max(surface_elevation(ctx, g.x, zg, case.flume.height) - zg, 0.0)
            vol = water_column(ctx, g.x, zg)
            col = np.sort(p.z[fl & (np.abs(p.x - g.x) < 0.5 * case.spacing)])
            top = 0.0
            if col.size and col[0] - zg < 2.0 * m.h + 0.5 * case.spacing:
                gaps = np.nonzero(np.diff(col) > 1.5 * case.spacing)[0]
                top = (col[gaps[0]] if gaps.size else col[-1]) + 0.5 * case.spacing - zg
            low = (col[0] - zg) if top > 0 else np.nan
            rows.append((t, g.name, surf, vol, top, low))
    a.out.mkdir(parents=True, exist_ok=True)
    with open(a.out / "sheet_gauge.csv", "w") as fh:
        fh.write("time_s,gauge,surface_m,volume_m,particles_m,lowest_particle_m\n")
        for r in rows:
            fh.write(f"{r[0]:.4f},{r[1]},{r[2]:.5f},{r[3]:.5f},{r[4]:.5f},{r[5]:.5f}\n")
    with xr.open_dataset(a.run_dir / "probes.nc") as ds:
        shift, how = clock_shift(case, ds)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(len(gauges), 1, figsize=(8, 2.4 * len(gauges)), sharex=True,
                             squeeze=False)
    from coastsph.waves import agreement
    table = ["| gauge | measured mean depth (m) | surface rule | volume rule | particles | "
             "dry (surface / volume / measured) | lowest particle above the ground (median, m) | "
             "A_r / P_d, surface rule | A_r / P_d, volume rule |",
             "|---|---|---|---|---|---|---|---|---|"]
    for ax, g in zip(axes[:, 0], gauges):
        sel = [r for r in rows if r[1] == g.name]
        t = np.array([r[0] for r in sel])
        cols = {k: np.array([r[i] for r in sel]) for k, i in (("surface", 2), ("volume", 3),
                                                               ("particles", 4))}
        dat = _data(g)
        if dat is not None:
            td = dat[:, 0] + (shift if shift is not None else g.data_time_shift)
            ax.plot(td, dat[:, 1], "k-", lw=1.2, label="measured")
            # the gauge reads about 5 mm before the water arrives: wet is 3 mm above that
            base = float(np.median(dat[: max(3, len(dat) // 10), 1]))
            wet = dat[:, 1] > base + 0.003
            t0, t1 = (td[wet].min(), td[wet].max()) if wet.any() else (t.min(), t.max())
            win = (t >= t0) & (t <= min(t1, t.max()))
            md = float(np.interp(t[win], td, dat[:, 1]).mean()) if win.any() else np.nan
            dry_m = float(np.mean(np.interp(t[win], td, dat[:, 1]) < base + 0.003)) \
                if win.any() else np.nan
        else:
            win = np.ones_like(t, dtype=bool)
            md, dry_m = np.nan, np.nan
        for k, st in (("surface", "C1-"), ("volume", "C3-"), ("particles", "C2:")):
            ax.plot(t, cols[k], st, lw=1.0, label=k)
        ax.set_ylabel(f"{g.name} depth (m)")
        mean = {k: float(v[win].mean()) if win.any() else np.nan for k, v in cols.items()}
        dry = {k: float(np.mean(v[win] < 0.002)) if win.any() else np.nan for k, v in cols.items()}
        table.append(f"| {g.name} | {md:.4f} | {mean['surface']:.4f} | {mean['volume']:.4f} | "
                     f"{mean['particles']:.4f} | {dry['surface']:.2f} / {dry['volume']:.2f} / "
                     f"{dry_m:.2f} | {np.nanmedian([r[5] for r in sel]):.4f} | "
                     + " | ".join(_ap(agreement, t, cols[k], dat, shift, g) for k in ("surface", "volume"))
                     + " |")
    axes[0, 0].legend(fontsize=7, ncol=4)
    axes[-1, 0].set_xlabel(f"t (s), run clock ({how})")
    fig.tight_layout()
    from coastsph.output.plotting import save_report_figure
    save_report_figure(fig, a.out / "sheet_gauge.png", dpi=90)
    (a.out / "sheet_gauge.md").write_text(
        f"Inundation read three ways on the snapshots of `{a.run_dir.name}` (every "
        f"{np.median(np.diff([f[0] for f in frames])):.3f} s); means over the time the laboratory "
        "gauge is wet (3 mm above its reading before the water arrives) within the run.\n\n" + "\n".join(table) + "\n")
    print("\n".join(table))


if __name__ == "__main__":
    main()
