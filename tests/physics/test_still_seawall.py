"""Still water in a flume with a 1:10 slope and a trapezoidal sea wall.

What is asserted, and why not more: the gauges must read the still-water level the particles
represent within dx/2, the water behind the sea wall must stay dry, the overtopped volume must
stay zero, the force on the sea wall must match hydrostatics, and the water as a whole must stay
still - 90 % of the particles slower than 2.5 % of sqrt(g h) after 2 s under the dynamic
boundary (2.2 % measured at h = 2.0 dx) and under mDBC on stairs (1.1 %), 5 % under the coastal
default, mDBC with its rows along the faces (4.1 %: the current up the 1:2 face), the median
below 0.5 % (1.5 % under the coastal default, which measures 0.9 %).
The largest speed is only bounded at 15 % of sqrt(g h) (measured 11 % with the default
h = 2.0 dx, 6 % with 1.4 dx; 11 % of the particles exceed 2 %): next to the 1:2 seaward face the dynamic boundary particles and the
symmetric pressure gradient (Eq. 5) drive a persistent spurious current of 0.05-0.3 m/s in a thin
layer along the face (measured and discussed in docs/model.md; the same happens with
a staircase lattice wall, with density diffusion, and at dx = 0.01 m).  It is printed with -s.
"""

from pathlib import Path

import numpy as np
import pytest

from coastsph import load_case
from coastsph.sph.particles import FLUID
from coastsph.app.runner import run_case

CASE = Path(__file__).parents[1] / "data" / "cases" / "still_seawall.toml"


#: the walls run: the coastal default (mDBC, layers along the faces), mDBC with the faces rounded
#: to the lattice, and the dynamic boundary (the paper preset's walls); each with its bounds on
#: the 90th percentile and the median of the speed after 2 s, in sqrt(g h) (measured: 4.1 % and
#: 0.9 %, 1.1 % and 0.1 %, 2.2 % and under 0.5 %)
WALLS = {"coastal": ([], 0.05, 0.015), "stairs": (['physics.boundary_layout="stairs"'], 0.025, 0.005),
         "dbc": (['physics.boundary="dbc"'], 0.025, 0.005)}


@pytest.fixture(scope="module", params=list(WALLS))
def still(request):
    case = load_case(CASE, ["output.vtk={}", "output.images={}", *WALLS[request.param][0]])
    res = run_case(case)
    res.walls = request.param
    return res


def test_water_stays_still(still):
    m = still.model
    p = m.particles
    fl = p.kind == FLUID
    speed = np.hypot(p.u[fl], p.w[fl])
    c = np.sqrt(9.81 * still.built.depth)
    q90 = float(np.percentile(speed, 90))
    print(f"\nstill seawall after {m.time:.2f} s: max {speed.max():.4f} m/s, 90% {q90:.4f} m/s, "
          f"median {np.median(speed):.5f} m/s, {np.mean(speed > 0.02 * c):.1%} above 2% of "
          f"sqrt(gh) = {0.02 * c:.4f} m/s")
    assert m.time == pytest.approx(2.0)
    # the dynamic boundary: 2.2 % of sqrt(gh) at h = 2.0 dx (under 2 % at 1.4 dx); mDBC with its
    # rows along the 1:2 face (the coastal default) drives a current up the face, 4.1 %, which
    # the stairs layout removes, 1.1 % (docs/validation.md, the coastal preset's shortfalls)
    assert q90 < WALLS[still.walls][1] * c
    assert np.median(speed) < WALLS[still.walls][2] * c
    # the spurious current along the 1:2 face is stronger with the wider default kernel: 11 % of
    # sqrt(gh) (0.18 m/s) at h = 2.0 dx against 6 % at 1.4 dx, the walls' shortfall that modified
    # dynamic boundaries are to remove
    assert speed.max() < 0.15 * c


def test_gauges_read_the_level(still):
    ds = still.probes.dataset()
    lv = still.built.geometry.represented_level
    dx = still.built.case.spacing
    elev = ds["elevation"].values
    print("\nrepresented level", lv, "gauges (first, last):", elev[0], elev[-1])
    assert np.all(np.abs(elev - lv) < dx / 2)
    assert np.all(ds["depth"].values == 0.0)              # land behind the wall stays dry
    assert np.all(np.abs(ds["overtopped_volume"].values) < 1e-12)


def test_force_on_seawall_is_hydrostatic(still):
    """Seaward face 1:2 from the toe at z = 0.08 m: Fx = rho g d^2/2, Fz = -rho g d^2 (the water
    over the face), d = level - 0.08 m; within 10 % once settled (last second's mean)."""
    ds = still.probes.dataset()
    d = still.built.geometry.represented_level - 0.08
    fx_ref, fz_ref = 1000 * 9.81 * d * d / 2, -1000 * 9.81 * d * d
    late = ds.time.values >= 1.0
    fx = float(ds["fx"].values[late].mean())
    fz = float(ds["fz"].values[late].mean())
    print(f"\nseawall force: fx {fx:.1f} (hydrostatic {fx_ref:.1f}), fz {fz:.1f} ({fz_ref:.1f}) N/m")
    assert fx == pytest.approx(fx_ref, rel=0.10)
    assert fz == pytest.approx(fz_ref, rel=0.10)


def test_overturning_moment_is_hydrostatic(still):
    """The moment about the wall's heel: the hydrostatic pressure rho g (level - z) integrated
    along the wetted outline of the wall's polygon (geometry, not particles), within 10 %."""
    from coastsph.probes.structures import heel, overturning_moment, wetted_outline
    ds = still.probes.dataset()
    probe = next(c for c in still.built.case.probes if c.type == "force")
    name, wall = probe.name, probe.structure
    lv = still.built.geometry.represented_level
    pts, nrm, lens = wetted_outline(still.built, wall)
    wet = pts[:, 1] < lv
    p = 1000 * 9.81 * (lv - pts[wet, 1]) * lens[wet]
    x0, z0 = heel(still.built, wall)
    ref = overturning_moment(pts[wet, 0], pts[wet, 1], -p * nrm[wet, 0], -p * nrm[wet, 1], x0, z0)
    late = ds.time.values >= 1.0
    got = float(ds["moment"].sel(force_probe=name).values[late].mean())
    print(f"\nseawall moment about ({x0:.3f}, {z0:.3f}): {got:.1f} (hydrostatic {ref:.1f}) N m/m")
    assert ref < 0          # the water over the seaward face holds the wall down
    assert got == pytest.approx(ref, rel=0.10)


def test_pressure_probe_is_hydrostatic(still):
    ds = still.probes.dataset()
    lv = still.built.geometry.represented_level
    p = ds["pressure"].sel(pressure_probe="P_bed").values
    ref = 1000 * 9.81 * (lv - 0.05)
    # the mean is hydrostatic; a slow sloshing/acoustic oscillation of +-4 % remains
    assert abs(p.mean() - ref) < 0.02 * ref
    assert np.all(np.abs(p - ref) < 0.06 * ref)
