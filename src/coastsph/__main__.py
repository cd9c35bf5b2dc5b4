"""``python -m coastsph``: the command line (:mod:`coastsph.app.cli`)."""

from .app.cli import main

main()
