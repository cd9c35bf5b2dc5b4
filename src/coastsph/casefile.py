"""Case files: TOML (stdlib ``tomllib``) validated by :class:`coastsph.params.Case`.

``load_case(name_or_path, overrides)`` reads a built-in case (``coastsph cases``) or a file,
applies ``--set a.b=value`` overrides (values parsed as TOML, else taken as strings; list items
addressed by index, e.g. ``probes.0.x=3.5``), and validates.  Every failure is a
:class:`~coastsph.errors.ConfigError` whose one-line message names the key and the value; an
unknown key names the nearest valid one.  Paths in the case (probe data files) are relative to the
case file's folder; built-in cases find theirs in the package.
"""

from __future__ import annotations

import difflib
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any, Iterable

from pydantic import ValidationError

from .errors import ConfigError, format_validation_error
from .params import Case

MAX_CASE_BYTES = 1_000_000


def builtin_cases() -> dict[str, str]:
    """Built-in case name -> description."""
    out = {}
    for f in sorted(resources.files("coastsph.cases").iterdir(), key=lambda f: f.name):
        if f.name.endswith(".toml"):
            try:
                d = tomllib.loads(f.read_text())
                out[f.name[:-5]] = d.get("description", "")
            except tomllib.TOMLDecodeError:  # pragma: no cover - shipped files are tested
                out[f.name[:-5]] = "(unreadable)"
    return out


def _builtin_path(name: str) -> Path:
    return Path(str(resources.files("coastsph.cases") / f"{name}.toml"))


def read_case_file(name_or_path: str | Path) -> tuple[dict, Path]:
    """The raw TOML table of a built-in case or a file, and the folder its paths are relative to."""
    s = str(name_or_path)
    if s in builtin_cases():
        path = _builtin_path(s)
        base = path.parent / "data"
    else:
        path = Path(s)
        if not path.suffix and not path.exists():
            near = difflib.get_close_matches(s, list(builtin_cases()), n=1)
            hint = f" (did you mean {near[0]!r}?)" if near else ""
            raise ConfigError(f"case = {s!r}: not a built-in case{hint} and no such file; see "
                              "'coastsph cases'")
        if not path.is_file():
            raise ConfigError(f"case = {s!r}: no such case file")
        base = path.parent
    try:
        size = path.stat().st_size
        if size > MAX_CASE_BYTES:
            raise ConfigError(f"case = {s!r}: file is {size} bytes (more than {MAX_CASE_BYTES})")
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError:
        raise ConfigError(f"case = {s!r}: not UTF-8 text") from None
    except OSError as e:
        raise ConfigError(f"case = {s!r}: cannot read ({e.strerror or e})") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"case = {s!r}: TOML syntax error: {e}") from None
    return data, base


def parse_value(text: str) -> Any:
    """A command-line value: TOML syntax (numbers, booleans, arrays, inline tables, quoted
    strings), otherwise the text as a string."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def apply_override(data: dict, assignment: str) -> None:
    """Apply ``a.b.c=value`` to the raw case table (creating tables as needed)."""
    if "=" not in assignment:
        raise ConfigError(f"--set {assignment!r}: expected key=value")
    key, _, text = assignment.partition("=")
    parts = [k.strip() for k in key.strip().split(".")]
    if not all(parts):
        raise ConfigError(f"--set {assignment!r}: empty key")
    node: Any = data
    for i, k in enumerate(parts[:-1]):
        path = ".".join(parts[: i + 1])
        if isinstance(node, list):
            if not k.isdigit() or int(k) >= len(node):
                raise ConfigError(f"--set {key}: {path} is not an item of a list of {len(node)}")
            node = node[int(k)]
        else:
            node = node.setdefault(k, {})
        if not isinstance(node, (dict, list)):
            raise ConfigError(f"--set {key}: {path} is a value, not a table")
    last = parts[-1]
    value = parse_value(text.strip())
    if isinstance(node, list):
        if not last.isdigit() or int(last) >= len(node):
            raise ConfigError(f"--set {key}: not an item of a list of {len(node)}")
        node[int(last)] = value
    else:
        node[last] = value


def _inside(base: Path, value: str, key: str, trusted: bool = False) -> str:
    """The absolute path of ``value`` relative to ``base``; a path that leaves the case folder
    (absolute, or through '..' or a link) is a ConfigError naming the key."""
    if len(value) > 4096 or "\x00" in value:
        raise ConfigError(f"{key} = {value[:40]!r}...: not a usable path")
    root = base.resolve()
    p = (base / value).resolve()
    shipped = _builtin_path("dambreak").parent.resolve()      # the package's own data
    if not trusted and p != root and root not in p.parents and shipped not in p.parents:
        raise ConfigError(f"{key} = {value!r}: the path leaves the case file's folder {str(root)!r}")
    return str(p)


def _resolve_paths(data: dict, base: Path, trusted: bool = False) -> None:
    wm = data.get("wavemaker")
    if isinstance(wm, dict) and isinstance(wm.get("file"), str):
        wm["file"] = _inside(base, wm["file"], "wavemaker.file", trusted)
    probes = data.get("probes")
    for i, p in enumerate(probes if isinstance(probes, list) else []):
        if isinstance(p, dict) and isinstance(p.get("data"), str):
            p["data"] = _inside(base, p["data"], f"probes.{i}.data", trusted)


def validate_case(data: dict) -> Case:
    """Validate a raw case table; one-line ConfigError on failure."""
    try:
        return Case.model_validate(data)
    except ValidationError as e:
        raise ConfigError(format_validation_error(e, model=Case)) from None
    except (ValueError, TypeError, ArithmeticError) as e:  # geometry checks outside pydantic
        raise ConfigError(str(e).splitlines()[0] if str(e) else type(e).__name__) from None


def check_data_files(case: Case) -> None:
    for i, p in enumerate(case.probes):
        if p.data is not None and not Path(p.data).is_file():
            raise ConfigError(f"probes.{i}.data = {p.data!r} ({p.name}): no such file")


def load_case(name_or_path: str | Path, overrides: Iterable[str] = (), trusted: bool = False) -> Case:
    """Read, override, validate: the resolved :class:`Case`.  Data paths must stay inside the
    case file's folder, unless ``trusted`` (a case.toml that coastsph wrote into a run folder,
    whose paths are already absolute)."""
    data, base = read_case_file(name_or_path)
    for a in overrides:
        apply_override(data, a)
    _resolve_paths(data, base, trusted)
    case = validate_case(data)
    check_data_files(case)
    return case


def case_to_toml(case: Case) -> str:
    """The fully resolved case as TOML (every key, defaults included; None values omitted)."""
    import tomli_w
    d = case.model_dump(mode="json", exclude_none=True)
    return tomli_w.dumps(d, multiline_strings=False)
