"""The cost of a run before it starts: particles, projected time steps and wall time on this
machine's threads (``coastsph run`` prints it, ``coastsph sweep --dry-run`` lists it per member).

- **Steps**: the simulated time over the time step, fixed or the adaptive one the model starts
  with, cfl h / c0 (the acoustic condition, which sets dt in a wave flume; the measured median dt
  of the built-in cases is 0.80-0.97 of it), plus 5 % for the faster water of breaking waves.
- **Wall time**: particle-steps over a throughput (particle-steps per second).  Each finished
  run of 2,000 steps and 3,000 particles or more records its throughput for its wall treatment and thread count in
  ``throughput.json`` under ``$COASTSPH_CACHE_DIR`` (default ``~/.cache/coastsph``); the
  estimate takes the median of the last ten such records, so it learns the machine it runs on.
  Without a record it uses the per-thread throughput of :data:`DEFAULT_RATE`, measured on the
  2-core development machine (an ordinary laptop-class core), times the threads.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

#: particle-steps per second per thread at h = 2 spacings without a record on this machine,
#: scaled by (2 / h_factor)^2 for another h (the neighbours per particle); measured on the
#: 2-core development machine, otherwise idle, on examples/vertical_wall_regular.toml (7,171
#: particles, 2 threads): the coastal preset 7.1e5 particle-steps/s, the dynamic boundary at
#: h = 2 spacings 7.8e5, the paper preset (h = 1.3, no shifting) 2.2e6
DEFAULT_RATE = {"mdbc": 3.5e5, "dbc": 3.9e5}
MIN_STEPS_RECORDED = 2000
MIN_PARTICLES_RECORDED = 3000      # smaller runs are dominated by per-step overheads
KEEP = 10


@dataclass
class Estimate:
    particles: int
    steps: int
    dt: float          # s
    wall_s: float      # s
    rate: float        # particle-steps per second
    threads: int
    how: str           # where the rate comes from

    def line(self) -> str:
        return (f"estimate: {self.particles} particles, about {self.steps} steps (dt {self.dt:.3g} s), "
                f"about {_duration(self.wall_s)} on {self.threads} thread(s) ({self.how})")


def _duration(s: float) -> str:
    if not math.isfinite(s):
        return "?"
    if s < 90:
        return f"{s:.0f} s"
    if s < 5400:
        return f"{s / 60:.0f} min"
    return f"{s / 3600:.1f} h"


def cache_file() -> Path:
    root = os.environ.get("COASTSPH_CACHE_DIR")
    base = Path(root) if root else Path.home() / ".cache" / "coastsph"
    return base / "throughput.json"


def _key(boundary: str, h_factor: float, threads: int) -> str:
    return f"{boundary}/h{h_factor:g}/{threads}"


def _records() -> dict:
    try:
        return json.loads(cache_file().read_text())
    except (OSError, ValueError):
        return {}


def record_rate(boundary: str, h_factor: float, threads: int, rate: float, steps: int,
                particles: int) -> None:
    """Keep a finished run's throughput (particle-steps per second) for later estimates; a run
    shorter than MIN_STEPS_RECORDED steps or smaller than MIN_PARTICLES_RECORDED particles
    (overheads dominate them) is not kept.  Never fails."""
    if steps < MIN_STEPS_RECORDED or particles < MIN_PARTICLES_RECORDED \
            or not (rate > 0 and math.isfinite(rate)):
        return
    try:
        rec = _records()
        k = _key(boundary, h_factor, threads)
        rec[k] = (rec.get(k, []) + [float(rate)])[-KEEP:]
        f = cache_file()
        f.parent.mkdir(parents=True, exist_ok=True)
        tmp = f.with_suffix(".tmp")
        tmp.write_text(json.dumps(rec))
        os.replace(tmp, f)
    except OSError:
        pass


def rate_for(boundary: str, h_factor: float, threads: int) -> tuple[float, str]:
    """(particle-steps per second, where it comes from) for a wall treatment, smoothing length
    (in spacings) and thread count."""
    import statistics
    got = _records().get(_key(boundary, h_factor, threads))
    if got:
        return float(statistics.median(got)), f"the median of {len(got)} earlier run(s) here"
    per = DEFAULT_RATE.get(boundary, DEFAULT_RATE["mdbc"]) * (2.0 / h_factor) ** 2
    return per * threads, "no run recorded here yet: the development machine's rate"


def threads_now() -> int:
    try:
        import numba
        return int(numba.get_num_threads())
    except Exception:  # pragma: no cover - numba always present
        return os.cpu_count() or 1


def estimate(built, threads: int | None = None) -> Estimate:
    """The cost of running a built case to its end time (see the module's text)."""
    case = built.case
    m = built.model
    tp = case.time
    if tp.dt_mode == "fixed":
        dt = tp.dt
        factor = 1.0
    else:
        dt = tp.cfl * m.h / m.c0
        factor = 1.05
    steps = int(math.ceil(factor * case.end_time / dt))
    th = threads or threads_now()
    rate, how = rate_for(case.physics.boundary, case.physics.h_factor, th)
    n = m.n
    return Estimate(n, steps, dt, n * steps / rate, rate, th, how)
