"""The paper's validation cases (Ju & Lin 2007, section 5), read from their scenario files
(scenarios/ex1_case1.toml ... ex2_case3.toml, the one definition the Rust side reads too), and
their closed-form kinematics.

A paper case is a scenario of one form: [parameters] with vehicle.v0 (the bridge start values
besides), two segments (a0 until_speed = v_target, then a0 = 0) and [stop] rear_off_deck with a
tail. From t = 0 (front wheel at x = 0) until the rear axle has left the deck (x - D > deck
length), plus the tail (docs/model.md, "The paper's cases").

The averaged motion is prescribed (docs/model.md, "Braking and acceleration"), so x(t) and v(t) are
known in closed form:

    v(t) = v0 + a0 t,               x(t) = x0 + v0 t + a0 t^2 / 2        for t <= t_a
    v(t) = v_target,                x(t) = x(t_a) + v_target (t - t_a)   for t >  t_a

with t_a = (v_target - v0) / a0.
"""
from __future__ import annotations

import dataclasses
import functools
import math
from pathlib import Path

import numpy as np

from . import scenario as scn_mod
from .errors import UserError
from .paths import scenarios_dir

# The FMU's defaults (the paper's example 2) that the kinematics depend on.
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
    "sensor[1].x": 20.0,
    "sensor[2].x": 60.0,
    "sensor[3].x": 100.0,
    "sensor[4].x": 120.0,
}


@dataclasses.dataclass(frozen=True)
class Case:
    """One validation case. `bridge` holds the start values other than vehicle.v0."""

    name: str
    bridge: dict
    v0: float
    a0: float
    v_target: float
    tail: float = 0.5
    description: str = ""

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
        """End of the case: the rear axle has left the deck, plus the tail (0.5 s)."""
        return self.t_rear_leaves + self.tail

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

    def midspan_sensors(self) -> list[tuple[str, float, float]]:
        """(sensor, span start x, span end x) for every sensor at the centre of a span."""
        span, n = self.param("bridge.spanLength"), int(self.param("bridge.nSpans"))
        out = []
        for k in range(1, 5):
            x = self.param(f"sensor[{k}].x")
            j = math.floor(x / span)
            if j < n and math.isclose(x, (j + 0.5) * span, abs_tol=1e-9):
                out.append((f"sensor[{k}]", j * span, (j + 1) * span))
        return out


def case_from_scenario(path: Path) -> Case:
    """The Case of a paper-form scenario file (see the module doc); UserError otherwise."""
    scn = scn_mod.load(path)
    segs = getattr(scn.schedule, "segments", None)
    form = (segs is not None and len(segs) == 2 and segs[0].until_speed is not None
            and segs[0].until_position is None and segs[0].until_time is None
            and segs[1].a0 == 0.0 and "vehicle.v0" in scn.parameters
            and scn.rear_off_deck and scn.stop_time is None)
    if not form:
        raise UserError(f"{path}: not a paper case (vehicle.v0, a0 until_speed, then a0 = 0, "
                        "stop rear_off_deck)")
    params = dict(scn.parameters)
    v0 = float(params.pop("vehicle.v0"))
    return Case(scn.name, params, v0=v0, a0=segs[0].a0, v_target=segs[0].until_speed,
                tail=scn.tail, description=scn.description)


@functools.lru_cache(maxsize=None)
def _load(folder: str) -> dict:
    files = sorted(Path(folder).glob("ex*_case*.toml"))
    if not files:
        raise UserError(f"no paper case files (ex*_case*.toml) in {folder}")
    return {c.name: c for c in map(case_from_scenario, files)}


def paper_cases() -> dict[str, Case]:
    """name -> Case, from the scenario files (read once per process)."""
    return _load(str(scenarios_dir().resolve()))


def case_file(name: str) -> Path:
    return scenarios_dir() / f"{name}.toml"


def __getattr__(name):
    # CASES and MIDSPAN_SENSORS (per example: ex1, ex2) are read from the files when first used
    if name == "CASES":
        return paper_cases()
    if name == "MIDSPAN_SENSORS":
        out = {}
        for c in paper_cases().values():
            out.setdefault(c.name.split("_")[0], c.midspan_sensors())
        return out
    raise AttributeError(name)
