"""The one list of wave makers: ``REGISTRY`` maps the ``[wavemaker]`` ``wave`` name to the maker
class.  The case's ``[wavemaker]`` table (:data:`WAVEMAKER_CONFIG_UNION`, used by
:class:`coastsph.case.schema.Case`) is the union of the registered makers' ``config`` models,
discriminated by ``wave``; :func:`make_wavemaker` builds the maker a table names."""

from __future__ import annotations

from typing import Annotated, Union

from pydantic import BeforeValidator, Field

from .absorption import ActiveAbsorption
from .bichromatic import BichromaticPaddle
from ..config.fields import DefaultTag
from .base import PaddleSite, WaveMaker, WaveMakerConfig
from .file import FilePaddle
from .focused import FocusedPaddle
from .irregular import IrregularPaddle
from .regular import RegularPaddle
from .solitary import SolitaryPiston

REGISTRY: dict[str, type[WaveMaker]] = {
    "solitary": SolitaryPiston,
    "regular": RegularPaddle,
    "file": FilePaddle,
    "bichromatic": BichromaticPaddle,
    "irregular": IrregularPaddle,
    "focused": FocusedPaddle,
}

#: the maker a ``[wavemaker]`` table without ``wave`` makes
DEFAULT_WAVE = "regular"

for _name, _maker in REGISTRY.items():
    _f = _maker.config.model_fields.get("wave")
    if _f is None or _f.default != _name or _maker.config is WaveMakerConfig:
        raise TypeError(f"wave maker {_name!r}: {_maker.__name__}.config must be a WaveMakerConfig "
                        f"subclass with wave: Literal[{_name!r}] = {_name!r}")


def _choices() -> str:
    names = [repr(n) for n in REGISTRY]
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " or " + names[-1]


def _wave_tag(data):
    """Before the union: a table without ``wave`` means the default maker; an unknown ``wave``
    is an error naming the choices."""
    if isinstance(data, dict):
        if "wave" not in data:
            return {**data, "wave": DEFAULT_WAVE}
        w = data["wave"]
        if not (isinstance(w, str) and w in REGISTRY):
            r = repr(w)
            raise ValueError(f"wave = {r if len(r) <= 40 else r[:37] + '...'}: Input should be "
                             f"{_choices()}")
    return data


WAVEMAKER_CONFIG_UNION = Annotated[Union[tuple(m.config for m in REGISTRY.values())],
                                   Field(discriminator="wave"), BeforeValidator(_wave_tag),
                                   DefaultTag("wave", DEFAULT_WAVE)]


def make_wavemaker(cfg: WaveMakerConfig, site: PaddleSite) -> WaveMaker:
    """The maker for a validated ``[wavemaker]`` table at ``site``, wrapped in
    :class:`ActiveAbsorption` when ``active_absorption`` is set."""
    m = REGISTRY[cfg.wave].from_config(cfg, site)
    if cfg.active_absorption:
        period = getattr(cfg, "period", None) or getattr(cfg, "tp", None) or 2.0
        return ActiveAbsorption(m, site.depth, site.level, site.spacing, g=site.g,
                                drift_time=cfg.absorption_drift_periods * period)
    return m
