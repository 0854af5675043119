"""Scenario files (TOML) and the step-by-step runner behind scripts/simulate.py.

A scenario (see docs/tools.md for every key):

    name = "ex2_case3"
    [parameters]            # FMU start values by variable name
    "vehicle.v0" = 40.0
    [[segment]]             # a0 schedule: a0 held until a speed, a position (front axle) or a time
    a0 = -5.0
    until_speed = 30.0
    [[segment]]
    a0 = 0.0                # the last segment may have no end
    [output]
    interval = 1e-3         # s
    [stop]
    rear_off_deck = true    # x - (D1 + D2) > deck length, then `tail` more seconds
    tail = 0.5
    # time = 5.0            # or a fixed stop time
    max_time = 120.0        # guard (a vehicle stopped on the deck never leaves it)

or, instead of segments, a drive cycle:

    [drive_cycle]
    file = "cycle.csv"      # relative to the scenario file; columns: time and a0, or time and v
    kind = "a0"             # a0(t), piecewise linear (ramped exactly via the input derivative)
    # kind = "speed"        # target speed v(t), followed by a P controller:
    # kp = 1.0; a_min = -6.0; a_max = 3.0; controller_dt = 0.01

Segment ends are located exactly: the averaged motion is prescribed (constant a0 over a step),
so the time at which v or x reaches the segment's limit is solved in closed form
(vbi.kinematics) and the communication step is cut there; the switch of a0 happens exactly
between two steps. Outputs are recorded at every multiple of the output interval and at every
such event time.
"""
from __future__ import annotations

import csv
import dataclasses
import math
import tomllib
from pathlib import Path

import numpy as np

from . import kinematics as kin
from .fmu import ROOT, Model, Slave

EPS_T = 1e-9  # s: events closer than this to a grid point are merged with it


@dataclasses.dataclass
class Segment:
    a0: float
    until_speed: float | None = None
    until_position: float | None = None
    until_time: float | None = None

    def describe(self) -> str:
        end = ("forever" if self.until_speed is None and self.until_position is None
               and self.until_time is None else
               ", ".join(f"{k.replace('until_', '')} = {getattr(self, k):g}"
                         for k in ("until_speed", "until_position", "until_time")
                         if getattr(self, k) is not None))
        return f"a0 = {self.a0:g} until {end}"


class SegmentSchedule:
    """a0 held per segment; each segment ends at the first of its conditions."""

    def __init__(self, segments: list[Segment]):
        if not segments:
            raise ValueError("a scenario needs at least one [[segment]] or a [drive_cycle]")
        self.segments = segments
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
        g = self.current
        h = kin.INF
        if g.until_time is not None:
            h = min(h, max(0.0, g.until_time - t))
        if g.until_speed is not None:
            reached = (a > 0 and v >= g.until_speed) or (a < 0 and v <= g.until_speed)
            h = min(h, 0.0 if reached else kin.time_to_speed(v, a, g.until_speed, t_max=h_max))
        if g.until_position is not None:
            h = min(h, kin.time_to_position(x, v, a, g.until_position, t_max=h_max))
        return h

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
            raise ValueError("drive cycle: time must be non-decreasing")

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


class SpeedCycle:
    """Target speed v_ref(t) from a table (linear interpolation), followed by a P controller
    a0 = clip(kp (v_ref - v), a_min, a_max), sampled every controller_dt and held between."""

    def __init__(self, t, v, kp=1.0, a_min=-6.0, a_max=3.0, controller_dt=0.01):
        self.t, self.v = np.asarray(t, float), np.asarray(v, float)
        self.kp, self.a_min, self.a_max, self.dt = kp, a_min, a_max, controller_dt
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


@dataclasses.dataclass
class Scenario:
    name: str
    parameters: dict
    schedule: object
    interval: float = 1e-3
    stop_time: float | None = None
    rear_off_deck: bool = True
    tail: float = 0.5
    max_time: float = 120.0
    fmu: Path = ROOT / "dist" / "VehicleBridge.fmu"
    description: str = ""


def _read_cycle(path: Path):
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].lstrip().startswith("#")]
    header, data = rows[0], np.array(rows[1:], dtype=float)
    return [h.strip() for h in header], data


def load(path: str | Path) -> Scenario:
    path = Path(path)
    with open(path, "rb") as f:
        d = tomllib.load(f)
    known = {"name", "description", "fmu", "parameters", "segment", "drive_cycle", "output", "stop"}
    unknown = set(d) - known
    if unknown:
        raise ValueError(f"{path}: unknown keys {sorted(unknown)}")
    if ("segment" in d) == ("drive_cycle" in d):
        raise ValueError(f"{path}: give either [[segment]] tables or one [drive_cycle]")
    if "segment" in d:
        segs = []
        for s in d["segment"]:
            bad = set(s) - {"a0", "until_speed", "until_position", "until_time"}
            if bad:
                raise ValueError(f"{path}: segment keys {sorted(bad)} unknown")
            segs.append(Segment(float(s["a0"]), *(float(s[k]) if k in s else None
                                                  for k in ("until_speed", "until_position",
                                                            "until_time"))))
        schedule = SegmentSchedule(segs)
    else:
        dc = d["drive_cycle"]
        header, data = _read_cycle((path.parent / dc["file"]).resolve())
        kind = dc.get("kind", "a0")
        if kind == "a0":
            schedule = A0Cycle(data[:, 0], data[:, 1])
        elif kind == "speed":
            schedule = SpeedCycle(data[:, 0], data[:, 1], kp=float(dc.get("kp", 1.0)),
                                  a_min=float(dc.get("a_min", -6.0)),
                                  a_max=float(dc.get("a_max", 3.0)),
                                  controller_dt=float(dc.get("controller_dt", 0.01)))
        else:
            raise ValueError(f"{path}: drive_cycle.kind must be 'a0' or 'speed'")
    out, stop = d.get("output", {}), d.get("stop", {})
    fmu = Path(d["fmu"]) if "fmu" in d else ROOT / "dist" / "VehicleBridge.fmu"
    if not fmu.is_absolute():
        fmu = ROOT / fmu
    return Scenario(
        name=d.get("name", path.stem), parameters=dict(d.get("parameters", {})),
        schedule=schedule, interval=float(out.get("interval", 1e-3)),
        stop_time=float(stop["time"]) if "time" in stop else None,
        rear_off_deck=bool(stop.get("rear_off_deck", "time" not in stop)),
        tail=float(stop.get("tail", 0.5)), max_time=float(stop.get("max_time", 120.0)),
        fmu=fmu, description=d.get("description", ""),
    )


@dataclasses.dataclass
class Result:
    names: list[str]          # "time", "a0", then every output of the FMU
    data: np.ndarray          # one row per communication point
    events: list[tuple[float, str]]
    parameters: dict

    def __getitem__(self, name):
        return self.data[:, self.names.index(name)]

    def write_csv(self, path: Path) -> None:
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(self.names)
            for row in self.data:
                w.writerow([repr(float(x)) for x in row])


def _param(scn: Scenario, model: Model, name: str):
    return scn.parameters.get(name, model.start(name))


def run(scn: Scenario, model: Model | None = None, progress: bool = True) -> Result:
    """Runs the scenario; returns every output at every communication point."""
    own = model is None
    model = model or Model(scn.fmu)
    try:
        return _run(scn, model, progress)
    finally:
        if own:
            model.close()


def _run(scn: Scenario, model: Model, progress: bool) -> Result:
    from tqdm import tqdm

    deck = float(_param(scn, model, "bridge.nSpans")) * float(_param(scn, model, "bridge.spanLength"))
    wheelbase = float(_param(scn, model, "vehicle.D1")) + float(_param(scn, model, "vehicle.D2"))
    x_rear_off = deck + wheelbase
    events: list[tuple[float, str]] = []
    stop_at = scn.stop_time if scn.stop_time is not None else scn.max_time
    rear_done = not scn.rear_off_deck
    rows = []
    sched = scn.schedule
    with Slave(model, scn.name) as sl:
        sl.initialize(scn.parameters)
        ix, iv = sl.out_names.index("vehicle.x"), sl.out_names.index("vehicle.v")
        y = sl.outputs()
        a, s = sched.command(0.0, y[ix], y[iv])
        rows.append(np.concatenate(([0.0, a], y)))
        k_out = 1
        bar = tqdm(total=round(stop_at, 6) if scn.stop_time is not None else None,
                   unit="s", desc=scn.name, delay=1.0, disable=not progress,
                   bar_format="{l_bar}{bar}| {n:.2f}/{total_fmt} s simulated [{elapsed}]")
        t = 0.0
        guard = 0
        while t < stop_at - EPS_T:
            x, v = y[ix], y[iv]
            a, s = sched.command(t, x, v)
            t_grid = k_out * scn.interval
            h, why = min(t_grid, stop_at) - t, "grid"
            h_seg = sched.horizon(t, x, v, a, s or 0.0, h)
            if h_seg < h - EPS_T:
                h, why = h_seg, "segment"
            elif h_seg <= h + EPS_T and h_seg != kin.INF:
                why = "segment+grid"
            if not rear_done:
                h_r = kin.time_to_position(x, v, a, x_rear_off, s or 0.0, h)
                if h_r < h - EPS_T:
                    h, why = h_r, "rear"
                elif h_r <= h + EPS_T:
                    why += "+rear"
            if h <= EPS_T:  # an event right now: no step
                h = 0.0
            else:
                sl.step(h, a, s)
                t = sl.t = (min(t_grid, stop_at) if "grid" in why else t + h)
                y = sl.outputs()
                rows.append(np.concatenate(([t, a], y)))
                bar.update(h)
            if "grid" in why:
                k_out += 1
            if "segment" in why:
                msg = sched.on_event(t)
                if msg:
                    events.append((t, msg))
            if "rear" in why:
                rear_done = True
                events.append((t, f"rear axle leaves the deck (x = {x_rear_off:g} m)"))
                if scn.stop_time is None:
                    stop_at = min(scn.max_time, t + scn.tail)
                    bar.total = round(stop_at, 6)
            guard = guard + 1 if h == 0.0 else 0
            if guard > 100:
                raise RuntimeError(f"{scn.name}: no progress at t = {t}")
        bar.close()
        if not rear_done and scn.stop_time is None:
            events.append((t, f"max_time = {scn.max_time:g} s reached before the rear axle "
                              "left the deck"))
    return Result(["time", "a0"] + list(model.outputs), np.array(rows), events,
                  dict(scn.parameters))
