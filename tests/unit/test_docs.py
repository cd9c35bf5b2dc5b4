"""The README's parameter table is the generated one (one source of truth: params.py)."""

from pathlib import Path

from coastsph.params import parameter_table


def test_readme_parameter_table_is_current():
    readme = (Path(__file__).parents[2] / "README.md").read_text()
    assert parameter_table() in readme, "regenerate the README table with 'coastsph params'"
