"""The simulation's time step: trimmed so that output times, schedule times and the end time are
hit exactly, split into two equal steps rather than a full one and a sliver, and a collapsed
step is a blow-up.  Most tests drive a stand-in model whose stable dt is set by hand; the last
runs the dam break."""

from types import SimpleNamespace

import numpy as np
import pytest

from coastsph.simulation.loop import BlowUpError
from coastsph.simulation.schedules import IterationInterval, SpecifiedTimes, TimeInterval
from coastsph.simulation.loop import Simulation


class Clock:
    """The part of a model the time loop uses: time, iteration, stable_dt() and step(dt)."""

    def __init__(self, dt=0.01, dt_min=1e-8):
        self.time, self.iteration, self.dt = 0.0, 0, dt
        self.time_params = SimpleNamespace(dt_min=dt_min, cfl=0.2)
        self.dt_limits = (dt, dt, dt)

    def stable_dt(self):
        return self.dt

    def step(self, dt):
        self.time += dt
        self.iteration += 1


def sim_of(model, **kw):
    sim = Simulation(model, **kw)
    sim.check = lambda: None          # the stand-in has no particles to check
    return sim


def record(sim, schedule):
    seen = []
    sim.add_callback(lambda s: seen.append(s.model.time), schedule)
    return seen


def test_end_time_is_hit_exactly_without_a_sliver():
    """0.105 s at dt = 0.01 s: nine full steps, then the last 0.015 s as two equal steps of
    0.0075 s, not a full step and a 0.005 s sliver."""
    m = Clock(0.01)
    sim = sim_of(m, stop_time=0.105).run()
    assert m.time == 0.105 and sim.stop_reason == "stop_time"
    np.testing.assert_allclose(sim.dt_history[:9], 0.01)
    assert sim.dt_history[9:] == pytest.approx([0.0075, 0.0075], abs=1e-15)
    assert len(sim.dt_history) == m.iteration == 11


def test_a_remainder_within_rounding_of_one_step_is_one_step():
    m = Clock(0.01)
    sim = sim_of(m, stop_time=0.01 * (1 + 1e-10)).run()
    assert m.iteration == 1 and m.time == sim.stop_time


def test_a_remainder_just_over_one_step_is_split_in_two():
    m = Clock(0.01)
    sim = sim_of(m, stop_time=0.0101).run()
    assert sim.dt_history == pytest.approx([0.00505, 0.00505], abs=1e-15)
    assert m.time == 0.0101


def test_output_times_are_hit_exactly_and_no_step_is_below_half_the_stable_dt():
    m = Clock(0.01)
    sim = sim_of(m, stop_time=1.0)
    seen = record(sim, TimeInterval(0.025))
    spec = record(sim, SpecifiedTimes([0.333, 0.0171]))
    sim.run()
    assert seen == pytest.approx([0.025 * k for k in range(41)], abs=1e-12)
    assert spec == pytest.approx([0.0171, 0.333], abs=1e-12)
    assert m.time == 1.0
    assert min(sim.dt_history) >= 0.5 * 0.01 - 1e-15 and max(sim.dt_history) <= 0.01


def test_targets_closer_than_a_step_give_the_short_step_they_need():
    """Two output times 0.001 s apart cannot both be hit without a 0.001 s step: the trimming
    makes it, and hits both."""
    m = Clock(0.01)
    sim = sim_of(m, stop_time=0.05)
    spec = record(sim, SpecifiedTimes([0.02, 0.021]))
    sim.run()
    assert spec == pytest.approx([0.02, 0.021], abs=1e-12)
    assert min(sim.dt_history) == pytest.approx(0.001, abs=1e-12)


def test_iteration_schedules_do_not_trim_dt():
    m = Clock(0.01)
    sim = sim_of(m, stop_time=0.1)
    its = []
    sim.add_callback(lambda s: its.append(s.model.iteration), IterationInterval(3))
    sim.run()
    np.testing.assert_allclose(sim.dt_history, 0.01)
    assert its == [0, 3, 6, 9]


def test_a_fixed_dt_is_trimmed_too():
    m = Clock(1.0)                                  # the stable dt is ignored with a fixed dt
    sim = sim_of(m, stop_time=0.05, dt=0.02)
    seen = record(sim, TimeInterval(0.03))
    sim.run()
    assert seen == pytest.approx([0.0, 0.03], abs=1e-12) and m.time == 0.05
    assert sim.dt_history == pytest.approx([0.015, 0.015, 0.02], abs=1e-12)


def test_stop_iteration_stops_before_the_end_time():
    m = Clock(0.01)
    sim = sim_of(m, stop_time=1.0, stop_iteration=4).run()
    assert m.iteration == 4 and sim.stop_reason == "stop_iteration"


@pytest.mark.parametrize("dt", [1e-9, 0.0, float("nan"), float("inf")])
def test_a_collapsed_or_non_finite_step_is_a_blow_up(dt):
    m = Clock(dt, dt_min=1e-8)
    with pytest.raises(BlowUpError, match="time step collapsed"):
        sim_of(m, stop_time=1.0).run()
    assert m.iteration == 0


def test_dam_break_hits_its_output_times_and_end_time(dambreak_model):
    m = dambreak_model(0.1)
    sim = Simulation(m, stop_time=0.04)
    seen = record(sim, TimeInterval(0.0073))
    sim.run()
    assert m.time == pytest.approx(0.04, abs=1e-14)
    assert seen == pytest.approx([0.0073 * k for k in range(6)], abs=1e-12)
    assert len(sim.dt_history) == m.iteration and sum(sim.dt_history) == pytest.approx(0.04)
    dt_free = max(sim.dt_history)
    assert min(sim.dt_history) > 0.2 * dt_free      # no sliver steps


def test_filter_interval_filters_once_per_interval_of_simulated_time(dambreak_model):
    """physics.filter_interval (s): the density filter acts once each time the simulated time
    crosses a multiple of the interval, whatever dt is, and instead of every filter_every steps."""
    from coastsph.simulation.loop import Simulation
    for dt in (2.0e-4, 3.1e-4):
        m = dambreak_model(0.1, 'physics.density_filter="mls"', "physics.filter_interval=0.0025",
                           settle=False)
        Simulation(m, stop_time=0.02, dt=dt).run()
        assert m.filter_applications == 8                # at 0.0025, 0.005, ..., 0.02 s
    m = dambreak_model(0.1, 'physics.density_filter="mls"', settle=False)   # every 30 steps
    Simulation(m, stop_iteration=95, dt=2.0e-4).run()
    assert m.filter_applications == 3
