"""Fluid that legitimately leaves the domain is removed and counted, not a crash."""

import numpy as np
import pytest

from coastsph import Simulation, load_case
from coastsph.simulation.loop import BlowUpError
from coastsph.sph.particles import FLUID


def test_escaping_fluid_is_removed_and_counted(dambreak_model):
    m = dambreak_model(0.05, "end_time=0.01")
    sim = Simulation(m, stop_time=0.01)
    n_fluid = m.particles.count(FLUID)
    i = int(np.nonzero(m.particles.kind == FLUID)[0][-1])
    m.particles.z[i] = m.domain.zmax + 0.1   # a splash over the top
    m.particles.w[i] = 3.0
    sim.run()
    assert m.removed == 1 and m.particles.count(FLUID) == n_fluid - 1


def test_unphysically_fast_escape_is_a_blow_up(dambreak_model):
    m = dambreak_model(0.05, "end_time=0.01")
    sim = Simulation(m, stop_time=0.01)
    i = int(np.nonzero(m.particles.kind == FLUID)[0][-1])
    m.particles.x[i] = m.domain.xmax + 0.1
    m.particles.u[i] = 10 * m.c0
    with pytest.raises(BlowUpError, match="left the domain"):
        sim.run()


@pytest.fixture
def expanded(dambreak_built):
    """Factory: a dam break (case, model, i) whose fluid particle i has expanded to 0.45 rho0."""
    def make(*extra):
        built = dambreak_built(0.05, "end_time=0.01", *extra)
        return _expand_one(built.case, built.model)
    return make


def _expand_one(case, m):
    i = int(np.nonzero(m.particles.kind == FLUID)[0][-1])
    m.particles.rho[i] = 0.45 * m.physics.rho0     # a void opening in the flow
    return case, m, i


def test_density_outside_the_band_stops_the_run_by_default(expanded):
    case, m, i = expanded()
    with pytest.raises(BlowUpError, match="density outside the allowed band"):
        Simulation(m, stop_time=0.01).run()


def test_density_removal_removes_counts_and_logs_the_particle(expanded):
    case, m, i = expanded()
    n_fluid = m.particles.count(FLUID)
    x_i = float(m.particles.x[i])
    sim = Simulation(m, stop_time=0.01, remove_density=(700.0, 1300.0), remove_density_limit=5)
    sim.run()
    assert m.removed == 1 and m.removed_density == 1 and m.particles.count(FLUID) == n_fluid - 1
    step, t, k, x, z, rho = m.density_removals[0]
    assert (step, k) == (0, 1) and x == x_i and rho == pytest.approx(450.0)
    assert np.all((m.particles.rho[m.particles.kind == FLUID] > 700.0))


def test_more_removals_than_the_limit_are_a_blow_up(expanded):
    case, m, i = expanded()
    m.particles.rho[i - 1] = 1400.0
    sim = Simulation(m, stop_time=0.01, remove_density=(700.0, 1300.0), remove_density_limit=1)
    with pytest.raises(BlowUpError, match="2 fluid particles left the density range 700-1300"):
        sim.run()
    assert m.removed == 0      # nothing half-done: the state is as it was


def test_case_key_turns_removal_on_in_a_run_and_it_is_logged(tmp_path, dambreak_built):
    import json
    from coastsph.app.runner import run_case
    built = dambreak_built(0.05, "end_time=0.01", "time.remove_density_outside=[700.0, 1300.0]")
    case, m, i = _expand_one(built.case, built.model)
    run_case(case, tmp_path / "run", built=built, vtk=False)
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["removed_for_density"] == 1 and summary["stop_reason"] == "stop_time"
    assert [r[:3] for r in summary["density_removals"]] == [[0, 0.0, 1]]
    assert "removed 1 fluid particle(s) for density at step 0" in (tmp_path / "run" / "run.log").read_text()


def test_an_inverted_removal_band_is_a_config_error():
    with pytest.raises(ValueError, match="remove_density_outside"):
        load_case("dambreak", ["time.remove_density_outside=[1300.0, 700.0]"])
