"""Exact event times of the FMU's prescribed averaged motion over one communication step.

Over a step the FMU integrates x'' = a0 + s (t - t_n) exactly (s: the input derivative, 0 when
a0 is held), and a vehicle braked to v = 0 stays stopped while a0 <= 0 (docs/model.md). Given the
state (x, v) at the step start these functions return the time inside the step at which a
speed or a position is reached, so a runner can end the step exactly there.
"""
from __future__ import annotations

import math

import numpy as np

INF = math.inf


def _smallest_root(coeffs_high_first, t_max: float) -> float:
    """Smallest real root in [0, t_max] of a polynomial (numpy order), else inf."""
    c = np.trim_zeros(np.asarray(coeffs_high_first, dtype=float), "f")
    if c.size <= 1:
        return INF
    roots = np.roots(c)
    best = INF
    for r in roots:
        if abs(r.imag) <= 1e-9 * max(1.0, abs(r.real)) and -1e-12 <= r.real <= t_max:
            best = min(best, max(r.real, 0.0))
    return best


def stays_stopped(v: float, a: float, s: float = 0.0) -> bool:
    """The stop rule (the FMU's own, vbi_physics::kinematics::stays_stopped): a vehicle at
    speed v with a0 = a + s*t stands still from now when it is at rest and a0 is negative, or
    zero and not rising."""
    return v <= 0.0 and (a < 0.0 or (a == 0.0 and s <= 0.0))


def stop_time(v: float, a: float, s: float = 0.0, t_max: float = INF) -> float:
    """Time at which the speed reaches 0 (a braking vehicle stops there), else inf."""
    if v <= 0.0:
        return 0.0 if stays_stopped(v, a, s) else INF
    if s == 0.0:
        return v / -a if a < 0.0 and v / -a <= t_max else INF
    return _smallest_root([s / 2.0, a, v], t_max)


def time_to_speed(v: float, a: float, v_target: float, s: float = 0.0,
                  t_max: float = INF) -> float:
    """First t in [0, t_max] with v(t) = v_target, else inf."""
    if s == 0.0:
        if a == 0.0:
            return 0.0 if v == v_target else INF
        t = (v_target - v) / a
        if t < 0.0:
            return INF
        if v_target < 0.0:
            return INF
        return t if t <= t_max else INF
    return _smallest_root([s / 2.0, a, v - v_target], t_max)


def time_to_position(x: float, v: float, a: float, x_target: float, s: float = 0.0,
                     t_max: float = INF) -> float:
    """First t in [0, t_max] with x(t) = x_target (the vehicle moving forward), else inf.
    A vehicle that stops before reaching x_target never reaches it (while a0 <= 0)."""
    if x >= x_target:
        return 0.0
    ts = stop_time(v, a, s, t_max)
    horizon = min(t_max, ts)
    if s == 0.0:
        if a == 0.0:
            t = (x_target - x) / v if v > 0.0 else INF
        else:
            disc = v * v + 2.0 * a * (x_target - x)
            if disc < 0.0:
                return INF
            # the root reached first, in a form without cancellation
            t = 2.0 * (x_target - x) / (v + math.sqrt(disc))
        return t if t <= horizon else INF
    return _smallest_root([s / 6.0, a / 2.0, v, x - x_target], horizon)


def advance(x: float, v: float, a: float, h: float, s: float = 0.0) -> tuple[float, float]:
    """(x, v) after h (with the stop rule for constant a; used for planning, not as truth)."""
    if s == 0.0 and a < 0.0 and v + a * h < 0.0:
        ts = v / -a
        return x + v * ts + 0.5 * a * ts * ts, 0.0
    return x + v * h + 0.5 * a * h * h + s * h ** 3 / 6.0, max(0.0, v + a * h + 0.5 * s * h * h)
