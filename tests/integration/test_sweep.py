"""Parameter sweeps on dask.distributed."""

import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from coastsph.config.errors import ConfigError
from coastsph.app.sweep import members, parse_vary

CMD = [sys.executable, "-m", "coastsph"]


def test_vary_ranges_lists_and_product():
    a = parse_vary("wavemaker.height=0.05:0.15:5")
    assert a.key == "wavemaker.height" and np.allclose(a.values, [0.05, 0.075, 0.1, 0.125, 0.15])
    b = parse_vary("wavemaker.period=1.5,2.0")
    assert b.values == [1.5, 2.0]
    m = members([a, b])
    assert len(m) == 10 and m[1] == {"wavemaker.height": 0.05, "wavemaker.period": 2.0}
    for bad in ("nokey", "x=1:2:0", "x=a:b:3", "=1,2", "x="):
        with pytest.raises(ConfigError):
            parse_vary(bad)


def test_sweep_of_four_members_with_one_failing_then_a_rerun_runs_nothing(tmp_path):
    out = tmp_path / "sw"
    args = \
        ["sweep", "dambreak", "--vary", "spacing=0.1,0.12,0.14,-1", "--workers", "2", "--out", str(out)]
    r = subprocess.run(CMD + args, capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    assert "4 members (4 run now): 3 done, 1 failed" in r.stdout
    with xr.open_dataset(out / "sweep.nc") as ds:
        assert list(ds["spacing"].values) == [0.1, 0.12, 0.14, -1.0]
        assert list(ds["status"].values) == ["done", "done", "done", "failed"]
        assert "spacing = -1" in str(ds["error"].values[3])
        assert np.all(np.isfinite(ds["max_runup"].values[:3])) and np.isnan(ds["max_runup"].values[3])
        assert np.all(ds["max_runup"].values[:3] > 1.0)             # the fronts left x = 1 m
        assert np.all(ds["peak_force"].values[:3] > 0)
    assert (out / "sweep_max_runup.png").is_file()
    r = subprocess.run(CMD + args, capture_output=True, text=True, timeout=900)
    assert r.returncode == 0 and "4 members (0 run now): 3 done, 1 failed" in r.stdout
