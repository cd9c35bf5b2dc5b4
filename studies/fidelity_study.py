"""How the kernel support h/Delta decides whether a wave keeps its height (docs/validation/fidelity.md).

Each run changes only ``physics.h_factor`` (and the spacing for a resolution pair); every other
key keeps its default (the paper's set: MLS, XSPH 0.5, SPS, laminar viscosity), except that the
density filter runs every FILTER_INTERVAL seconds of simulated time (``physics.filter_interval``)
instead of every 30 steps, so that a change of h or of the spacing, which changes dt, does not
change how often the filter acts.

Studies (each writes one JSON line per run to ``<out>/<study>.jsonl``, and skips runs already
there, so an interrupted study continues):

- ``solitary``: a solitary wave H/h0 = 0.35 or 0.1 (h0 = 0.2 m) made by the paddle of Eq. 17-18 in
  a flat 10.5 m flume: the crest at 10, 20, 30 and 40 h0 from the paddle over H0, the crest speed
  between 10 and 40 h0 against theory, the volume above the still water in the crest window and
  behind it (the trailing tail) at the time the crest passes 30 h0, and the particle-scale part
  of the kinetic energy then.
- ``regular``: regular waves kh = 1.0 (T = 1.2 s in h = 0.3 m), H/h = 0.1, first order, with a
  damping zone: the mean zero-crossing height over the last six whole periods at 1, 3 and 5
  wavelengths from the paddle.
- ``still``: a still-water tank 1 m x 0.3 m for 2 s: the largest fluid speed at the end (the
  floor instability that made 1.3 fail), at Delta = 0.0125 m.
- ``dambreak``: the built-in dam break at Delta = 0.02 m to 1 s: the surge front against
  Koshizuka & Oka (rms of x/L over the record) and the wall time per simulated second.

    python studies/fidelity_study.py solitary --h 1.3 1.4 1.7 2.0 2.5 --res 10
    python studies/fidelity_study.py report            # the tables of fidelity.md

Page: docs/validation/fidelity.md (rows in docs/validation/fidelity_data/).
Regenerate (from the project root): ``python studies/fidelity_study.py <study> ..., then python
studies/fidelity_study.py report``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np
from study_io import ROOT   # (this folder: the scripts run from it)

OUT = ROOT / "runs" / "fidelity"
FILTER_INTERVAL = 0.0075   # s: 30 steps of the h = 1.4 Delta run at Delta = h0/10 (dt about 2.5e-4 s)
H0_DEPTH = 0.2             # m, solitary-wave depth
G = 9.81


EXTRA_SETS: list = []      # --set overrides applied to every case of a study (e.g. shifting)


def _overrides(sets=()) -> tuple:
    """The overrides of one run: its own, then the study's ``--set`` ones (every case of a
    study, built from a dict or a built-in case, takes them from here)."""
    return (*sets, *EXTRA_SETS)


def _case(data: dict, sets=()):
    from coastsph.case.load import apply_override, validate_case
    for s in _overrides(sets):
        apply_override(data, s)
    return validate_case(data)


LAYERS = {"mode": "3"}      # boundary layers: "3" (the default) or "auto" (enough for the kernel)


def layers_for(h: float) -> int:
    """Boundary layers for the whole kernel support of the first fluid row: the row sits Delta/2
    in front of the wall and layer k at (k + 1/2) Delta behind it, (k + 1) Delta from the row, so
    a support 2h reaches ceil(2 h / Delta - 1) layers (3 for h up to 2 Delta, 4 for 2.5 Delta)."""
    return 3 if LAYERS["mode"] == "3" else max(3, math.ceil(2.0 * h - 1.0 - 1e-9))


def _physics(h: float) -> dict:
    """h and the boundary layers; the filter's interval too, except under ``--set
    physics.preset=paper`` (whose filter acts every 30 steps, as the paper's)."""
    out = {"h_factor": h, "boundary_layers": layers_for(h)}
    if not any(s.replace(" ", "").startswith("physics.preset=") for s in EXTRA_SETS):
        out["filter_interval"] = FILTER_INTERVAL
    return out


# ---------------------------------------------------------------------------- solitary
INITIAL_CREST = 8.0        # depths: where the ``initial`` study places the crest at t = 0


def solitary_case(h: float, res: int, ratio: float, start: str = "paddle"):
    """The flat-bed solitary-wave case; ``start``: "paddle" (Eq. 17-18 piston at x = 0) or
    "initial" (the exact wave placed with its crest at INITIAL_CREST depths at t = 0, no
    paddle).  Returns the case, the time the crest is (or would be) at x = 0, and Eq. 16's C."""
    from types import SimpleNamespace
    from coastsph.wavemakers import SolitaryPiston
    from coastsph.wavemakers.solitary import ExactSolitaryPiston
    H = ratio * H0_DEPTH
    dx = H0_DEPTH / res
    c = math.sqrt(G * (H0_DEPTH + H))
    gauges = [{"type": "surface", "name": f"G{k}", "x": k * H0_DEPTH} for k in (10, 20, 30, 40)]
    data = {"name": f"sol_r{ratio}_h{h}_n{res}", "spacing": dx,
            "flume": {"length": 10.5, "height": 0.5}, "water": {"level": H0_DEPTH},
            "physics": _physics(h), "probes": gauges,
            "output": {"probes": {"every": 0.005}, "vtk": {}, "images": {},
                       "checkpoint": {}}}
    if start in ("paddle", "eq17-18", "exact"):
        data["wavemaker"] = {"type": "piston", "wave": "solitary", "height": H}
        if start != "paddle":
            data["wavemaker"]["motion"] = start
        case = _case(data)
        sp = (ExactSolitaryPiston if case.wavemaker.motion == "exact" else SolitaryPiston)(
            H, H0_DEPTH)
    else:
        from coastsph.waves.solitary_exact import solve
        c_exact = solve(H, H0_DEPTH, G).celerity
        sp = SimpleNamespace(crest_time=-INITIAL_CREST * H0_DEPTH / c_exact)
        data["initial_wave"] = {"height": H, "x": INITIAL_CREST * H0_DEPTH}
    data["end_time"] = round(sp.crest_time + (40 * H0_DEPTH + 0.6) / c, 3)
    return _case(data), sp, c


def _profile(ctx, x0: float, x1: float, dx: float, level: float):
    """(x, eta) of the free surface between x0 and x1 every dx (m)."""
    from coastsph.probes import surface_elevation
    xs = np.arange(x0, x1, dx)
    e = np.array([surface_elevation(ctx, x, 0.0, 0.5) for x in xs]) - level
    return xs, e


def _particle_scale_ke(ctx):
    """Kinetic energy of the fluid (J/m) and the part of it at the particle scale: 1/2 m |u_a -
    <u>_a|^2 with <u>_a the kernel (Shepard) average of the fluid velocity at particle a."""
    from coastsph.sph.particles import FLUID
    m = ctx.model
    p = m.particles
    fl = p.kind == FLUID
    s = ctx.interpolate(p.x[fl], p.z[fl])
    ub = s[:, 2] / s[:, 0]
    wb = s[:, 3] / s[:, 0]
    mass = p.mass[fl]
    ke = 0.5 * float(np.sum(mass * (p.u[fl] ** 2 + p.w[fl] ** 2)))
    noise = 0.5 * float(np.sum(mass * ((p.u[fl] - ub) ** 2 + (p.w[fl] - wb) ** 2)))
    return ke, noise


def run_solitary(h: float, res: int, ratio: float, start: str = "paddle") -> dict:
    from coastsph.case.build import build
    from coastsph.probes import ProbeContext, ProbeRecorder, make_probes
    from coastsph.simulation.schedules import SpecifiedTimes, TimeInterval
    from coastsph.simulation.loop import Simulation
    case, sp, c_th = solitary_case(h, res, ratio, start)
    H = ratio * H0_DEPTH
    built = build(case)
    model = built.model
    rec = ProbeRecorder(make_probes(built), built)
    sim = Simulation(model, stop_time=case.end_time)
    sim.add_callback(rec, TimeInterval(0.005), "probes")
    # the profile and energies when the crest passes 30 h0 (theory's time, corrected below)
    t30 = sp.crest_time + 30 * H0_DEPTH / c_th
    snap = {}

    def grab(s):
        ctx = ProbeContext(s.model, built.geometry)
        xs, e = _profile(ctx, 1.0, 10.3, 0.5 * case.spacing, built.geometry.represented_level)
        snap.update(t=s.model.time, x=xs, eta=e, ke=_particle_scale_ke(ctx))

    sim.add_callback(grab, SpecifiedTimes([round(t30, 4)]), "profile")
    t0 = time.perf_counter()
    sim.run()
    wall = time.perf_counter() - t0
    ds = rec.dataset()
    eta = ds["eta"].values
    t = ds.time.values
    crests, tcrest = [], []
    for j in range(eta.shape[1]):
        k = int(np.nanargmax(eta[:, j]))
        # the crest time to a fraction of a sample: a parabola through the three samples
        if 0 < k < t.size - 1:
            y0, y1, y2 = eta[k - 1, j], eta[k, j], eta[k + 1, j]
            den = y0 - 2 * y1 + y2
            off = 0.5 * (y0 - y2) / den if den != 0 else 0.0
        else:
            off = 0.0
        crests.append(float(eta[k, j]) / H)
        tcrest.append(float(t[k] + off * (t[1] - t[0])))
    speed = 30 * H0_DEPTH / (tcrest[3] - tcrest[0])
    # volumes at the profile time: the crest window (the theoretical sech^2 holds 99.9 % of its
    # volume within 3.8/n of the crest) and the tail behind it
    xs, e = snap["x"], snap["eta"]
    n = math.sqrt(3 * H / (4 * H0_DEPTH ** 2 * (H0_DEPTH + H)))
    xc = float(xs[np.argmax(e)])
    win = (xs > xc - 3.8 / n) & (xs < xc + 3.8 / n)
    dxp = xs[1] - xs[0]
    v_theory = 4.0 * H0_DEPTH ** 2 * math.sqrt(H / (3.0 * H0_DEPTH))     # int H sech^2 = 2H/n
    v_crest = float(e[win].sum() * dxp)
    tail = (xs > 1.5) & (xs <= xc - 3.8 / n)
    v_tail = float(e[tail].sum() * dxp)
    tail_rms = float(np.sqrt(np.mean(e[tail] ** 2))) / H if tail.any() else math.nan
    ke, noise = snap["ke"]
    steps = model.iteration
    from coastsph.waves.solitary_exact import solve
    wave = solve(H, H0_DEPTH, G)
    sgrid = np.linspace(-wave.half_length, wave.half_length, 20001)
    v_exact = float(np.sum(wave.elevation(sgrid)) * (sgrid[1] - sgrid[0]))
    motion = getattr(case.wavemaker, "motion", None) if case.wavemaker is not None else None
    return {"study": "initial" if start == "initial" else "solitary", "h": h, "res": res,
            "motion": motion, "sets": list(EXTRA_SETS), "volume_exact": v_crest / v_exact,
            "ratio": ratio, "dx": case.spacing,
            "crest": crests, "crest_times": tcrest, "speed": speed, "speed_theory": c_th,
            "volume_crest": v_crest / v_theory, "volume_tail": v_tail / v_theory,
            "tail_rms": tail_rms, "ke": ke, "ke_particle_scale": noise / ke if ke > 0 else math.nan,
            "t_profile": snap["t"], "profile_x": xs[::4].round(4).tolist(),
            "profile_eta": e[::4].round(6).tolist(), "particles": model.n, "steps": steps,
            "sim_time": case.end_time, "wall_s": wall, "wall_per_sim_s": wall / case.end_time,
            "mean_dt": case.end_time / steps}


# ---------------------------------------------------------------------------- regular
def regular_case(h: float, res: int):
    from coastsph.waves import wavelength
    depth, T, H = 0.3, 1.2, 0.03
    L = wavelength(T, depth)
    dx = depth / res
    gauges = [{"type": "surface", "name": f"L{k}", "x": round(k * L, 4)} for k in (1, 3, 5)]
    data = {"name": f"reg_h{h}_n{res}", "spacing": dx, "end_time": 20.0,
            "flume": {"length": 5 * L + 3.0, "height": 0.6}, "water": {"level": depth},
            "wavemaker": {"type": "piston", "wave": "regular", "height": H, "period": T,
                          "ramp_periods": 2, "order": 1},
            "damping": [{"x0": 5 * L + 0.4, "x1": 5 * L + 3.0, "rate": 15.0}],
            "physics": _physics(h), "probes": gauges,
            "output": {"probes": {"every": 0.02}, "vtk": {}, "images": {}, "checkpoint": {}}}
    return _case(data), L, T, H


def run_regular(h: float, res: int) -> dict:
    from coastsph.app.runner import run_case
    from coastsph.waves import zero_crossing
    case, L, T, H = regular_case(h, res)
    t0 = time.perf_counter()
    r = run_case(case)
    wall = time.perf_counter() - t0
    ds = r.probes.dataset()
    t = ds.time.values
    sel = t >= case.end_time - 6 * T
    heights, means = [], []
    for j in range(ds["eta"].shape[1]):
        e = ds["eta"].values[sel, j]
        heights.append(zero_crossing(t[sel], e).H_mean / H)
        means.append(float(np.mean(e)))
    m = r.model
    return {"study": "regular", "h": h, "res": res, "dx": case.spacing, "height": heights,
            "mean_level": means, "particles": m.n, "steps": m.iteration,
            "sim_time": case.end_time, "wall_s": wall, "wall_per_sim_s": wall / case.end_time}


# ---------------------------------------------------------------------------- still / dam break
def run_still(h: float, res: int) -> dict:
    from coastsph.app.runner import run_case
    from coastsph.sph.particles import FLUID
    dx = 0.0125
    data = {"name": f"still_h{h}", "spacing": dx, "end_time": 2.0,
            "flume": {"length": 1.0, "height": 0.4}, "water": {"level": 0.3, "settle_time": 0.0},
            "physics": _physics(h), "output": {"probes": {}, "vtk": {}, "images": {},
                                              "checkpoint": {}}}
    case = _case(data)
    t0 = time.perf_counter()
    r = run_case(case)
    wall = time.perf_counter() - t0
    p = r.model.particles
    fl = p.kind == FLUID
    speed = np.hypot(p.u[fl], p.w[fl])
    floor = fl & (p.z < 2 * dx)
    return {"study": "still", "h": h, "res": res, "dx": dx, "max_speed": float(speed.max()),
            "floor_max_speed": float(np.hypot(p.u[floor], p.w[floor]).max()),
            "wall_s": wall}


def run_dambreak(h: float, res: int) -> dict:
    """The dam break (column L = 1 m) to 1 s: the front's rms distance from Koshizuka & Oka's
    (s, m), unshifted and after the best release delay in [0, 0.1] s, as tests/physics/test_dambreak.py."""
    from coastsph import load_case
    from coastsph.app.runner import run_case
    own = [f"physics.{k}={v}" for k, v in _physics(h).items()]
    case = load_case("dambreak", _overrides([*own, "end_time=1.0",
        "output.probes={every=0.01}", "output.vtk={}", "output.images={}",
        "output.checkpoint={}"]))
    t0 = time.perf_counter()
    r = run_case(case)
    wall = time.perf_counter() - t0
    front = r.probes.series("front")
    ko = np.loadtxt(ROOT / "tests" / "data" / "dam_break" /
                    "dualsphysics_EXP_X-DamTipPosition_Koshizuka_Oka1996.txt", skiprows=2)

    def rms(delay):
        sel = (ko[:, 1] < 3.8) & (ko[:, 0] - delay > 0.0) & (ko[:, 0] - delay <= front[-1, 0])
        sim = np.interp(ko[sel, 0] - delay, front[:, 0], front[:, 1])
        return float(np.sqrt(np.mean((sim - ko[sel, 1]) ** 2)))

    shifted = min(rms(d) for d in np.linspace(0.0, 0.1, 101))
    m = r.model
    return {"study": "dambreak", "h": h, "res": res, "dx": case.spacing, "front_rms": rms(0.0),
            "front_rms_delay": shifted, "front_end": float(front[-1, 1]), "particles": m.n,
            "steps": m.iteration, "sim_time": case.end_time, "wall_s": wall,
            "wall_per_sim_s": wall / case.end_time}


RUNNERS = {"solitary": run_solitary,
           "initial": lambda h, res, ratio: run_solitary(h, res, ratio, start="initial"),
           "eq17": lambda h, res, ratio: run_solitary(h, res, ratio, start="eq17-18"),
           "regular": run_regular, "still": run_still,
           "dambreak": run_dambreak}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("study", choices=list(RUNNERS) + ["report"])
    ap.add_argument("--h", type=float, nargs="*", default=[1.3, 1.4, 1.7, 2.0, 2.5])
    ap.add_argument("--res", type=int, nargs="*", default=[10])
    ap.add_argument("--ratio", type=float, nargs="*", default=[0.35, 0.1])
    ap.add_argument("--out", type=Path, default=OUT)
    ap.add_argument("--layers", choices=["3", "auto"], default="3",
                    help="boundary layers: 3 (the default) or enough for the kernel support")
    ap.add_argument("--set", action="append", default=[], dest="sets",
                    help="a case override for every run (as coastsph --set); use its own --out")
    a = ap.parse_args(argv)
    LAYERS["mode"] = a.layers
    EXTRA_SETS[:] = a.sets
    a.out.mkdir(parents=True, exist_ok=True)
    if a.study == "report":
        report(a.out)
        return
    path = a.out / f"{a.study}.jsonl"
    done = set()
    if path.is_file():
        for ln in path.read_text().splitlines():
            d = json.loads(ln)
            done.add((d["h"], d["res"], d.get("ratio"), d.get("layers", 3)))
    for res in a.res:
        for h in a.h:
            for ratio in (a.ratio if a.study in ("solitary", "initial", "eq17") else [None]):
                if (h, res, ratio, layers_for(h)) in done:
                    continue
                t0 = time.time()
                try:
                    out = RUNNERS[a.study](h, res, ratio) if ratio is not None else \
                        RUNNERS[a.study](h, res)
                except Exception as e:          # a blow-up is a result too
                    out = {"study": a.study, "h": h, "res": res, "ratio": ratio,
                           "error": f"{type(e).__name__}: {e}"}
                out.setdefault("ratio", ratio)
                out["layers"] = layers_for(h)
                if a.sets:
                    out["sets"] = a.sets
                with open(path, "a") as fh:
                    fh.write(json.dumps(out) + "\n")
                print(f"{a.study} h={h} res={res} ratio={ratio}: {time.time() - t0:.0f} s",
                      flush=True)


def _load(out: Path, study: str) -> list[dict]:
    p = out / f"{study}.jsonl"
    return [json.loads(ln) for ln in p.read_text().splitlines()] if p.is_file() else []


def _volumes(d: dict) -> tuple[float, float]:
    """Volume above the still water (over the theoretical 4 h0^2 sqrt(H/3h0)) in the crest window
    and in the tail behind it, from the stored profile, with the surface gauge's reading of the
    undisturbed water ahead of the wave (x > crest + 3.8/n) taken as the zero: the 0.5
    volume-fraction surface sits a few millimetres off the lattice's still-water level, which
    over metres of flume is a volume of the order of the wave's own."""
    H = d["ratio"] * H0_DEPTH
    x = np.asarray(d["profile_x"])
    e = np.asarray(d["profile_eta"])
    n = math.sqrt(3 * H / (4 * H0_DEPTH ** 2 * (H0_DEPTH + H)))
    xc = float(x[np.argmax(e)])
    ahead = x > xc + 3.8 / n
    zero = float(np.median(e[ahead])) if ahead.sum() >= 5 else 0.0
    e = e - zero
    dxp = x[1] - x[0]
    v = 4.0 * H0_DEPTH ** 2 * math.sqrt(H / (3.0 * H0_DEPTH))
    win = (x > xc - 3.8 / n) & (x < xc + 3.8 / n)
    tail = (x > 1.5) & (x <= xc - 3.8 / n)
    return float(e[win].sum() * dxp) / v, float(e[tail].sum() * dxp) / v


def report(out: Path) -> None:
    """Print the Markdown tables of fidelity.md from the JSON lines."""
    rows = [dict(d, start="paddle") for d in _load(out, "solitary")] + \
        [dict(d, start="initial") for d in _load(out, "initial")]
    print("| start | H/h0 | Delta | h/Delta | layers | crest/H0 at 10, 20, 30, 40 h0 | 40/10 | "
          "speed / theory | crest volume | tail volume | tail rms/H0 | particle-scale KE | "
          "wall s per sim s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for d in sorted(rows, key=lambda d: (d["start"] != "paddle", -d["ratio"], d["res"], d["h"],
                                         d.get("layers", 3))):
        print(f"| {d['start']} ", end="")
        lay = d.get("layers", 3)
        if "error" in d:
            print(f"| {d['ratio']} | h0/{d['res']} | {d['h']} | {lay} | {d['error'][:60]} |||||||")
            continue
        c = d["crest"]
        vc, vt = _volumes(d)
        print(f"| {d['ratio']} | h0/{d['res']} | {d['h']} | {lay} | " + ", ".join(f"{v:.3f}" for v in c)
              + f" | {c[3] / c[0]:.3f} | {d['speed'] / d['speed_theory']:.3f} | "
              f"{vc:.3f} | {vt:+.3f} | {d['tail_rms']:.3f} | "
              f"{d['ke_particle_scale']:.4f} | {d['wall_per_sim_s']:.1f} |")
    rows = _load(out, "regular")
    print("\n| Delta | h/Delta | layers | H/H_target at 1, 3, 5 L | 5 L / 1 L | wall s per sim s |")
    print("|---|---|---|---|---|---|")
    for d in sorted(rows, key=lambda d: (d["res"], d["h"], d.get("layers", 3))):
        lay = d.get("layers", 3)
        if "error" in d:
            print(f"| h/{d['res']} | {d['h']} | {lay} | {d['error'][:60]} |||")
            continue
        hh = d["height"]
        print(f"| h/{d['res']} | {d['h']} | {lay} | " + ", ".join(f"{v:.3f}" for v in hh) +
              f" | {hh[2] / hh[0]:.3f} | {d['wall_per_sim_s']:.1f} |")
    rows = _load(out, "still")
    print("\n| h/Delta | layers | largest fluid speed after 2 s (m/s) | in the floor rows (m/s) |")
    print("|---|---|---|---|")
    for d in sorted(rows, key=lambda d: (d["h"], d.get("layers", 3))):
        lay = d.get("layers", 3)
        if "error" in d:
            print(f"| {d['h']} | {lay} | {d['error'][:60]} | |")
            continue
        print(f"| {d['h']} | {lay} | {d['max_speed']:.4f} | {d['floor_max_speed']:.4f} |")
    rows = _load(out, "dambreak")
    print("\n| h/Delta | layers | front rms vs Koshizuka & Oka (m), unshifted / best delay | "
          "steps to 1 s | wall s per sim s |")
    print("|---|---|---|---|---|")
    for d in sorted(rows, key=lambda d: (d["h"], d.get("layers", 3))):
        lay = d.get("layers", 3)
        if "error" in d:
            print(f"| {d['h']} | {lay} | {d['error'][:60]} | | |")
            continue
        print(f"| {d['h']} | {lay} | {d['front_rms']:.3f} / {d['front_rms_delay']:.3f} | {d['steps']} | "
              f"{d['wall_per_sim_s']:.1f} |")


if __name__ == "__main__":
    main(sys.argv[1:])
