"""Paddle motions and wave-maker configuration (issue 4)."""

import json
import math

import numpy as np
import pytest

from coastsph.case.load import validate_case
from coastsph.config.errors import ConfigError
from coastsph.wavemakers.bichromatic import BichromaticConfig, BichromaticPaddle
from coastsph.wavemakers import (REGISTRY, ActiveAbsorption, FileConfig, FilePaddle, FocusedConfig,
                                 IrregularConfig, PaddleSite, RegularConfig, RegularPaddle,
                                 SolitaryConfig, SolitaryPiston, WaveMaker, WaveMakerConfig,
                                 make_wavemaker, paddle_amplitude, paddle_x, ramp)
from coastsph.waves import piston_transfer, wavenumber


def test_solitary_piston_eq17_stroke_start_and_speed():
    H, h = 0.07, 0.2
    s = SolitaryPiston(H, h)
    assert s.motion(0.0) == (0.0, 0.0)
    assert s.stroke == pytest.approx(4 * math.sqrt(H * (H + h) / 3), rel=1e-3)  # Goring's stroke
    X, U = s.motion(s.crest_time)
    assert X == pytest.approx(0.5 * s.stroke, rel=1e-3)
    c = math.sqrt(9.81 * (H + h))
    assert U == pytest.approx(c * H / (h + H), rel=1e-6)      # dX/dt = C eta / (h + eta) at the crest
    ts = np.linspace(0, 2 * s.crest_time, 400)
    xs = [s.motion(t)[0] for t in ts]
    assert np.all(np.diff(xs) >= -1e-12)                        # forward only


def test_regular_piston_first_order_stroke_and_ramp():
    H, T, h = 0.04, 1.2, 0.3
    p = RegularPaddle(H, T, h, ramp_periods=2.0)
    kh = wavenumber(2 * math.pi / T, h) * h
    assert p.stroke == pytest.approx(H / piston_transfer(kh))
    assert p.motion(0.0) == (0.0, 0.0)
    ts = np.arange(2 * T, 6 * T, 0.001)
    X = np.array([p.motion(t)[0] for t in ts])
    assert X.max() == pytest.approx(0.5 * p.stroke, rel=1e-4)
    # the velocity is the derivative of the displacement, ramp included
    for t in (0.3, 1.1, 2.5, 3.7):
        d = 1e-6
        num = (p.motion(t + d)[0] - p.motion(t - d)[0]) / (2 * d)
        assert p.motion(t)[1] == pytest.approx(num, rel=1e-6, abs=1e-9)
    assert ramp(0.5, 1.0)[0] == pytest.approx(0.5) and ramp(2.0, 1.0) == (1.0, 0.0)


def test_second_order_adds_a_double_frequency_stroke():
    p1 = RegularPaddle(0.04, 1.2, 0.3, ramp_periods=0, order=1)
    p2 = RegularPaddle(0.04, 1.2, 0.3, ramp_periods=0, order=2)
    kh = p1.k * 0.3
    expect = 0.04 ** 2 / (32 * 0.3) * (3 * math.cosh(kh) / math.sinh(kh) ** 3 - 2 / p1.transfer)
    assert p2.a2 == pytest.approx(expect) and p1.a2 == 0.0
    t = 0.1
    assert p2.motion(t)[0] - p1.motion(t)[0] == pytest.approx(expect * math.sin(2 * p1.omega * t))


def test_flap_rotates_about_its_hinge():
    p = RegularPaddle(0.04, 1.2, 0.3, ramp_periods=0, kind="flap", x_face=0.1, z_hinge=0.0, arm=0.3)
    zref = np.array([0.0, 0.15, 0.3])
    xref = np.full(3, 0.1)
    t = 0.3 * 1.2 / 4 * 4 / 1.2 * 0.3
    x, z, u, w = p.state(t, xref, zref)
    X = p.motion(t)[0]
    assert x[0] == pytest.approx(0.1) and z[0] == pytest.approx(0.0)     # the hinge stays put
    assert x[2] - 0.1 == pytest.approx(0.3 * math.sin(math.atan2(X, 0.3)))
    assert np.allclose(np.hypot(x - 0.1, z), zref)                       # rigid rotation
    assert u[2] == pytest.approx(p.motion(t)[1] * 0.3 / (0.3 ** 2 + X ** 2) * z[2], rel=1e-9)


def test_file_paddle_interpolates_and_holds():
    f = FilePaddle(np.array([0.0, 1.0, 2.0]), np.array([0.1, 0.2, 0.1]))
    assert f.motion(0.5) == (pytest.approx(0.05), pytest.approx(0.1))
    assert f.motion(1.5) == (pytest.approx(0.05), pytest.approx(-0.1))
    assert f.motion(3.0) == (pytest.approx(0.0), 0.0)


def test_exact_solitary_piston_moves_with_the_exact_waves_flux():
    """The exact paddle's velocity is c eta / (d + eta) of the exact wave at its own position,
    its stroke the wave's volume over the depth, and it is smooth, forward only and stops."""
    from coastsph.waves.solitary_exact import solve
    from coastsph.wavemakers.solitary import ExactSolitaryPiston
    H, h = 0.07, 0.2
    s = ExactSolitaryPiston(H, h)
    wave = solve(H, h)
    assert s.c == pytest.approx(wave.celerity, rel=1e-12)
    assert s.motion(0.0) == (0.0, 0.0)
    grid = np.linspace(-wave.half_length, wave.half_length, 20001)
    volume = float(np.sum(wave.elevation(grid)) * (grid[1] - grid[0]))
    assert s.stroke == pytest.approx(volume / h, rel=2e-3)
    # against Eq. 17-18: the same rule with the KdV wave makes a longer stroke (more volume)
    assert SolitaryPiston(H, h).stroke > 1.05 * s.stroke
    ts = np.linspace(0.0, s._tau[-1] + 0.5, 801)
    X = np.array([s.motion(t)[0] for t in ts])
    U = np.array([s.motion(t)[1] for t in ts])
    assert np.all(np.diff(X) >= -1e-12) and s.motion(ts[-1]) == (s.stroke, 0.0)
    # U is dX/dt, and at every time the flux of the wave at the paddle
    k = slice(1, -1)
    np.testing.assert_allclose(U[k], np.gradient(X, ts)[k], atol=2e-3)
    for t in (0.8, s.crest_time, 1.6):
        x, u = s.motion(t)
        eta = float(wave.elevation(np.array([x]), x_crest=s.c * t - s.s0)[0])
        assert u == pytest.approx(s.c * eta / (h + eta), rel=1e-4, abs=1e-6)
    x, u = s.motion(s.crest_time)                       # fastest where the crest passes
    assert u == pytest.approx(s.c * H / (h + H), rel=2e-3)


BASE = {"spacing": 0.02, "flume": {"length": 6.0, "height": 0.5}, "water": {"level": 0.2}}


@pytest.mark.parametrize("wm, msg", [
    ({"wave": "solitary", "height": 0.25}, "wavemaker.height = 0.25 m is not smaller than the water depth"),
    ({"wave": "solitary", "height": 0.17}, "breaks at the paddle"),
    ({"wave": "solitary", "height": 0.152}, "the exact solitary wave is solved up to H/h = 0.75"),
    ({"wave": "regular", "height": 0.1, "period": 0.6}, "Miche limit"),
    ({"wave": "regular", "height": 0.05}, "period"),
    ({"wave": "file"}, "file"),
    ({"wave": "file", "file": "/nonexistent/paddle.txt"}, "wavemaker.file = '/nonexistent/paddle.txt': no such file"),
    ({"wave": "solitary", "height": 0.05, "active_absorption": True}, "active_absorption"),
    ({"wave": "regular", "height": 0.05, "period": 60.0}, "past the middle of the flume"),
    ({"wave": "regular", "height": 0.05, "period": 1.5, "type": "wedge"}, "wavemaker.type"),
])
def test_wavemaker_errors_name_the_key(wm, msg):
    with pytest.raises(ConfigError, match=msg.replace("(", r"\(").replace(")", r"\)")):
        try:
            validate_case({**BASE, "wavemaker": wm})
        except ConfigError:
            raise
        except Exception as e:  # noqa: BLE001 - the loader turns these into ConfigError
            raise AssertionError(f"not a ConfigError: {e!r}")


def test_no_still_water_no_wavemaker():
    with pytest.raises(ConfigError, match="wavemaker: needs still water"):
        validate_case({**BASE, "water": {"blocks": [{"x0": 0, "x1": 1, "z0": 0, "z1": 0.2}]},
                       "wavemaker": {"wave": "solitary", "height": 0.05}})


def test_paddle_particles_replace_the_left_wall():
    from coastsph import build
    from coastsph.case.geometry import PADDLE_GROUP
    from coastsph.sph.particles import FLUID, MOVING
    c = validate_case({**BASE, "wavemaker": {"wave": "regular", "height": 0.03, "period": 1.2}})
    b = build(c, settle=False)
    p = b.model.particles
    mv = p.kind == MOVING
    assert mv.sum() > 3 * 20 and np.all(p.group[mv] == PADDLE_GROUP)
    xp = p.x[mv].max() + 0.5 * 0.02
    assert p.x[p.kind == FLUID].min() == pytest.approx(xp + 0.01)
    wm = b.model.motions[PADDLE_GROUP]
    assert wm.x_face == pytest.approx(xp)                           # rest position given to it
    assert xp >= wm.max_backward_excursion == wm.max_excursion > 0  # room to move back
    assert not np.any((p.kind == 1) & (p.x < 0) & (p.z > 0))     # no left wall


def test_active_absorption_pushes_back_against_a_surplus():
    from types import SimpleNamespace
    from coastsph.sph.particles import Particles
    target = RegularPaddle(0.04, 1.2, 0.3, ramp_periods=0, x_face=0.1)
    a = ActiveAbsorption(target, depth=0.3, level=0.3, spacing=0.02)
    face = 0.1 + target.displacement(0.3)                                # the face at t = 0.3 s
    p = Particles.new(face + np.array([0.01, 0.07]), np.array([0.34, 0.2]), 0)  # water 0.05 m high
    model = SimpleNamespace(particles=p, time=0.3)                       # target eta(0.3) = 0
    a.after_step(model, 1e-3)
    eta = 0.34 + 0.01 - 0.3
    assert a.uc == pytest.approx(-math.sqrt(9.81 / 0.3) * (eta - target.target_elevation(0.3)))
    assert a.uc < 0 and a.motion(0.3)[1] == pytest.approx(target.motion(0.3)[1] + a.uc)


# --- the wave-maker API: base class, registry, placement ------------------------------------------

class _Creep(WaveMaker):
    """The smallest wave maker: X = 0.01 t (m), nothing but the two abstract members."""

    def motion(self, t):
        return 0.01 * t, 0.01

    @property
    def max_excursion(self):
        return 0.02


def test_the_base_class_defaults_and_its_abstract_members():
    with pytest.raises(TypeError):
        WaveMaker()                                            # motion, max_excursion abstract
    m = _Creep()
    assert (m.kind, m.x_face, m.z_hinge, m.arm) == ("piston", 0.0, 0.0, None)
    assert m.displacement(2.0) == pytest.approx(0.02) and m.face_x(2.0) == pytest.approx(0.02)
    assert m.max_backward_excursion == m.max_excursion        # symmetric unless told otherwise
    assert m.get_state() == {} and m.set_state({}) is None and m.after_step(None, 1e-3) is None
    with pytest.raises(NotImplementedError):
        m.target_elevation(0.0)
    with pytest.raises(NotImplementedError):
        _Creep.from_config(RegularConfig(height=0.03, period=1.2), PaddleSite(0.3, 0.3, 0.02))
    x, z, u, w = m.state(1.0, np.array([0.0, -0.02]), np.array([0.1, 0.2]))
    assert np.allclose(x, [0.01, -0.01]) and np.allclose(z, [0.1, 0.2]) and np.allclose(u, 0.01)
    assert np.all(w == 0)


def test_translation_is_a_motion_with_no_op_hooks():
    from coastsph.sph.motion import Motion, constant_velocity
    t = constant_velocity(0.1)
    assert isinstance(t, Motion) and isinstance(_Creep(), Motion)
    assert t.get_state() == {} and t.after_step(None, 1e-3) is None


def test_the_rest_position_comes_with_the_constructor():
    p = RegularPaddle(0.04, 1.2, 0.3, x_face=0.5, z_hinge=-0.1, arm=0.45)
    assert (p.x_face, p.z_hinge, p.arm) == (0.5, -0.1, 0.45)
    assert RegularPaddle(0.04, 1.2, 0.3).arm == 0.3            # default arm: the depth
    assert p.face_x(0.7) == pytest.approx(0.5 + p.motion(0.7)[0])
    site = PaddleSite(depth=0.3, level=0.25, spacing=0.02, x_face=0.12, z_bed=-0.05)
    assert site.rest("flap") == {"kind": "flap", "x_face": 0.12, "z_hinge": -0.05, "arm": 0.3}
    m = make_wavemaker(RegularConfig(type="flap", height=0.03, period=1.2), site)
    assert (m.kind, m.x_face, m.z_hinge, m.arm) == ("flap", 0.12, -0.05, 0.3)


def test_the_registry_builds_each_maker_from_its_config(tmp_path):
    f = tmp_path / "paddle.txt"
    f.write_text("# t X\n0 0\n1 0.02\n2 0\n")
    site = PaddleSite(depth=0.3, level=0.3, spacing=0.02, x_face=0.1)
    cfgs = {"solitary": SolitaryConfig(height=0.05),
            "regular": RegularConfig(height=0.03, period=1.2, order=2),
            "file": FileConfig(file=str(f), start_time=0.5),
            "bichromatic": BichromaticConfig(heights=(0.03, 0.02), periods=(1.1, 1.3)),
            "irregular": IrregularConfig(hm0=0.03, tp=1.2),
            "focused": FocusedConfig(hm0=0.03, tp=1.2, focus_x=3.0, focus_time=8.0)}
    assert set(REGISTRY) == set(cfgs)
    for name, cfg in cfgs.items():
        assert cfg.wave == name and isinstance(cfg, WaveMakerConfig)
        m = make_wavemaker(cfg, site)
        assert isinstance(m, REGISTRY[name]) and REGISTRY[name].config is type(cfg)
        assert m.x_face == 0.1 and m.motion(0.0) == (0.0, 0.0)
    s = make_wavemaker(cfgs["solitary"], site)
    assert s.height == 0.05 and s.depth == 0.3
    r = make_wavemaker(cfgs["regular"], site)
    assert (r.height, r.period, r.order) == (0.03, 1.2, 2) and r.a2 != 0
    fp = make_wavemaker(cfgs["file"], site)
    assert np.allclose(fp.times, [0.5, 1.5, 2.5]) and fp.max_excursion == pytest.approx(0.02)


def test_a_wavemaker_table_selects_its_config_by_wave_and_defaults_to_regular():
    c = validate_case({**BASE, "wavemaker": {"height": 0.03, "period": 1.2}})
    assert type(c.wavemaker) is RegularConfig and c.wavemaker.wave == "regular"
    c = validate_case({**BASE, "wavemaker": {"wave": "solitary", "height": 0.05}})
    assert type(c.wavemaker) is SolitaryConfig
    again = validate_case(json.loads(c.model_dump_json()))     # a checkpoint's stored case
    assert again.wavemaker == c.wavemaker
    for wm, msg in [({"wave": "wedge"}, "wavemaker: wave = 'wedge': Input should be 'solitary', "
                     "'regular', 'file', 'bichromatic', 'irregular' or 'focused'"),
                    ({"height": 0.05}, "wavemaker: period: a regular wave needs a period"),
                    ({"wave": "solitary"}, "wavemaker: height: a solitary wave needs a height"),
                    ({"wave": "solitary", "height": 0.05, "period": 1.0}, "wavemaker.period: unknown key"),
                    ({"wave": "regular", "height": 0.03, "period": 1.2, "order": 2, "type": "flap"},
                     "order = 2: the second-order correction is for a piston")]:
        with pytest.raises(ConfigError, match=msg):
            validate_case({**BASE, "wavemaker": wm})


def test_paddle_x_follows_the_makers_backward_excursion():
    sol = validate_case({**BASE, "wavemaker": {"wave": "solitary", "height": 0.05}})
    s = make_wavemaker(sol.wavemaker, PaddleSite(0.2, 0.2, 0.02))
    assert s.max_backward_excursion == 0.0 and s.max_excursion == pytest.approx(s.stroke)
    assert paddle_x(sol) == 0.0                                # only moves forward: no room behind
    assert paddle_amplitude(sol) == pytest.approx(s.stroke)
    reg = validate_case({**BASE, "wavemaker": {"wave": "regular", "height": 0.03, "period": 1.2}})
    r = make_wavemaker(reg.wavemaker, PaddleSite(0.2, 0.2, 0.02))
    assert r.max_backward_excursion == r.max_excursion == pytest.approx(0.5 * r.stroke)
    layers = reg.physics.boundary_layers
    assert paddle_x(reg) == pytest.approx(math.ceil((r.max_excursion + layers * 0.02) / 0.02) * 0.02)
    assert paddle_x(reg.model_copy(update={"wavemaker": reg.wavemaker.model_copy(update={"x": 0.4})})) == 0.4


def test_active_absorption_wraps_its_target_explicitly():
    site = PaddleSite(depth=0.3, level=0.3, spacing=0.02, x_face=0.16, z_bed=0.0)
    cfg = RegularConfig(height=0.03, period=1.2, active_absorption=True)
    a = make_wavemaker(cfg, site)
    assert isinstance(a, ActiveAbsorption) and type(a.target) is RegularPaddle
    t = a.target
    assert (a.kind, a.x_face, a.z_hinge, a.arm) == ("piston", t.x_face, t.z_hinge, t.arm) == \
        ("piston", 0.16, 0.0, 0.3)
    assert a.max_excursion == t.max_excursion and a.max_backward_excursion == t.max_backward_excursion
    assert a.target_elevation(0.9) == t.target_elevation(0.9)
    a.xc, a.uc = 0.003, -0.01
    assert a.motion(0.9) == (pytest.approx(t.motion(0.9)[0] + 0.003), pytest.approx(t.motion(0.9)[1] - 0.01))
    st = a.get_state()
    assert st == {"xc": 0.003, "uc": -0.01, "em": 0.0}         # the checkpoint format
    b = make_wavemaker(cfg, site)
    b.set_state(st)
    assert (b.xc, b.uc) == (0.003, -0.01)
    with pytest.raises(ValueError, match="only for a piston"):
        ActiveAbsorption(RegularPaddle(0.03, 1.2, 0.3, kind="flap"), 0.3, 0.3, 0.02)
    with pytest.raises(TypeError):
        ActiveAbsorption(t, 0.3, 0.3, 0.02, x_face=1.0)        # the rest position is the target's


def test_bichromatic_is_the_sum_of_two_first_order_paddles_with_one_ramp():
    """Each component has its own Biesel stroke; the motion, its velocity and the target
    elevation are the sums of two regular first-order paddles ramped over the longer period."""
    H, T, h = (0.03, 0.02), (1.1, 1.3), 0.3
    b = BichromaticPaddle(H, T, h, ramp_periods=2.0)
    parts = [RegularPaddle(Hi, Ti, h, ramp_periods=2.0 * max(T) / Ti) for Hi, Ti in zip(H, T)]
    for t in (0.0, 0.4, 1.7, 2.6, 5.3, 11.0):
        X, U = b.motion(t)
        assert X == pytest.approx(sum(p.motion(t)[0] for p in parts), abs=1e-15)
        assert U == pytest.approx(sum(p.motion(t)[1] for p in parts), abs=1e-14)
        assert b.target_elevation(t) == pytest.approx(sum(p.target_elevation(t) for p in parts),
                                                      abs=1e-15)
    assert b.max_excursion == pytest.approx(sum(0.5 * p.stroke for p in parts))
    # after the ramp the envelope beats with the group period T1 T2 / (T2 - T1) = 7.15 s
    # between (H1 + H2)/2 and |H1 - H2|/2 (sampled here over windows of about one period)
    ts = np.arange(2.6, 2.6 + 7.15, 0.002)
    eta = np.abs([b.target_elevation(t) for t in ts])
    w = int(1.2 / 0.002)
    env = np.array([eta[i:i + w].max() for i in range(0, eta.size - w, w // 4)])
    assert env.max() == pytest.approx(0.5 * (H[0] + H[1]), rel=0.05)
    assert env.min() < 0.4 * env.max()                    # the group's node


def test_bichromatic_case_keys_and_limits():
    c = validate_case({**BASE, "wavemaker": {"wave": "bichromatic", "heights": [0.03, 0.02],
                                             "periods": [1.1, 1.3], "active_absorption": True}})
    assert type(c.wavemaker) is BichromaticConfig and c.wavemaker.heights == (0.03, 0.02)
    for wm, msg in [({"heights": [0.03, 0.02]}, r"wavemaker.periods: Field required"),
                    ({"heights": [0.03], "periods": [1.1, 1.3]}, "wavemaker.heights"),
                    ({"heights": [0.2, 0.15], "periods": [1.1, 1.3]},
                     r"H1 \+ H2 is not smaller than the water depth"),
                    ({"heights": [0.1, 0.01], "periods": [0.5, 1.3]}, "steeper than the Miche"),
                    ({"heights": [0.03, -0.01], "periods": [1.1, 1.3]}, "both must be positive")]:
        with pytest.raises(ConfigError, match=msg):
            validate_case({**BASE, "wavemaker": {"wave": "bichromatic", **wm}})


def test_active_absorption_does_not_drift_on_a_steady_error():
    """Water that stands 2 mm below the target's level for ever: without drift control the
    correction would integrate it into sqrt(g/h) 0.002 t, 1.1 m in 100 s; with it the paddle
    leaves its rest position by a few centimetres and comes back."""
    from types import SimpleNamespace
    from coastsph.sph.particles import Particles
    target = RegularPaddle(1e-9, 1.2, 0.3, ramp_periods=0, x_face=0.1)
    a = ActiveAbsorption(target, depth=0.3, level=0.3, spacing=0.02, drift_time=12.0)
    dt = 0.01
    xs = []
    for i in range(12000):                                # 120 s = 10 drift times
        t = i * dt
        face = a.face_x(t)
        p = Particles.new(np.array([face + 0.01]), np.array([0.3 - 0.002 - 0.01]), 0)
        a.after_step(SimpleNamespace(particles=p, time=t), dt)
        xs.append(a.xc)
    xs = np.array(xs)
    assert np.abs(xs).max() < 0.1
    assert abs(xs[-1]) < 0.005 and abs(xs[-1000:].mean()) < 0.005
    assert a.em == pytest.approx(0.002, rel=0.01)
