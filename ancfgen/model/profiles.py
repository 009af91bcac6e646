"""Prescribed motions f(t) for rheonomic joints: hub angles and coordinate motions.

Each profile is a small frozen dataclass, callable as ``profile(t)``, with its first two time derivatives
``rate(t)`` and ``acceleration(t)`` (for plots and checks; the constraints differentiate numerically). All
profiles start at f(0) = 0, so a joint driven by one starts from the reference configuration.

``SpinUp(omega_s, T_s)`` -- the spin-up manoeuvre of a beam clamped to a hub (Simo & Vu-Quoc, J. Appl. Mech.
53 (1986) 849, and the ANCF spin-up studies after it):

    theta(t) = (omega_s / T_s) (t^2 / 2 + (T_s / 2 pi)^2 (cos(2 pi t / T_s) - 1))     for 0 <= t < T_s
    theta(t) = omega_s t - omega_s T_s / 2                                           for t >= T_s

so theta' = (omega_s / T_s) (t - (T_s / 2 pi) sin(2 pi t / T_s)) rises smoothly from 0 to omega_s, and
theta'' = (omega_s / T_s) (1 - cos(2 pi t / T_s)) is continuous, zero at both ends of the spin-up.

``ConstantRate(omega)`` -- f(t) = omega t (a hub turning at constant speed: start it with the matching
``[initial] angular_velocity``, or the initial velocity is inconsistent with the joint).

``Harmonic(amplitude, frequency)`` -- f(t) = amplitude (1 - cos(2 pi frequency t)): an oscillation about
f = amplitude that starts at rest (f(0) = f'(0) = 0), so it needs no initial velocity.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class SpinUp:
    """The spin-up angle theta(t) of Simo & Vu-Quoc (1986): from rest to ``omega_s`` in ``T_s`` (module docstring)."""

    omega_s: float  # final angular speed (rad/s)
    T_s: float  # duration of the spin-up (s)

    def __call__(self, t: float) -> float:
        """theta(t)."""
        w, T = self.omega_s, self.T_s
        if t < T:
            return w / T * (t * t / 2 + (T / (2 * math.pi)) ** 2 * (math.cos(2 * math.pi * t / T) - 1))
        return w * t - w * T / 2

    def rate(self, t: float) -> float:
        """theta'(t) = (omega_s / T_s) (t - (T_s / 2 pi) sin(2 pi t / T_s)), then omega_s."""
        w, T = self.omega_s, self.T_s
        if t < T:
            return w / T * (t - T / (2 * math.pi) * math.sin(2 * math.pi * t / T))
        return w

    def acceleration(self, t: float) -> float:
        """theta''(t) = (omega_s / T_s) (1 - cos(2 pi t / T_s)), then 0."""
        w, T = self.omega_s, self.T_s
        return w / T * (1 - math.cos(2 * math.pi * t / T)) if t < T else 0.0


@dataclass(frozen=True)
class ConstantRate:
    """f(t) = omega t."""

    omega: float  # rate (rad/s for an angle, m/s for a coordinate)

    def __call__(self, t: float) -> float:
        """f(t) = omega t."""
        return self.omega * t

    def rate(self, t: float) -> float:
        """f'(t) = omega."""
        return self.omega

    def acceleration(self, t: float) -> float:
        """f''(t) = 0."""
        return 0.0


@dataclass(frozen=True)
class Harmonic:
    """f(t) = amplitude (1 - cos(2 pi frequency t)), starting at rest."""

    amplitude: float
    frequency: float  # Hz

    def __call__(self, t: float) -> float:
        """f(t) = a (1 - cos(w t)), w = 2 pi frequency."""
        return self.amplitude * (1 - math.cos(2 * math.pi * self.frequency * t))

    def rate(self, t: float) -> float:
        """f'(t) = a w sin(w t)."""
        w = 2 * math.pi * self.frequency
        return self.amplitude * w * math.sin(w * t)

    def acceleration(self, t: float) -> float:
        """f''(t) = a w^2 cos(w t)."""
        w = 2 * math.pi * self.frequency
        return self.amplitude * w * w * math.cos(w * t)


Profile = SpinUp | ConstantRate | Harmonic

