"""Probes against states with known answers (issue 3)."""

import numpy as np
import pytest

from coastsph import build
from coastsph.case.load import validate_case
from coastsph.sph.particles import FLUID
from coastsph.probes import ProbeContext, ProbeRecorder, make_probes
from coastsph.probes.structures import landward_volume

RHO, G = 1000.0, 9.81


def flat_case(**over):
    d = {"name": "flat", "spacing": 0.02, "flume": {"length": 1.0, "height": 0.6},
         "water": {"level": 0.3, "settle_time": 0.0},
         "probes": [{"type": "surface", "name": "WG", "x": 0.41},
                    {"type": "pressure", "name": "P", "x": 0.5, "z": 0.1},
                    {"type": "pressure", "name": "Pdry", "x": 0.5, "z": 0.5},
                    {"type": "velocity", "name": "V", "x": 0.5, "z": 0.15},
                    {"type": "overtopping", "name": "Q", "x": 0.8},
                    {"type": "force", "name": "F", "structure": "box"},
                    {"type": "inundation", "name": "D", "x": 0.9}],
         "structures": [{"type": "polygon", "name": "box",
                         "points": [[0.6, -0.1], [0.7, -0.1], [0.7, 0.4], [0.6, 0.4]]}],
         "water_fill": None}
    d.pop("water_fill")
    d.update(over)
    return validate_case(d)


@pytest.fixture(scope="module")
def built():
    return build(flat_case(), settle=False)


def sample(built):
    ctx = ProbeContext(built.model, built.geometry)
    return {p.name: p.sample(ctx) for p in make_probes(built)}


def test_hydrostatic_state_reads_level_pressure_and_force(built):
    s = sample(built)
    lv = built.geometry.represented_level
    assert lv == pytest.approx(0.3)
    assert s["WG"][0] == pytest.approx(lv, abs=0.1 * 0.02)           # elevation
    assert s["WG"][1] == pytest.approx(0.0, abs=0.1 * 0.02)          # eta
    assert s["P"][0] == pytest.approx(RHO * G * (lv - 0.1), rel=0.01)
    assert s["Pdry"][0] == 0.0
    assert s["V"] == (0.0, 0.0)
    # the box rises above the level, so the pool behind it stays dry (fill = "connected"): the
    # water pushes only on its left face, Fx = +rho g d^2 / 2, and nothing vertical
    fx, fz, _ = s["F"]
    assert fx == pytest.approx(RHO * G * lv ** 2 / 2, rel=0.05)
    # the vertical reaction is not zero: where the face meets the bed the wall particles of the
    # box and of the bed share fluid neighbours; 6.5 % of fx with the default h = 2.0 dx (under
    # 5 % at 1.4 dx), a shortfall of the particle force method (method = "pressure" below)
    assert abs(fz) < 0.08 * fx
    assert s["D"] == (0.0,)
    assert s["Q"] == (0.0, 0.0)


def test_pressure_force_method_integrates_the_wall_pressure():
    # method = "pressure": the 'wall' pressure over the wetted face of the box, and over
    # the flume's wetted outline (the left wall and the bed under the water)
    b = build(flat_case(probes=[{"type": "force", "name": "F", "structure": "box",
                                 "method": "pressure"},
                                {"type": "force", "name": "Ff", "structure": "flume",
                                 "method": "pressure"}]), settle=False)
    s = sample(b)
    lv = b.geometry.represented_level
    fx, fz, _ = s["F"]
    assert fx == pytest.approx(RHO * G * lv ** 2 / 2, rel=0.025)
    assert abs(fz) < 1e-9 * fx
    ffx, ffz, _ = s["Ff"]
    assert ffx == pytest.approx(-fx, rel=1e-6)                 # the left wall, the other way
    assert ffz == pytest.approx(-RHO * G * lv * 0.6, rel=0.005)  # the weight on the wet bed


def test_velocity_probe_recovers_a_uniform_field(built):
    m = built.model
    p = m.particles
    fl = p.kind == FLUID
    u0, w0 = p.u.copy(), p.w.copy()
    p.u[fl], p.w[fl] = 0.3, -0.1
    try:
        v = sample(built)["V"]
    finally:
        p.u[:], p.w[:] = u0, w0
    assert v == pytest.approx((0.3, -0.1), rel=1e-12)


def test_overtopping_counts_water_moved_past_the_section_and_removed_water(built):
    m = built.model
    rec = ProbeRecorder(make_probes(built), built)
    p = m.particles
    fl = np.nonzero(p.kind == FLUID)[0][:5]
    vol = float(np.sum(p.mass[fl] / p.rho[fl]))
    x0 = p.x[fl].copy()
    v0 = landward_volume(m, 0.8)
    try:
        p.x[fl] = 0.85                       # five particles carried over the box
        assert landward_volume(m, 0.8) - v0 == pytest.approx(vol)
        m.removed_x.append(np.array([0.95, 0.2]))      # and two gone out of the domain
        m.removed_volume.append(np.array([4e-4, 4e-4]))
        assert landward_volume(m, 0.8) - v0 == pytest.approx(vol + 4e-4)
    finally:
        p.x[fl] = x0
        m.removed_x.clear()
        m.removed_volume.clear()
    assert rec.probes[4].v0 == pytest.approx(v0)


def test_dataset_layout_units_and_csv(built, tmp_path):
    class Sim:
        model = built.model
    rec = ProbeRecorder(make_probes(built), built, tmp_path)
    rec(Sim)
    rec.write_netcdf()
    import xarray as xr
    with xr.open_dataset(tmp_path / "probes.nc") as ds:
        assert set(ds["surface_gauge"].values) == {"WG"}
        assert list(ds["pressure_probe"].values) == ["P", "Pdry"]
        assert ds["pressure"].dims == ("time", "pressure_probe")
        assert ds["pressure"].attrs["units"] == "Pa" and "sum_b V_b W p_b" in ds["pressure"].attrs["method"]
        assert ds["fx"].attrs["units"] == "N/m" and ds["overtopped_volume"].attrs["units"] == "m^3/m"
        assert float(ds["surface_gauge_x"][0]) == 0.41 and ds["removed_particles"].dims == ("time",)
    lines = (tmp_path / "probes.csv").read_text().splitlines()
    assert lines[0].split(",")[:3] == ["time_s", "WG.elevation_m", "WG.eta_m"] and len(lines) == 2


def test_front_of_the_dam_break_column():
    from coastsph import load_case
    b = build(load_case("dambreak", ["spacing=0.05"]))
    ctx = ProbeContext(b.model, b.geometry)
    front = [p for p in make_probes(b) if p.name == "front"][0]
    assert front.sample(ctx) == (pytest.approx(0.975),)


def test_density_diffusion_leaves_hydrostatics_alone_and_smooths_a_bump():
    """The delta-SPH option (not the paper's model): with the Fourtakas hydrostatic correction a
    hydrostatic column is not diffused; a density bump is."""
    out = {}
    for delta in (0.0, 0.1):
        c = flat_case(physics={"density_diffusion": delta})
        m = build(c, settle=False).model
        m._sort(m.half)
        p = m.particles
        fl = np.nonzero(p.kind == FLUID)[0]
        inner = fl[(p.x[fl] > 0.1) & (p.x[fl] < 0.5) & (p.z[fl] > 0.06) & (p.z[fl] < 0.24)]
        d_hyd = m.compute_forces(p).drho[inner].copy()
        k = inner[np.argmin(np.hypot(p.x[inner] - 0.3, p.z[inner] - 0.15))]
        p.rho[k] += 1.0
        d_bump = m.compute_forces(p).drho[k]
        out[delta] = (d_hyd, d_bump)
    # kg/m^3/s: what remains is the curvature of the Tait profile that the first-order hydrostatic
    # correction leaves, delta h c0 d2rho/dz2 = delta h c0 rho0 (1 - gamma) g^2 / c0^4 (-0.08 at
    # h = 1.4 dx, -0.11 at 2.0 dx; see terms/density_diffusion.py)
    ph = c.physics
    curv = 0.1 * m.h * m.c0 * ph.rho0 * (1.0 - ph.gamma) * ph.gravity ** 2 / m.c0 ** 4
    assert np.max(np.abs(out[0.1][0] - out[0.0][0])) < 1.5 * abs(curv)
    assert out[0.0][1] == pytest.approx(0.0, abs=1e-9)            # at rest: no continuity change
    assert out[0.1][1] < -10.0                                    # the bump diffuses away


def _sheet_case(thickness_rows: int, method: str):
    dx = 0.01
    top = 0.3
    return validate_case({
        "name": "sheet", "spacing": dx, "flume": {"length": 1.2, "height": 0.6},
        "water": {"level": 0.2, "settle_time": 0.0,
                  "blocks": [{"x0": 0.55, "x1": 0.95, "z0": top, "z1": top + thickness_rows * dx}]},
        "structures": [{"type": "polygon", "name": "deck",
                        "points": [[0.5, -0.1], [1.0, -0.1], [1.0, top], [0.5, top]]}],
        "probes": [{"type": "inundation", "name": "S", "x": 0.75, "method": method},
                   {"type": "inundation", "name": "D", "x": 0.25, "method": method}]})


@pytest.mark.parametrize("rows", [1, 2, 3, 6])
def test_inundation_volume_method_keeps_a_thin_sheet(rows):
    # a sheet of 1-6 particles on a deck: the column volume reads its thickness; the 0.5
    # volume-fraction surface reads a one-particle sheet as dry (0 at h = 2 dx, 0.74 dx at 1.4)
    out = {}
    for method in ("volume", "surface"):
        b = build(_sheet_case(rows, method), settle=False)
        ctx = ProbeContext(b.model, b.geometry)
        out[method] = {p.name: p.sample(ctx)[0] for p in make_probes(b)}
    t = rows * 0.01
    assert out["volume"]["S"] == pytest.approx(t, rel=0.05)
    assert out["volume"]["D"] == pytest.approx(0.2, abs=0.002)       # deep water: the depth
    assert out["surface"]["D"] == pytest.approx(0.2, abs=0.004)
    if rows == 1:
        assert out["surface"]["S"] < 0.5 * t                           # the old rule's loss


def _tank(**over):
    d = {"name": "tank", "spacing": 0.01, "end_time": 0.2, "flume": {"length": 0.6, "height": 0.45},
         "water": {"level": 0.3},
         "probes": [{"type": "pressure", "name": "bed", "x": 0.3, "z": 0.005,
                     "method": "corrected"},
                    {"type": "pressure", "name": "bed_shepard", "x": 0.3, "z": 0.005,
                     "method": "shepard"},
                    {"type": "pressure", "name": "bed_carried", "x": 0.3, "z": 0.0},
                    {"type": "pressure", "name": "side", "x": 0.0, "z": 0.1,
                     "sensor_size": 0.04, "method": "corrected"}]}
    d.update(over)
    return validate_case(d)


def test_corrected_pressure_reads_the_wall_across_a_gap():
    # the gap a dynamic boundary holds under moving water, made here by removing the two fluid
    # rows above the bed: the corrected interpolation extrapolates the hydrostatic field to the
    # wall, the Shepard average of the water above reads low; the carried pressure (the
    # default) carries each particle's pressure down to the bed itself
    b = build(_tank(water={"level": 0.3, "settle_time": 0.0}), settle=False)
    m = b.model
    p = m.particles
    m.remove_particles((p.kind == FLUID) & (p.z < 0.02))
    s = sample(b)
    lv = b.geometry.represented_level
    ref = RHO * G * (lv - 0.005)
    assert s["bed"][0] == pytest.approx(ref, rel=0.005)
    assert s["bed_shepard"][0] < 0.98 * ref
    assert s["bed_carried"][0] == pytest.approx(RHO * G * lv, rel=0.002)


def test_pressure_half_a_spacing_above_the_bed_in_still_water():
    # the walls issue's check: after settling and 0.2 s, within 2 % of hydrostatic
    from coastsph.simulation.loop import Simulation
    b = build(_tank())
    Simulation(b.model, stop_time=0.2).run()
    s = sample(b)
    lv = b.geometry.represented_level
    for name in ("bed", "bed_shepard"):
        assert s[name][0] == pytest.approx(RHO * G * (lv - 0.005), rel=0.02), name
    assert s["bed_carried"][0] == pytest.approx(RHO * G * lv, rel=0.02)   # (dbc: +1.0 %)
    assert s["side"][0] == pytest.approx(RHO * G * (lv - 0.1), rel=0.02)


def test_sensor_face_lies_along_the_wall():
    from coastsph.probes.points import PressureProbe
    b = build(_tank(water={"level": 0.3, "settle_time": 0.0}), settle=False)
    side = next(p for p in make_probes(b) if p.name == "side")
    assert isinstance(side, PressureProbe)
    px, pz = side.points
    assert np.allclose(px, 0.0) and np.allclose(np.abs(np.diff(pz)), 0.01)   # 4 cm along the wall
    bed = next(p for p in make_probes(b) if p.name == "bed")
    assert bed.points[0].size == 1
    # the hydrostatic field is linear: the face average is the centre value
    s = sample(b)
    assert s["side"][0] == pytest.approx(RHO * G * (b.geometry.represented_level - 0.1), rel=0.005)
