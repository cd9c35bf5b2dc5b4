"""One place per probe: the registry in coastsph.probes gives the Case.probes union, its
description, the checks, the error locations and the sweep summaries."""

import json
import math
import typing
from typing import Annotated, Literal, Optional, Union

import numpy as np
import pytest
from pydantic import BaseModel, Field, ValidationError

from coastsph.config.fields import StrictModel
from coastsph.config.errors import _display_loc, format_validation_error
from coastsph.case.schema import Case
from coastsph.probes import PROBE_TYPES, REGISTRY, ProbeConfig


def test_every_probe_type_names_its_config_model_and_key():
    # the registry's order is PROBE_TYPES' (a new type appends itself there, nowhere else)
    assert list(REGISTRY) == [cls.key() for cls in PROBE_TYPES]
    assert {"surface", "inundation", "pressure", "velocity", "overtopping", "force", "front",
            "runup"} <= set(REGISTRY)
    for cls in PROBE_TYPES:
        assert issubclass(cls.config_model, ProbeConfig)
        assert REGISTRY[cls.key()] is cls


def test_case_probes_union_and_description_come_from_the_registry():
    f = Case.model_fields["probes"]
    item = typing.get_args(f.annotation)[0]
    members = typing.get_args(typing.get_args(item)[0])
    assert members == tuple(cls.config_model for cls in PROBE_TYPES)
    assert ", ".join(REGISTRY) in f.description


def test_probe_positions_for_the_geometry_plot():
    c = Case.model_validate({"water": {"level": 0.3}, "probes": [
        {"type": "surface", "name": "a", "x": 1.0}, {"type": "pressure", "name": "b", "x": 1.0, "z": 0.1},
        {"type": "force", "name": "c", "structure": "flume"}]})
    assert [p.position() for p in c.probes] == [(1.0, None), (1.0, 0.1), (None, None)]


class _Regular(StrictModel):
    wave: Literal["regular"] = "regular"
    height: float = Field(..., gt=0)


class _Solitary(StrictModel):
    wave: Literal["solitary"] = "solitary"
    height: float = Field(..., gt=0)


class _Root(BaseModel):
    wavemaker: Optional[Annotated[Union[_Regular, _Solitary], Field(discriminator="wave")]] = None
    other: Union[_Regular, _Solitary, None] = Field(None, discriminator="wave")
    probes: list = []


@pytest.mark.parametrize("key", ["wavemaker", "other"])
def test_error_locations_drop_the_tag_of_any_discriminated_union(key):
    with pytest.raises(ValidationError) as ei:
        _Root.model_validate({key: {"wave": "regular", "height": -1}})
    assert ei.value.errors()[0]["loc"] == (key, "regular", "height")
    assert format_validation_error(ei.value, model=_Root).startswith(f"{key}.height = -1")
    with pytest.raises(ValidationError) as ei:
        _Root.model_validate({key: {"wave": "regular", "heigth": 1}})
    assert "did you mean 'height'" in format_validation_error(ei.value, model=_Root)
    with pytest.raises(ValidationError) as ei:
        _Root.model_validate({key: {"wave": "swell"}})
    assert format_validation_error(ei.value, model=_Root).startswith(f"{key}: wave 'swell'")


def test_case_error_locations():
    assert _display_loc(("probes", 2, "pressure", "z"), Case) == "probes.2.z"
    assert _display_loc(("structures", 0, "polygon", "points", 1, 0), Case) == "structures.0.points.1.0"
    assert _display_loc(("flume", "surface"), Case) == "flume.surface"     # not a union: kept
    assert _display_loc(("probes", 0, "surface"), Case) == "probes.0"


def _probes_nc(folder, with_eta=True):
    import xarray as xr
    t = np.linspace(0, 1, 20)
    ds = xr.Dataset(coords={"time": t, "surface_gauge": ["g1", "g2"], "front_gauge": ["f"],
                            "force_probe": ["F"], "overtopping_section": ["o"]})
    e = np.column_stack([0.1 * np.sin(8 * t), 0.2 * np.sin(8 * t)])
    ds["elevation"] = (("time", "surface_gauge"), e + 0.3)
    if with_eta:
        ds["eta"] = (("time", "surface_gauge"), e)
    ds["front"] = (("time", "front_gauge"), t[:, None] * 2)
    ds["fx"] = (("time", "force_probe"), -5 * t[:, None])
    ds["overtopped_volume"] = (("time", "overtopping_section"), 0.01 * t[:, None])
    folder.mkdir()
    ds.to_netcdf(folder / "probes.nc")
    (folder / "summary.json").write_text(json.dumps({"wall_s": 3.0}))


def test_sweep_summaries_are_gathered_from_the_probe_classes(tmp_path):
    from coastsph.app.sweep import Axis, gather
    a, b, c = tmp_path / "m0", tmp_path / "m1", tmp_path / "m2"
    _probes_nc(a)
    _probes_nc(b, with_eta=False)
    c.mkdir()                                   # a failed member: nothing
    ds = gather([Axis("spacing", [0.1, 0.2, 0.3])], [a, b, c], ["done", "done", "failed"], ["", "", "x"])
    assert list(ds["gauge"].values) == ["g1", "g2"]
    assert ds["max_elevation"].dims == ("spacing", "gauge")
    assert ds["max_elevation"].values[0, 1] == pytest.approx(0.2, abs=0.01)
    assert ds["max_elevation"].values[1, 1] == pytest.approx(0.5, abs=0.01)   # no eta: elevation
    assert np.isfinite(ds["Hm0"].values[:2]).all() and np.isnan(ds["Hm0"].values[2]).all()
    assert ds["max_runup"].values[0] == pytest.approx(2.0)
    assert ds["peak_force"].values[0] == pytest.approx(5.0)
    assert ds["overtopped_volume"].values[0] == pytest.approx(0.01)
    assert ds["wall_time"].values[0] == 3.0
    for v in ("max_runup", "peak_force", "overtopped_volume", "wall_time"):
        assert math.isnan(ds[v].values[2])
    assert ds["peak_force"].attrs["units"] == "N/m" and ds["max_elevation"].attrs["units"] == "m"
