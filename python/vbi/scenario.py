"""Scenario files (TOML) and the step-by-step runner behind `vbi simulate`.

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
from .errors import UserError, check_keys, number
from .fmu import Model, Slave
from .paths import fmu_path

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
            raise UserError("a scenario needs at least one [[segment]] or a [drive_cycle]")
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
            raise UserError("drive cycle: time must be non-decreasing")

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
    fmu: Path | None = None       # None: vbi.paths.fmu_path() (--fmu, VBI_FMU, the built one)
    description: str = ""
    source: str = "scenario"      # where the settings came from, for error messages


KEYS = {"name": str, "description": str, "fmu": str, "parameters": dict, "segment": list,
        "drive_cycle": dict, "output": dict, "stop": dict}
SEGMENT_KEYS = ("a0", "until_speed", "until_position", "until_time")
DRIVE_CYCLE_KEYS = ("file", "kind", "kp", "a_min", "a_max", "controller_dt")
OUTPUT_KEYS = ("interval",)
STOP_KEYS = ("rear_off_deck", "tail", "time", "max_time")


def _read_cycle(path: Path, where: str):
    """(header, data) of a drive-cycle CSV: a header row, then numbers; '#' lines skipped."""
    if not path.is_file():
        raise UserError(f"{where}: drive-cycle file {path} not found")
    with open(path, newline="") as f:
        rows = [(n, r) for n, r in enumerate(csv.reader(f), 1)
                if r and not r[0].lstrip().startswith("#")]
    if len(rows) < 3:
        raise UserError(f"{path}: a drive cycle needs a header row and at least two rows")
    header = [h.strip() for h in rows[0][1]]
    data = []
    for n, r in rows[1:]:
        if len(r) != len(header):
            raise UserError(f"{path}, line {n}: {len(r)} columns, the header has {len(header)}")
        try:
            data.append([float(c) for c in r])
        except ValueError:
            raise UserError(f"{path}, line {n}: {','.join(r)!r} is not all numbers") from None
    data = np.array(data)
    if not np.all(np.isfinite(data)):
        raise UserError(f"{path}: contains a non-finite number")
    return header, data


def load(path: str | Path) -> Scenario:
    """Reads and checks a scenario file; UserError names the file, the key and the value."""
    path = Path(path)
    if not path.is_file():
        raise UserError(f"scenario file {path} not found")
    try:
        with open(path, "rb") as f:
            d = tomllib.load(f)
    except tomllib.TOMLDecodeError as e:
        raise UserError(f"{path}: not valid TOML: {e}") from None
    check_keys(str(path), d, KEYS)
    for k, typ in KEYS.items():
        if k in d and not isinstance(d[k], typ):
            kind = {str: "a string", dict: "a table [" + k + "]",
                    list: "an array of tables [[" + k + "]]"}[typ]
            raise UserError(f"{path}: {k} must be {kind}")
    if ("segment" in d) == ("drive_cycle" in d):
        raise UserError(f"{path}: give either [[segment]] tables or one [drive_cycle]")
    if "segment" in d:
        segs = []
        for i, s in enumerate(d["segment"], 1):
            where = f"{path}: [[segment]] {i}"
            check_keys(where, s, SEGMENT_KEYS)
            if "a0" not in s:
                raise UserError(f"{where}: a0 (m/s2) is missing")
            a0 = number(f"{where}: a0", s["a0"])
            ends = {}
            for k, lo in (("until_speed", 0.0), ("until_position", None), ("until_time", 0.0)):
                if k in s:
                    ends[k] = number(f"{where}: {k}", s[k], minimum=lo)
            if a0 == 0.0 and "until_speed" in ends:
                raise UserError(f"{where}: a0 = 0 never changes the speed, so until_speed is "
                                "never reached; end it with until_position or until_time")
            segs.append(Segment(a0, **ends))
        for i, g in enumerate(segs[:-1], 1):
            if g.until_speed is None and g.until_position is None and g.until_time is None:
                raise UserError(f"{path}: [[segment]] {i} has no end (until_speed, "
                                "until_position or until_time) but is not the last one")
        schedule = SegmentSchedule(segs)
    else:
        dc = d["drive_cycle"]
        where = f"{path}: [drive_cycle]"
        check_keys(where, dc, DRIVE_CYCLE_KEYS)
        if "file" not in dc or not isinstance(dc["file"], str):
            raise UserError(f"{where}: file = \"cycle.csv\" is missing (a path relative to "
                            "the scenario file)")
        kind = dc.get("kind", "a0")
        if kind not in ("a0", "speed"):
            raise UserError(f"{where}: kind = {kind!r}: allowed 'a0' (a0(t)) or 'speed' "
                            "(target speed v(t))")
        cycle = (path.parent / dc["file"]).resolve()
        header, data = _read_cycle(cycle, where)
        want = ["time", "a0" if kind == "a0" else "v"]
        if header[:2] != want or len(header) != 2:
            raise UserError(f"{cycle}: header {','.join(header)!r}; kind = {kind!r} needs the "
                            f"columns {','.join(want)}")
        if np.any(np.diff(data[:, 0]) < 0) or data[0, 0] < 0:
            raise UserError(f"{cycle}: time must start at >= 0 and not decrease")
        if kind == "a0":
            schedule = A0Cycle(data[:, 0], data[:, 1])
        else:
            if np.any(data[:, 1] < 0):
                raise UserError(f"{cycle}: a target speed v < 0 (the vehicle never reverses)")
            kw = {}
            for k, lo, hi in (("kp", 0.0, None), ("a_min", None, 0.0), ("a_max", 0.0, None),
                              ("controller_dt", 0.0, None)):
                if k in dc:
                    kw[k] = number(f"{where}: {k}", dc[k], minimum=lo, maximum=hi,
                                   exclusive_min=lo is not None, exclusive_max=hi is not None)
            schedule = SpeedCycle(data[:, 0], data[:, 1], **kw)
    out, stop = d.get("output", {}), d.get("stop", {})
    check_keys(f"{path}: [output]", out, OUTPUT_KEYS)
    check_keys(f"{path}: [stop]", stop, STOP_KEYS)
    interval = number(f"{path}: [output] interval", out.get("interval", 1e-3), minimum=0.0,
                      exclusive_min=True)
    stop_time = (number(f"{path}: [stop] time", stop["time"], minimum=0.0, exclusive_min=True)
                 if "time" in stop else None)
    rear = stop.get("rear_off_deck", "time" not in stop)
    if not isinstance(rear, bool):
        raise UserError(f"{path}: [stop] rear_off_deck = {rear!r}: needs true or false")
    if stop_time is None and not rear:
        raise UserError(f"{path}: [stop] needs time = ... or rear_off_deck = true")
    tail = number(f"{path}: [stop] tail", stop.get("tail", 0.5), minimum=0.0)
    max_time = number(f"{path}: [stop] max_time", stop.get("max_time", 120.0), minimum=0.0,
                      exclusive_min=True)
    fmu = None
    if "fmu" in d:
        fmu = Path(d["fmu"])
        if not fmu.is_absolute():
            fmu = path.parent / fmu
    return Scenario(
        name=d.get("name", path.stem), parameters=dict(d.get("parameters", {})),
        schedule=schedule, interval=interval, stop_time=stop_time, rear_off_deck=rear,
        tail=tail, max_time=max_time, fmu=fmu, description=d.get("description", ""),
        source=str(path),
    )


@dataclasses.dataclass
class Result:
    names: list[str]          # "time", "a0", then every output of the FMU
    data: np.ndarray          # one row per communication point
    events: list[tuple[float, str]]
    parameters: dict
    units: dict = dataclasses.field(default_factory=dict)  # column -> unit

    def __getitem__(self, name):
        return self.data[:, self.names.index(name)]

    def write_csv(self, path: Path, settings: dict | None = None) -> Path:
        """<path> and its sidecar <path>.json (units, settings, events); returns the JSON's path."""
        from .output import write_table
        return write_table(path, self.names, self.data, self.units,
                           {**(settings or {}), "events": [{"time": t, "what": m}
                                                           for t, m in self.events]})


def _param(params: dict, model: Model, name: str):
    return params.get(name, model.start(name))


def run(scn: Scenario, model: Model | None = None, progress: bool = True) -> Result:
    """Runs the scenario; returns every output at every communication point."""
    own = model is None
    model = model or Model(scn.fmu if scn.fmu is not None else fmu_path())
    try:
        return _run(scn, model, progress)
    finally:
        if own:
            model.close()


def _run(scn: Scenario, model: Model, progress: bool) -> Result:
    from tqdm import tqdm

    # checked before the exit event is placed from them (an Integer must be an integer)
    params = model.check_start_values(scn.parameters, f"{scn.source}: [parameters]")
    deck = _param(params, model, "bridge.nSpans") * _param(params, model, "bridge.spanLength")
    wheelbase = _param(params, model, "vehicle.D1") + _param(params, model, "vehicle.D2")
    x_rear_off = deck + wheelbase
    events: list[tuple[float, str]] = []
    stop_at = scn.stop_time if scn.stop_time is not None else scn.max_time
    rear_done = not scn.rear_off_deck
    rows = []
    sched = scn.schedule
    with Slave(model, scn.name) as sl:
        sl.initialize(params)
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
    names = ["time", "a0"] + list(model.outputs)
    data = np.array(rows)
    units = {"time": "s", "a0": "m/s2", **{n: model.unit(n) for n in model.outputs}}
    if isinstance(sched, SpeedCycle):  # the target speed, for plots and comparisons
        names.append("v_ref")
        data = np.column_stack([data, [sched.v_ref(t) for t in data[:, 0]]])
        units["v_ref"] = "m/s"
    return Result(names, data, events, dict(params), units)
