"""The documentation: docs/parameters.md is the generated table (one source of truth: the schema),
every relative link in the README and docs/*.md points at a file that exists, and the user-facing
docs carry no tracker references."""

import re
import runpy
from pathlib import Path

import pytest

from coastsph.case.schema import parameter_table

ROOT = Path(__file__).parents[2]
DOCS = ROOT / "docs"
# written later, once the engine refactor lands; the README links to it already
PENDING = {DOCS / "extending.md"}


def _pages(findings: bool = False):
    """The README and the user pages of docs/, with the findings pages of docs/validation/."""
    pages = [ROOT / "README.md", *sorted(DOCS.glob("*.md"))]
    return pages + sorted(DOCS.glob("validation/*.md")) if findings else pages


def _anchors(text: str) -> set[str]:
    """GitHub's heading anchors: lower case, punctuation dropped, spaces to hyphens."""
    return {re.sub(r"[^\w\- ]", "", h.strip().lower()).replace(" ", "-")
            for h in re.findall(r"^#+ (.+)$", text, flags=re.M)}


def test_parameters_page_is_current():
    text = (DOCS / "parameters.md").read_text()
    assert parameter_table() in text, "regenerate it with 'python tools/make_parameters.py'"
    render = runpy.run_path(str(ROOT / "tools" / "make_parameters.py"))["render"]
    assert text == render(), "regenerate it with 'python tools/make_parameters.py'"
    assert "python tools/make_parameters.py" in text.split("| key |")[0]   # the note says how


def test_docs_hold_no_code():
    # docs/ is for users: the study scripts are in studies/, the generator in tools/
    assert not sorted(DOCS.rglob("*.py"))
    assert (ROOT / "studies" / "study_io.py").is_file()


def test_every_key_of_every_table_is_documented():
    # the optional tables ([wavemaker], [initial_wave]) and every wave maker's own keys included
    from coastsph.case.initial_wave import InitialWaveConfig
    from coastsph.wavemakers.registry import DEFAULT_WAVE, REGISTRY
    table = parameter_table()
    for maker in REGISTRY.values():
        for key in maker.config.model_fields:
            assert f"| `wavemaker.{key}` |" in table, key
    assert f"| `wavemaker.wave` | {DEFAULT_WAVE} |" in table
    for key in InitialWaveConfig.model_fields:
        assert f"| `initial_wave.{key}` |" in table, key
    for kind in ('"surface"', '"runup"', '"seawall"'):
        assert kind in table


def test_readme_points_at_the_moved_sections():
    readme = (ROOT / "README.md").read_text()
    for page in ("parameters.md", "model.md", "validation.md", "performance.md", "extending.md"):
        assert f"](docs/{page})" in readme, page
    assert "| key | default | unit | meaning |" not in readme     # the table lives in docs/


@pytest.mark.parametrize("page", _pages(findings=True), ids=lambda p: str(p.relative_to(ROOT)))
def test_relative_links_resolve(page):
    text = page.read_text()
    broken = []
    for target in re.findall(r"\]\(([^)\s]+)\)", text):
        if re.match(r"[a-z]+://", target):
            continue
        path, _, anchor = target.partition("#")
        dest = (page.parent / path).resolve() if path else page.resolve()
        if dest in PENDING:
            continue
        if not dest.exists() or (anchor and anchor not in _anchors(dest.read_text())):
            broken.append(target)
    assert not broken, f"{page.name}: {broken}"


@pytest.mark.parametrize("page", _pages(), ids=lambda p: str(p.relative_to(ROOT)))
def test_no_tracker_references(page):
    text = page.read_text()
    hits = re.findall(r".{0,30}(?:\b[Ii]ssues?\b(?: \d+|'s)|#\d+\b).{0,30}", text)
    assert not hits, hits
