"""Second-order wave generation in a flat flume: does ``order = 2`` make a wave group's bound
long wave and bound harmonics without the spurious free waves a first-order paddle sheds?

A bichromatic group (H1 = H2 = 0.04 m, T1 = 1.6 s, T2 = 1.2 s, h = 0.3 m, piston; the group
period 4.8 s) is run twice at 0.03 m for 30 s, at first and at second order, with gauges
every 0.5 m from 1 to 5 m in front of the paddle and a 3 m damping zone at the far end.  Every
frequency of the group (f1, f2, their difference, sums and harmonics) is a harmonic of
1/4.8 s, so a Fourier analysis over whole group periods separates them exactly.  At each gauge
the amplitudes at the difference frequency f2 - f1 (the long wave) and at f1 + f2 (the sum
wave) are set beside the bound waves of the theory (:mod:`coastsph.waves.second_order`): a
first-order paddle's long wave is the bound one plus a free one that travels at sqrt(g h)
instead of the group velocity, so its amplitude changes along the flume; a second-order
paddle's should follow the bound one.

    python studies/second_order_study.py    # writes docs/validation/second_order_study.json + .png

Page: docs/validation/sea_states.md (its data and figure: docs/validation/second_order_study.json,
.png).
Regenerate (from the project root): ``python studies/second_order_study.py``.
"""

from __future__ import annotations

import json
import sys

import numpy as np
from study_io import PAGES   # (this folder: the scripts run from it)

H, T, DEPTH, DX = (0.04, 0.04), (1.6, 1.2), 0.3, 0.03
TG = T[0] * T[1] / (T[0] - T[1])
XS = [round(1.0 + 0.5 * i, 2) for i in range(9)]
END = 30.0


def case(order: int):
    from coastsph.case.load import validate_case
    return validate_case({
        "name": f"bichromatic_order{order}", "spacing": DX, "end_time": END,
        "flume": {"length": 9.0, "height": 0.6}, "water": {"level": DEPTH},
        "wavemaker": {"type": "piston", "wave": "bichromatic", "heights": list(H),
                      "periods": list(T), "ramp_periods": 2.0, "order": order},
        "damping": [{"x0": 6.0, "x1": 9.0, "rate": 15.0}],
        "probes": [{"type": "surface", "name": f"G{i}", "x": x} for i, x in enumerate(XS)],
        "output": {"probes": {"every": 0.02}}})


def harmonics(t, eta, t0: float, periods: int):
    """Complex amplitudes of eta at n / TG, n = 0 ... 12, over ``periods`` group periods from
    t0 (a DFT over whole periods of the group)."""
    w = (t >= t0) & (t < t0 + periods * TG)
    tt, e = t[w], eta[w]
    n = np.arange(13)
    basis = np.exp(-2j * np.pi * np.outer(tt, n) / TG)
    amp = 2.0 * (basis * e[:, None]).mean(axis=0)
    amp[0] /= 2.0
    return amp


def bound_series(x, t, maker):
    """The theory's second-order (bound) elevation at distance x (m) from the paddle."""
    from coastsph.waves.second_order import second_order_series
    from coastsph.waves.theory import wavenumber
    p = maker.second
    k = np.asarray(wavenumber(p.omegas, DEPTH))
    return second_order_series(t, p.omegas, p.amps, p.phases - k * x, p._mats, rows=(0,))[0]


def main() -> int:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from coastsph.app.runner import run_case
    from coastsph.wavemakers.bichromatic import BichromaticPaddle
    from coastsph.wavemakers.placement import paddle_x
    from coastsph.waves.theory import wavenumber

    theory = BichromaticPaddle(H, T, DEPTH, order=2)
    f = np.arange(13) / TG
    i_low, i_sum = 1, 7                               # f2 - f1 and f1 + f2 (n = 1 and 7)
    w0 = 2 * np.pi * (1 / T[0] + 1 / T[1]) / 2
    k0 = float(wavenumber(w0, DEPTH))
    cg = 0.5 * (1 + 2 * k0 * DEPTH / np.sinh(2 * k0 * DEPTH)) * w0 / k0
    res = {"group": {"H": H, "T": T, "h": DEPTH, "spacing": DX, "Tg": TG, "gauges_x": XS},
           "f_low": float(f[i_low]), "f_sum": float(f[i_sum])}
    series = {}
    for order in (1, 2):
        c = case(order)
        xp = paddle_x(c)
        r = run_case(c)
        ds = r.probes.dataset()
        t, e = ds.time.values, ds["eta"].values
        rows = []
        for g, x in enumerate(XS):
            d = x - xp
            t0 = 2 * max(T) * 2.0 + d / cg + TG                # after the ramp and the front
            periods = int((END - t0) // TG)
            a = harmonics(t, e[:, g] - e[t < 1.0, g].mean(), t0, periods)
            tb = np.arange(t0, t0 + periods * TG, 0.02)
            b = harmonics(tb, bound_series(d, tb, theory), t0, periods)
            rows.append({"x": x, "distance": d, "periods": periods,
                         "low": abs(a[i_low]), "low_bound": abs(b[i_low]),
                         "sum": abs(a[i_sum]), "sum_bound": abs(b[i_sum]),
                         "f1": abs(a[3]), "f2": abs(a[4])})
        res[f"order{order}"] = rows
        series[order] = rows
    for order in (1, 2):
        rows = series[order]
        lo = np.array([r["low"] for r in rows])
        lb = np.array([r["low_bound"] for r in rows])
        su = np.array([r["sum"] for r in rows])
        sb = np.array([r["sum_bound"] for r in rows])
        res[f"order{order}_summary"] = {
            "low_over_bound_mean": float(np.mean(lo / lb)),
            "low_over_bound_range": [float(np.min(lo / lb)), float(np.max(lo / lb))],
            "low_rms_error_over_bound": float(np.sqrt(np.mean((lo - lb) ** 2)) / np.mean(lb)),
            "sum_over_bound_mean": float(np.mean(su / sb)),
            "sum_rms_error_over_bound": float(np.sqrt(np.mean((su - sb) ** 2)) / np.mean(sb))}
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.6))
    for order, style in ((1, "o--"), (2, "s-")):
        rows = series[order]
        xs = [r["distance"] for r in rows]
        ax[0].plot(xs, [1e3 * r["low"] for r in rows], style, label=f"SPH, order {order}")
        ax[1].plot(xs, [1e3 * r["sum"] for r in rows], style, label=f"SPH, order {order}")
    xs = [r["distance"] for r in series[2]]
    ax[0].plot(xs, [1e3 * r["low_bound"] for r in series[2]], "k-", lw=2, label="bound (theory)")
    ax[1].plot(xs, [1e3 * r["sum_bound"] for r in series[2]], "k-", lw=2, label="bound (theory)")
    ax[0].set_title(f"long wave, f2 - f1 = {f[i_low]:.3f} Hz")
    ax[1].set_title(f"sum wave, f1 + f2 = {f[i_sum]:.3f} Hz")
    for a in ax:
        a.set_xlabel("distance from the paddle (m)")
        a.set_ylabel("amplitude (mm)")
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(PAGES / "second_order_study.png", dpi=110)
    (PAGES / "second_order_study.json").write_text(json.dumps(res, indent=1))
    print(json.dumps({k: v for k, v in res.items() if k.endswith("summary")}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
