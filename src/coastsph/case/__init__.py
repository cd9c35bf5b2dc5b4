"""The case layer: from a case file to a built model.

- :mod:`.schema` - :class:`Case`, the case file's tables with every key's unit and default (the
  physics and time tables are the core's, :mod:`coastsph.sph.settings`; wave makers and probes
  bring their own tables).
- :mod:`.load` - :func:`load_case`: read a TOML file or a built-in case, apply ``--set``
  overrides, validate the schema, then the checks that need the geometry.
- :mod:`.geometry` - the flume's particles (:class:`FlumeGeometry`) and the geometry checks.
- :mod:`.initial_wave` - a wave already in the flume at t = 0.
- :mod:`.build` - :func:`build`: particles, model, wave maker, damping and settling (:class:`Built`).
- :mod:`.still_water` - a still tank built in Python, for tests and benchmarks.
"""

from .build import Built, build
from .load import load_case
from .schema import Case

__all__ = ["Built", "Case", "build", "load_case"]
