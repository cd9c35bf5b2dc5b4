"""Sea states in a flat flume at a coarse resolution: does the flume make the spectrum the paddle
was given, and does a NewWave group come into focus where and when it was aimed?

1. irregular: the sea-state test case (JONSWAP Hm0 = 0.04 m, Tp = 1.2 s, h = 0.3 m, 30
   components, 0.03 m): Hm0, Tp, Tm-1,0 at two gauges over one repeat of the signal; then the
   paddle calibrated on that run at the first gauge (``coastsph calibrate``, 6 bands) and the
   same sea run again with the correction;
2. focused: a NewWave group of the same spectrum, linear crest 0.03 m aimed at x = 4 m,
   t = 12 s, with gauges every 0.25 m from 2.5 to 5.5 m: the largest crest at each gauge and
   its time.

    python studies/sea_state_study.py            # writes docs/validation/sea_state_study.json

Page: docs/validation/sea_states.md (its data: docs/validation/sea_state_study.json).
Regenerate (from the project root): ``python studies/sea_state_study.py``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
from study_io import ROOT, PAGES   # (this folder: the scripts run from it)

TEST_CASE = ROOT / "tests" / "data" / "cases" / "irregular_flat.toml"


def irregular() -> dict:
    import tempfile

    import xarray as xr

    from coastsph import load_case
    from coastsph.app.runner import run_case
    from coastsph.wavemakers.calibration import paddle_correction
    from coastsph.waves import spectrum
    from coastsph.waves.spectra import components
    f, a, _ = components("jonswap", 0.04, 1.2, 3.3, 0.5 / 1.2, 3.0 / 1.2, 30)
    out = {"target": {"Hm0": 0.04, "Tp": 1.2, "Tm10": float(np.sum(a ** 2 / f) / np.sum(a ** 2))}}
    sets: list[str] = []
    with tempfile.TemporaryDirectory() as tmp:
        for label in ("first", "calibrated"):
            case = load_case(TEST_CASE, sets + ["output.vtk={}", "output.images={}"])
            run = Path(tmp) / label
            run_case(case, run)
            with xr.open_dataset(run / "probes.nc") as ds:
                ds = ds.load()
            t, e = ds.time.values, ds["eta"].values
            names = list(ds["surface_gauge"].values)
            w = (t >= 2.4) & (t < 2.4 + 14.4)
            res = {}
            for g in names:
                sp = spectrum(t[w], e[w, names.index(g)])
                res[g] = {"Hm0": sp.Hm0, "Tp": sp.Tp, "Tm10": sp.Tm10}
            out[label] = res
            if label == "first":
                pairs, _ = paddle_correction(case, ds, "G1", bands=6, start=2.4)
                out["correction"] = pairs
                value = "[" + ", ".join(f"[{fr:g}, {k:g}]" for fr, k in pairs) + "]"
                sets = [f"wavemaker.correction={value}"]
    return out


def focused() -> dict:
    from coastsph.case.load import validate_case
    from coastsph.app.runner import run_case
    xs = [round(2.5 + 0.25 * i, 2) for i in range(13)]
    case = validate_case({
        "name": "focused_flat", "spacing": 0.03, "end_time": 16.0,
        "flume": {"length": 10.0, "height": 0.6}, "water": {"level": 0.3},
        "wavemaker": {"type": "piston", "wave": "focused", "hm0": 0.04, "tp": 1.2,
                      "gamma": 3.3, "components": 60, "crest": 0.03, "focus_x": 4.0,
                      "focus_time": 12.0},
        "damping": [{"x0": 6.5, "x1": 10.0, "rate": 15.0}],
        "probes": [{"type": "surface", "name": f"F{i}", "x": x} for i, x in enumerate(xs)],
        "output": {"probes": {"every": 0.01}}})
    r = run_case(case)
    ds = r.probes.dataset()
    t, e = ds.time.values, ds["eta"].values
    crest = e.max(axis=0)
    k = int(np.argmax(crest))
    return {"aimed": {"x": 4.0, "t": 12.0, "crest": 0.03},
            "gauges_x": xs, "max_crest": crest.tolist(),
            "time_of_max": [float(t[np.argmax(e[:, i])]) for i in range(len(xs))],
            "largest": {"x": xs[k], "crest": float(crest[k]), "t": float(t[np.argmax(e[:, k])])}}


def main() -> int:
    res = {"irregular": irregular(), "focused": focused()}
    (PAGES / "sea_state_study.json").write_text(json.dumps(res, indent=1))
    print(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
