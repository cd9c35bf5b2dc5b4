"""Schedules: when each is due, which time it asks the simulation to hit next, and its state as a
checkpoint stores it (a JSON round trip)."""

import json
import math
from types import SimpleNamespace

import pytest

from coastsph.simulation.schedules import IterationInterval, SpecifiedTimes, TimeInterval


def at(t=0.0, it=0):
    """A stand-in for the model: schedules read only its time and iteration."""
    return SimpleNamespace(time=t, iteration=it)


def _roundtrip(st):
    return json.loads(json.dumps(st))            # what a checkpoint does with the state


# --- TimeInterval -----------------------------------------------------------------------------

def test_time_interval_is_due_at_zero_and_once_per_interval():
    s = TimeInterval(0.1)
    assert s.due(at(0.0))
    assert not s.due(at(0.0))                     # not twice at the same time
    assert not s.due(at(0.05))
    assert s.due(at(0.1))
    assert not s.due(at(0.15))
    assert s.due(at(0.2))


def test_time_interval_next_time_is_the_next_multiple():
    s = TimeInterval(0.25)
    assert s.next_time(0.0) == 0.25
    assert s.next_time(0.1) == 0.25
    assert s.next_time(0.25) == 0.5               # at a multiple: the one after it
    assert s.next_time(1.3) == 1.5


def test_time_interval_a_time_a_rounding_error_short_of_a_multiple_counts_as_it():
    """Landing an ulp below k * interval (float arithmetic) must neither leave the output
    pending nor ask for a step of 1e-17 s."""
    s = TimeInterval(0.1)
    t = 3 * 0.1 - 4e-16                           # 0.29999999999999966
    assert t < 0.30000000000000004 and s.next_time(t) == pytest.approx(0.4, abs=1e-15)
    assert s.due(at(0.0)) and s.due(at(t))
    assert not s.due(at(3 * 0.1))                 # that was output 3 already


@pytest.mark.parametrize("interval", [0.1, 1 / 3, 0.0123, 7e-4])
def test_time_interval_does_not_drift_over_many_intervals(interval):
    """Step from target to target as the simulation does (t += target - t) for 10,000
    intervals: every interval fires exactly once, at k * interval (no accumulated drift), and the
    next target is never the current time (no zero-length step)."""
    s = TimeInterval(interval)
    t, fired = 0.0, []
    for _ in range(10_000):
        if s.due(at(t)):
            fired.append(t)
        target = s.next_time(t)
        assert target - t > 0.5 * interval
        t += target - t
    assert s.due(at(t))
    fired.append(t)
    assert len(fired) == 10_001
    worst = max(abs(f - k * interval) for k, f in enumerate(fired))
    assert worst <= 1e-12 * max(1.0, 10_000 * interval)


def test_time_interval_state_round_trip():
    a = TimeInterval(0.1)
    for t in (0.0, 0.1, 0.2):
        assert a.due(at(t))
    b = TimeInterval(0.1)
    b.set_state(_roundtrip(a.get_state()))
    assert not b.due(at(0.2))                     # already written before the checkpoint
    assert b.due(at(0.3))
    fresh = TimeInterval(0.1)
    assert fresh.due(at(0.2))                     # without the state it would fire again


@pytest.mark.parametrize("bad", [0.0, -1.0, math.inf, math.nan])
def test_time_interval_rejects_a_non_positive_or_non_finite_interval(bad):
    with pytest.raises(ValueError, match="interval"):
        TimeInterval(bad)


# --- IterationInterval ------------------------------------------------------------------------

def test_iteration_interval_due_on_multiples_and_never_trims_dt():
    s = IterationInterval(7)
    assert [i for i in range(30) if s.due(at(it=i))] == [0, 7, 14, 21, 28]
    assert s.due(at(it=14))                       # stateless: the iteration decides
    assert s.next_time(0.123) == math.inf


def test_iteration_interval_state_round_trip_and_bad_interval():
    a = IterationInterval(3)
    b = IterationInterval(3)
    b.set_state(_roundtrip(a.get_state()))
    assert [b.due(at(it=i)) for i in range(7)] == [a.due(at(it=i)) for i in range(7)]
    with pytest.raises(ValueError, match=">= 1"):
        IterationInterval(0)


# --- SpecifiedTimes ---------------------------------------------------------------------------

def test_specified_times_sorts_its_times():
    s = SpecifiedTimes([0.3, 0.1, 0.2])
    assert s.times == [0.1, 0.2, 0.3]
    assert s.next_time(0.0) == 0.1
    assert not s.due(at(0.05))
    assert s.due(at(0.1))
    assert s.next_time(0.1) == 0.2
    assert s.due(at(0.2)) and s.due(at(0.3))
    assert s.next_time(0.3) == math.inf


def test_specified_times_fires_once_per_time():
    s = SpecifiedTimes([0.1])
    assert s.due(at(0.1))
    assert not s.due(at(0.1)) and not s.due(at(0.5))


def test_specified_times_a_duplicated_time_fires_once():
    """The same time given twice is one output at that time, not a second one a step later."""
    s = SpecifiedTimes([0.2, 0.1, 0.2])
    assert s.times == [0.1, 0.2]
    fired = [t for t in (0.0, 0.1, 0.2, 0.21, 0.22) if s.due(at(t))]
    assert fired == [0.1, 0.2]


def test_specified_times_next_time_skips_a_time_just_reached():
    s = SpecifiedTimes([0.5])
    assert s.next_time(0.5 - 1e-13) == math.inf   # within the tolerance: no 1e-13 s step
    assert s.next_time(0.5 - 1e-6) == 0.5
    assert s.due(at(0.5 - 1e-10))                 # and it counts as reached


def test_specified_times_state_round_trip():
    a = SpecifiedTimes([0.1, 0.2, 0.3])
    assert a.due(at(0.1)) and a.due(at(0.2))
    b = SpecifiedTimes([0.1, 0.2, 0.3])
    b.set_state(_roundtrip(a.get_state()))
    assert b.next_time(0.2) == 0.3 and b.next_time(0.0) == 0.3
    assert not b.due(at(0.2))
    assert b.due(at(0.3))
