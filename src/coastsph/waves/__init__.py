"""Wave theory and wave analysis, usable on any series (measured or simulated)."""

from .analysis import (Agreement, SeaState, Separation, Spectrum, ZeroCrossing, agreement, resample,
                       sea_state, separate, spectrum, transmission, zero_crossing)
from .theory import (celerity, flap_transfer, group_velocity, piston_transfer, solitary_celerity,
                     solitary_n, solitary_profile, stokes2_elevation, wavelength, wavenumber)

__all__ = ["Agreement", "SeaState", "sea_state", "Separation", "Spectrum", "ZeroCrossing", "agreement", "resample",
           "separate", "spectrum", "transmission", "zero_crossing", "celerity", "flap_transfer",
           "group_velocity", "piston_transfer", "solitary_celerity", "solitary_n",
           "solitary_profile", "stokes2_elevation", "wavelength", "wavenumber"]
