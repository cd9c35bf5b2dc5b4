"""Wave theory (pure NumPy): linear dispersion, piston and flap transfer functions, the solitary
wave (the paper's Eq. 14-16) and second-order Stokes waves.  SI units throughout."""

from __future__ import annotations

import math

import numpy as np

G = 9.81


def wavenumber(omega, depth: float, g: float = G):
    """k (1/m) solving omega^2 = g k tanh(k h) (Newton from Eckart's approximation, to 1e-14).
    ``omega`` (rad/s) may be an array; k = 0 for omega = 0."""
    w = np.asarray(omega, dtype=float)
    k0 = w * w / g
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.where(k0 * depth > 0, k0 / np.sqrt(np.tanh(k0 * depth)), 0.0)
        for _ in range(50):
            t = np.tanh(k * depth)
            f = g * k * t - w * w
            df = g * t + g * k * depth * (1.0 - t * t)
            step = np.where(df > 0, f / np.where(df > 0, df, 1.0), 0.0)
            k = k - step
            if np.all(np.abs(step) <= 1e-14 * np.maximum(k, 1e-30)):
                break
    return float(k) if np.ndim(k) == 0 else k


def wavelength(period: float, depth: float, g: float = G) -> float:
    """L = 2 pi / k (m) of a wave of ``period`` (s) in ``depth`` (m)."""
    return 2.0 * math.pi / wavenumber(2.0 * math.pi / period, depth, g)


def celerity(period: float, depth: float, g: float = G) -> float:
    return wavelength(period, depth, g) / period


def group_velocity(period: float, depth: float, g: float = G) -> float:
    k = wavenumber(2.0 * math.pi / period, depth, g)
    kh = k * depth
    return 0.5 * (1.0 + 2.0 * kh / math.sinh(2.0 * kh)) * celerity(period, depth, g)


def piston_transfer(kh: float) -> float:
    """H/S of a piston wave maker (Biesel): 2 (cosh 2kh - 1) / (sinh 2kh + 2kh)."""
    return 2.0 * (math.cosh(2 * kh) - 1.0) / (math.sinh(2 * kh) + 2 * kh)


def flap_transfer(kh: float) -> float:
    """H/S of a flap hinged at the bed, S the stroke at the still-water level (Biesel):
    4 (sinh kh / kh) (kh sinh kh - cosh kh + 1) / (sinh 2kh + 2kh)."""
    return 4.0 * (math.sinh(kh) / kh) * (kh * math.sinh(kh) - math.cosh(kh) + 1.0) / \
        (math.sinh(2 * kh) + 2 * kh)


def solitary_n(height: float, depth: float) -> float:
    """n of Eq. 15 (1/m): sqrt(3 H0 / (4 h0^2 (h0 + H0)))."""
    return math.sqrt(3.0 * height / (4.0 * depth ** 2 * (depth + height)))


def solitary_celerity(height: float, depth: float, g: float = G) -> float:
    """C of Eq. 16 (m/s): sqrt(g (H0 + h0))."""
    return math.sqrt(g * (height + depth))


def solitary_profile(x, t, height: float, depth: float, x0: float = 0.0, g: float = G):
    """eta = H0 sech^2(n (x - x0 - C t)) (m), Eq. 14, with the crest at x0 at t = 0."""
    n = solitary_n(height, depth)
    c = solitary_celerity(height, depth, g)
    return height / np.cosh(n * (np.asarray(x, dtype=float) - x0 - c * np.asarray(t, dtype=float))) ** 2


def stokes2_amplitude(height: float, k: float, depth: float) -> float:
    """The second harmonic's amplitude (m) of a Stokes wave of height ``height`` (m) and wave
    number ``k`` (1/m) in ``depth`` (m): (pi H^2 / 8L) cosh kh (2 + cosh 2kh) / sinh^3 kh."""
    kh = k * depth
    L = 2.0 * math.pi / k
    return math.pi * height ** 2 / (8.0 * L) * math.cosh(kh) * (2.0 + math.cosh(2 * kh)) \
        / math.sinh(kh) ** 3


def stokes2_elevation(x, t, height: float, period: float, depth: float, phase: float = 0.0,
                      g: float = G):
    """Second-order Stokes surface elevation (m): eta = H/2 cos th + a2 cos 2th
    (:func:`stokes2_amplitude`), th = k x - omega t + phase."""
    w = 2.0 * math.pi / period
    k = wavenumber(w, depth, g)
    th = k * np.asarray(x, dtype=float) - w * np.asarray(t, dtype=float) + phase
    return 0.5 * height * np.cos(th) + stokes2_amplitude(height, k, depth) * np.cos(2 * th)
