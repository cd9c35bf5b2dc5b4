"""Wave makers: paddle motions for moving boundary particles (the case's ``[wavemaker]``).

A wave maker is a :class:`~coastsph.wavemakers.base.WaveMaker` (a :class:`coastsph.sph.motion.Motion`):
its ``motion(t) -> (X, dX/dt)`` is the paddle (for a flap, the still-water-level point)
excursion from rest; the base class turns it into the paddle particles' positions and velocities
for a piston or a flap, and gives the excursions that place the paddle and the no-op hooks
(``after_step``, ``get_state``/``set_state``).

- ``wave = "solitary"`` - :class:`SolitaryPiston` (:mod:`.solitary`), the paper's Eq. 17-18.
- ``wave = "regular"`` (the default) - :class:`RegularPaddle` (:mod:`.regular`), Biesel first
  order with a ramp, optionally Madsen's (1971) second-order correction (piston).
- ``wave = "bichromatic"`` - :class:`BichromaticPaddle` (:mod:`.bichromatic`), two components.
- ``wave = "irregular"`` - :class:`IrregularPaddle` (:mod:`.irregular`), a JONSWAP or
  Pierson-Moskowitz sea of Hm0, Tp with random phases from a seed.
- ``wave = "focused"`` - :class:`FocusedPaddle` (:mod:`.focused`), a NewWave group focused at
  a given x and time.
- ``wave = "file"`` - :class:`FilePaddle` (:mod:`.file`), a signal of time (s), displacement (m).
- ``active_absorption = true`` - :class:`ActiveAbsorption` (:mod:`.absorption`) wraps the maker
  and absorbs waves coming back to the paddle.

To add a wave maker (one module, named in one place):

1. Write ``coastsph/wavemakers/<name>.py`` with its config model, a subclass of
   :class:`WaveMakerConfig` with ``wave: Literal["<name>"] = param("<name>", ...)``, its own keys
   (each with unit and description via :func:`coastsph.config.param`) and, if it needs the depth
   at the paddle, ``check(depth, g)``; and its maker, a dataclass subclass of :class:`WaveMaker`
   with ``config = <its config>``, ``from_config(cfg, site)`` (``site`` a :class:`PaddleSite`;
   pass ``**site.rest(cfg.type)`` for the rest position), ``motion(t)`` and ``max_excursion``
   (and ``max_backward_excursion`` if it is not symmetric).
2. Add it to ``REGISTRY`` in :mod:`coastsph.wavemakers.registry`.

The ``[wavemaker]`` table, :func:`make_wavemaker`, the paddle placement and the checks then
follow from the registry.
"""

from .absorption import ActiveAbsorption
from .base import G, PaddleSite, WaveMaker, WaveMakerConfig, ramp
from .file import FileConfig, FilePaddle
from .focused import FocusedConfig, FocusedPaddle
from .irregular import IrregularConfig, IrregularPaddle
from .placement import paddle_amplitude, paddle_site, paddle_x, validate_wavemaker
from .regular import RegularConfig, RegularPaddle
from .registry import DEFAULT_WAVE, REGISTRY, WAVEMAKER_CONFIG_UNION, make_wavemaker
from .solitary import SolitaryConfig, SolitaryPiston

__all__ = ["ActiveAbsorption", "DEFAULT_WAVE", "FileConfig", "FilePaddle", "FocusedConfig",
           "FocusedPaddle", "G", "IrregularConfig", "IrregularPaddle", "PaddleSite",
           "REGISTRY", "RegularConfig", "RegularPaddle", "SolitaryConfig", "SolitaryPiston",
           "WAVEMAKER_CONFIG_UNION", "WaveMaker", "WaveMakerConfig", "make_wavemaker",
           "paddle_amplitude", "paddle_site", "paddle_x", "ramp", "validate_wavemaker"]
