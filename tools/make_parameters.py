"""Regenerate ``docs/parameters.md`` from :mod:`coastsph.case.schema`, the one source of truth.

    python tools/make_parameters.py           # rewrite docs/parameters.md
    python tools/make_parameters.py --check   # exit 1 (and say so) if it is out of date

``tests/unit/test_docs.py`` fails when the committed file differs from :func:`render`.
"""

from __future__ import annotations

import sys
from pathlib import Path

PATH = Path(__file__).resolve().parents[1] / "docs" / "parameters.md"


def render() -> str:
    """The whole text of ``docs/parameters.md``: a short note and the generated table."""
    from coastsph.case.schema import parameter_table
    return (
        "# Parameters\n\n"
        "*Generated from `coastsph.case.schema`: do not edit by hand. Regenerate with "
        "`python tools/make_parameters.py`; `coastsph params` prints the same table.*\n\n"
        "Every key of a case file, with its default, unit and meaning. Keys are written as in\n"
        "`--set key=value`; `[]` marks the items of a list (`probes.0.x` in `--set`). A key that\n"
        "applies to one type of item names it, e.g. (type = \"seawall\").\n\n"
        + parameter_table() + "\n")


def main(argv: list[str]) -> int:
    text = render()
    if "--check" in argv:
        if not PATH.is_file() or PATH.read_text() != text:
            print(f"{PATH} is out of date: run python tools/make_parameters.py", file=sys.stderr)
            return 1
        return 0
    PATH.write_text(text)
    print(f"wrote {PATH}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
