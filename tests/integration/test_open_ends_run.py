"""A flume with an inlet and an outlet (tests/data/cases/open_flume.toml) run end to end: the
wave comes in, mass crosses both faces, the result does not depend on the thread count and a
run cut at a checkpoint resumes bit for bit although particles were made and removed."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

CMD = [sys.executable, "-m", "coastsph"]
CASE = Path(__file__).parents[1] / "data" / "cases" / "open_flume.toml"

SCRIPT = r"""
import sys, numpy as np
from coastsph import Simulation, build, load_case
m = build(load_case(sys.argv[1], ["end_time=1.2"])).model
Simulation(m, stop_time=1.2).run()
p = m.particles
np.save(sys.argv[2], np.stack([p.x, p.z, p.u, p.w, p.rho, p.kind.astype(float)]))
"""


def _final(out: Path):
    import meshio
    csv = (out / "probes.csv").read_text()
    vtus = sorted((out / "vtk").glob("particles_*.vtu"))
    m = meshio.read(vtus[-1])
    return csv, len(vtus), m.points.copy(), {k: np.asarray(v).copy() for k, v in m.point_data.items()}


@pytest.fixture(scope="module")
def straight(tmp_path_factory):
    out = tmp_path_factory.mktemp("open") / "run"
    r = subprocess.run(CMD + ["run", str(CASE), "--out", str(out), "--no-progress"],
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    return out


def test_the_wave_comes_in_and_mass_crosses_both_faces(straight):
    s = json.loads((straight / "summary.json").read_text())
    ob = s["open_boundaries"]
    assert set(ob) == {"inlet", "outlet"}
    for name in ob:
        assert ob[name]["volume_in"] > 0 and ob[name]["volume_out"] > 0, name
    assert ob["inlet"]["created"] > 0
    import pandas as pd
    d = pd.read_csv(straight / "probes.csv")
    H = 0.04
    # after the ramp (1 s) and the group's travel (0.95 m/s): the wave one spacing high has its
    # height at G1 (0.6 m in) and most of it at G2 (1.6 m in)
    for g, t0, lo in (("G1", 2.0, 0.7), ("G2", 2.8, 0.4)):
        late = d[d.time_s > t0]
        rng = late[f"{g}.eta_m"].max() - late[f"{g}.eta_m"].min()
        assert lo * H < rng < 1.3 * H, (g, rng)
    # the fluid's volume stays that of the still water, to a few particles per metre
    fluid0 = 60 * 8
    assert abs(s["fluid"] - fluid0) < 0.05 * fluid0, s["fluid"]
    assert s["buffer"] > 0
    log = (straight / "run.log").read_text()
    assert "open end 'inlet':" in log and "open end 'outlet':" in log


def test_same_result_for_one_and_two_threads_with_open_ends(tmp_path):
    res = []
    for nt in (1, 2):
        env = dict(os.environ, NUMBA_NUM_THREADS=str(nt))
        f = tmp_path / f"out{nt}.npy"
        r = subprocess.run([sys.executable, "-c", SCRIPT, str(CASE), str(f)], env=env,
                           capture_output=True, text=True, timeout=900)
        assert r.returncode == 0, r.stderr
        res.append(np.load(f))
    assert res[0].shape == res[1].shape
    assert np.array_equal(res[0], res[1])


def test_open_ends_resume_bit_for_bit(straight, tmp_path):
    out = tmp_path / "cut"
    r = subprocess.run(CMD + ["run", str(CASE), "--end-time", "1.13", "--out", str(out),
                              "--no-progress"], capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    r = subprocess.run(CMD + ["run", "--resume", str(out), "--set", "end_time=3.5",
                              "--no-progress"], capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    a, b = _final(straight), _final(out)
    assert a[0] == b[0] and a[1] == b[1]
    assert np.array_equal(a[2], b[2])
    for k in a[3]:
        assert np.array_equal(a[3][k], b[3][k]), k
    sa = json.loads((straight / "summary.json").read_text())["open_boundaries"]
    sb = json.loads((out / "summary.json").read_text())["open_boundaries"]
    assert sa == sb
