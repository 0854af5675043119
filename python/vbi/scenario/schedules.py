"""a0 schedules of a scenario: what a0 is at a time and state, and how long until it changes.

Every schedule has
    command(t, x, v) -> (a0, slope)    a0 to hold (or ramp with slope, m/s^3) from t on;
    horizon(t, x, v, a, s, h_max)      time from t to the schedule's next switch, if it comes
                                       within h_max, else inf;
    on_event(t) -> str | None          called at that switch; a message for the event list;
    at_rest_for_good(t) -> bool        whether a vehicle at rest at t stays at rest (for the
                                       `stopped` stop rule);
    reset()                            back to t = 0, called at the start of every run, so
                                       one loaded scenario can be run again and again.

The averaged motion is prescribed (constant a0, or a0 ramped, over a step), so the time at which
v or x reaches a segment's limit is solved in closed form (vbi.kinematics) and the runner cuts
the communication step there.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from .. import kinematics as kin
from ..errors import UserError

EPS_T = 1e-9  # s: events closer than this to a grid point are merged with it


@dataclasses.dataclass
class Segment:
    """a0 held until the first of: the speed reaches until_speed, the front axle reaches
    until_position, the (absolute) time reaches until_time; no end: held to the stop."""

    a0: float
    until_speed: float | None = None
    until_position: float | None = None
    until_time: float | None = None

    @property
    def ends(self) -> dict:
        return {k: getattr(self, k) for k in ("until_speed", "until_position", "until_time")
                if getattr(self, k) is not None}

    def describe(self) -> str:
        end = ", ".join(f"{k.replace('until_', '')} = {v:g}" for k, v in self.ends.items())
        return f"a0 = {self.a0:g} until {end or 'the stop'}"

    def time_to_end(self, t, x, v, h_max=kin.INF) -> float:
        """Time from (t, x, v) to the first of this segment's ends, if within h_max; else inf.
        0 when an end is met already (a speed limit the motion has passed or moves away from,
        a position behind the front axle, a time already past)."""
        a = self.a0
        h = kin.INF
        if self.until_time is not None:
            h = min(h, max(0.0, self.until_time - t))
        if self.until_speed is not None:
            reached = (a > 0 and v >= self.until_speed) or (a < 0 and v <= self.until_speed)
            h = min(h, 0.0 if reached else kin.time_to_speed(v, a, self.until_speed, t_max=h_max))
        if self.until_position is not None:
            h = min(h, kin.time_to_position(x, v, a, self.until_position, t_max=h_max))
        return h

    def why_at_once(self, t, x, v) -> str:
        """Why this segment, starting at (t, x, v), ends at once (see time_to_end)."""
        a = self.a0
        if self.until_time is not None and self.until_time <= t + EPS_T:
            return (f"until_time = {self.until_time:g} s is an absolute time (from t = 0) and "
                    f"this segment starts at t = {t:.6g} s; for {self.until_time:g} s more "
                    f"write until_time = {t + self.until_time:.6g}")
        if self.until_position is not None and x >= self.until_position:
            return (f"until_position = {self.until_position:g} m is behind the front axle, "
                    f"at x = {x:.6g} m when the segment starts")
        way = "up" if a > 0 else "down"
        return (f"until_speed = {self.until_speed:g} m/s: the speed is {v:.6g} m/s when the "
                f"segment starts and a0 = {a:g} m/s2 moves it {way}, away from (or past) "
                f"the limit; braking is a negative a0")


class SegmentSchedule:
    """a0 held per segment; each segment ends at the first of its conditions."""

    def __init__(self, segments: list[Segment]):
        if not segments:
            raise UserError("a scenario needs at least one [[segment]] or a [drive_cycle]")
        self.segments = segments
        self.i = 0

    def reset(self):
        self.i = 0

    @property
    def current(self) -> Segment:
        return self.segments[self.i]

    def command(self, t, x, v):
        return self.current.a0, None

    def horizon(self, t, x, v, a, s, h_max) -> float:
        """Time from t to the end of the current segment, if within h_max; else inf."""
        if self.i == len(self.segments) - 1:
            return kin.INF
        return self.current.time_to_end(t, x, v, h_max)

    def check(self, x0: float, v0: float, where: str) -> list[str]:
        """Follows the prescribed averaged motion from (x0, v0) through the segments (closed
        form, no FMU): UserError for a segment that would end at once (it would run as if it
        were not there); warnings (strings) for segments that are never reached."""
        t, x, v = 0.0, x0, v0
        for i, g in enumerate(self.segments[:-1], 1):
            h = g.time_to_end(t, x, v)
            if h <= EPS_T:
                raise UserError(f"{where} {i} ({g.describe()}) ends at t = {t:.6g} s, as soon as "
                                f"it starts: {g.why_at_once(t, x, v)}")
            if h == kin.INF:
                return [f"{where} {i} ({g.describe()}) never ends (from x = {x:.6g} m, "
                        f"v = {v:.6g} m/s at t = {t:.6g} s), so segment {i + 1} and later "
                        "never run"]
            x, v = kin.advance(x, v, g.a0, h)
            t += h
        return []

    def at_rest_for_good(self, t) -> bool:
        """True when a vehicle at rest now stays at rest: a0 <= 0 and no later switch can
        change it (the last segment, or one that only a speed or position can end)."""
        g = self.current
        return g.a0 <= 0 and (self.i == len(self.segments) - 1 or g.until_time is None)

    def on_event(self, t) -> str:
        done = self.current
        self.i += 1
        return f"segment {self.i} ({done.describe()}) ends; now {self.current.describe()}"


class A0Cycle:
    """a0(t) from a table, piecewise linear: a0 and its slope are set at each step start and
    steps are cut at the table's time points, so the FMU follows the polyline exactly."""

    def __init__(self, t, a):
        self.t, self.a = np.asarray(t, float), np.asarray(a, float)
        if self.t.size < 1 or np.any(np.diff(self.t) < 0):
            raise UserError("drive cycle: time must be non-decreasing")

    def reset(self):
        pass  # a0 is a function of t alone

    def _interval(self, t):
        return int(np.searchsorted(self.t, t + EPS_T, side="right")) - 1

    def command(self, t, x, v):
        k = self._interval(t)
        if k < 0:
            return float(self.a[0]), 0.0
        if k >= self.t.size - 1:
            return float(self.a[-1]), 0.0
        dt = self.t[k + 1] - self.t[k]
        slope = (self.a[k + 1] - self.a[k]) / dt
        return float(self.a[k] + slope * (t - self.t[k])), float(slope)

    def horizon(self, t, x, v, a, s, h_max):
        k = self._interval(t)
        if k + 1 < self.t.size:
            return max(0.0, self.t[k + 1] - t)
        return kin.INF

    def on_event(self, t):
        return None

    def at_rest_for_good(self, t) -> bool:
        """True past the table's end with a last a0 <= 0."""
        return t >= self.t[-1] - EPS_T and self.a[-1] <= 0


class SpeedCycle:
    """Target speed v_ref(t) from a table (linear interpolation), followed by a P controller
    a0 = clip(kp (v_ref - v), a_min, a_max), sampled every controller_dt and held between."""

    def __init__(self, t, v, kp=1.0, a_min=-6.0, a_max=3.0, controller_dt=0.01):
        self.t, self.v = np.asarray(t, float), np.asarray(v, float)
        self.kp, self.a_min, self.a_max, self.dt = kp, a_min, a_max, controller_dt
        self.reset()

    def reset(self):
        self._next = 0.0
        self._a = 0.0
        self._k = 0

    def v_ref(self, t):
        return float(np.interp(t, self.t, self.v))

    def command(self, t, x, v):
        if t + EPS_T >= self._next:
            self._a = float(np.clip(self.kp * (self.v_ref(t) - v), self.a_min, self.a_max))
            self._k += 1
            self._next = self._k * self.dt
        return self._a, None

    def horizon(self, t, x, v, a, s, h_max):
        return max(0.0, self._next - t)

    def on_event(self, t):
        return None

    def at_rest_for_good(self, t) -> bool:
        """True past the table's end with a last target speed of 0."""
        return t >= self.t[-1] - EPS_T and self.v[-1] == 0.0
