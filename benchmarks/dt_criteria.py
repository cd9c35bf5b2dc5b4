"""coastsph's time-step limits against DualSPHysics' form, on the dam break.

coastsph: dt = cfl min(sqrt(h / |a|max), min_a h / (c_a + max_b |h v_ab.r_ab / (r^2 + eta^2)|)),
c_a = c0 (rho_a / rho0)^((gamma - 1) / 2), and 0.125 h^2 / nu.  DualSPHysics 5 (JSph::DtVariable):
dt = CFL min(sqrt(h / |a|max), h / (max(c0, 10 |v|max) + h max_ab v_ab.r_ab / (r^2 + eta^2))),
the pair term signed (separating pairs).  The script runs the dam break to 1 s with coastsph's
dt, counts which of coastsph's limits binds, and every 100 steps evaluates both forms on the
same state (and c0 with the signed pair term alone).

    python benchmarks/dt_criteria.py --dx 0.02
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.02)
    ap.add_argument("--every", type=int, default=100)
    a = ap.parse_args(argv)
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import numpy as np
    from numba import njit
    import throughput as tp
    from coastsph.sph.neighbours import neighbour_lists
    from coastsph.sph.particles import FLUID

    @njit(cache=False)
    def pair_terms(x, z, u, w, kind, off, idx, h, eta2):
        n = x.shape[0]
        signed = np.zeros(n)
        absolute = np.zeros(n)
        for i in range(n):
            for k in range(off[i], off[i + 1]):
                b = idx[k]
                if kind[i] != FLUID and kind[b] != FLUID:
                    continue
                dx = x[i] - x[b]
                dz = z[i] - z[b]
                mu = h * ((u[i] - u[b]) * dx + (w[i] - w[b]) * dz) / (dx * dx + dz * dz + eta2)
                signed[i] = max(signed[i], mu)
                absolute[i] = max(absolute[i], abs(mu))
        return signed, absolute

    tp.NUMERICS[:] = ["default"]
    m = tp.fresh_model(tp._case(a.dx, True))
    ph = m.physics
    cfl = m.time_params.cfl
    binding = {"force": 0, "sound+viscous": 0, "diffusion": 0}
    rows = []
    g = m.grid
    while m.time < 1.0 - 1e-12:
        dt = m.stable_dt()
        dtf, dtcv, dtv = m.dt_limits
        if math.isfinite(dtf):
            lim = [cfl * dtf, cfl * dtcv, 0.125 * dtv]
            binding[list(binding)[int(np.argmin(lim))]] += 1
        if m.iteration % a.every == 1:
            p = m.particles
            fl = p.kind == FLUID
            m._sort(m.half)
            off, idx = neighbour_lists(p.x, p.z, m.cell_start, g.xmin, g.zmin, g.cell, g.ncx,
                                       g.ncz, 2.0 * m.h)
            s, ab = pair_terms(p.x, p.z, p.u, p.w, p.kind, off, idx, m.h, 0.01 * m.h * m.h)
            c = m.c0 * (p.rho[fl] / ph.rho0) ** (0.5 * (ph.gamma - 1.0))
            ours = float((m.h / (c + ab[fl])).min())
            vmax = float(np.sqrt(p.u[fl] ** 2 + p.w[fl] ** 2).max())
            dsph = m.h / (max(m.c0, 10.0 * vmax) + float(s.max()))
            c0_signed = m.h / (m.c0 + float(s[fl].max()))
            rows.append((m.time, ours, dsph, c0_signed, vmax))
        m.step(min(dt, 1.0 - m.time))
    r = np.array(rows)
    after = r[:, 0] > 0.65
    out = {"dx": a.dx, "steps": m.iteration, "c0": m.c0, "binding_limit_steps": binding,
           "dualsphysics_over_coastsph_median": float(np.median(r[:, 2] / r[:, 1])),
           "dualsphysics_over_coastsph_after_impact_median": float(np.median(r[after, 2] / r[after, 1])),
           "c0_signed_over_coastsph_median": float(np.median(r[:, 3] / r[:, 1])),
           "vmax_max": float(r[:, 4].max())}
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
