"""Traffic scenarios: several vehicles (or trains), each with its own kind, start and a0
schedule, run through an FMU with vehicle slots (`python3 scripts/build_fmu.py --vehicles N`).

    name = "convoy"
    [parameters]                 # bridge, solver and road start values
    "bridge.nSpans" = 3
    [[vehicle]]                  # slot 1
    kind = "three_axle"          # a kind of the FMU's vehicle[k].kind, or:
    # file = "train.toml"        # a vehicle file (docs/vehicles.md), relative to this file
    x0 = 0.0                     # first axle at t = 0 (m; < 0: on the approach)
    v0 = 25.0
    parameters = { m3 = 9000.0 } # the kind's parameters (vehicle[k].<name>)
    [[vehicle.segment]]          # its a0 schedule, as a single vehicle's [[segment]]s
    a0 = -4.0
    until_speed = 0.0
    [[vehicle]]                  # slot 2 ...
    [output]
    interval = 1e-3
    [stop]                       # the first met, then `tail`: every vehicle done, where done =
    off_deck = true              #   its last axle has left the deck, or
    stopped = true               #   it is at rest for good
    tail = 0.5
    max_time = 120.0
    # time = 10.0                # or a fixed stop time

The slots the scenario does not use are emptied (`vehicle[k].kind = "none"`).
"""
from __future__ import annotations

import dataclasses
import re
import warnings
from pathlib import Path

import numpy as np

from .. import kinematics as kin
from ..errors import InputWarning, UserError, check_keys, number
from ..fmu import Model, Slave
from .loading import SEGMENT_KEYS, file_name, output_and_stop, profile_next_to
from .running import Result
from .schedules import EPS_T, Segment, SegmentSchedule

KEYS = {"name": str, "description": str, "fmu": str, "parameters": dict, "vehicle": list,
        "output": dict, "stop": dict}
VEHICLE_KEYS = ("kind", "file", "x0", "v0", "parameters", "segment")
STOP_KEYS = ("off_deck", "stopped", "tail", "time", "max_time")
SLOT_INPUT = re.compile(r"vehicle\[(\d+)\]\.a0")
# At rest: a speed below this (m/s). A segment that brakes `until_speed = 0` ends at the closed-
# form time of v = 0, where the FMU's speed is a rounding error above zero (about 1e-12 m/s).
V_REST = 1e-9


@dataclasses.dataclass
class TrafficVehicle:
    kind: str | None          # None: from `file`
    file: Path | None
    x0: float
    v0: float
    parameters: dict
    schedule: SegmentSchedule


@dataclasses.dataclass
class TrafficScenario:
    name: str
    parameters: dict
    vehicles: list[TrafficVehicle]
    interval: float = 1e-3
    stop_time: float | None = None
    off_deck: bool = True
    stopped: bool = True
    tail: float = 0.5
    max_time: float = 120.0
    fmu: Path | None = None
    description: str = ""
    source: str = "scenario"


def is_traffic(d: dict) -> bool:
    """Whether the contents of a scenario file are a traffic scenario ([[vehicle]] tables)."""
    return "vehicle" in d


def _segments(where: str, items) -> SegmentSchedule:
    if not isinstance(items, list) or not items:
        raise UserError(f"{where}: needs at least one [[vehicle.segment]] (a0 and its end)")
    segs = []
    for i, s in enumerate(items, 1):
        w = f"{where} [[vehicle.segment]] {i}"
        if not isinstance(s, dict):
            raise UserError(f"{w}: must be a table")
        check_keys(w, s, SEGMENT_KEYS)
        if "a0" not in s:
            raise UserError(f"{w}: a0 (m/s2) is missing")
        ends = {k: number(f"{w}: {k}", s[k], minimum=lo)
                for k, lo in (("until_speed", 0.0), ("until_position", None),
                              ("until_time", 0.0)) if k in s}
        segs.append(Segment(number(f"{w}: a0", s["a0"]), **ends))
    for i, g in enumerate(segs[:-1], 1):
        if g.until_speed is None and g.until_position is None and g.until_time is None:
            raise UserError(f"{where} [[vehicle.segment]] {i} has no end but is not the last")
    return SegmentSchedule(segs)


def vehicle_of(where: str, v, path: Path) -> tuple[str | None, Path | None, dict]:
    """(kind, file, parameters) of a [[vehicle]] table: a kind of the FMU and its parameters,
    or a vehicle file (relative to the scenario file's folder); UserError names the key."""
    if not isinstance(v, dict):
        raise UserError(f"{where}: must be a table")
    check_keys(where, v, VEHICLE_KEYS)
    if ("kind" in v) == ("file" in v):
        raise UserError(f"{where}: give kind = \"...\" or file = \"vehicle.toml\" (one)")
    file = None
    if "file" in v:
        if not isinstance(v["file"], str):
            raise UserError(f"{where}: file must be a string")
        file = (path.parent / v["file"]).resolve()
        if not file.is_file():
            raise UserError(f"{where}: file = {v['file']!r}: {file} not found (a relative "
                            "name is read from the scenario file's folder)")
    elif not isinstance(v["kind"], str):
        raise UserError(f"{where}: kind must be a string")
    params = v.get("parameters", {})
    if not isinstance(params, dict):
        raise UserError(f"{where}: parameters must be a table of numbers")
    if file is not None and params:
        raise UserError(f"{where}: parameters and file: the file gives the vehicle's "
                        "parameters")
    return (v.get("kind"), file,
            {n: number(f"{where}: parameters.{n}", x) for n, x in params.items()})


def from_dict(d: dict, path: Path) -> TrafficScenario:
    """A traffic scenario from the contents of its file; UserError names the key."""
    check_keys(str(path), d, KEYS)
    for k, typ in KEYS.items():
        if k in d and not isinstance(d[k], typ):
            raise UserError(f"{path}: {k} has the wrong type ({typ.__name__} expected)")
    if not d["vehicle"]:
        raise UserError(f"{path}: [[vehicle]] is empty")
    vehicles = []
    for k, v in enumerate(d["vehicle"], 1):
        where = f"{path}: [[vehicle]] {k}"
        kind, file, params = vehicle_of(where, v, path)
        vehicles.append(TrafficVehicle(
            kind=kind, file=file,
            x0=number(f"{where}: x0", v.get("x0", 0.0)),
            v0=number(f"{where}: v0", v.get("v0", 30.0), minimum=0.0),
            parameters=params, schedule=_segments(where, v.get("segment"))))
    interval, stop_time, rules, tail, max_time = output_and_stop(
        path, d, STOP_KEYS, ("off_deck", "stopped"))
    fmu = None
    if "fmu" in d:
        fmu = Path(d["fmu"]) if Path(d["fmu"]).is_absolute() else path.parent / d["fmu"]
    return TrafficScenario(
        name=file_name(path, d["name"]) if "name" in d else path.stem,
        parameters=profile_next_to(path, dict(d.get("parameters", {}))),
        vehicles=vehicles, interval=interval, stop_time=stop_time,
        off_deck=rules["off_deck"], stopped=rules["stopped"],
        tail=tail, max_time=max_time,
        fmu=fmu, description=d.get("description", ""), source=str(path))


def slots_of(model: Model) -> int:
    """The FMU's vehicle slots (0 for the default FMU, whose one vehicle is `vehicle.*`)."""
    return sum(1 for n in model.var if SLOT_INPUT.fullmatch(n))


def check_slots(n: int, model: Model, source: str) -> int:
    """The FMU's slot count; UserError naming the build_fmu.py options when it has fewer than
    `n` vehicle slots."""
    slots = slots_of(model)
    if slots < n:
        what = ("it is the default FMU, with one vehicle and no slots" if slots == 0 else
                f"it has {slots} vehicle slot{'s' if slots > 1 else ''}")
        raise UserError(f"{source}: {n} vehicles, but the FMU {model.fmu}: {what}. Build "
                        f"one with `python3 scripts/build_fmu.py --vehicles {n} --sensors 4` "
                        "(dist/VehicleBridge-{n}v4s.fmu) and give it with --fmu or fmu = "
                        "\"...\"".replace("{n}", str(n)))
    return slots


def start_values(scn: TrafficScenario, model: Model) -> dict:
    """The FMU start values of the scenario, checked against the FMU; UserError names the
    build_fmu.py options when the FMU has too few slots."""
    n, slots = len(scn.vehicles), check_slots(len(scn.vehicles), model, scn.source)
    values = dict(scn.parameters)
    for k, v in enumerate(scn.vehicles, 1):
        p = f"vehicle[{k}]"
        if v.file is not None:
            values[f"{p}.file"] = str(v.file)
        else:
            values[f"{p}.kind"] = v.kind
        values[f"{p}.x0"], values[f"{p}.v0"] = v.x0, v.v0
        values.update({f"{p}.{name}": x for name, x in v.parameters.items()})
    for k in range(n + 1, slots + 1):
        values[f"vehicle[{k}].kind"] = "none"
    return model.check_start_values(values, f"{scn.source}")


def run(scn: TrafficScenario, model: Model, progress: bool = False) -> Result:
    """Runs the traffic scenario; every output at every communication point (and event)."""
    values = start_values(scn, model)
    n = len(scn.vehicles)
    found = []
    for k, v in enumerate(scn.vehicles, 1):
        v.schedule.reset()
        found += v.schedule.check(v.x0, v.v0, f"{scn.source}: [[vehicle]] {k}")
    full = {name: values.get(name, model.start(name)) for name in model.parameters}
    deck = full["bridge.nSpans"] * full["bridge.spanLength"]
    events: list[tuple[float, str]] = []
    stop_at = scn.stop_time if scn.stop_time is not None else scn.max_time
    rows = []
    with Slave(model, scn.name) as sl:
        sl.initialize(values)
        for w in found:
            warnings.warn(w, InputWarning, stacklevel=2)
        col = {name: i for i, name in enumerate(sl.out_names)}
        y = sl.outputs()
        length = [y[col[f"vehicle[{k}].length"]] for k in range(1, n + 1)]
        done = [False] * n
        left = [False] * n

        def state(k):
            return y[col[f"vehicle[{k + 1}].x"]], y[col[f"vehicle[{k + 1}].v"]]

        def commands(t):
            return [v.schedule.command(t, *state(k))[0] for k, v in enumerate(scn.vehicles)]

        a = commands(0.0)
        rows.append(np.concatenate(([0.0], a, y)))
        t, k_out, finished = 0.0, 1, False
        while t < stop_at - EPS_T:
            a = commands(t)
            t_grid = min(k_out * scn.interval, stop_at)
            # What may end this step: the output grid, a vehicle's segment, a vehicle's exit.
            ends = [(t_grid - t, "grid", -1)]
            for k, v in enumerate(scn.vehicles):
                x, vel = state(k)
                ends.append((v.schedule.horizon(t, x, vel, a[k], 0.0, t_grid - t), "segment", k))
                if not left[k]:
                    ends.append((kin.time_to_position(x, vel, a[k], deck + length[k], 0.0,
                                                      t_grid - t), "exit", k))
            h = min(e[0] for e in ends)
            hits = [(what, k) for hk, what, k in ends if hk <= h + EPS_T]
            if h > EPS_T:
                t_next = t_grid if ("grid", -1) in hits else t + h
                sl.step_inputs_to(t_next, {f"vehicle[{k + 1}].a0": a[k] for k in range(n)})
                t = sl.t
                y = sl.outputs()
                rows.append(np.concatenate(([t], a, y)))
            for what, k in hits:
                if what == "grid":
                    k_out += 1
                elif what == "segment":
                    if (msg := scn.vehicles[k].schedule.on_event(t)):
                        events.append((t, f"vehicle {k + 1}: {msg}"))
                else:
                    left[k] = True
                    events.append((t, f"vehicle {k + 1}: its last axle leaves the deck "
                                      f"(x = {deck + length[k]:g} m)"))
            for k, v in enumerate(scn.vehicles):
                x, vel = state(k)
                if (not done[k] and scn.stopped and vel <= V_REST and a[k] <= 0
                        and v.schedule.at_rest_for_good(t)
                        and v.schedule.horizon(t, x, 0.0, a[k], 0.0, kin.INF) > EPS_T):
                    done[k] = True
                    events.append((t, f"vehicle {k + 1}: at rest for good at x = {x:.6g} m"))
                if scn.off_deck and left[k]:
                    done[k] = True
            if scn.stop_time is None and all(done) and not finished:
                finished = True
                stop_at = min(stop_at, t + scn.tail)
                events.append((t, f"every vehicle has left the deck or is at rest; stop after "
                                  f"the {scn.tail:g} s tail"))
    names = ["time"] + [f"vehicle[{k}].a0" for k in range(1, n + 1)] + list(model.outputs)
    units = {"time": "s", **{f"vehicle[{k}].a0": "m/s2" for k in range(1, n + 1)},
             **{name: model.unit(name) for name in model.outputs}}
    return Result(names, np.array(rows), events, dict(values), units, found)


def pier_envelope(res: Result, quantity: str = "V") -> list[tuple[str, float, float]]:
    """(pier, least, greatest) of each pier's base force `quantity` (V, M or N) over the run,
    then the sum of the base shears (`sum pier[*].V`) for V."""
    piers = sorted((n for n in res.names if re.fullmatch(rf"pier\[\d+\]\.{quantity}", n)),
                   key=lambda n: int(n[5:n.index("]")]))
    out = [(n, float(res[n].min()), float(res[n].max())) for n in piers]
    if quantity == "V" and piers:
        total = sum(res[n] for n in piers)
        out.append(("sum pier[*].V", float(total.min()), float(total.max())))
    return out
