"""Errors the user sees as one line (exit code 2 for configuration, 3 for a blow-up)."""

from __future__ import annotations


class ConfigError(ValueError):
    """A bad case parameter: the message names the key and the value."""


class BlowUpError(RuntimeError):
    """A numerical blow-up, with where and when it happened."""

    def __init__(self, message: str, step: int, time: float, particle: int | None = None):
        super().__init__(message)
        self.step = step
        self.time = time
        self.particle = particle


def _valid_keys(model, loc) -> list[str]:
    """Field names of the (sub)model that the error location ``loc`` (minus its last part) is in."""
    import typing
    from pydantic import BaseModel
    tp = model
    for part in loc[:-1]:
        if isinstance(tp, type) and issubclass(tp, BaseModel):
            f = tp.model_fields.get(str(part))
            if f is None:
                return []
            tp = f.annotation
        else:
            args = typing.get_args(tp)
            origin = typing.get_origin(tp)
            if origin is list and isinstance(part, int):
                tp = args[0]
            elif args:  # Optional / Annotated / Union: pick the member named by the tag
                members = []
                for a in args:
                    members += list(typing.get_args(a)) if typing.get_origin(a) is typing.Union else [a]
                    if typing.get_origin(a) is typing.Annotated:
                        members += list(typing.get_args(typing.get_args(a)[0]))
                pick = None
                for m in members:
                    if isinstance(m, type) and issubclass(m, BaseModel):
                        t = m.model_fields.get("type")
                        if t is not None and t.default == part:
                            pick = m
                if pick is None:
                    return []
                tp = pick
        while typing.get_origin(tp) in (typing.Union, typing.Annotated) or \
                type(tp).__name__ == "UnionType":
            args = [a for a in typing.get_args(tp) if a is not type(None)]
            if typing.get_origin(tp) is typing.Annotated or len(args) == 1:
                tp = args[0]
            else:
                break
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        return list(tp.model_fields)
    return []


def _display_loc(loc) -> str:
    """Dotted key from a pydantic location, dropping union tags (e.g. 'probes.0.x')."""
    out = []
    for i, p in enumerate(loc):
        if isinstance(p, str) and i > 0 and isinstance(loc[i - 1], int) and i < len(loc) - 1 \
                and p in ("seawall", "breakwater", "polygon", "surface", "inundation", "pressure",
                          "velocity", "overtopping", "force", "front"):
            continue
        if p == "__root__":
            continue
        out.append(str(p))
    return ".".join(out)


def format_validation_error(exc, prefix: str = "", model=None) -> str:
    """One line from a pydantic ValidationError: 'key.path = value: reason'; an unknown key
    names the nearest valid key of its table when ``model`` (the root pydantic model) is given."""
    import difflib
    errs = exc.errors()
    parts = []
    for e in errs[:3]:
        loc = tuple(e.get("loc", ()))
        shown = _display_loc(loc)
        key = f"{prefix}{shown}" if shown else ""
        msg = e.get("msg", "invalid")
        if msg.startswith("Value error, "):
            msg = msg[len("Value error, "):]
        if e.get("type") == "extra_forbidden":
            msg = "unknown key"
            if model is not None and loc:
                near = difflib.get_close_matches(str(loc[-1]), _valid_keys(model, loc), n=1, cutoff=0.5)
                if near:
                    msg += f" (did you mean {near[0]!r}?)"
        if e.get("type") == "union_tag_invalid":
            msg = msg.replace("Input tag", "type").replace(" found using 'type'", "")
        inp = e.get("input")
        if not key:
            parts.append(msg)
        elif "input" in e and e.get("type") != "extra_forbidden" and not isinstance(inp, (dict, list)):
            r = repr(inp)
            parts.append(f"{key} = {r if len(r) <= 60 else r[:57] + '...'}: {msg}")
        else:
            parts.append(f"{key}: {msg}")
    more = f" (and {len(errs) - 3} more)" if len(errs) > 3 else ""
    return "; ".join(parts) + more
