"""The SPH core: particles, the model's equations and its integrators (Numba kernels).

Nothing here reads a case file; :class:`~coastsph.sph.model.Model` takes particles and the
settings of :mod:`.settings`.

- :mod:`.particles` - :class:`Particles`, the structure of arrays, and the particle kinds.
- :mod:`.kernels` - the Wendland C2 kernel (Eq. 2-3); :mod:`.eos` - Tait's equation (Eq. 13).
- :mod:`.terms` - one small pair function per term (pressure, viscosity, SPS, XSPH, continuity,
  density diffusion, artificial pressure).
- :mod:`.neighbours` - the cell list; :mod:`.interaction` - the fused neighbour loop that sums
  the terms.
- :mod:`.mdbc` - modified dynamic boundary conditions (wall particles from ghost nodes).
- :mod:`.filters` - density filters (MLS, Shepard); :mod:`.xsph_density` - continuity with the
  XSPH velocity; :mod:`.shifting` - particle shifting.
- :mod:`.damping` - damping zones; :mod:`.motion` - prescribed motions of moving boundaries;
  :mod:`.settle` - the damped settling before t = 0.
- :mod:`.settings` - :class:`PhysicsParams` and :class:`TimeParams`, every numerical parameter.
- :mod:`.model` - :class:`Model`: the state and one ``step(dt)`` (predictor-corrector or Verlet).
- :mod:`.threads` - how many threads the kernels run on.

The package imports nothing on its own so that :func:`coastsph.sph.threads.prepare` runs before
Numba starts its threads; import the modules by name.
"""
