"""Errors the user sees as one line (exit code 2 for configuration, 3 for a blow-up)."""

from __future__ import annotations

import re


class ConfigError(ValueError):
    """A bad case parameter: the message names the key and the value."""


def one_line(msg: str) -> str:
    """``msg`` with its line breaks escaped, so that it stays one line."""
    return msg.replace("\r", "\\r").replace("\n", "\\n")


def _part(p) -> str:
    """One part of a dotted key: as it is, or escaped where it is not printable text."""
    t = str(p)
    if t.isprintable():
        return t
    return repr(t)[1:-1]


def shown_key(parts) -> str:
    """A dotted key for a message ('probes.0.x'); parts that are not printable are escaped."""
    return ".".join(_part(p) for p in parts)


def _short_repr(v) -> str:
    try:
        r = repr(v)
    except ValueError:                    # an int beyond sys.get_int_max_str_digits()
        return f"<an integer of about {int(v.bit_length() * 0.30103) + 1} digits>"
    return r if len(r) <= 60 else r[:57] + "..."


def _unwrap(tp, disc=None):
    """Strip ``Optional`` and ``Annotated`` from a type; returns (type, the name of the
    discriminator field of a tagged union found on the way, else ``disc``)."""
    import types
    import typing
    while True:
        origin = typing.get_origin(tp)
        if origin is typing.Annotated:
            args = typing.get_args(tp)
            for meta in args[1:]:
                d = getattr(meta, "discriminator", None)
                if isinstance(d, str):
                    disc = d
            tp = args[0]
            continue
        if origin is typing.Union or isinstance(tp, types.UnionType):
            args = [a for a in typing.get_args(tp) if a is not type(None)]
            if len(args) == 1:
                tp = args[0]
                continue
        return tp, disc


def _is_model(tp) -> bool:
    from pydantic import BaseModel
    return isinstance(tp, type) and issubclass(tp, BaseModel)


def _tags(member, disc: str) -> list[str]:
    """The tag values (as text) that select ``member`` of a union discriminated on ``disc``."""
    import typing
    f = member.model_fields.get(disc)
    if f is None:
        return []
    vals = typing.get_args(f.annotation) if typing.get_origin(f.annotation) is typing.Literal \
        else (f.default,)
    return [str(v) for v in vals]


def _walk(model, loc) -> tuple[list, object]:
    """Follow a pydantic error location through the root ``model``: (the location without the
    parts that select a member of a discriminated union, e.g. ('probes', 0, 'surface', 'x') ->
    ['probes', 0, 'x'] or ('wavemaker', 'regular', 'height') -> ['wavemaker', 'height'], and
    the type reached, None where the location leaves the models)."""
    import types
    import typing
    tp, disc = model, None
    kept: list = []
    for part in loc:
        if tp is None:
            kept.append(part)
            continue
        tp, disc = _unwrap(tp, disc)
        if _is_model(tp):
            f = tp.model_fields.get(part) if isinstance(part, str) else None
            kept.append(part)
            tp, disc = (None, None) if f is None else \
                (f.annotation, f.discriminator if isinstance(f.discriminator, str) else None)
            continue
        origin = typing.get_origin(tp)
        args = typing.get_args(tp)
        if origin is list and isinstance(part, int) and args:
            kept.append(part)
            tp, disc = args[0], None
            continue
        if (origin is typing.Union or isinstance(tp, types.UnionType)) and disc is not None:
            pick = [m for m in args if _is_model(m) and str(part) in _tags(m, disc)]
            if pick:                       # the tag of a discriminated union: not shown
                tp, disc = pick[0], None
                continue
        kept.append(part)
        tp = None
    return kept, tp


def _valid_keys(model, loc) -> list[str]:
    """Field names of the (sub)model that the error location ``loc`` (minus its last part) is in."""
    _, tp = _walk(model, loc[:-1])
    tp, _ = _unwrap(tp)
    return list(tp.model_fields) if _is_model(tp) else []


def _display_loc(loc, model=None) -> str:
    """Dotted key from a pydantic location, dropping the parts that select a member of a
    discriminated union (e.g. ('probes', 0, 'surface', 'x') -> 'probes.0.x'); ``model`` is the
    root model the location starts in (without one, every part of the location is kept)."""
    if model is None:
        return shown_key(p for p in loc if p != "__root__")
    kept, _ = _walk(model, tuple(loc))
    return shown_key(p for p in kept if p != "__root__")


def format_validation_error(exc, prefix: str = "", model=None) -> str:
    """One line from a pydantic ValidationError: 'key.path = value: reason'; an unknown key
    names the nearest valid key of its table when ``model`` (the root pydantic model) is given."""
    import difflib
    errs = exc.errors()
    parts = []
    for e in errs[:3]:
        loc = tuple(e.get("loc", ()))
        shown = _display_loc(loc, model)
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
        if e.get("type") == "union_tag_invalid":   # "Input tag 'x' found using 'type' ..."
            msg = re.sub(r"^Input tag (.*) found using '(\w+)'", r"\2 \1", msg, flags=re.S)
        inp = e.get("input")
        if not key:
            parts.append(msg)
        elif "input" in e and e.get("type") != "extra_forbidden" and not isinstance(inp, (dict, list)):
            parts.append(f"{key} = {_short_repr(inp)}: {msg}")
        else:
            parts.append(f"{key}: {msg}")
    more = f" (and {len(errs) - 3} more)" if len(errs) > 3 else ""
    return one_line("; ".join(parts) + more)
