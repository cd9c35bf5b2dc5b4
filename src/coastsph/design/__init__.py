"""Design-manual predictions to set beside a simulation: EurOtop (2018) mean overtopping and
run-up (:mod:`.eurotop`)."""

from .eurotop import (Prediction, breaker_parameter, discharge_uncertainty,
                      overtopping_smooth_slope, overtopping_vertical_wall, runup_smooth_slope,
                      vertical_wall_impulsive, wavelength_m10)

__all__ = ["Prediction", "breaker_parameter", "discharge_uncertainty", "overtopping_smooth_slope",
           "overtopping_vertical_wall", "runup_smooth_slope", "vertical_wall_impulsive",
           "wavelength_m10"]
