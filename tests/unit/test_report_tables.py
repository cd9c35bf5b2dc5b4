"""The validation report's wave-by-wave table (coastsph.app.validate._per_wave_table)."""

import numpy as np
import xarray as xr

from coastsph.app.validate import _per_wave_table


def test_per_wave_volume_and_peak_force():
    T = 2.0
    t = np.arange(0.0, 10.0 + 1e-9, 0.01)
    # a volume that steps up by k * 0.01 m^3/m in wave k (from t = 4 s), and a force whose peak
    # in wave k is 100 k N/m
    k = np.floor((t - 4.0) / T) + 1
    v = np.where(t < 4.0, 0.0, np.cumsum(np.where(np.isclose((t - 4.0) % T, 1.0), 0.01 * k, 0.0)))
    fx = np.where(t >= 4.0, 100.0 * k * np.sin(np.pi * ((t - 4.0) % T) / T), 0.0)
    ds = xr.Dataset({"overtopped_volume": (("time", "overtopping_section"), v[:, None]),
                     "fx": (("time", "force_probe"), fx[:, None])},
                    coords={"time": t, "overtopping_section": ["Q"], "force_probe": ["F"]})
    lines = _per_wave_table(ds, t, 4.0, T, 3)
    rows = [ln for ln in lines if ln.startswith("| ") and ln[2].isdigit()]
    assert len(rows) == 3
    got = [[float(c) for c in r.strip("|").split("|")[2:]] for r in rows]
    assert np.allclose([g[0] for g in got], [0.01, 0.02, 0.03])
    assert np.allclose([g[1] for g in got], [100.0, 200.0, 300.0], rtol=1e-3)
    mean = [ln for ln in lines if ln.startswith("| mean")][0]
    largest = [ln for ln in lines if ln.startswith("| largest")][0]
    assert "0.02000" in mean and "300.0" in largest


def test_no_table_without_overtopping_or_force():
    t = np.arange(0.0, 4.0, 0.01)
    ds = xr.Dataset({"eta": (("time",), np.zeros_like(t))}, coords={"time": t})
    assert _per_wave_table(ds, t, 0.0, 1.0, 2) == []


def test_numerics_line_names_the_preset_and_its_departures():
    """A report's numerics line names the preset and the keys a reader needs to reproduce it."""
    from coastsph.sph.settings import PhysicsParams
    from coastsph.app.validate import numerics
    coastal = numerics(PhysicsParams())
    assert coastal.startswith("preset coastal, h = 2 spacings, mdbc walls (carried pressure)")
    assert "density diffusion 0.1" in coastal and "fickian shifting (in continuity too)" in coastal
    assert "XSPH" not in coastal and "filter" not in coastal
    paper = numerics(PhysicsParams(preset="paper"))
    assert paper.startswith("preset paper, h = 1.3 spacings, dbc walls, MLS filter every 30 steps")
    assert "XSPH 0.5" in paper and "shifting" not in paper and "diffusion" not in paper
    mirrored = numerics(PhysicsParams(wall_continuity="mirrored", shifting_continuity=False))
    assert "continuity with the mirrored flow" in mirrored
    assert "fickian shifting" in mirrored and "(in continuity too)" not in mirrored
