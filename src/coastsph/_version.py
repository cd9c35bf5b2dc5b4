"""The version of coastsph (read by pyproject.toml, written into every run's outputs)."""

__version__ = "0.4.0"
