"""Particles as a structure of arrays."""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

FLUID = 0
FIXED = 1
MOVING = 2
BUFFER = 3   # an open boundary's buffer particle (coastsph.sph.openbc): moved and set by theory
KIND_NAMES = {FLUID: "fluid", FIXED: "fixed boundary", MOVING: "moving boundary",
              BUFFER: "open-boundary buffer"}


@dataclass
class Particles:
    """Positions (m), velocities (m/s), density (kg/m^3), mass (kg per m width), kind, group.

    ``group`` names the geometry group a boundary particle belongs to (0 for fluid); moving
    groups have a motion attached in the :class:`~coastsph.sph.model.Model`.  ``xref, zref`` are the
    rest positions that motions displace.  ``gx, gz`` (m) is a boundary particle's offset to its ghost
    node across the wall (:mod:`coastsph.sph.mdbc`; zero for fluid and under the dynamic boundary).
    """

    x: np.ndarray
    z: np.ndarray
    u: np.ndarray
    w: np.ndarray
    rho: np.ndarray
    mass: np.ndarray
    kind: np.ndarray
    group: np.ndarray
    xref: np.ndarray
    zref: np.ndarray
    gx: np.ndarray
    gz: np.ndarray

    @classmethod
    def empty(cls) -> "Particles":
        f = np.zeros(0)
        return cls(f, f, f, f, f, f, np.zeros(0, np.int8), np.zeros(0, np.int32), f, f, f, f)

    @classmethod
    def new(cls, x, z, kind, group=0, rho=1000.0, mass=0.0) -> "Particles":
        x = np.ascontiguousarray(x, dtype=np.float64)
        z = np.ascontiguousarray(z, dtype=np.float64)
        n = x.shape[0]
        return cls(x, z, np.zeros(n), np.zeros(n), np.full(n, float(rho)), np.full(n, float(mass)),
                   np.full(n, kind, np.int8), np.full(n, group, np.int32), x.copy(), z.copy(),
                   np.zeros(n), np.zeros(n))

    def __len__(self) -> int:
        return self.x.shape[0]

    def arrays(self):
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def concat(self, other: "Particles") -> "Particles":
        return Particles(**{k: np.concatenate([v, getattr(other, k)]) for k, v in self.arrays().items()})

    def permute(self, order: np.ndarray) -> None:
        for k, v in self.arrays().items():
            setattr(self, k, np.ascontiguousarray(v[order]))

    def copy(self) -> "Particles":
        return Particles(**{k: v.copy() for k, v in self.arrays().items()})

    def count(self, kind: int) -> int:
        return int(np.count_nonzero(self.kind == kind))
