"""Shared fixtures.

The dam break is the suite's work-horse model: many tests need it built at a coarse spacing with
a few ``--set`` style overrides.  The factories here load and build each distinct variant once
per session and hand every test its own deep copy, so a test may step, move or corrupt its model
freely without touching another test's.

    def test_something(dambreak_model):
        m = dambreak_model(0.05, "end_time=0.01")       # spacing, then overrides
        ...

    def test_other(dambreak_built):
        built = dambreak_built(0.1, settle=False)        # the whole Built (case, geometry, model)
"""

from __future__ import annotations

import copy
import os
import tempfile

import pytest

# the runs of the suite must not teach the user's machine record of throughputs
# (coastsph.app.estimate): they keep theirs in a folder of their own, inherited by subprocesses
os.environ["COASTSPH_CACHE_DIR"] = tempfile.mkdtemp(prefix="coastsph-test-cache-")

from coastsph import build, load_case


def _key(spacing, overrides):
    return (float(spacing), tuple(overrides))


@pytest.fixture(scope="session")
def dambreak_case():
    """Factory ``dambreak_case(spacing=0.05, *overrides) -> Case``: the built-in dam break with
    ``spacing=...`` and the given overrides (``"key=value"`` strings, as ``--set``), loaded once per
    distinct argument list; each call returns an independent copy."""
    cache = {}

    def make(spacing: float = 0.05, *overrides: str):
        k = _key(spacing, overrides)
        if k not in cache:
            cache[k] = load_case("dambreak", [f"spacing={spacing}", *overrides])
        return cache[k].model_copy(deep=True)

    return make


@pytest.fixture(scope="session")
def dambreak_built(dambreak_case):
    """Factory ``dambreak_built(spacing=0.05, *overrides, settle=True, check=True) -> Built``: the
    dam break built by :func:`coastsph.build` once per distinct arguments; each call returns an
    independent deep copy (its model can be stepped or changed without affecting other tests)."""
    cache = {}

    def make(spacing: float = 0.05, *overrides: str, settle: bool = True, check: bool = True):
        k = (_key(spacing, overrides), settle, check)
        if k not in cache:
            cache[k] = build(dambreak_case(spacing, *overrides), check=check, settle=settle)
        return copy.deepcopy(cache[k])

    return make


@pytest.fixture(scope="session")
def dambreak_model(dambreak_built):
    """Factory ``dambreak_model(spacing=0.05, *overrides, settle=True) -> Model``: the model of
    :func:`dambreak_built`, an independent copy per call."""

    def make(spacing: float = 0.05, *overrides: str, settle: bool = True):
        return dambreak_built(spacing, *overrides, settle=settle).model

    return make
