"""The pydantic pieces every case model is built from (:mod:`coastsph.case.schema`, the probes'
config models in :mod:`coastsph.probes`): a strict base model, the field helper that records a
unit and a one-line description, and the (x, z) point.

Kept apart from :mod:`coastsph.case.schema` so that modules which params itself imports (the probe
package, whose config models form ``Case.probes``) can build their models without an import
cycle.
"""

from __future__ import annotations

from dataclasses import dataclass

from pydantic import BaseModel, ConfigDict, Field, model_validator


def param(default, unit: str, description: str, **kw):
    """A pydantic field with its SI ``unit`` and a one-line ``description`` (both appear in the
    parameter table, ``coastsph params``); ``...`` as the default makes it required."""
    return Field(default, description=description, json_schema_extra={"unit": unit}, **kw)


class StrictModel(BaseModel):
    """Base: unknown keys are errors; numbers must be finite; a boolean is not a number."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, validate_assignment=True)

    @model_validator(mode="before")
    @classmethod
    def _no_bool_for_numbers(cls, data):
        if isinstance(data, dict):
            for k, v in data.items():
                f = cls.model_fields.get(k) if isinstance(k, str) else None
                if isinstance(v, bool) and f is not None:
                    ann = f.annotation
                    if ann is not bool and bool not in getattr(ann, "__args__", ()):
                        raise ValueError(f"{k} = {v}: a number, not a boolean")
        return data


Point = tuple[float, float]


@dataclass(frozen=True)
class DefaultTag:
    """Annotated metadata of a discriminated union whose tag may be left out: the member a
    table without ``key`` becomes (read by the parameter table; pydantic ignores it)."""

    key: str
    value: str
