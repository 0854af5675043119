"""The paper's validation cases (Ju & Lin 2007, section 5) and their closed-form kinematics.

Used by run_example.py and by the Python tests. Each case: a bridge (FMU start values), an
initial speed v0 and an averaged acceleration a0 held until the speed reaches v_target, then 0.
Each runs from t = 0 (front wheel at x = 0) until the rear axle has left the deck
(x - D > deck length), plus 0.5 s, as the model contract (shared spec) fixes.

The averaged motion is prescribed (contract, "Braking and acceleration"), so x(t) and v(t) are
known in closed form:

    v(t) = v0 + a0 t,               x(t) = x0 + v0 t + a0 t^2 / 2        for t <= t_a
    v(t) = v_target,                x(t) = x(t_a) + v_target (t - t_a)   for t >  t_a

with t_a = (v_target - v0) / a0.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

# The contract's defaults (the paper's example 2) that the kinematics depend on.
DEFAULTS = {
    "bridge.nSpans": 3,
    "bridge.spanLength": 40.0,
    "vehicle.D1": 7.0,
    "vehicle.D2": 7.0,
    "vehicle.x0": 0.0,
    "vehicle.m1": 1e3,
    "vehicle.m2": 1e3,
    "vehicle.m3": 18e3,
    "g": 9.81,
}

TAIL = 0.5  # s after the rear axle has left the deck


@dataclasses.dataclass(frozen=True)
class Case:
    """One validation case. `bridge` holds the start values that differ from the defaults."""

    name: str
    bridge: dict
    v0: float
    a0: float
    v_target: float

    # --- parameters, defaults overridden by the case -------------------------------------
    def param(self, name: str) -> float:
        return float(self.start_values().get(name, DEFAULTS[name]))

    def start_values(self) -> dict:
        sv = dict(self.bridge)
        sv["vehicle.v0"] = self.v0
        return sv

    @property
    def deck_length(self) -> float:
        return self.param("bridge.nSpans") * self.param("bridge.spanLength")

    @property
    def wheel_base(self) -> float:
        return self.param("vehicle.D1") + self.param("vehicle.D2")

    # --- closed-form kinematics ----------------------------------------------------------
    @property
    def t_accel_end(self) -> float:
        """t_a: when v reaches v_target and a0 switches to 0 (s)."""
        return (self.v_target - self.v0) / self.a0

    def x(self, t):
        """Front-axle position x(t) (m); t may be a float or a numpy array."""
        ta, x0 = self.t_accel_end, self.param("vehicle.x0")
        xa = x0 + self.v0 * ta + 0.5 * self.a0 * ta * ta
        t = np.asarray(t, dtype=float)
        return np.where(t <= ta, x0 + self.v0 * t + 0.5 * self.a0 * t * t,
                        xa + self.v_target * (t - ta))

    def v(self, t):
        """Speed v(t) (m/s)."""
        ta = self.t_accel_end
        t = np.asarray(t, dtype=float)
        return np.where(t <= ta, self.v0 + self.a0 * t, self.v_target)

    def time_at_position(self, x_target: float) -> float:
        """First t >= 0 at which x(t) = x_target (m), x_target >= x0."""
        ta, x0 = self.t_accel_end, self.param("vehicle.x0")
        s = x_target - x0
        xa = self.v0 * ta + 0.5 * self.a0 * ta * ta
        if s <= xa:
            # v0 t + a0 t^2 / 2 = s, the root reached first (valid for either sign of a0)
            return (-self.v0 + math.sqrt(self.v0 * self.v0 + 2.0 * self.a0 * s)) / self.a0
        return ta + (s - xa) / self.v_target

    @property
    def t_rear_leaves(self) -> float:
        """When the rear axle leaves the deck: x(t) - D = deck length (s)."""
        return self.time_at_position(self.deck_length + self.wheel_base)

    @property
    def t_end(self) -> float:
        """End of the case: the rear axle has left the deck, plus 0.5 s."""
        return self.t_rear_leaves + TAIL

    # --- the FMU input ---------------------------------------------------------------------
    def input_table(self):
        """a0(t) as fmpy's structured input array; the switch to 0 at t_a is a step (duplicated
        time point), which fmpy applies as its right-hand value from t_a on."""
        ta, te = self.t_accel_end, self.t_end
        rows = [(0.0, self.a0)]
        if ta < te:
            rows += [(ta, self.a0), (ta, 0.0), (te, 0.0)]
        else:
            rows += [(te, self.a0)]
        return np.array(rows, dtype=[("time", np.float64), ("a0", np.float64)])

    # --- static facts --------------------------------------------------------------------
    def static_axle_loads(self) -> tuple[float, float]:
        """(R1, R2) of the vehicle at rest on rigid ground: m1 g + m3 g D2/D, m2 g + m3 g D1/D."""
        g, m1, m2, m3 = (self.param(n) for n in ("g", "vehicle.m1", "vehicle.m2", "vehicle.m3"))
        d1, d2 = self.param("vehicle.D1"), self.param("vehicle.D2")
        d = d1 + d2
        return (m1 + m3 * d2 / d) * g, (m2 + m3 * d1 / d) * g

    @property
    def total_mass(self) -> float:
        return sum(self.param(n) for n in ("vehicle.m1", "vehicle.m2", "vehicle.m3"))


# ex1: one 40 m span on 10 m piers. Its sensors are moved onto the 40 m deck (the defaults,
# 20/60/100/120 m, are for example 2's 120 m deck): midspan 20 m, quarter points, the far end.
EX1_BRIDGE = {
    "bridge.nSpans": 1,
    "bridge.pierHeight": 10.0,
    "sensor[1].x": 20.0,
    "sensor[2].x": 10.0,
    "sensor[3].x": 30.0,
    "sensor[4].x": 40.0,
}

CASES = {
    "ex1_case1": Case("ex1_case1", EX1_BRIDGE, v0=30.0, a0=5.0, v_target=40.0),
    "ex1_case2": Case("ex1_case2", EX1_BRIDGE, v0=30.0, a0=2.0, v_target=40.0),
    "ex2_case1": Case("ex2_case1", {}, v0=30.0, a0=5.0, v_target=45.0),
    "ex2_case2": Case("ex2_case2", {}, v0=30.0, a0=2.0, v_target=45.0),
    "ex2_case3": Case("ex2_case3", {}, v0=40.0, a0=-5.0, v_target=30.0),
}

# Sensors at a span's midspan, per example: (sensor name, span start x, span end x) (m).
MIDSPAN_SENSORS = {
    "ex1": [("sensor[1]", 0.0, 40.0)],
    "ex2": [("sensor[1]", 0.0, 40.0), ("sensor[2]", 40.0, 80.0), ("sensor[3]", 80.0, 120.0)],
}
