"""The bottom layer: how a case's parameters are declared and checked, shared by every layer above.

- :mod:`.fields` - :class:`StrictModel` (unknown keys are errors), :func:`param` (a field with
  its unit and description, from which ``coastsph params`` and docs/parameters.md are made),
  :data:`Point`, :class:`DefaultTag`.
- :mod:`.errors` - :class:`ConfigError` and the one-line messages that name the offending key.
- :mod:`.bed` - the bed line and the structures' polygons as a case describes them
  (:func:`bed_z`, :func:`structure_polygon`), which wave makers, probes and the case's checks ask.
"""

from .bed import bed_z, structure_polygon
from .errors import ConfigError
from .fields import DefaultTag, Point, StrictModel, param

__all__ = ["ConfigError", "DefaultTag", "Point", "StrictModel", "bed_z", "param",
           "structure_polygon"]
