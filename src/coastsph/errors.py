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


def format_validation_error(exc, prefix: str = "") -> str:
    """One line from a pydantic ValidationError: 'key.path = value: reason'."""
    errs = exc.errors()
    parts = []
    for e in errs[:3]:
        loc = ".".join(str(p) for p in e.get("loc", ()) if p != "__root__")
        key = f"{prefix}{loc}" if loc else prefix.rstrip(".") or "case"
        msg = e.get("msg", "invalid")
        if msg.startswith("Value error, "):
            msg = msg[len("Value error, "):]
        if e.get("type") == "extra_forbidden":
            msg = "unknown key"
        if "input" in e and e.get("type") != "extra_forbidden" and not isinstance(e["input"], dict):
            parts.append(f"{key} = {e['input']!r}: {msg}")
        else:
            parts.append(f"{key}: {msg}")
    more = f" (and {len(errs) - 3} more)" if len(errs) > 3 else ""
    return "; ".join(parts) + more
