"""Convoy sweeps: a column of vehicles braking together on the bridge (count x gap x speed x
deceleration x braking point x road seed), on an FMU with vehicle slots, serially or on dask.

The convoy is the [[vehicle]] tables of a traffic scenario, in order, repeated to the count
(one table: identical vehicles; two: alternating). At t = 0 the first axle of vehicle 1 is at the
deck's start (x = 0) and each vehicle behind follows at `gap`, the clear distance from the last
axle of the vehicle ahead to its own first axle (the vehicles' lengths come from the FMU). All
run at v0; when vehicle 1's first axle reaches x_brake, every vehicle brakes at the same instant
with a0 = -decel to a stop (the worst longitudinal load: EN 1991-2 and the issue's "trucks
braking together"), so the gaps stay as they were. The run ends when every vehicle has left the
deck or is at rest, plus a 0.5 s tail.

Per point, over the whole run: the peak of the sum of the pier base shears (the braking load on
the foundations), each pier's peak base shear, each sensor's peak deck deflection and
longitudinal displacement; shears through the 20 ms centred moving average (vbi.signals), as
everywhere. The convoy factor of a channel is its peak over the peak of one vehicle (the
convoy's vehicle 1 alone) at the same speed, deceleration, braking point, seed and --vary
values: the one-vehicle runs are always part of the grid.
"""
from __future__ import annotations

import itertools
import re
import tomllib
from pathlib import Path

import numpy as np

from .errors import UserError
from .fmu import Model, Slave
from .scenario import traffic
from .scenario.loading import profile_next_to
from .scenario.schedules import Segment, SegmentSchedule
from .signals import FILTER, centred_average
from .sweep import model_from_bytes, params_key

CHANNELS = ("V_sum", "V", "w", "u")
FACTORS = ("V_sum", "V", "w")
TAIL = 0.5  # s after every vehicle is done
TITLES = {"V_sum": f"sum of the pier base shears ({FILTER * 1e3:g} ms average)",
          "V": f"largest pier base shear ({FILTER * 1e3:g} ms average)",
          "w": "largest deck deflection at a sensor", "u": "largest deck displacement u"}
UNITS = {"count": "", "gap": "m", "v0": "m/s", "decel": "m/s2", "x_brake": "m", "seed": "",
         "Gd": "m3", "t_brake": "s", "t_end": "s", "x_end": "m", "V_sum": "N", "t_V_sum": "s",
         "V": "N", "pier_V": "", "w": "m", "sensor_w": "", "u": "m", "sensor_u": "",
         "on_deck": ""}
VEHICLE_PARAM = re.compile(r"vehicle\.(\w+)")


def vehicles_of_scenario(path: Path) -> tuple[list[dict], dict, list[str]]:
    """(the convoy's vehicle definitions {kind, file, parameters}, the scenario's [parameters],
    notes) from a traffic scenario file. Its vehicles' x0, v0 and [[vehicle.segment]]s are the
    sweep's to set: they are left out, and a note says so."""
    try:
        d = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as e:
        raise UserError(f"{path}: not valid TOML: {e}") from None
    if not isinstance(d.get("vehicle"), list) or not d["vehicle"]:
        raise UserError(f"{path}: a convoy sweep needs [[vehicle]] tables (the convoy's "
                        "vehicles, repeated to each --vehicles count)")
    defs, set_here = [], set()
    for k, v in enumerate(d["vehicle"], 1):
        kind, file, params = traffic.vehicle_of(f"{path}: [[vehicle]] {k}", v, path)
        defs.append({"kind": kind, "file": None if file is None else str(file),
                     "parameters": params})
        set_here |= {key for key in ("x0", "v0", "segment") if key in v}
    notes = []
    if set_here:
        notes.append(f"{path}: the [[vehicle]] tables' {', '.join(sorted(set_here))} are not "
                     "used: the sweep sets every vehicle's x0 (from --gap), v0 (--v0) and a0 "
                     "(--decel from --x-brake)")
    params = d.get("parameters", {})
    if not isinstance(params, dict):
        raise UserError(f"{path}: [parameters] must be a table")
    return defs, profile_next_to(path, dict(params)), notes


def grid(counts, gaps, v0s, decels, xbs, seeds, gd, varied: dict | None = None):
    """The points: count x gap x v0 x decel x x_brake x seed x the --vary combinations. Count 1
    (the reference of the convoy factors) is always in, once per combination of the others
    (its gap is 0: there is nobody to follow)."""
    names = list(varied or {})
    combos = [dict(zip(names, c)) for c in itertools.product(*(varied or {}).values())]
    shapes = [(1, 0.0)] + [(int(n), float(g)) for n in sorted(set(counts)) if n > 1
                           for g in gaps]
    return [{"count": n, "gap": g, "v0": float(v), "decel": float(d), "x_brake": float(x),
             "seed": int(s), "Gd": float(gd), "params": p}
            for p, v, d, x, s, (n, g) in itertools.product(combos, v0s, decels, xbs, seeds,
                                                            shapes)]


def split_params(params: dict) -> tuple[dict, dict]:
    """(FMU start values, vehicle parameters) of a point's --vary values: `vehicle.<name>` sets
    that parameter of every vehicle of the convoy."""
    fmu, vehicle = {}, {}
    for name, value in params.items():
        m = VEHICLE_PARAM.fullmatch(name)
        (vehicle if m else fmu)[m.group(1) if m else name] = value
    return fmu, vehicle


def with_params(vehicle: dict, extra: dict) -> dict:
    """A vehicle definition with `extra` parameters; a vehicle file takes none."""
    if extra and vehicle["file"] is not None:
        raise UserError(f"--vary vehicle.{next(iter(extra))}: vehicle file {vehicle['file']} "
                        "gives its own parameters; vary the parameters of a kind instead")
    return {**vehicle, "parameters": {**vehicle["parameters"], **extra}}


def lengths(model: Model, defs: list[dict], base: dict) -> list[float]:
    """Each vehicle's first-to-last-axle length, from the FMU (each in slot 1 once, the others
    empty): the FMU also checks its kind and parameters here, before any run."""
    out = []
    for v in defs:
        probe = _scenario([v], [0.0], 1.0, 0.0, 0.0, base)
        with Slave(model, "convoy-length") as sl:
            sl.initialize(traffic.start_values(probe, model))
            out.append(float(sl.get("vehicle[1].length")))
    return out


def _scenario(defs, x0s, v0: float, decel: float, t_brake: float,
              params: dict) -> traffic.TrafficScenario:
    vehicles = []
    for v, x0 in zip(defs, x0s):
        cruise = [Segment(0.0, until_time=t_brake)] if t_brake > 0 else []
        schedule = SegmentSchedule(cruise + [Segment(-decel, until_speed=0.0), Segment(0.0)])
        vehicles.append(traffic.TrafficVehicle(
            kind=v["kind"], file=None if v["file"] is None else Path(v["file"]), x0=x0, v0=v0,
            parameters=dict(v["parameters"]), schedule=schedule))
    return traffic.TrafficScenario(name="convoy", parameters=dict(params), vehicles=vehicles,
                                   tail=TAIL, source="convoy sweep point")


def convoy(defs: list[dict], count: int) -> list[dict]:
    """The convoy's vehicles: the definitions in order, repeated to `count`."""
    return [defs[k % len(defs)] for k in range(count)]


def start_positions(length_of: list[float], gap: float) -> list[float]:
    """x0 of each vehicle: the first at 0, each next one `gap` behind the last axle ahead."""
    x0 = [0.0]
    for ahead in length_of[:-1]:
        x0.append(x0[-1] - ahead - gap)
    return x0


def scenario_of(point: dict, defs: list[dict], length_of: list[float],
                base: dict) -> traffic.TrafficScenario:
    """The traffic scenario of one point (defs and length_of: the convoy's, vehicle by
    vehicle)."""
    fmu_params, vehicle_params = split_params(point.get("params", {}))
    cars = [with_params(v, vehicle_params) for v in convoy(defs, point["count"])]
    lens = convoy(length_of, point["count"])
    params = {**base, **fmu_params, "road.Gd": point["Gd"], "road.seed": point["seed"]}
    return _scenario(cars, start_positions(lens, point["gap"]), point["v0"], point["decel"],
                     point["x_brake"] / point["v0"], params)


def run_point(fmu_bytes: bytes, point: dict, base: dict, defs: list[dict],
              length_of: list[float]) -> dict:
    """One convoy run: the point and its peaks (module doc)."""
    model = model_from_bytes(fmu_bytes)
    res = traffic.run(scenario_of(point, defs, length_of, base), model)
    return {**point, **peaks(res, point)}


def peaks(res, point: dict) -> dict:
    """The peaks of one run (module doc) and where they are."""
    t = res["time"]
    piers = sorted((n for n in res.names if re.fullmatch(r"pier\[\d+\]\.V", n)),
                   key=lambda n: int(n[5:n.index("]")]))
    sensors = sorted({n[:n.index("]") + 1] for n in res.names if re.fullmatch(
        r"sensor\[\d+\]\.w", n)}, key=lambda n: int(n[7:-1]))
    shear = {n: centred_average(t, res[n], FILTER) for n in piers}
    total = np.abs(sum(shear.values()))
    out = {"t_brake": point["x_brake"] / point["v0"], "t_end": float(t[-1]),
           "x_end": float(res["vehicle[1].x"][-1]),
           "V_sum": float(total.max()), "t_V_sum": float(t[int(np.argmax(total))])}
    for n in piers:
        out[f"V{n[5:n.index(']')]}"] = float(np.abs(shear[n]).max())
    governing = max(piers, key=lambda n: out[f"V{n[5:n.index(']')]}"])
    out["V"], out["pier_V"] = out[f"V{governing[5:governing.index(']')]}"], \
        int(governing[5:governing.index("]")])
    for q in "wu":
        for s in sensors:
            out[f"{q}{s[7:-1]}"] = float(np.abs(res[f"{s}.{q}"]).max())
        top = max(sensors, key=lambda s: out[f"{q}{s[7:-1]}"])
        out[q], out[f"sensor_{q}"] = out[f"{q}{top[7:-1]}"], int(top[7:-1])
    return out


def factor_rows(results: list[dict]) -> list[dict]:
    """Each result as a table row (the --vary values as columns) with its convoy factors: its
    peak over the one-vehicle run of the same v0, decel, x_brake, seed and --vary values."""
    def key(r):
        return (r["v0"], r["decel"], r["x_brake"], r["seed"], params_key(r.get("params", {})))

    alone = {key(r): r for r in results if r["count"] == 1}
    rows = []
    for r in results:
        row = {k: v for k, v in r.items() if k != "params"}
        row.update(r.get("params", {}))
        one = alone[key(r)]
        for ch in FACTORS:
            row[f"factor_{ch}"] = r[ch] / one[ch] if one[ch] > 0 else float("nan")
        rows.append(row)
    return rows


def figure(rows: list[dict], varied=()):
    """Per channel: the peak against the gap, a line per vehicle count, each the largest over
    the other dimensions (v0, decel, x_brake, seed, --vary); one vehicle as a dashed level."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2), constrained_layout=True)
    scale = {"V_sum": (1e-3, "kN"), "V": (1e-3, "kN"), "w": (1e3, "mm")}
    others = ", ".join(["v0", "decel", "x_brake", "seed", *varied])
    for ax, ch in zip(axes, ("V_sum", "V", "w")):
        f, unit = scale[ch]
        one = max(r[ch] for r in rows if r["count"] == 1) * f
        ax.axhline(one, color="0.4", ls="--", lw=1.2, label="1 vehicle")
        for n in sorted({r["count"] for r in rows if r["count"] > 1}):
            gaps = sorted({r["gap"] for r in rows if r["count"] == n})
            top = [max(r[ch] for r in rows if r["count"] == n and r["gap"] == g) * f
                   for g in gaps]
            ax.plot(gaps, top, "o-", label=f"{n} vehicles")
        ax.set_xlabel("gap between vehicles (m)")
        ax.set_ylabel(f"peak ({unit})")
        ax.set_title(TITLES[ch], fontsize=10)
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="lower right", fontsize=8, framealpha=0.9)
    fig.suptitle(f"Convoys braking together: each point the largest over {others}",
                 fontsize=11)
    return fig


def plot(rows: list[dict], out: Path, varied=()) -> Path:
    """figure() written to <out>/convoy.png."""
    import matplotlib.pyplot as plt

    fig = figure(rows, varied)
    path = out / "convoy.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
