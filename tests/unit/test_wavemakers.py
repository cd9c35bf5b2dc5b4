"""Paddle motions and wave-maker configuration (issue 4)."""

import math

import numpy as np
import pytest

from coastsph.casefile import validate_case
from coastsph.errors import ConfigError
from coastsph.wavemakers import FilePaddle, RegularPaddle, SolitaryPiston, ramp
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
    p = RegularPaddle(0.04, 1.2, 0.3, ramp_periods=0, kind="flap")
    p.x_hinge, p.z_hinge, p.arm = 0.1, 0.0, 0.3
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


BASE = {"spacing": 0.02, "flume": {"length": 6.0, "height": 0.5}, "water": {"level": 0.2}}


@pytest.mark.parametrize("wm, msg", [
    ({"wave": "solitary", "height": 0.25}, "wavemaker.height = 0.25 m is not smaller than the water depth"),
    ({"wave": "solitary", "height": 0.17}, "breaks at the paddle"),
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
    from coastsph.geometry import PADDLE_GROUP
    from coastsph.particles import FLUID, MOVING
    c = validate_case({**BASE, "wavemaker": {"wave": "regular", "height": 0.03, "period": 1.2}})
    b = build(c, settle=False)
    p = b.model.particles
    mv = p.kind == MOVING
    assert mv.sum() > 3 * 20 and np.all(p.group[mv] == PADDLE_GROUP)
    xp = p.x[mv].max() + 0.5 * 0.02
    assert p.x[p.kind == FLUID].min() == pytest.approx(xp + 0.01)
    assert xp >= b.model.motions[PADDLE_GROUP].amplitude          # room to move back
    assert not np.any((p.kind == 1) & (p.x < 0) & (p.z > 0))     # no left wall


def test_active_absorption_pushes_back_against_a_surplus():
    from types import SimpleNamespace
    from coastsph.particles import Particles
    from coastsph.wavemakers import ActiveAbsorption
    target = RegularPaddle(0.04, 1.2, 0.3, ramp_periods=0)
    a = ActiveAbsorption(target, depth=0.3, level=0.3, spacing=0.02)
    p = Particles.new(np.array([0.11, 0.13]), np.array([0.34, 0.2]), 0)   # water 0.05 m high
    model = SimpleNamespace(particles=p, time=0.3)                       # target eta(0.3) = 0
    a.after_step(model, 1e-3, face_x=0.1)
    eta = 0.34 + 0.01 - 0.3
    assert a.uc == pytest.approx(-math.sqrt(9.81 / 0.3) * (eta - target.target_elevation(0.3)))
    assert a.uc < 0 and a.motion(0.3)[1] == pytest.approx(target.motion(0.3)[1] + a.uc)
