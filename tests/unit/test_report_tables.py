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


def test_numerics_line_names_the_density_ties():
    """A report's numerics line says which of the four density ties a run used."""
    from coastsph.sph.settings import PhysicsParams
    from coastsph.app.validate import numerics
    plain = numerics(PhysicsParams(boundary="mdbc", shifting="fickian",
                                   wall_continuity="mirrored"))
    assert "mean-preserving" not in plain and "in continuity" not in plain
    assert "continuity with the mirrored flow" in plain and "(carried pressure)" in plain
    tied = numerics(PhysicsParams(boundary="mdbc", shifting="fickian", xsph_continuity=True,
                                  filter_mean_preserving=True, shifting_continuity=True))
    assert "(mean-preserving)" in tied
    assert "XSPH 0.5 (in continuity too)" in tied
    assert "fickian shifting (in continuity too)" in tied
    assert "mirrored" not in tied
