"""Samples every probe on one schedule; writes ``probes.csv`` as it goes and ``probes.nc``
(xarray / NetCDF) at the end of the run (and whenever ``write_netcdf`` is called)."""

from __future__ import annotations

import csv
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .base import ProbeContext


@dataclass
class ProbeRecorder:
    """Callback ``recorder(simulation)``; ``finalize`` writes the NetCDF file."""

    probes: list
    built: object
    folder: Path | None = None
    times: list = field(default_factory=list)
    rows: list = field(default_factory=list)        # one list of tuples (per probe) per sample
    removed: list = field(default_factory=list)

    def __post_init__(self):
        if self.folder is not None:
            self.folder = Path(self.folder)
            self.rewrite_csv()

    def rewrite_csv(self) -> None:
        """Write probes.csv from the samples held (after a resume: exactly those of the
        checkpoint, so rows written after it are dropped, none duplicated)."""
        tmp = self.csv_path.with_suffix(".csv.tmp")
        with open(tmp, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(self.csv_header())
            for t, row, rem in zip(self.times, self.rows, self.removed):
                w.writerow([f"{t:.9g}"] + [f"{v:.9g}" for r in row for v in r] + [str(rem)])
        os.replace(tmp, self.csv_path)

    def get_state(self) -> dict:
        return {"times": self.times, "rows": [[list(r) for r in row] for row in self.rows],
                "removed": self.removed, "probes": [p.get_state() for p in self.probes]}

    def set_state(self, st: dict) -> None:
        self.times = [float(t) for t in st["times"]]
        self.rows = [[tuple(float(v) for v in r) for r in row] for row in st["rows"]]
        self.removed = [int(v) for v in st["removed"]]
        for p, s in zip(self.probes, st["probes"]):
            p.set_state(s)
        if self.folder is not None:
            self.rewrite_csv()

    @property
    def csv_path(self) -> Path:
        return self.folder / "probes.csv"

    @property
    def nc_path(self) -> Path:
        return self.folder / "probes.nc"

    def csv_header(self) -> list[str]:
        cols = ["time_s"]
        for pr in self.probes:
            cols += [f"{pr.name}.{v.name}_{v.units}" for v in pr.variables]
        return cols + ["removed_particles"]

    def __call__(self, sim) -> None:
        m = sim.model
        ctx = ProbeContext(m, self.built.geometry)
        row = [pr.sample(ctx) for pr in self.probes]
        self.times.append(m.time)
        self.rows.append(row)
        self.removed.append(m.removed)
        if self.folder is not None:
            with open(self.csv_path, "a", newline="") as fh:
                flat = [f"{m.time:.9g}"] + [f"{v:.9g}" for r in row for v in r] + [str(m.removed)]
                csv.writer(fh).writerow(flat)
                fh.flush()

    def series(self, name: str, variable: str | None = None) -> np.ndarray:
        """(time, value) columns of one probe's variable (its first by default)."""
        k = [p.name for p in self.probes].index(name)
        pr = self.probes[k]
        j = 0 if variable is None else [v.name for v in pr.variables].index(variable)
        return np.column_stack([self.times, [r[k][j] for r in self.rows]]) if self.rows \
            else np.zeros((0, 2))

    def dataset(self):
        """The samples as an xarray Dataset: dimension ``time`` and one dimension per probe
        family (e.g. ``surface_gauge``) whose coordinate holds the probe names."""
        import xarray as xr
        from .._version import __version__
        t = np.asarray(self.times, dtype=float)
        ds = xr.Dataset(coords={"time": ("time", t, {"units": "s", "long_name": "simulated time"})})
        fams: dict = {}
        for k, pr in enumerate(self.probes):
            fams.setdefault(pr.family, []).append(k)
        for fam, idx in fams.items():
            names = [self.probes[k].name for k in idx]
            ds.coords[fam] = (fam, np.array(names, dtype=object), {"long_name": f"{fam} name"})
            for key in self.probes[idx[0]].coords:
                vals = [self.probes[k].coords[key][0] for k in idx]
                ds.coords[f"{fam}_{key}"] = (fam, np.asarray(vals, dtype=float),
                                             {"units": self.probes[idx[0]].coords[key][1]})
            for j, var in enumerate(self.probes[idx[0]].variables):
                data = np.array([[r[k][j] for k in idx] for r in self.rows], dtype=float) \
                    .reshape(len(t), len(idx))
                doc = type(self.probes[idx[0]]).__doc__ or ""
                ds[var.name] = (("time", fam), data, {"units": var.units, "long_name": var.description,
                                                      "method": " ".join(doc.split())})
        ds["removed_particles"] = ("time", np.asarray(self.removed, dtype=np.int64),
                                   {"units": "1", "long_name": "fluid particles removed after "
                                    "leaving the domain (cumulative)"})
        case = self.built.case
        ds.attrs.update({"title": f"coastsph probes: {case.name}", "source": f"coastsph "
                         f"{__version__}", "case": case.name,
                         "spacing_m": case.spacing, "Conventions": "CF-1.8"})
        return ds

    def write_netcdf(self) -> Path | None:
        if self.folder is None:
            return None
        tmp = self.nc_path.with_suffix(".nc.tmp")
        self.dataset().to_netcdf(tmp)
        os.replace(tmp, self.nc_path)
        return self.nc_path

    def finalize(self, sim) -> None:
        self.write_netcdf()
