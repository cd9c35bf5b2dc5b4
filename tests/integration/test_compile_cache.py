"""Numba's on-disk cache serves a new process: a second ``coastsph`` process compiles nothing.

The force pass is built by a factory (its options are compile-time choices) and closes over
another compiled function; numba's own cache key for such a closure changed from process to
process, so every run compiled it again (coastsph.sph.interaction._cache_by_options)."""

import os
import subprocess
import sys

SCRIPT = """
from coastsph import build, load_case
m = build(load_case("dambreak", ["spacing=0.1"]), settle=False).model
m.step(1e-5)
"""


def _saved(env) -> list[str]:
    r = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, env=env,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    return [ln for ln in r.stdout.splitlines() if "data saved" in ln]


def test_a_second_process_compiles_nothing():
    env = dict(os.environ, NUMBA_DEBUG_CACHE="1")
    _saved(env)                       # the first may compile (and save) what is not cached yet
    assert _saved(env) == []


def test_each_option_set_has_cache_files_of_its_own():
    # two sweep workers compiling different option sets at once must not write the same file
    from coastsph.sph.interaction import Options, build_interaction
    a = build_interaction(Options()).force_pass._cache._cache_file
    b = build_interaction(Options(xsph=False)).force_pass._cache._cache_file
    assert a._index_path != b._index_path
