"""The step-by-step runner behind `vbi simulate`: a Scenario through the FMU, every output at
every communication point.

Communication points are the multiples of the output interval plus every event time: a
schedule's switch (located exactly, vbi.scenario.schedules) and the rear axle leaving the deck.
Several boundaries can fall on one point; `Boundary` names which ones a step ended at.
"""
from __future__ import annotations

import dataclasses
import enum
import warnings

import numpy as np

from .. import kinematics as kin
from .. import plausibility
from ..errors import InputWarning
from ..fmu import Model, Slave
from ..paths import fmu_path
from .loading import Scenario
from .schedules import EPS_T, SegmentSchedule, SpeedCycle


class Boundary(enum.Flag):
    """What ends a communication step (several can coincide)."""

    NONE = 0
    GRID = enum.auto()      # a multiple of the output interval (or the stop time)
    SEGMENT = enum.auto()   # the schedule switches a0
    REAR_OFF = enum.auto()  # the rear axle leaves the deck


@dataclasses.dataclass
class Result:
    names: list[str]          # "time", "a0", then every output of the FMU
    data: np.ndarray          # one row per communication point
    events: list[tuple[float, str]]
    parameters: dict
    units: dict = dataclasses.field(default_factory=dict)  # column -> unit
    warnings: list[str] = dataclasses.field(default_factory=list)

    def __getitem__(self, name):
        return self.data[:, self.names.index(name)]

    def write_csv(self, path: Path, settings: dict | None = None) -> Path:
        """<path> and its sidecar <path>.json (units, settings, events); returns the JSON's path."""
        from ..output import write_table
        return write_table(path, self.names, self.data, self.units,
                           {**(settings or {}), "events": [{"time": t, "what": m}
                                                           for t, m in self.events]})


def _param(params: dict, model: Model, name: str):
    return params.get(name, model.start(name))


def check(scn: Scenario, model: Model) -> tuple[dict, list[str]]:
    """The scenario's start values checked against the FMU (UserError), and the warnings of
    what runs but probably not as meant (vbi.plausibility, schedule segments never reached)."""
    # checked before the exit event is placed from them (an Integer must be an integer)
    params = model.check_start_values(scn.parameters, f"{scn.source}: [parameters]")
    full = {n: _param(params, model, n) for n in model.parameters}
    deck = full["bridge.nSpans"] * full["bridge.spanLength"]
    found = plausibility.check(full, deck, scn.interval)
    sched = scn.schedule
    if isinstance(sched, SegmentSchedule):
        where = f"{scn.source}: [[segment]]"
        found += [w for i, g in enumerate(sched.segments, 1)
                  if (w := plausibility.check_a0(f"{where} {i}", g.a0)) is not None]
        found += sched.check(full["vehicle.x0"], full["vehicle.v0"], where)
    elif isinstance(sched, SpeedCycle):
        found += plausibility.check_speed_table(f"{scn.source}: [drive_cycle]",
                                                float(sched.v[0]), float(sched.v.max()),
                                                full["vehicle.v0"])
    return params, found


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

    params, found = check(scn, model)
    deck = _param(params, model, "bridge.nSpans") * _param(params, model, "bridge.spanLength")
    wheelbase = _param(params, model, "vehicle.D1") + _param(params, model, "vehicle.D2")
    x_rear_off = deck + wheelbase
    events: list[tuple[float, str]] = []
    stop_at = scn.stop_time if scn.stop_time is not None else scn.max_time
    rear_done = False  # the exit is an event (marked in the plots) whatever the stop rule
    at_rest = False
    rows = []
    sched = scn.schedule
    sched.reset()
    with Slave(model, scn.name) as sl:
        sl.initialize(params)
        for w in found:  # once the FMU has accepted the values (its refusal comes first)
            warnings.warn(w, InputWarning, stacklevel=2)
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
            if (scn.stopped and not at_rest and scn.stop_time is None and v == 0.0
                    and a <= 0 and (s or 0.0) <= 0 and sched.at_rest_for_good(t)
                    and sched.horizon(t, x, 0.0, a, 0.0, kin.INF) > EPS_T):
                at_rest = True
                events.append((t, f"vehicle at rest for good at x = {x:.6g} m (v = 0, "
                                  f"a0 = {a:g} <= 0, no switch left); stop after the "
                                  f"{scn.tail:g} s tail"))
                stop_at = min(stop_at, scn.max_time, t + scn.tail)
                bar.total = round(stop_at, 6)
                if t >= stop_at - EPS_T:
                    break
            t_grid = k_out * scn.interval
            h, why = min(t_grid, stop_at) - t, Boundary.GRID
            h_seg = sched.horizon(t, x, v, a, s or 0.0, h)
            if h_seg < h - EPS_T:
                h, why = h_seg, Boundary.SEGMENT
            elif h_seg <= h + EPS_T and h_seg != kin.INF:
                why = Boundary.SEGMENT | Boundary.GRID
            if not rear_done:
                h_r = kin.time_to_position(x, v, a, x_rear_off, s or 0.0, h)
                if h_r < h - EPS_T:
                    h, why = h_r, Boundary.REAR_OFF
                elif h_r <= h + EPS_T:
                    why |= Boundary.REAR_OFF
            if h <= EPS_T:  # an event right now: no step
                h = 0.0
            else:
                sl.step_to(min(t_grid, stop_at) if Boundary.GRID in why else t + h, a, s)
                t = sl.t
                y = sl.outputs()
                rows.append(np.concatenate(([t, a], y)))
                bar.update(h)
            if Boundary.GRID in why:
                k_out += 1
            if Boundary.SEGMENT in why:
                msg = sched.on_event(t)
                if msg:
                    events.append((t, msg))
            if Boundary.REAR_OFF in why:
                rear_done = True
                events.append((t, f"rear axle leaves the deck (x = {x_rear_off:g} m)"))
                if scn.stop_time is None and scn.rear_off_deck:
                    stop_at = min(stop_at, scn.max_time, t + scn.tail)
                    bar.total = round(stop_at, 6)
            guard = guard + 1 if h == 0.0 else 0
            if guard > 100:
                raise RuntimeError(f"{scn.name}: no progress at t = {t}")
        bar.close()
        if scn.rear_off_deck and not rear_done and not at_rest and scn.stop_time is None:
            events.append((t, f"max_time = {scn.max_time:g} s reached before the rear axle "
                              "left the deck"))
    names = ["time", "a0"] + list(model.outputs)
    data = np.array(rows)
    units = {"time": "s", "a0": "m/s2", **{n: model.unit(n) for n in model.outputs}}
    if isinstance(sched, SpeedCycle):  # the target speed, for plots and comparisons
        names.append("v_ref")
        data = np.column_stack([data, [sched.v_ref(t) for t in data[:, 0]]])
        units["v_ref"] = "m/s"
    full = {n: _param(params, model, n) for n in model.parameters}
    contact = plausibility.contact_warnings(
        data[:, 0], {n: data[:, names.index(n)] for n in ("contact.R1", "contact.R2")},
        plausibility.static_axle_loads(full))
    for w in contact:
        warnings.warn(w, InputWarning, stacklevel=2)
    return Result(names, data, events, dict(params), units, found + contact)
