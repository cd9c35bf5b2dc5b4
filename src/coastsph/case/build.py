"""Case -> geometry -> particles -> model: the one place a case becomes a runnable model."""

from __future__ import annotations

from dataclasses import dataclass, field


from ..sph.eos import tait_b
from .geometry import FlumeGeometry, build_particles, check_particles, has_paddle
from ..sph.model import Domain, Model
from .schema import Case
from ..sph.settings import sound_speed


@dataclass
class Built:
    """A case turned into a model, with its geometry (for probes and plots)."""

    case: Case
    geometry: FlumeGeometry
    model: Model
    depth: float        # m, the water depth h0 that sets the speed of sound
    settled: dict = field(default_factory=dict)   # settling steps and residual speed


def build(case: Case, check: bool = True, settle: bool = True) -> Built:
    """Geometry, particles (hydrostatic), domain and model of a validated case.  With ``check``
    the particle set is checked for overlaps, leaks and gaps (ConfigError); with ``settle`` still
    water is relaxed first (:mod:`coastsph.sph.settle`, ``water.settle_time``)."""
    geo = FlumeGeometry.from_case(case)
    ph = case.physics
    dx = case.spacing
    F, surf = geo.fluid_points()
    if len(F) == 0:
        from ..config.errors import ConfigError
        raise ConfigError("water: no fluid particle fits (water shallower than one spacing, or "
                          "every wet point inside a structure)")
    depth = float(surf.max() - (F[:, 1].min() - 0.5 * dx))
    c0 = sound_speed(ph, depth)
    B = tait_b(c0, ph.rho0, ph.gamma)
    p = build_particles(geo, ph.rho0, ph.gravity, B, ph.gamma, fluid=(F, surf))
    open_ends = []
    if case.inlet is not None or case.outlet is not None:
        from .open_boundaries import make as make_open_ends
        open_ends = make_open_ends(case, geo.represented_level, B, ph.h_factor * dx)
        for ob in open_ends:
            p = p.concat(ob.initial_particles())
    if check:
        check_particles(p, geo)
    L, H = case.flume.length, case.flume.height
    margin = (ph.boundary_layers + 2) * dx
    zb = float(geo.ground_z.min())
    from .open_boundaries import reach_outside
    out_l, out_r = reach_outside(case)
    # the box particles must stay in: walls (and open ends' buffers) plus a quarter of their
    # height for splashes
    dom = Domain(-margin - 2 * out_l, L + margin + 2 * out_r, zb - margin,
                 H + 0.25 * (H - zb) + margin)
    motions = {}
    if has_paddle(case):
        from .geometry import PADDLE_GROUP
        from ..wavemakers import make_wavemaker, paddle_site
        site = paddle_site(case, level=geo.represented_level)
        motions[PADDLE_GROUP] = make_wavemaker(case.wavemaker, site)
    model = Model(p, ph, dx, depth, dom, motions=motions, time_params=case.time)
    model.open_boundaries = open_ends
    if case.damping:
        from ..sph.damping import Damping
        model.dampers = [Damping(z.x0, z.x1, z.rate) for z in case.damping]
    built = Built(case, geo, model, depth)
    if settle:
        from ..sph.settle import settle as relax
        built.settled = relax(model, settle_time(case))
    return built


def settle_time(case: Case) -> float:
    """The settling duration (s): ``water.settle_time``, or 0.3 s for still water without water
    blocks (a dam-break column must not settle) and without an initial wave, else 0."""
    w = case.water
    if w.settle_time is not None:
        return w.settle_time
    return 0.3 if (w.level is not None and not w.blocks and case.initial_wave is None) else 0.0
