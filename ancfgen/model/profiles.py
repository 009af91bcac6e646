"""Functions of time: prescribed motions f(t) of rheonomic joints, and the time factors of loads.

Motions (hub angles, coordinate motions). Each is a small frozen dataclass, callable as ``profile(t)``, with
its first two time derivatives ``rate(t)`` and ``acceleration(t)`` (for plots and checks; the constraints
differentiate numerically). All motions start at f(0) = 0, so a joint driven by one starts from the reference
configuration.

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

Load factors (a load F times f(t), ancfgen.model.loads.LoadSet): dimensionless, 1 the load as given. Each takes
``off``, a switch-off time: f(t) = 0 from t = off on (a load that is released).

``Ramp(end, start)`` -- 0 before ``start``, (t - start) / (end - start) up to ``end``, then 1.
``SmoothStep(end, start)`` -- the same rise as s^2 (3 - 2 s), s = (t - start) / (end - start): f' = 0 at both ends.
``Step(start)`` -- 0 before ``start``, then 1.
``Sine(frequency, phase, start)`` -- sin(2 pi frequency (t - start) + phase) from ``start`` on (phase in
degrees), 0 before.
``Table(times, values)`` -- piecewise linear through the points (t_i, f_i), t_i increasing; f_0 before t_0 and
the last value after the last time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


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


def _rise(t: float, start: float, end: float) -> float:
    """s = (t - start) / (end - start) clipped to [0, 1]."""
    return min(max((t - start) / (end - start), 0.0), 1.0)


@dataclass(frozen=True)
class _LoadFactor:
    """A load factor f(t) (module docstring): ``value(t)``, and 0 from the switch-off time ``off`` on."""

    off: float | None = field(default=None, kw_only=True)  # the switch-off time (s); None: never

    def __post_init__(self) -> None:
        """``off`` after the start of the factor's rise (a load switched off before it acts is an error)."""
        start = getattr(self, "start", None)
        if self.off is not None and start is not None and self.off <= start:
            raise ValueError(f"off = {self.off} must come after start = {start}")

    def value(self, t: float) -> float:
        """f(t) before the switch-off."""
        raise NotImplementedError

    def __call__(self, t: float) -> float:
        """f(t): value(t), or 0 from ``off`` on."""
        return 0.0 if self.off is not None and t >= self.off else self.value(t)


@dataclass(frozen=True)
class _Rise(_LoadFactor):
    """A rise from 0 at ``start`` to 1 at ``end``."""

    end: float  # s
    start: float = 0.0  # s

    def __post_init__(self) -> None:
        """end after start, off after start."""
        if self.end <= self.start:
            raise ValueError(f"end = {self.end} must come after start = {self.start}")
        super().__post_init__()


@dataclass(frozen=True)
class Ramp(_Rise):
    """Linear from 0 at ``start`` to 1 at ``end``."""

    def value(self, t: float) -> float:
        """s = (t - start) / (end - start) in [0, 1]."""
        return _rise(t, self.start, self.end)


@dataclass(frozen=True)
class SmoothStep(_Rise):
    """s^2 (3 - 2 s), s = (t - start) / (end - start) in [0, 1]: from 0 to 1 with zero slope at both ends."""

    def value(self, t: float) -> float:
        """s^2 (3 - 2 s)."""
        s = _rise(t, self.start, self.end)
        return s * s * (3.0 - 2.0 * s)


@dataclass(frozen=True)
class Step(_LoadFactor):
    """0 before ``start``, 1 from ``start`` on."""

    start: float = 0.0  # s

    def value(self, t: float) -> float:
        """1 for t >= start."""
        return 1.0 if t >= self.start else 0.0


@dataclass(frozen=True)
class Sine(_LoadFactor):
    """sin(2 pi frequency (t - start) + phase) for t >= start, 0 before; ``phase`` in degrees."""

    frequency: float  # Hz
    phase: float = 0.0  # degrees
    start: float = 0.0  # s

    def __post_init__(self) -> None:
        """frequency > 0."""
        if self.frequency <= 0:
            raise ValueError(f"frequency = {self.frequency} must be > 0")
        super().__post_init__()

    def value(self, t: float) -> float:
        """sin(2 pi f (t - start) + phase)."""
        if t < self.start:
            return 0.0
        return math.sin(2 * math.pi * self.frequency * (t - self.start) + math.radians(self.phase))


@dataclass(frozen=True)
class Table(_LoadFactor):
    """Piecewise linear through (times[i], values[i]); the first value before the first time, the last after."""

    times: tuple[float, ...]  # s, strictly increasing
    values: tuple[float, ...]

    def __post_init__(self) -> None:
        """At least two points, as many values as times, times strictly increasing."""
        if len(self.times) < 2 or len(self.values) != len(self.times):
            raise ValueError(f"needs as many values as times, at least 2: got {len(self.times)} times and "
                             f"{len(self.values)} values")
        steps = np.diff(self.times)
        if np.any(steps <= 0):
            i = int(np.argmax(steps <= 0))
            raise ValueError(f"times must increase: times[{i + 1}] = {self.times[i + 1]} after "
                             f"times[{i}] = {self.times[i]}")
        if self.off is not None and self.off <= self.times[0]:
            raise ValueError(f"off = {self.off} must come after the first time {self.times[0]}")

    def value(self, t: float) -> float:
        """Linear interpolation (np.interp)."""
        return float(np.interp(t, self.times, self.values))


LoadFactor = Ramp | SmoothStep | Step | Sine | Table

