"""The EurOtop dike with its seaward end cut off and an inlet in place of the paddle: does the
shortened flume give the full flume's design answers, and for how much less?

Writes ``eurotop_dike`` (the built-in case, its committed spacing and record) with the first
``--cut`` metres of the flume removed: everything moves seaward by ``--cut``, the paddle and its
active absorption go, and an ``[inlet]`` at the new x = 0 imposes the same sea as it would be
``--cut`` metres from the paddle (``inlet.paddle_distance``), absorbing what the dike reflects.
Then it runs ``coastsph validate`` on it.  ``--compare FULL`` sets the run beside the
full-flume run FULL (its run folder: the committed report docs/validation/eurotop_dike_dx0.025
was made from one) over the time both have reached, from ``--from`` s: each gauge's Hm0 and Tp,
the incident sea separated at S1-S3, the correlation and RMS difference of the gauges' series,
the lag that best aligns them and each run's lag behind the linear theory of the sea, the
overtopped volume, the largest run-up and force; the rows go to
docs/validation/open_dike.json and are printed.

    python studies/open_dike_study.py --cut 1.4 --run-dir runs/dike_open
    python studies/open_dike_study.py --cut 1.4 --run-dir runs/dike_open --write-only
    python studies/open_dike_study.py --run-dir runs/dike_open --compare runs/dike_cand
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def cut_case(cut: float) -> str:
    """The TOML text of eurotop_dike with its first ``cut`` metres replaced by an inlet."""
    src = ROOT / "src" / "coastsph" / "cases" / "eurotop_dike.toml"
    d = tomllib.loads(src.read_text())
    d["name"] = "eurotop_dike_open"
    d["description"] = d["description"] + f" (first {cut:g} m cut, inlet)"
    d["flume"]["length"] = round(d["flume"]["length"] - cut, 6)
    for s in d["structures"]:
        s["toe"] = round(s["toe"] - cut, 6)
    for p in d["probes"]:
        for k in ("x", "x0", "x1"):
            if k in p:
                p[k] = round(p[k] - cut, 6)
    wm = d["wavemaker"]
    wm.pop("active_absorption", None)
    wm.pop("type", None)
    d["inlet"] = {"paddle_distance": cut}
    import tomli_w
    return tomli_w.dumps(d)


def compare(run: Path, full: Path, cut: float, t_from: float) -> dict:
    """The open run ``run`` against the full-flume run ``full`` over their common time from
    ``t_from`` (s); positions in the open run are ``cut`` m seaward of the full flume's."""
    import numpy as np
    import pandas as pd
    from coastsph.waves.analysis import sea_state, separate
    a = pd.read_csv(run / "probes.csv")
    b = pd.read_csv(full / "probes.csv")
    t_end = min(a["time_s"].iloc[-1], b["time_s"].iloc[-1])
    sel_a = (a["time_s"] >= t_from - 1e-9) & (a["time_s"] <= t_end + 1e-9)
    sel_b = (b["time_s"] >= t_from - 1e-9) & (b["time_s"] <= t_end + 1e-9)
    a, b = a[sel_a].reset_index(drop=True), b[sel_b].reset_index(drop=True)
    n = min(len(a), len(b))
    a, b = a.iloc[:n], b.iloc[:n]
    t = a["time_s"].to_numpy()
    band = (1 / 6.0, 4.0)
    out = {"window_s": [round(float(t[0]), 3), round(float(t[-1]), 3)], "cut_m": cut,
           "gauges": {}}
    for g in ("S1", "S2", "S3", "T"):
        ea, eb = a[f"{g}.eta_m"].to_numpy(), b[f"{g}.eta_m"].to_numpy()
        sa, sb = sea_state(t, ea, band=band), sea_state(t, eb, band=band)
        out["gauges"][g] = {"Hm0_open": sa.Hm0, "Hm0_full": sb.Hm0, "Tp_open": sa.Tp,
                            "Tp_full": sb.Tp, "r": float(np.corrcoef(ea, eb)[0, 1]),
                            "rms_diff_m": float(np.sqrt(np.mean((ea - eb) ** 2)))}
    # the lag that best aligns the two runs' series, and each run's lag behind the linear
    # theory of the imposed sea (the inlet's IncidentWave, referred to the paddle)
    from coastsph.case.build import build
    from coastsph.case.load import load_case
    case = load_case(run / "case.toml", trusted=True)
    wave = build(case, settle=False).model.open_boundaries[0].wave
    x_open = {p.name: p.x for p in case.probes if getattr(p, "type", "") == "surface"}
    dt = float(np.median(np.diff(t)))
    lags = np.arange(-20, 21)

    def lag_of(e, ref):
        rs = [np.corrcoef(np.roll(e, -k)[20:-20], ref[20:-20])[0, 1] for k in lags]
        i = int(np.argmax(rs))
        return float(lags[i] * dt), float(rs[i])
    for g in ("S1", "S2", "S3", "T"):
        ea, eb = a[f"{g}.eta_m"].to_numpy(), b[f"{g}.eta_m"].to_numpy()
        theory = np.array([wave.elevation(tt, x_open[g]) for tt in t])
        lag, r = lag_of(ea, eb)
        out["gauges"][g].update({"open_later_than_full_s": lag, "r_aligned": r,
                                 "open_later_than_theory_s": lag_of(ea, theory)[0],
                                 "full_later_than_theory_s": lag_of(eb, theory)[0]})
    xs_full = [2.0, 2.25, 2.6]
    for label, d in (("open", a), ("full", b)):
        sp = separate(t, np.vstack([d[f"{g}.eta_m"].to_numpy() for g in ("S1", "S2", "S3")]),
                      xs_full, 0.3, *band)
        out[f"incident_Hm0_{label}"] = sp.Hm0_incident
        out[f"Kr_{label}"] = sp.Kr
    for label, d in (("open", a), ("full", b)):
        v = d["Q_crest.overtopped_volume_m^3/m"].to_numpy()
        out[f"overtopped_m3_per_m_{label}"] = float(v[-1] - v[0])
        out[f"runup_max_m_{label}"] = float(d["R_slope.runup_m"].max())
        out[f"fx_max_N_per_m_{label}"] = float(d["F_dike.fx_N/m"].max())
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cut", type=float, default=1.4)
    ap.add_argument("--run-dir", default="runs/dike_open")
    ap.add_argument("--write-only", action="store_true")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--compare", default=None, help="the full-flume run folder to compare with")
    ap.add_argument("--from", dest="t_from", type=float, default=6.22,
                    help="start (s) of the compared window (the full report's record start)")
    a = ap.parse_args(argv)
    run = Path(a.run_dir)
    if a.compare:
        import json
        r = compare(run, Path(a.compare), a.cut, a.t_from)
        print(json.dumps(r, indent=1))
        (ROOT / "docs" / "validation" / "open_dike.json").write_text(json.dumps(r, indent=1) + "\n")
        return 0
    run.parent.mkdir(parents=True, exist_ok=True)
    case = run.with_suffix(".toml")
    case.write_text(cut_case(a.cut))
    print(case)
    if a.write_only:
        return 0
    cmd = ["coastsph", "validate", str(case), "--run-dir", str(run), "--no-progress"]
    for s in a.set:
        cmd += ["--set", s]
    return subprocess.call(cmd)


if __name__ == "__main__":
    sys.exit(main())
