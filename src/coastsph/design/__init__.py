"""Design-manual predictions to set beside a simulation: EurOtop (2018) mean overtopping,
individual volumes and run-up (:mod:`.eurotop`); Goda's (2000) wave pressures, force and moment
on an upright wall, with Takahashi's impulsive coefficient (:mod:`.goda`).  The design answers
of a run's report, which set these beside the run, are :mod:`coastsph.app.report`."""

from .eurotop import (Prediction, VolumeDistribution, breaker_parameter, discharge_uncertainty,
                      overtopping_smooth_slope, overtopping_vertical_wall, overtopping_volumes,
                      runup_smooth_slope, vertical_wall_impulsive, wavelength_m10)
from .goda import GodaLoad, goda_wall, takahashi_impulsive

__all__ = ["GodaLoad", "Prediction", "VolumeDistribution", "goda_wall", "breaker_parameter",
           "discharge_uncertainty", "overtopping_smooth_slope", "overtopping_vertical_wall",
           "overtopping_volumes", "runup_smooth_slope", "takahashi_impulsive",
           "vertical_wall_impulsive", "wavelength_m10"]
