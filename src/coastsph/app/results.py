"""The summary at the end of every run: per probe what an engineer reads first (a gauge's
largest elevation and wave height, a section's overtopped volume and discharge, a structure's
peak force total and above the still-water load), on the console and in ``summary.json``
under ``results``.

Each probe type computes its own (``Probe.results`` and ``Probe.result_units`` in
:mod:`coastsph.probes`), over one :class:`~coastsph.probes.base.Record`:

- the record: from when the waves reach the structure (the wave maker's start and ramp plus the
  peak period's group travel, :func:`coastsph.app.report.record_window`, or ``design.start``)
  to the end of the run; the whole run for a solitary wave, a paddle file or no wave maker;
- the still water: before the fastest wave, sqrt(g (h + H)) over the paddle's depth and the wave
  height (less a solitary wave's front), can have come from the paddle to the first structure
  (the first sample only without a wave maker);
- one particle's volume: spacing^2 per metre width, the smallest volume a section can count.
"""

from __future__ import annotations

import math

import numpy as np

from ..probes import PROBE_TYPES
from ..probes.base import Record


def structure_x(case) -> float:
    """x (m) of the seaward end of the first structure (the flume's end without one)."""
    if not case.structures:
        return case.flume.length
    s = case.structures[0]
    return float(min(p[0] for p in s.points)) if s.type == "polygon" else float(s.toe)


def still_end(case) -> float:
    """The time (s) before which the water at the structures is still: the wave maker's start
    plus the travel of the fastest wave it makes, sqrt(g (h + H)) over the depth h at the paddle
    and the wave height H, to the first structure, less for a solitary wave the time its front
    (down to 1e-3 H, :func:`coastsph.case.initial_wave.extent`) runs ahead of its crest; 0
    without a wave maker or with a wave already in the flume."""
    wm = case.wavemaker
    if wm is None or case.initial_wave is not None or case.water.level is None:
        return 0.0
    from ..config.bed import bed_z
    from ..case.advice import wave_height
    depth = case.water.level - float(bed_z(case, np.array([wm.x or 0.0]))[0])
    if depth <= 0:
        return float(wm.start_time)
    H = (wave_height(case) or (0.0, ""))[0]
    c = math.sqrt(case.physics.gravity * (depth + H))
    ahead = 0.0
    if wm.wave == "solitary" and H > 0:
        from ..case.initial_wave import extent
        ahead = extent(H, depth)
    return float(wm.start_time) + max(structure_x(case) - ahead, 0.0) / c


def record_of(case, ds) -> tuple[Record, str]:
    """The record of a run's probes dataset and a phrase saying how its start was chosen."""
    from .report import record_window
    t = ds.time.values.astype(float)
    if t.size == 0:
        return Record(0.0, 0.0, 0.0, case.spacing ** 2), "no samples"
    t0, t1, how = record_window(case, t)
    if t0 >= t1:
        t0, how = float(t[0]), "the whole run: it ends before the waves reach the structure"
    return Record(t0, t1, still_end(case), case.spacing ** 2), how


def run_results(case, ds) -> dict:
    """{probe type: {probe name: {quantity: value}}} of a run's probes dataset, with the record
    under ``"record"``."""
    rec, how = record_of(case, ds)
    out: dict = {"record": {"start_s": rec.t0, "end_s": rec.t1, "how": how,
                            "still_water_until_s": rec.still_end}}
    if ds.time.size < 2:
        return out
    for cls in PROBE_TYPES:
        r = cls.results(ds, rec)
        if r:
            out[cls.key()] = r
    return out


def _fmt(v, unit: str) -> str:
    if isinstance(v, (int, np.integer)) and not unit:
        return f"{v}"
    if not isinstance(v, (int, float)) or not math.isfinite(v):
        return "-"
    if unit == "s":
        return f"{v:.2f} s"
    if unit in ("N/m", "Pa"):
        return f"{v:.1f} {unit}"
    if unit == "m^3/m":
        return f"{v:.3g} {unit}"
    if unit == "l/s per m":
        return f"{v:.3g} {unit}"
    return f"{v:.4f} {unit}".strip()


def result_lines(results: dict) -> list[str]:
    """The console lines of :func:`run_results`: one per probe, its quantities in the order its
    type declares them."""
    from ..probes import REGISTRY
    lines = []
    rec = results.get("record")
    if rec:
        lines.append(f"record {rec['start_s']:.2f}-{rec['end_s']:.2f} s; start: {rec['how']}")
    for key, per in results.items():
        cls = REGISTRY.get(key)
        if cls is None:
            continue
        for name, row in per.items():
            parts = [f"{label} {_fmt(row[q], unit)}" for q, (unit, label) in
                     cls.result_units.items() if q in row]
            lines.append(f"{name} ({key}): " + ", ".join(parts))
    return lines
