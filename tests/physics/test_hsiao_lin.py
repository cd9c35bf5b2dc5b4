"""Hsiao & Lin (2010) case 1 at the built-in coarse resolution (``slow``: about 4 min on
2 cores, run with ``pytest -m slow``).

The solitary wave is run to just after it has passed WG10 (x = 12.644 m, on the 1:20 slope
0.96 m before the sea wall's toe).  Asserted: the highest crest at WG10 is within 15 % of the
measured one (0.0864 m in the data file the case names), and the crest arrives at WG10 after WG1
at the measured interval within 0.3 s (the clock is aligned at WG1, as validate does).

Not reached at this resolution, so marked as a strict expected failure (it fails the suite the
day it passes, so the mark must then go): with the default numerics (h = 2.0 spacings) at 0.02 m
the wave arrives at WG1 at its measured height (0.073 against 0.071 m), but the crest at WG10,
where it shoals and starts to break, is 0.063 m, 0.73 of the measured 0.0864 m (2026-12-15).
At 0.01 m it is 0.0886 m, 1.03 of the measured (docs/validation/hsiao_lin_2010_case1_dx0.01);
at 1.4 spacings it was 0.43 at 0.02 m (docs/validation/damping.md).
"""

import numpy as np
import pytest

from coastsph import load_case
from coastsph.probes.base import read_measurements
from coastsph.app.runner import run_case


@pytest.mark.slow
@pytest.mark.xfail(strict=True, raises=AssertionError,
                   reason="crest at WG10 is 0.73 of the measured one at dx = 0.02 m "
                          "(1.03 at 0.01 m; docs/validation/fidelity.md)")
def test_wg10_crest_height_within_15_percent():
    case = load_case("hsiao_lin_2010_case1", ["end_time=9.3", "output.vtk={}", "output.images={}",
                                              "output.checkpoint={}"])
    probes = {p.name: p for p in case.probes}
    case = case.model_copy(update={"probes": [probes["WG1"], probes["WG10"]]})
    rec = run_case(case).probes
    crest = {}
    for name in ("WG1", "WG10"):
        s = rec.series(name, "eta")
        d = read_measurements(probes[name].data)
        k, j = int(np.argmax(s[:, 1])), int(np.argmax(d[:, 1]))
        crest[name] = (s[k, 1], s[k, 0], d[j, 1], d[j, 0])
    h, t, hm, tm = crest["WG10"]
    print(f"\nWG10 crest {h:.4f} m (measured {hm:.4f} m, ratio {h / hm:.2f}); WG1 crest "
          f"{crest['WG1'][0]:.4f} m (measured {crest['WG1'][2]:.4f} m)")
    assert abs(h / hm - 1.0) <= 0.15
    travel, travel_m = t - crest["WG1"][1], tm - crest["WG1"][3]
    assert travel == pytest.approx(travel_m, abs=0.3)
