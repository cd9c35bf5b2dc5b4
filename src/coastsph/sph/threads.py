"""How many threads coastsph runs on, and how its threads wait.

- **Thread count.**  ``coastsph --threads N ...`` or the environment variable
  ``COASTSPH_THREADS=N``; by default the cores this process may use: its CPU affinity
  (``taskset``, a batch scheduler's core binding) and any cgroup CPU quota (a container's
  ``--cpus``), not the machine's core count.
- **Waiting.**  Numba's GNU OpenMP threads spin between parallel regions; a step has about ten
  regions.  When two runs share the cores, each run's idle thread spins on a core the other run
  needs, and both collapse (to 1/13 of their solo speed on 2 cores).  Before the
  OpenMP runtime starts, coastsph sets ``GOMP_SPINCOUNT`` (how long an idle thread spins before
  it sleeps) to :data:`SPINCOUNT` unless the user set it or ``OMP_WAIT_POLICY``: long enough to
  bridge the gap between two regions of one step, short enough to give the core away when it
  is shared.  The measurements behind the choice are in docs/performance.md
  (benchmarks/sharing.py).

:func:`prepare` runs when :mod:`coastsph` is imported (before any parallel region);
:func:`configure` when the command line has read ``--threads``.
"""

from __future__ import annotations

import math
import os

ENV = "COASTSPH_THREADS"
SPINCOUNT = "3000"    # GOMP_SPINCOUNT default set by prepare() (see docs/performance.md)


def usable_cores() -> int:
    """The cores this process may run on: its affinity mask, capped by a cgroup CPU quota."""
    try:
        n = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        n = os.cpu_count() or 1
    quota = _cgroup_quota()
    if quota is not None:
        n = min(n, max(1, math.ceil(quota)))
    return max(1, n)


def _cgroup_quota() -> float | None:
    """CPUs allowed by the cgroup (v2 ``cpu.max`` or v1 ``cfs_quota_us / cfs_period_us``), or
    None where there is no limit."""
    try:
        text = open("/sys/fs/cgroup/cpu.max").read().split()
        if text and text[0] != "max":
            return int(text[0]) / int(text[1])
        return None
    except (OSError, ValueError, IndexError):
        pass
    try:
        q = int(open("/sys/fs/cgroup/cpu/cpu.cfs_quota_us").read())
        p = int(open("/sys/fs/cgroup/cpu/cpu.cfs_period_us").read())
        return q / p if q > 0 and p > 0 else None
    except (OSError, ValueError):
        return None


def requested(value: str | int | None = None) -> int | None:
    """The thread count asked for (an argument, else ``COASTSPH_THREADS``), or None.  Raises
    ValueError naming the variable for a value that is not a positive integer."""
    src = "--threads"
    if value is None:
        value = os.environ.get(ENV)
        src = ENV
        if value is None or str(value).strip() == "":
            return None
    try:
        n = int(value)
    except (TypeError, ValueError):
        raise ValueError(f"{src} = {str(value)[:40]!r}: not a whole number of threads") from None
    if n < 1:
        raise ValueError(f"{src} = {n}: must be at least 1")
    return n


def prepare() -> None:
    """Set the OpenMP wait default and Numba's pool size before Numba starts its threads
    (both are read once, when the first parallel region runs)."""
    if "GOMP_SPINCOUNT" not in os.environ and "OMP_WAIT_POLICY" not in os.environ:
        os.environ["GOMP_SPINCOUNT"] = SPINCOUNT
    if "NUMBA_NUM_THREADS" not in os.environ:
        try:
            n = requested()
        except ValueError:
            n = None        # reported by configure(), where the error can reach the user
        os.environ["NUMBA_NUM_THREADS"] = str(max(n or 0, usable_cores()))


def configure(value: str | int | None = None) -> int:
    """Set the threads of this process: ``value`` (``--threads``), else ``COASTSPH_THREADS``,
    else :func:`usable_cores`; never more than Numba's pool.  Returns the count."""
    import numba
    n = requested(value)
    if n is None:
        n = usable_cores()
    n = min(n, numba.config.NUMBA_NUM_THREADS)
    numba.set_num_threads(n)
    return n
