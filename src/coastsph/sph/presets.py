"""Named numerical sets (``physics.preset``): the one place that says what each preset sets.

- ``"coastal"`` (the default): the defaults of :class:`coastsph.sph.settings.PhysicsParams` and
  :class:`~coastsph.sph.settings.TimeParams` as they stand, with nothing added: h = 2 spacings;
  mDBC walls carrying the fluid's pressure (Adami et al. 2012; wall Riemann pressure,
  no-penetration); density diffusion delta = 0.1 (Fourtakas et al. 2019, as DualSPHysics) in
  place of the MLS filter; Fickian shifting (Lind et al. 2012) with its share in continuity in
  place of XSPH; laminar viscosity + SPS; predictor-corrector with the adaptive step.  Each
  particle's density then follows the kernel sum of the positions it actually moves to, so the
  particles do not pack over a long record (docs/validation/packing.md), and no option undoes
  another's.  A solitary-wave piston follows the exact solitary wave.
- ``"paper"``: the model of Mahmoudi et al. (2014) as the paper gives it: h = 1.3 spacings,
  dynamic boundary particles, the MLS filter every 30 steps, XSPH 0.5, laminar + SPS, the
  predictor-corrector at the fixed dt = 5e-5 s of the paper's Section 2.5, and the solitary wave
  of Eq. 17-18.

Any key a case gives itself overrides its preset's.  To add a preset: one entry in
:data:`PRESETS` (physics keys, time keys, and the solitary piston's motion).
"""

from __future__ import annotations

from typing import Any

#: preset name -> {"physics": {...}, "time": {...}, "solitary_motion": str}
PRESETS: dict[str, dict[str, Any]] = {
    "coastal": {"physics": {}, "time": {}, "solitary_motion": "exact"},
    "paper": {
        "physics": {
            "h_factor": 1.3,
            "boundary": "dbc",
            "density_filter": "mls",
            "filter_every": 30,
            "filter_interval": None,
            "xsph_eps": 0.5,
            "density_diffusion": 0.0,
            "shifting": "none",
            "viscosity": "laminar",
            "sps": True,
            "artificial_pressure": 0.0,
        },
        "time": {"scheme": "predictor-corrector", "dt_mode": "fixed", "dt": 5.0e-5},
        "solitary_motion": "eq17-18",
    },
}

DEFAULT = "coastal"


def fill(data: dict, section: str, preset: str) -> dict:
    """``data`` (a case's ``[physics]`` or ``[time]`` table as given) with the preset's values
    under the keys it does not set itself."""
    values = PRESETS[preset][section]
    return {**values, **data} if values else data
