"""The applications on top of the library.

- :mod:`.runner` - :func:`run_case`: a case to a run folder (outputs, probes, checkpoints, logs).
- :mod:`.validate` - a run's report against its measurements; :mod:`.report` - its design
  answers beside EurOtop and Goda (:mod:`coastsph.design`).
- :mod:`.sweep` - parameter sweeps on Dask.
- :mod:`.cli` - the ``coastsph`` command.
"""
