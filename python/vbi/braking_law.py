"""The braking laws shared by the Python controllers (vbi.controllers) and the controller
FMU (vbi/brake_controller_fmu.py). Pure Python, no dependencies (it is packed into the
controller FMU).

Stop at a target position, with a deceleration limit a_max and a jerk limit j_max:

* cruising (a0 -> 0), the law watches the event indicator
      g = (x_target - x) - d_stop(v),
  d_stop(v) = distance to stop from v with a0 ramped from 0 to -a_brake at the jerk limit, then
  held (a_brake <= a_max is the planned deceleration). Braking starts when g <= 0 (the event).
* braking, the commanded deceleration is the constant one that stops exactly at the target from
  the current state, a_req = v^2 / (2 (x_target - x)), clipped to a_max; the command a0 moves
  towards -a_req at most at j_max (a0 is ramped over each control step: value + slope, the
  bridge FMU follows the ramp through fmi2SetRealInputDerivatives), so |da0/dt| <= j_max.
* stopped (v = 0 while braking), the law is done: a0 ramps back to 0 (the FMU keeps a vehicle
  at v = 0 stopped while a0 <= 0). The ramp ends at -AT_REST, and the next update sets a0 to
  exactly 0: a ramp aimed at 0 itself ends 1e-18 m/s2 above it in the bridge FMU's arithmetic,
  which sets the vehicle creeping at 1e-31 m/s; and a creeping vehicle is no reason to brake
  again (at the target that asked for a_max, and a0 chattered between 0 and -j_max h).
"""
from __future__ import annotations

import math

AT_REST = 1e-9  # m/s2: where the ramp of a0 back to 0 ends once stopped (then a0 = 0 exactly)


def stopping_distance(v: float, a_brake: float, j_max: float) -> float:
    """Distance to stop from v: a0 ramps from 0 to -a_brake at rate j_max, then stays."""
    if v <= 0.0:
        return 0.0
    tr = a_brake / j_max
    dv = 0.5 * a_brake * tr
    if v <= dv:  # stops during the ramp: v - j t^2 / 2 = 0
        ts = math.sqrt(2.0 * v / j_max)
        return v * ts - j_max * ts ** 3 / 6.0
    d_ramp = v * tr - j_max * tr ** 3 / 6.0
    v1 = v - dv
    return d_ramp + v1 * v1 / (2.0 * a_brake)


def rate_limit(a_now: float, a_target: float, h: float, j_max: float) -> float:
    """The slope (m/s^3) that moves a_now towards a_target over h, at most j_max."""
    return max(-j_max, min(j_max, (a_target - a_now) / h))


class StopAtTarget:
    """Brakes so that the front axle stops at x_target. update() once per control step."""

    def __init__(self, x_target: float, a_brake: float = 3.0, a_max: float = 6.0,
                 j_max: float = 5.0, tol: float = 1e-6):
        if not (0 < a_brake <= a_max and j_max > 0):
            raise ValueError("need 0 < a_brake <= a_max and j_max > 0")
        self.x_target, self.a_brake, self.a_max, self.j_max = x_target, a_brake, a_max, j_max
        self.tol = tol
        self.braking = False
        self.stopped = False  # braked to v = 0: a0 back to 0, for good
        self.a = 0.0          # the command a0 at the current time
        self.slope = 0.0      # its slope over the current control step
        self.t_event = None

    def indicator(self, x: float, v: float) -> float:
        return (self.x_target - x) - stopping_distance(v, self.a_brake, self.j_max)

    def update(self, t: float, x: float, v: float, h_elapsed: float,
               h_next: float) -> tuple[float, float]:
        """Measurement (x, v) at t, h_elapsed after the previous update (the command advances
        along its ramp by that); returns (a0 at t, slope over the next h_next)."""
        self.a += self.slope * h_elapsed
        if not self.braking and self.indicator(x, v) <= self.tol:
            self.braking, self.t_event = True, t
        if self.braking and v == 0.0:
            self.stopped = True
        if self.stopped and abs(self.a) <= 2.0 * AT_REST:  # the ramp back has ended
            self.a, self.slope = 0.0, 0.0
            return self.a, self.slope
        if self.braking and not self.stopped:
            d = self.x_target - x
            a_req = v * v / (2.0 * d) if d > 1e-9 else self.a_max
            target = -min(a_req, self.a_max)
        else:  # stopped: back towards 0, ending a hair below it (see the module doc)
            target = -AT_REST if self.stopped else 0.0
        self.slope = rate_limit(self.a, target, h_next, self.j_max)
        return self.a, self.slope


class TrackSpeed:
    """Tracks a speed profile v_ref(t) (callable): feed-forward dv_ref/dt plus a P term,
    clipped to +-a_max, jerk-limited to j_max."""

    def __init__(self, v_ref, kp: float = 2.0, a_max: float = 4.0, j_max: float = 10.0,
                 dt_ff: float = 1e-3):
        self.v_ref, self.kp, self.a_max, self.j_max, self.dt_ff = v_ref, kp, a_max, j_max, dt_ff
        self.a = 0.0
        self.slope = 0.0

    def update(self, t: float, x: float, v: float, h_elapsed: float,
               h_next: float) -> tuple[float, float]:
        self.a += self.slope * h_elapsed
        ff = (self.v_ref(t + self.dt_ff) - self.v_ref(t)) / self.dt_ff
        target = max(-self.a_max, min(self.a_max, ff + self.kp * (self.v_ref(t) - v)))
        self.slope = rate_limit(self.a, target, h_next, self.j_max)
        return self.a, self.slope
