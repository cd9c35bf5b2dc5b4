"""Case files: TOML (stdlib ``tomllib``) validated by :class:`coastsph.case.schema.Case`.

``load_case(name_or_path, overrides)`` reads a built-in case (``coastsph cases``) or a file,
applies ``--set a.b=value`` overrides (values parsed as TOML, else taken as strings; list items
addressed by index, e.g. ``probes.0.x=3.5``), and validates.  Every failure is a
:class:`~coastsph.config.errors.ConfigError` whose one-line message names the key and the value; an
unknown key names the nearest valid one; this holds for any file or override, however
pathological (nested more than ``MAX_DEPTH`` deep, integers beyond TOML's 64 bits or with
thousands of digits, keys that are not valid text, folders, unreadable or vanishing files,
unusable data paths).  Paths in the case (probe data files) are relative to the
case file's folder; built-in cases find theirs in the package.
"""

from __future__ import annotations

import difflib
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any, Iterable

from pydantic import ValidationError

from ..config.errors import ConfigError, format_validation_error, one_line, shown_key
from .geometry import validate_case_geometry
from .schema import Case

MAX_CASE_BYTES = 1_000_000
MAX_DEPTH = 32          # nesting of arrays and tables (a real case nests 4 deep)
INT64 = 2 ** 63         # TOML integers are 64-bit signed


def _shown(s: str) -> str:
    """``repr`` of a path or value for a message, shortened."""
    r = repr(s)
    return r if len(r) <= 200 else r[:197] + "..."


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
    c = f"case = {_shown(s)}"
    if s in builtin_cases():
        path = _builtin_path(s)
        base = path.parent / "data"
    else:
        path = Path(s)
        try:
            exists, is_file, is_dir = path.exists(), path.is_file(), path.is_dir()
        except (OSError, ValueError) as e:            # e.g. a name too long
            raise ConfigError(f"{c}: not a usable path ({getattr(e, 'strerror', None) or e})") from None
        if not path.suffix and not exists:
            near = difflib.get_close_matches(s, list(builtin_cases()), n=1)
            hint = f" (did you mean {near[0]!r}?)" if near else ""
            raise ConfigError(f"{c}: not a built-in case{hint} and no such file; see "
                              "'coastsph cases'")
        if is_dir:
            raise ConfigError(f"{c}: a folder, not a case file")
        if not is_file:
            raise ConfigError(f"{c}: no such case file")
        base = path.parent
    try:
        size = path.stat().st_size
        if size > MAX_CASE_BYTES:
            raise ConfigError(f"{c}: file is {size} bytes (more than {MAX_CASE_BYTES})")
        with open(path, "rb") as fh:                  # at most the limit, even if it grew
            raw = fh.read(MAX_CASE_BYTES + 1)
        if len(raw) > MAX_CASE_BYTES:
            raise ConfigError(f"{c}: file is more than {MAX_CASE_BYTES} bytes")
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise ConfigError(f"{c}: not UTF-8 text") from None
    except OSError as e:                              # vanished, permission denied, ...
        raise ConfigError(f"{c}: cannot read ({e.strerror or e})") from None
    except MemoryError:
        raise ConfigError(f"{c}: out of memory reading it") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"{c}: TOML syntax error: {one_line(str(e))}") from None
    except (RecursionError, MemoryError, ValueError) as e:
        raise ConfigError(f"{c}: {_toml_trouble(e)}") from None
    return data, base


def _toml_trouble(e: BaseException) -> str:
    """What tomllib choked on, other than a syntax error, in words."""
    if isinstance(e, RecursionError):
        return "arrays or tables nested too deeply"
    if isinstance(e, MemoryError):
        return "out of memory parsing it"
    if "digits" in str(e):           # int() refuses more than sys.get_int_max_str_digits()
        return "an integer with too many digits"
    return f"unreadable value ({one_line(str(e))})"


def parse_value(text: str) -> Any:
    """A command-line value: TOML syntax (numbers, booleans, arrays, inline tables, quoted
    strings), otherwise the text as a string."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text
    except (RecursionError, MemoryError, ValueError) as e:
        raise ConfigError(f"value {_shown(text)}: {_toml_trouble(e)}") from None


def _index(k: str) -> int | None:
    """A list index given as a key part ('0', '12'), else None."""
    return int(k) if len(k) <= 9 and k.isascii() and k.isdigit() else None


def apply_override(data: dict, assignment: str) -> None:
    """Apply ``a.b.c=value`` to the raw case table (creating tables as needed)."""
    if "=" not in assignment:
        raise ConfigError(f"--set {_shown(assignment)}: expected key=value")
    key, _, text = assignment.partition("=")
    parts = [k.strip() for k in key.strip().split(".")]
    if not all(parts):
        raise ConfigError(f"--set {_shown(assignment)}: empty key")
    key = shown_key(parts)
    node: Any = data
    for i, k in enumerate(parts[:-1]):
        path = shown_key(parts[: i + 1])
        if isinstance(node, list):
            j = _index(k)
            if j is None or j >= len(node):
                raise ConfigError(f"--set {key}: {path} is not an item of a list of {len(node)}")
            node = node[j]
        else:
            node = node.setdefault(k, {})
        if not isinstance(node, (dict, list)):
            raise ConfigError(f"--set {key}: {path} is a value, not a table")
    last = parts[-1]
    try:
        value = parse_value(text.strip())
    except ConfigError as e:
        raise ConfigError(f"--set {key}: {e}") from None
    if isinstance(node, list):
        j = _index(last)
        if j is None or j >= len(node):
            raise ConfigError(f"--set {key}: not an item of a list of {len(node)}")
        node[j] = value
    else:
        node[last] = value


def _inside(base: Path, value: str, key: str, trusted: bool = False) -> str:
    """The absolute path of ``value`` relative to ``base``; a path that leaves the case folder
    (absolute, or through '..' or a link) is a ConfigError naming the key."""
    if len(value) > 4096 or "\x00" in value:
        raise ConfigError(f"{key} = {value[:40]!r}...: not a usable path")
    try:
        root = base.resolve()
        p = (base / value).resolve()
    except (OSError, RuntimeError, ValueError) as e:   # a symlink loop, a name too long
        raise ConfigError(f"{key} = {_shown(value)}: not a usable path ({one_line(str(e))})") from None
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


def _check_raw(data) -> None:
    """Refuse, naming the key, what no case key can hold and what would trip up the validation
    or its messages: nesting deeper than MAX_DEPTH, a key that is not (valid Unicode) text, an
    integer outside TOML's 64 bits.  Iterative, so a deep table cannot exhaust the stack."""
    stack = [(data, ())]
    while stack:
        v, path = stack.pop()
        if len(path) > MAX_DEPTH:
            raise ConfigError(f"{shown_key(path[:MAX_DEPTH])}: arrays or tables nested more than "
                              f"{MAX_DEPTH} deep")
        if isinstance(v, dict):
            for k, x in v.items():
                if not isinstance(k, str):
                    raise ConfigError(f"{shown_key(path + (repr(k),))}: a key must be text, not "
                                      f"{type(k).__name__}")
                try:
                    k.encode("utf-8")
                except UnicodeEncodeError:
                    raise ConfigError(f"{shown_key(path + (k,))}: a key must be valid Unicode "
                                      "text") from None
                stack.append((x, path + (k,)))
        elif isinstance(v, (list, tuple)):
            stack.extend((x, path + (i,)) for i, x in enumerate(v))
        elif isinstance(v, int) and not isinstance(v, bool) and not -INT64 <= v < INT64:
            shown = str(v) if v.bit_length() < 128 else \
                f"<an integer of about {int(v.bit_length() * 0.30103) + 1} digits>"
            raise ConfigError(f"{shown_key(path)} = {shown}: an integer outside the 64-bit range "
                              "of TOML")


def validate_case(data: dict) -> Case:
    """Validate a raw case table: the schema (:class:`Case`), then the checks that need the case's
    geometry (:func:`~coastsph.case.geometry.validate_case_geometry`); one-line ConfigError on
    failure."""
    _check_raw(data)
    try:
        case = Case.model_validate(data)
        validate_case_geometry(case)     # what needs the geometry, after the schema
        return case
    except ValidationError as e:
        raise ConfigError(format_validation_error(e, model=Case)) from None
    except ArithmeticError as e:                         # e.g. an overflow in a geometry check
        raise ConfigError(f"a number too large or too small to compute with "
                          f"({type(e).__name__}: {one_line(str(e))})") from None
    except (ValueError, TypeError) as e:                 # geometry checks outside pydantic
        raise ConfigError(one_line(str(e)) if str(e) else type(e).__name__) from None
    except RecursionError:
        raise ConfigError("the case is nested too deeply to validate") from None
    except MemoryError:
        raise ConfigError("out of memory validating the case") from None


def check_data_files(case: Case) -> None:
    for i, p in enumerate(case.probes):
        if p.data is None:
            continue
        try:
            ok = Path(p.data).is_file()
        except (OSError, ValueError) as e:                 # e.g. a name too long
            raise ConfigError(f"probes.{i}.data = {_shown(p.data)} ({p.name}): not a usable path "
                              f"({getattr(e, 'strerror', None) or e})") from None
        if not ok:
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
