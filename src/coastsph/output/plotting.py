"""Figures: the set-up before a run (``coastsph plot-geometry``), a finished run (``coastsph
plot``: probe time series against measurements, snapshots, an animation), and the particle
drawing helpers that the image writer, the runner and the validation report share
(:func:`marker_size`, :func:`particle_field`, :func:`scatter_particles`, :func:`plot_particles`,
:func:`save_particle_image`) and the VTK readers (:func:`vtk_frames`, :func:`read_frame`).
matplotlib is imported only when something is drawn."""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import numpy as np

from ..sph.particles import FIXED, FLUID, MOVING


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _figsize(xr: float, zr: float, w: float = 11.0):
    return w, min(max(2.6, w * zr / max(xr, 1e-9) + 1.3), 8.5)


def marker_size(ax, spacing: float, xrange: float, zrange: float) -> float:
    """Scatter marker area (pt^2) so that a particle covers about one spacing on the axes."""
    fig = ax.figure
    bbox = ax.get_position()
    w_pt = bbox.width * fig.get_figwidth() * 72.0
    h_pt = bbox.height * fig.get_figheight() * 72.0
    scale = min(w_pt / max(xrange, 1e-9), h_pt / max(zrange, 1e-9))
    return max(0.05, (0.9 * spacing * scale) ** 2)


FIELD_LABELS = {"pressure": "pressure (Pa)", "speed": "speed (m/s)", "u": "u (m/s)",
                "w": "w (m/s)", "density": "density (kg/m^3)"}


def particle_field(model, name: str) -> np.ndarray:
    """A per-particle field by name: pressure (Pa), speed, u, w (m/s), density (kg/m^3)."""
    p = model.particles
    return {"pressure": model.pressure, "speed": lambda: np.hypot(p.u, p.w), "u": lambda: p.u,
            "w": lambda: p.w, "density": lambda: p.rho}[name]()


def scatter_particles(ax, x, z, values, kind, spacing: float, vmax: float, xrange: float,
                      zrange: float, vmin: float = 0.0, cmap: str = "jet"):
    """Walls in grey, fluid coloured by ``values`` on [vmin, vmax]; markers sized so that a
    particle covers about one spacing of an axes spanning xrange x zrange.  Returns the mappable."""
    fl = kind == FLUID
    size = marker_size(ax, spacing, xrange, zrange)
    ax.scatter(x[~fl], z[~fl], s=size, c="0.55", marker="s", linewidths=0)
    return ax.scatter(x[fl], z[fl], s=size, c=values[fl], cmap=cmap, vmin=vmin, vmax=vmax,
                      linewidths=0)


def _limits(values, fl, field: str, vmax):
    if vmax is not None:
        return (0.0 if field in ("pressure", "speed") else -vmax), vmax
    v = values[fl] if fl.any() else np.zeros(1)
    if field == "density":
        return float(np.percentile(v, 1)), float(np.percentile(v, 99)) + 1e-9
    if field in ("u", "w"):
        a = max(float(np.percentile(np.abs(v), 99)), 1e-6)
        return -a, a
    return 0.0, max(float(np.percentile(v, 99)), 1e-6)


def plot_particles(ax, model, vmax: float | None = None, title: str | None = None,
                   field: str = "pressure"):
    """Scatter of the model's particles coloured by ``field``; walls in grey."""
    p = model.particles
    fl = p.kind == FLUID
    vals = particle_field(model, field)
    lo, hi = _limits(vals, fl, field, vmax)
    cmap = "RdBu_r" if field in ("u", "w") else "jet"
    sc = scatter_particles(ax, p.x, p.z, vals, p.kind, model.spacing, hi, float(np.ptp(p.x)),
                           float(np.ptp(p.z)), vmin=lo, cmap=cmap)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.set_title(title if title is not None else f"t = {model.time:.3f} s")
    return sc


def save_particle_image(model, path: Path, field: str = "pressure", vmax: float | None = None,
                        width: float = 10.0, dpi: int = 110) -> Path:
    """A PNG of the model's particles coloured by ``field`` with a colour bar (what
    :class:`~coastsph.output.writers.ImageWriter` writes), written to a temporary name and renamed."""
    plt = _plt()
    xr = float(np.ptp(model.particles.x)) or 1.0
    zr = float(np.ptp(model.particles.z)) or 1.0
    hgt = min(max(2.5, width * zr / xr + 1.2), 8.0)
    fig, ax = plt.subplots(figsize=(width, hgt), dpi=dpi)
    sc = plot_particles(ax, model, vmax, field=field)
    fig.colorbar(sc, ax=ax, label=FIELD_LABELS[field], shrink=0.8)
    fig.tight_layout()
    path = Path(path)
    tmp = path.with_suffix(".tmp.png")
    fig.savefig(tmp)
    plt.close(fig)
    os.replace(tmp, path)
    return path


def plot_geometry(built, path: Path, zoom: tuple | None = None) -> Path:
    """Particles by kind (fluid blue, fixed boundary grey, structures in colour, moving red),
    structure outlines, still-water level, and probes, to a PNG."""
    plt = _plt()
    case = built.case
    p = built.model.particles
    geo = built.geometry
    xr = float(np.ptp(p.x))
    zr = float(np.ptp(p.z))
    fig, ax = plt.subplots(figsize=_figsize(xr if zoom is None else zoom[1] - zoom[0], zr),
                           dpi=120)
    ax.set_aspect("equal")
    if zoom is not None:
        ax.set_xlim(zoom[0], zoom[1])
    size = marker_size(ax, case.spacing, xr if zoom is None else zoom[1] - zoom[0], zr)
    fl = p.kind == FLUID
    ax.scatter(p.x[fl], p.z[fl], s=size, c="tab:blue", linewidths=0, label=f"fluid ({fl.sum()})")
    # structures in colours that are neither the fluid's blue nor the moving particles' red
    colours = ["tab:green", "tab:orange", "tab:purple", "tab:brown", "tab:olive", "tab:pink",
               "tab:cyan", "k"]
    k = 0
    for name, gid in geo.groups.items():
        sel = (p.kind == FIXED) & (p.group == gid)
        if sel.any():
            if name == "flume":
                c = "0.5"
            else:
                c, k = colours[k % len(colours)], k + 1
            ax.scatter(p.x[sel], p.z[sel], s=size, c=[c], marker="s", linewidths=0,
                       label=f"{name} ({sel.sum()})")
    mv = p.kind == MOVING
    if mv.any():
        ax.scatter(p.x[mv], p.z[mv], s=size, c="tab:red", marker="s", linewidths=0,
                   label=f"paddle, moving ({mv.sum()})")
    import shapely
    for name, poly in geo.structures.items():
        # the exposed surface only: the outline where it borders the wet region
        edge = poly.exterior.intersection(geo.wet.buffer(1e-6 * case.spacing))
        for part in shapely.get_parts(shapely.line_merge(edge) if edge.geom_type == "MultiLineString"
                                      else edge):
            if part.geom_type == "LineString":
                xs, zs = part.xy
                ax.plot(xs, zs, "k-", lw=0.6)
    if case.water.level is not None:
        ax.axhline(case.water.level, color="tab:cyan", lw=0.6, ls="--", label="still-water level")
    zt = case.flume.height
    for pr in case.probes:
        px, pz = pr.position()      # (x, z), None where the probe has no such coordinate
        if px is not None and pz is not None:
            ax.plot(px, pz, "^", color=pr.marker_colour, ms=5)
            ax.annotate(pr.name, (px, pz), fontsize=6, xytext=(2, 3), textcoords="offset points")
        elif px is not None:
            ax.axvline(px, color=pr.marker_colour, lw=0.5, ls=":")
            ax.annotate(pr.name, (px, zt), fontsize=6, rotation=90, va="top", ha="right")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.set_title(f"{case.name}: {built.model.n} particles, spacing {case.spacing} m", fontsize=10)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), markerscale=3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def _load_data(probe: dict) -> np.ndarray | None:
    from ..probes.base import read_measurements
    f = probe.get("data")
    if not f or not Path(f).is_file():
        return None
    return read_measurements(f, probe.get("data_scale", 1.0), probe.get("data_time_shift", 0.0))


#: variables left out of the probe figure: another variable of the same probe shows them
#: (the surface elevation z beside eta, the rate beside the cumulative volume, the run-up
#: point's z and x beside the run-up height)
REDUNDANT = {"elevation": "eta", "overtopping_rate": "overtopped_volume", "runup_z": "runup",
             "runup_x": "runup"}
#: variables drawn in one panel (same units)
TOGETHER = (("fx", "fz"),)


def probe_panels(ds) -> list[tuple[str, str, list[str]]]:
    """The panels of the probe figure: (family, probe name, its variables in the panel), one
    panel per probe and quantity, without the redundant variables, the measured one first."""
    fams: dict = {}
    for var in ds.data_vars:
        if var == "removed_particles" or ds[var].ndim != 2:
            continue
        fams.setdefault(ds[var].dims[1], []).append(str(var))
    panels = []
    for fam, vars_ in fams.items():
        keep = [v for v in vars_ if REDUNDANT.get(v) not in vars_]
        groups, used = [], set()
        for v in keep:
            if v in used:
                continue
            tog = next((list(g) for g in TOGETHER if v in g), [v])
            tog = [u for u in tog if u in keep]
            used.update(tog)
            groups.append(tog)
        for name in ds[fam].values:
            panels += [(fam, str(name), g) for g in groups]
    return panels


def plot_run(run_dir: Path, animate: bool = True, out: Path | None = None) -> list[Path]:
    """From a run folder: ``plots/probes.png`` (each probe's series, measurements overlaid where
    the case names a data file), ``plots/snapshots.png`` (particles at up to 6 VTK times) and
    ``plots/animation.gif`` (or .mp4 where ffmpeg exists)."""
    import xarray as xr
    plt = _plt()
    run_dir = Path(run_dir)
    out = Path(out) if out else run_dir / "plots"
    out.mkdir(parents=True, exist_ok=True)
    written = []
    summary = json.loads((run_dir / "summary.json").read_text())
    case = summary["resolved_case"]
    probes = {p["name"]: p for p in case.get("probes", [])}
    nc = run_dir / "probes.nc"
    if nc.is_file():
        with xr.open_dataset(nc) as ds:
            panels = probe_panels(ds)
            if panels:
                cols = 1 if len(panels) <= 8 else 2
                rows = -(-len(panels) // cols)
                fig, axes = plt.subplots(rows, cols, figsize=(9 * cols, 1.6 * rows + 0.6),
                                         sharex=True, squeeze=False, dpi=100)
                for ax, (fam, name, vars_) in zip(axes.T.ravel(), panels):
                    for var in vars_:
                        da = ds[var].sel({fam: name})
                        ax.plot(ds.time, da, lw=1.0, label=var if len(vars_) > 1 else "coastsph")
                    data = _load_data(probes.get(name, {}))
                    if data is not None:
                        ax.plot(data[:, 0], data[:, 1], "k.", ms=3, label="measured")
                    if data is not None or len(vars_) > 1:
                        ax.legend(fontsize=7)
                    units = ds[vars_[0]].attrs.get("units", "")
                    ax.set_ylabel(f"{name}\n{', '.join(vars_)} ({units})", fontsize=8)
                    ax.tick_params(labelsize=7)
                for ax in axes.T.ravel()[len(panels):]:
                    ax.set_visible(False)
                for ax in axes[-1, :]:
                    ax.set_xlabel("t (s)")
                if ds.time.size > 1:
                    axes[-1, 0].set_xlim(float(ds.time[0]), float(ds.time[-1]))
                fig.tight_layout()
                path = out / "probes.png"
                fig.savefig(path)
                plt.close(fig)
                written.append(path)
    frames = vtk_frames(run_dir)
    if frames:
        pick = [frames[i] for i in sorted(set(np.linspace(0, len(frames) - 1, min(6, len(frames)))
                                               .round().astype(int)))]
        written.append(_snapshot_grid(pick, case, out / "snapshots.png"))
        if animate:
            written.append(_animation(frames, case, out))
    return written


def vtk_frames(run_dir: Path) -> list[tuple[float, Path]]:
    """The (time, .vtu path) of every snapshot listed in ``run_dir/vtk/particles.pvd``, in order;
    empty when the run wrote none."""
    import xml.etree.ElementTree as ET
    pvd = run_dir / "vtk" / "particles.pvd"
    if not pvd.is_file():
        return []
    root = ET.parse(pvd).getroot()
    return [(float(d.get("timestep")), pvd.parent / d.get("file")) for d in root.iter("DataSet")]


def read_frame(path: Path):
    """One VTK snapshot: x and z (m) and a dict of the per-particle scalars (pressure, density,
    kind, group) by name."""
    import meshio
    m = meshio.read(path)
    d = {k: np.asarray(v).reshape(len(m.points), -1)[:, 0] for k, v in m.point_data.items()
         if k != "velocity"}
    return m.points[:, 0], m.points[:, 2], d


def _draw(ax, x, z, d, spacing, vmax, xlim, zlim):
    ax.set_xlim(*xlim)
    ax.set_ylim(*zlim)
    ax.set_aspect("equal")
    return scatter_particles(ax, x, z, d["pressure"], d["kind"], spacing, vmax,
                             xlim[1] - xlim[0], zlim[1] - zlim[0])


def _frame_limits(frames):
    x, z, d = read_frame(frames[0][1])
    w = d["kind"] != FLUID
    src = w if w.any() else slice(None)
    pad = 0.02 * max(np.ptp(x), 1e-9)
    return (x[src].min() - pad, x[src].max() + pad), (z[src].min() - pad, z[src].max() + pad), \
        max(float(np.percentile(d["pressure"][d["kind"] == FLUID], 99)), 1.0)


def _snapshot_grid(frames, case, path):
    plt = _plt()
    xlim, zlim, vmax = _frame_limits(frames)
    w, hgt = _figsize(xlim[1] - xlim[0], zlim[1] - zlim[0], 8.0)
    fig, axes = plt.subplots(len(frames), 1, figsize=(w, hgt * len(frames) * 0.8), squeeze=False,
                             dpi=100)
    for ax, (t, f) in zip(axes[:, 0], frames):
        x, z, d = read_frame(f)
        sc = _draw(ax, x, z, d, case["spacing"], vmax, xlim, zlim)
        ax.set_title(f"t = {t:.3f} s", fontsize=9)
        ax.tick_params(labelsize=7)
    fig.colorbar(sc, ax=axes, label="pressure (Pa)", shrink=0.6)
    fig.savefig(path)
    plt.close(fig)
    return path


def _animation(frames, case, out: Path) -> Path:
    from matplotlib.animation import FFMpegWriter, FuncAnimation, PillowWriter
    plt = _plt()
    xlim, zlim, vmax = _frame_limits(frames)
    fig, ax = plt.subplots(figsize=_figsize(xlim[1] - xlim[0], zlim[1] - zlim[0], 8.0), dpi=80)

    def draw(i):
        ax.clear()
        t, f = frames[i]
        x, z, d = read_frame(f)
        _draw(ax, x, z, d, case["spacing"], vmax, xlim, zlim)
        ax.set_title(f"{case['name']}  t = {t:.3f} s", fontsize=9)
        return []

    anim = FuncAnimation(fig, draw, frames=len(frames), blit=False)
    if shutil.which("ffmpeg"):
        path = out / "animation.mp4"
        anim.save(path, writer=FFMpegWriter(fps=10))
    else:
        path = out / "animation.gif"
        anim.save(path, writer=PillowWriter(fps=10))
    plt.close(fig)
    return path


def save_report_figure(fig, path: Path, **savefig_kw) -> None:
    """Save a report figure as a 256-colour PNG (a third of the size, for committed reports)."""
    fig.savefig(path, **savefig_kw)
    from PIL import Image
    with Image.open(path) as im:
        small = im.convert("RGB").quantize(colors=256, method=Image.Quantize.MEDIANCUT)
    small.save(path, optimize=True)
