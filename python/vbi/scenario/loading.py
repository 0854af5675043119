"""Scenario files (TOML): reading and checking them into a `Scenario` (docs/tools.md lists
every key).

    name = "ex2_case3"
    [parameters]            # FMU start values by variable name
    "vehicle.v0" = 40.0
    [[segment]]             # a0 schedule: a0 held until a speed, a position (front axle) or a
    a0 = -5.0               # time (absolute, from t = 0)
    until_speed = 30.0
    [[segment]]
    a0 = 0.0                # the last segment may have no end
    [output]
    interval = 1e-3         # s
    [stop]                  # the first rule met, then `tail` more seconds:
    rear_off_deck = true    #   the rear axle leaves the deck (x - (D1 + D2) = deck length)
    stopped = true          #   the vehicle is at rest for good (v = 0, a0 <= 0, no switch left)
    tail = 0.5
    max_time = 120.0        # guard
    # time = 5.0            # or a fixed stop time instead of the rules

or, instead of segments, a drive cycle:

    [drive_cycle]
    file = "cycle.csv"      # relative to the scenario file; columns: time and a0, or time and v
    kind = "a0"             # a0(t), piecewise linear (ramped exactly via the input derivative)
    # kind = "speed"        # target speed v(t), followed by a P controller:
    # kp = 1.0; a_min = -6.0; a_max = 3.0; controller_dt = 0.01
"""
from __future__ import annotations

import csv
import dataclasses
import re
import tomllib
from pathlib import Path

import numpy as np

from ..errors import UserError, check_keys, number
from .schedules import A0Cycle, Segment, SegmentSchedule, SpeedCycle


@dataclasses.dataclass
class Scenario:
    name: str
    parameters: dict
    schedule: object
    interval: float = 1e-3
    stop_time: float | None = None
    rear_off_deck: bool = True
    stopped: bool = True          # stop rule: at rest for good (see vbi.scenario.running)
    tail: float = 0.5
    max_time: float = 120.0
    fmu: Path | None = None       # None: vbi.paths.fmu_path() (--fmu, VBI_FMU, the built one)
    description: str = ""
    source: str = "scenario"      # where the settings came from, for error messages

    def record(self, start_values: dict) -> dict:
        """The scenario as the contents of a scenario file, complete: every start value
        (`start_values`), the schedule (a drive cycle's rows inline) and the stop rule, so
        that `from_dict` repeats the run from it alone."""
        d = {"name": self.name, "description": self.description,
             "parameters": dict(start_values), "output": {"interval": self.interval}}
        sched = self.schedule
        if isinstance(sched, SegmentSchedule):
            d["segment"] = [{"a0": g.a0, **g.ends} for g in sched.segments]
        elif isinstance(sched, A0Cycle):
            d["drive_cycle"] = {"kind": "a0", "table": np.column_stack([sched.t, sched.a]).tolist()}
        else:
            d["drive_cycle"] = {"kind": "speed",
                                "table": np.column_stack([sched.t, sched.v]).tolist(),
                                "kp": sched.kp, "a_min": sched.a_min, "a_max": sched.a_max,
                                "controller_dt": sched.dt}
        d["stop"] = ({"time": self.stop_time} if self.stop_time is not None else
                     {"rear_off_deck": self.rear_off_deck, "stopped": self.stopped,
                      "tail": self.tail, "max_time": self.max_time})
        return d


KEYS = {"name": str, "description": str, "fmu": str, "parameters": dict, "segment": list,
        "drive_cycle": dict, "output": dict, "stop": dict}
SEGMENT_KEYS = ("a0", "until_speed", "until_position", "until_time")
DRIVE_CYCLE_KEYS = ("file", "table", "kind", "kp", "a_min", "a_max", "controller_dt")
OUTPUT_KEYS = ("interval",)
STOP_KEYS = ("rear_off_deck", "stopped", "tail", "time", "max_time")


def _table(rows, where: str) -> np.ndarray:
    """table = [[t, value], ...] of a drive cycle given inline (a run's record)."""
    ok = (isinstance(rows, list) and len(rows) >= 2
          and all(isinstance(r, list) and len(r) == 2 for r in rows))
    if not ok:
        raise UserError(f"{where}: needs at least two [t, value] rows")
    return np.array([[number(where, v) for v in r] for r in rows])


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


SAFE_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.+-]*")


def file_name(path: Path, name) -> str:
    """The scenario's name, which names its output files: letters, digits and _ . + -, not
    starting with a dot (no folder separators, no .., so nothing lands outside --out)."""
    if not isinstance(name, str) or not SAFE_NAME.fullmatch(name) or ".." in name:
        raise UserError(f"{path}: name = {name!r}: it names the output files, so only letters, "
                        "digits and _ . + - are allowed, not starting with '.' (no '/', no "
                        "'..')")
    return name


def profile_next_to(path: Path, params: dict) -> dict:
    """road.profileFile given as a relative name is read from the scenario file's folder (the
    FMU would look in its own unpacked resources): it becomes that file's absolute path."""
    f = params.get("road.profileFile")
    if not isinstance(f, str) or not f or f.startswith("file:") or Path(f).is_absolute():
        return params
    full = (path.parent / f).resolve()
    if not full.is_file():
        raise UserError(f'{path}: [parameters] "road.profileFile" = {f!r}: {full} not found '
                        "(a relative name is read from the scenario file's folder)")
    return {**params, "road.profileFile": str(full)}


def load(path: str | Path) -> Scenario:
    """Reads and checks a scenario file; UserError names the file, the key and the value."""
    path = Path(path)
    if path.is_dir():
        raise UserError(f"scenario {path} is a folder, not a scenario file (.toml)")
    if not path.is_file():
        raise UserError(f"scenario file {path} not found")
    try:
        with open(path, "rb") as f:
            d = tomllib.load(f)
    except tomllib.TOMLDecodeError as e:
        raise UserError(f"{path}: not valid TOML: {e}") from None
    from . import traffic

    if traffic.is_traffic(d):  # [[vehicle]] tables: several vehicles, an FMU with slots
        return traffic.from_dict(d, path)
    return from_dict(d, path)


def output_and_stop(path: Path, d: dict, stop_keys, rule_names) -> tuple:
    """The [output] interval and the [stop] table of a scenario: (interval, stop time or None,
    {rule: bool} for `rule_names`, tail, max_time). A fixed time and the rules exclude each
    other; without a time at least one rule must be on (all are by default)."""
    out, stop = d.get("output", {}), d.get("stop", {})
    check_keys(f"{path}: [output]", out, OUTPUT_KEYS)
    check_keys(f"{path}: [stop]", stop, stop_keys)
    interval = number(f"{path}: [output] interval", out.get("interval", 1e-3), minimum=0.0,
                      exclusive_min=True)
    stop_time = (number(f"{path}: [stop] time", stop["time"], minimum=0.0, exclusive_min=True)
                 if "time" in stop else None)
    rules = {}
    for k in rule_names:
        rules[k] = stop.get(k, "time" not in stop)
        if not isinstance(rules[k], bool):
            raise UserError(f"{path}: [stop] {k} = {rules[k]!r}: needs true or false")
        if stop_time is not None and k in stop:
            raise UserError(f"{path}: [stop] time = {stop_time:g} and {k} exclude each other: "
                            f"a fixed stop time, or the rules {' / '.join(rule_names)} (the "
                            "first met, then tail)")
    if stop_time is None and not any(rules.values()):
        raise UserError(f"{path}: [stop] needs time = ..., "
                        + " or ".join(f"{k} = true" for k in rule_names))
    tail = number(f"{path}: [stop] tail", stop.get("tail", 0.5), minimum=0.0)
    max_time = number(f"{path}: [stop] max_time", stop.get("max_time", 120.0), minimum=0.0,
                      exclusive_min=True)
    return interval, stop_time, rules, tail, max_time


def from_dict(d: dict, path: Path) -> Scenario:
    """A scenario from the contents of a scenario file (or a run's record, `record`); `path`
    names it in messages, and relative file names are read from its folder."""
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
        if ("file" in dc) == ("table" in dc) or not isinstance(dc.get("file", ""), str):
            raise UserError(f"{where}: file = \"cycle.csv\" is missing (a path relative to "
                            "the scenario file), or give the rows as table = [[t, value], ...]")
        kind = dc.get("kind", "a0")
        if kind not in ("a0", "speed"):
            raise UserError(f"{where}: kind = {kind!r}: allowed 'a0' (a0(t)) or 'speed' "
                            "(target speed v(t))")
        if "table" in dc:
            cycle = f"{where} table"
            data = _table(dc["table"], cycle)
        else:
            cycle = (path.parent / dc["file"]).resolve()
            header, data = _read_cycle(cycle, where)
            want = ["time", "a0" if kind == "a0" else "v"]
            if header[:2] != want or len(header) != 2:
                raise UserError(f"{cycle}: header {','.join(header)!r}; kind = {kind!r} needs "
                                f"the columns {','.join(want)}")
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
    timing = output_and_stop(path, d, STOP_KEYS, ("rear_off_deck", "stopped"))
    interval, stop_time, rules, tail, max_time = timing
    fmu = None
    if "fmu" in d:
        fmu = Path(d["fmu"])
        if not fmu.is_absolute():
            fmu = path.parent / fmu
    return Scenario(
        name=file_name(path, d["name"]) if "name" in d else path.stem,
        parameters=profile_next_to(path, dict(d.get("parameters", {}))),
        schedule=schedule, interval=interval, stop_time=stop_time,
        rear_off_deck=rules["rear_off_deck"], stopped=rules["stopped"],
        tail=tail, max_time=max_time, fmu=fmu, description=d.get("description", ""),
        source=str(path),
    )

