#!/usr/bin/env python3
"""FMU part of the golden baseline (tests/golden/fmu_<run>.csv), and its check.

The baseline in tests/golden/ was made with the FMU built from commit 6d2e968 (the code before
the restructure) by scripts/golden/make_baseline.sh, which calls

    python fmu_runs.py --fmu VehicleBridge.fmu --out tests/golden

Check of another FMU against it (exit status 1 on any failure), by the baseline's rule:

    python fmu_runs.py --fmu dist/VehicleBridge.fmu --check tests/golden \
        --set solver.modalIntegration=newmark

Self-contained on purpose (fmpy, numpy and the standard library only; nothing from scripts/):
the runs must stay the same whatever later happens to scripts/vbi.

The runs (RUNS below):
  * the five paper cases, from the scenario TOML files as of 6d2e968 (a copy of them is kept in
    tests/golden/scenarios/, read by default), with the schedule semantics of
    scripts/vbi/scenario.py at 6d2e968: a0 held per [[segment]] until until_speed /
    until_position / until_time, the communication step cut exactly at a segment end (closed
    form of the prescribed averaged motion) and at the time the rear axle leaves the deck
    (x - (D1 + D2) = deck length), then `tail` more seconds; communication points on the
    multiples of [output] interval plus those event times;
  * variants of the default FMU that go through other code paths (see `extra_runs`).
Every output variable (causality output) is read at every communication point; the CSV keeps
every 10th point (0, 10, 20, ...) plus the last one, columns time, a0 (the input held over
the step that ended there; for the first row the a0 of the first step), then the outputs in
modelDescription order, values as repr(float).

Comparison rule (--check), per run and per channel (column) over the kept rows:
  max |new - old| <= 1e-9 * max |old|, and for a channel whose old values are all exactly 0:
  max |new| <= 1e-12 (absolute). The row count and the column names of the baseline must be
  reproduced (extra new columns are reported, not failed); a NaN anywhere fails.
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import math
import shutil
import sys
import tempfile
import tomllib
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

BASE_COMMIT = "6d2e968"
EPS_T = 1e-9          # s: events closer than this to a grid point are merged with it
EVERY = 10            # CSV: every 10th communication point, plus the last one
REL_TOL = 1e-9        # max |new - old| <= REL_TOL * max |old| per channel
ZERO_ABS_TOL = 1e-12  # for a channel that is exactly 0 in the baseline
INF = math.inf

HERE = Path(__file__).resolve().parent
DEFAULT_GOLDEN = HERE.parent.parent / "tests" / "golden"


# --------------------------------------------------------------------------------------------
# Exact event times of the prescribed averaged motion (scripts/vbi/kinematics.py at 6d2e968,
# the branches for a held a0, i.e. input derivative s = 0, which is all the runs here use)
# --------------------------------------------------------------------------------------------

def stop_time(v: float, a: float, t_max: float = INF) -> float:
    """Time at which the speed reaches 0 (a braking vehicle stops there), else inf."""
    if v <= 0.0:
        return 0.0 if a <= 0.0 else INF
    return v / -a if a < 0.0 and v / -a <= t_max else INF


def time_to_speed(v: float, a: float, v_target: float, t_max: float = INF) -> float:
    """First t in [0, t_max] with v(t) = v_target, else inf."""
    if a == 0.0:
        return 0.0 if v == v_target else INF
    t = (v_target - v) / a
    if t < 0.0 or v_target < 0.0:
        return INF
    return t if t <= t_max else INF


def time_to_position(x: float, v: float, a: float, x_target: float, t_max: float = INF) -> float:
    """First t in [0, t_max] with x(t) = x_target (moving forward), else inf."""
    if x >= x_target:
        return 0.0
    horizon = min(t_max, stop_time(v, a, t_max))
    if a == 0.0:
        t = (x_target - x) / v if v > 0.0 else INF
    else:
        disc = v * v + 2.0 * a * (x_target - x)
        if disc < 0.0:
            return INF
        t = 2.0 * (x_target - x) / (v + math.sqrt(disc))
    return t if t <= horizon else INF


# --------------------------------------------------------------------------------------------
# Run definitions
# --------------------------------------------------------------------------------------------

@dataclasses.dataclass
class Segment:
    a0: float
    until_speed: float | None = None
    until_position: float | None = None
    until_time: float | None = None


@dataclasses.dataclass
class ScenarioRun:
    """A run with scripts/vbi/scenario.py's semantics (segments, events, stop rule)."""
    name: str
    description: str
    parameters: dict
    segments: list
    interval: float = 1e-3
    stop_time: float | None = None
    rear_off_deck: bool = True
    tail: float = 0.5
    max_time: float = 120.0


@dataclasses.dataclass
class StepListRun:
    """A run given as an explicit list of communication steps (h, a0, slope): a0 None = the
    input is never set; slope None = no fmi2SetRealInputDerivatives call."""
    name: str
    description: str
    parameters: dict
    steps: list


def scenario_from_dict(d: dict, name: str | None = None, description: str | None = None,
                       extra: dict | None = None) -> ScenarioRun:
    """A [[segment]] scenario (the TOML layout of scenarios/*.toml) as a ScenarioRun; as
    scripts/vbi/scenario.py's load(), defaults included."""
    segs = [Segment(float(s["a0"]), *(float(s[k]) if k in s else None
                                      for k in ("until_speed", "until_position", "until_time")))
            for s in d["segment"]]
    out, stop = d.get("output", {}), d.get("stop", {})
    params = dict(d.get("parameters", {}))
    params.update(extra or {})
    return ScenarioRun(
        name=name or d["name"], description=description or d.get("description", ""),
        parameters=params, segments=segs, interval=float(out.get("interval", 1e-3)),
        stop_time=float(stop["time"]) if "time" in stop else None,
        rear_off_deck=bool(stop.get("rear_off_deck", "time" not in stop)),
        tail=float(stop.get("tail", 0.5)), max_time=float(stop.get("max_time", 120.0)),
    )


PAPER_CASES = ["ex1_case1", "ex1_case2", "ex2_case1", "ex2_case2", "ex2_case3"]


def paper_runs(scenario_dir: Path) -> list:
    runs = []
    for name in PAPER_CASES:
        with open(scenario_dir / f"{name}.toml", "rb") as f:
            runs.append(scenario_from_dict(tomllib.load(f)))
    return runs


def extra_runs(scenario_dir: Path) -> list:
    """Runs of the default FMU that exercise other paths."""
    with open(scenario_dir / "ex2_case3.toml", "rb") as f:
        ex2_3 = tomllib.load(f)
    with open(scenario_dir / "ex2_case1.toml", "rb") as f:
        ex2_1 = tomllib.load(f)
    runs = []
    # no input at all (a0 never set: its start value 0), default parameters, 3000 steps of 1 ms
    runs.append(StepListRun("no_input_3s", "defaults, a0 never set, h = 1e-3 s, t = 0 .. 3 s",
                            {}, [(1e-3, None, None)] * 3000))
    # the paper's literal contact switching at the deck ends
    runs.append(scenario_from_dict(ex2_3, "ex2_case3_discontinuous",
                                   "ex2_case3 with contact.continuous = false",
                                   {"contact.continuous": False}))
    # Rayleigh damping of the bridge
    runs.append(scenario_from_dict(ex2_3, "ex2_case3_damped",
                                   "ex2_case3 with bridge.dampingRatio = 0.02",
                                   {"bridge.dampingRatio": 0.02}))
    # random road (ISO 8608 class B: Gd(n0) = 64e-6 m3), seed 42, constant 30 m/s
    runs.append(scenario_from_dict(
        {"segment": [{"a0": 0.0}], "output": {"interval": 1e-3},
         "stop": {"rear_off_deck": True, "tail": 0.5}},
        "ex2_rough_classB_seed42",
        "defaults (v0 = 30 m/s, a0 = 0), road.Gd = 64e-6 m3 (ISO 8608 class B), road.seed = 42",
        {"road.Gd": 64e-6, "road.seed": 42}))
    # two spans (80 m deck; the default sensors 100 and 120 m would be off the deck)
    runs.append(scenario_from_dict(
        ex2_1, "ex2_case1_two_spans",
        "ex2_case1 schedule with bridge.nSpans = 2, sensors at 20, 40, 60, 80 m",
        {"bridge.nSpans": 2, "sensor[1].x": 20.0, "sensor[2].x": 40.0, "sensor[3].x": 60.0,
         "sensor[4].x": 80.0}))
    # variable communication step: h alternating 1e-3 and 2.5e-3 s (solver.dt = 1e-3), a0 = -4
    # for t < 1.5 s then +1.5 (a0 set at each step start from the step's start time), to t >= 4 s
    steps, t, k = [], 0.0, 0
    while t < 4.0 - EPS_T:
        h = 1e-3 if k % 2 == 0 else 2.5e-3
        steps.append((h, -4.0 if t < 1.5 - EPS_T else 1.5, None))
        t += h
        k += 1
    runs.append(StepListRun("variable_step", "defaults, h alternating 1e-3 / 2.5e-3 s, "
                            "a0 = -4 for t < 1.5 s, then +1.5, to t = 4 s", {}, steps))
    # a0 ramped through fmi2SetRealInputDerivatives: a0(t) = 2 - t (slope -1 m/s3), 1 ms steps
    runs.append(StepListRun("a0_ramp", "defaults, a0(t) = 2 - t m/s2 ramped by the input "
                            "derivative (slope -1 m/s3), h = 1e-3 s, t = 0 .. 4 s", {},
                            [(1e-3, 2.0 - k * 1e-3, -1.0) for k in range(4000)]))
    return runs


def all_runs(scenario_dir: Path) -> list:
    return paper_runs(scenario_dir) + extra_runs(scenario_dir)


# --------------------------------------------------------------------------------------------
# Simulation
# --------------------------------------------------------------------------------------------

class Model:
    """Model description plus one extracted copy of the FMU."""

    def __init__(self, fmu: Path):
        self.md = read_model_description(str(fmu), validate=False)
        self.dir = extract(str(fmu), unzipdir=tempfile.mkdtemp(prefix="golden_fmu_"))
        self.var = {v.name: v for v in self.md.modelVariables}
        self.outputs = [v.name for v in self.md.modelVariables if v.causality == "output"]

    def start(self, name: str):
        v = self.var[name]
        if v.type == "Real":
            return float(v.start)
        if v.type == "Integer":
            return int(v.start)
        if v.type == "Boolean":
            return v.start in (True, "true", "1", 1)
        return v.start

    def close(self):
        shutil.rmtree(self.dir, ignore_errors=True)


class Instance:
    def __init__(self, model: Model, name: str, parameters: dict):
        self.model = model
        self.fmu = FMU2Slave(guid=model.md.guid, unzipDirectory=model.dir,
                             modelIdentifier=model.md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.fmu.instantiate(loggingOn=False)
        self.vr_a0 = model.var["a0"].valueReference
        self.out_vrs = [model.var[n].valueReference for n in model.outputs]
        for pname, value in parameters.items():
            v = model.var[pname]
            vr = [v.valueReference]
            if v.type == "Real":
                self.fmu.setReal(vr, [float(value)])
            elif v.type in ("Integer", "Enumeration"):
                self.fmu.setInteger(vr, [int(value)])
            elif v.type == "Boolean":
                self.fmu.setBoolean(vr, [bool(value)])
            else:
                self.fmu.setString(vr, [str(value)])
        self.fmu.setupExperiment(startTime=0.0, stopTime=None)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.t = 0.0

    def step(self, h: float, a0: float | None, slope: float | None = None):
        if a0 is not None:
            self.fmu.setReal([self.vr_a0], [float(a0)])
        if slope is not None:
            self.fmu.setRealInputDerivatives([self.vr_a0], [1], [float(slope)])
        self.fmu.doStep(currentCommunicationPoint=self.t, communicationStepSize=h)
        self.t += h

    def outputs(self) -> list[float]:
        return list(self.fmu.getReal(self.out_vrs))

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def apply_perturbation(run, model: Model, perturb: dict, settings: dict | None = None) -> dict:
    params = {**run.parameters, **(settings or {})}
    for name, factor in perturb.items():
        params[name] = float(params.get(name, model.start(name))) * factor
    return params


def simulate_scenario(run: ScenarioRun, model: Model, params: dict) -> list[list[float]]:
    """scripts/vbi/scenario.py's _run at 6d2e968 (segment schedule, held a0)."""
    def param(name):
        return params.get(name, model.start(name))

    deck = float(param("bridge.nSpans")) * float(param("bridge.spanLength"))
    x_rear_off = deck + float(param("vehicle.D1")) + float(param("vehicle.D2"))
    stop_at = run.stop_time if run.stop_time is not None else run.max_time
    rear_done = not run.rear_off_deck
    seg = 0
    ix, iv = model.outputs.index("vehicle.x"), model.outputs.index("vehicle.v")
    inst = Instance(model, run.name, params)
    try:
        y = inst.outputs()
        rows = [[0.0, run.segments[seg].a0] + y]
        k_out, t, guard = 1, 0.0, 0
        while t < stop_at - EPS_T:
            x, v = y[ix], y[iv]
            a = run.segments[seg].a0
            t_grid = k_out * run.interval
            h, why = min(t_grid, stop_at) - t, "grid"
            # horizon of the current segment (the last one has none)
            h_seg = INF
            if seg < len(run.segments) - 1:
                g = run.segments[seg]
                if g.until_time is not None:
                    h_seg = min(h_seg, max(0.0, g.until_time - t))
                if g.until_speed is not None:
                    reached = (a > 0 and v >= g.until_speed) or (a < 0 and v <= g.until_speed)
                    h_seg = min(h_seg, 0.0 if reached else
                                time_to_speed(v, a, g.until_speed, t_max=h))
                if g.until_position is not None:
                    h_seg = min(h_seg, time_to_position(x, v, a, g.until_position, t_max=h))
            if h_seg < h - EPS_T:
                h, why = h_seg, "segment"
            elif h_seg <= h + EPS_T and h_seg != INF:
                why = "segment+grid"
            if not rear_done:
                h_r = time_to_position(x, v, a, x_rear_off, h)
                if h_r < h - EPS_T:
                    h, why = h_r, "rear"
                elif h_r <= h + EPS_T:
                    why += "+rear"
            if h <= EPS_T:  # an event right now: no step
                h = 0.0
            else:
                inst.step(h, a)
                t = inst.t = (min(t_grid, stop_at) if "grid" in why else t + h)
                y = inst.outputs()
                rows.append([t, a] + y)
            if "grid" in why:
                k_out += 1
            if "segment" in why:
                seg += 1
            if "rear" in why:
                rear_done = True
                if run.stop_time is None:
                    stop_at = min(run.max_time, t + run.tail)
            guard = guard + 1 if h == 0.0 else 0
            if guard > 100:
                raise RuntimeError(f"{run.name}: no progress at t = {t}")
    finally:
        inst.close()
    return rows


def simulate_steps(run: StepListRun, model: Model, params: dict) -> list[list[float]]:
    inst = Instance(model, run.name, params)
    try:
        first = run.steps[0][1]
        rows = [[0.0, 0.0 if first is None else first] + inst.outputs()]
        a_held = 0.0
        for h, a0, slope in run.steps:
            inst.step(h, a0, slope)
            if a0 is not None:
                a_held = a0
            rows.append([inst.t, a_held] + inst.outputs())
    finally:
        inst.close()
    return rows


def simulate(run, model: Model, perturb: dict | None = None,
             settings: dict | None = None) -> tuple[list[str], np.ndarray]:
    """All communication points of `run`: (names, rows), names = time, a0, outputs; `settings`
    are start values set in every run (over the run's own)."""
    params = apply_perturbation(run, model, perturb or {}, settings)
    if isinstance(run, ScenarioRun):
        rows = simulate_scenario(run, model, params)
    else:
        rows = simulate_steps(run, model, params)
    return ["time", "a0"] + list(model.outputs), np.array(rows, dtype=np.float64)


def kept(rows: np.ndarray) -> np.ndarray:
    """Every EVERY-th row plus the last one."""
    idx = list(range(0, len(rows), EVERY))
    if idx[-1] != len(rows) - 1:
        idx.append(len(rows) - 1)
    return rows[idx]


def write_csv(path: Path, names: list[str], rows: np.ndarray) -> None:
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(names)
        for row in rows:
            w.writerow([repr(float(x)) for x in row])


def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    with open(path, newline="") as f:
        r = csv.reader(f)
        names = next(r)
        rows = np.array([[float(x) for x in row] for row in r], dtype=np.float64)
    return names, rows


# --------------------------------------------------------------------------------------------
# Comparison
# --------------------------------------------------------------------------------------------

def compare_tables(old_names, old, new_names, new):
    """Per-channel comparison. Returns (stats, failures, notes): stats = {channel: (max abs
    diff, max |old|, relative diff or None for a zero channel)}, failures = list of str."""
    failures, notes, stats = [], [], {}
    extra = [n for n in new_names if n not in old_names]
    if extra:
        notes.append(f"columns not in the baseline (not compared): {extra}")
    if len(old) != len(new):
        failures.append(f"row count {len(new)} != baseline {len(old)}")
        return stats, failures, notes
    for j, name in enumerate(old_names):
        if name not in new_names:
            failures.append(f"{name}: missing")
            continue
        a, b = new[:, new_names.index(name)], old[:, j]
        if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
            failures.append(f"{name}: non-finite values")
            continue
        diff = float(np.max(np.abs(a - b))) if len(a) else 0.0
        peak = float(np.max(np.abs(b))) if len(b) else 0.0
        if peak > 0.0:
            rel = diff / peak
            stats[name] = (diff, peak, rel)
            if not diff <= REL_TOL * peak:
                failures.append(f"{name}: max |new - old| = {diff:.3e} = {rel:.3e} of the "
                                f"peak {peak:.6g} (limit {REL_TOL:g})")
        else:
            stats[name] = (diff, peak, None)
            if not diff <= ZERO_ABS_TOL:
                failures.append(f"{name}: baseline exactly 0, max |new| = {diff:.3e} "
                                f"(limit {ZERO_ABS_TOL:g})")
    return stats, failures, notes


def compare(run_name: str, new_names: list[str], new_kept_rows: np.ndarray,
            golden_dir: Path = DEFAULT_GOLDEN):
    """Compares a run's kept rows against tests/golden/fmu_<run_name>.csv."""
    old_names, old = read_csv(Path(golden_dir) / f"fmu_{run_name}.csv")
    return compare_tables(old_names, old, new_names, new_kept_rows)


def print_stats(run_name, stats, failures, notes):
    rels = {n: (s[2] if s[2] is not None else s[0]) for n, s in stats.items()}
    worst = max(rels, key=rels.get) if rels else "-"
    status = "FAIL" if failures else "ok"
    print(f"{run_name}: {status}, {len(stats)} channels, worst {worst} "
          f"{rels.get(worst, float('nan')):.3e}")
    cells = [f"{n}={r:.1e}" + ("(abs,zero)" if stats[n][2] is None else "")
             for n, r in rels.items()]
    for i in range(0, len(cells), 6):
        print("    " + "  ".join(cells[i:i + 6]))
    for n in notes:
        print(f"    note: {n}")
    for f in failures:
        print(f"    FAIL {f}")


# --------------------------------------------------------------------------------------------

def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--fmu", type=Path, required=True)
    ap.add_argument("--scenarios", type=Path, default=None,
                    help="scenario TOML directory (default: tests/golden/scenarios beside the "
                         "baseline: the copy of 6d2e968's scenarios/)")
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--out", type=Path, help="write the baseline CSVs into this directory")
    g.add_argument("--check", type=Path, help="compare against the baseline CSVs in this "
                                              "directory; exit 1 on any failure")
    ap.add_argument("--perturb", action="append", default=[], metavar="NAME=FACTOR",
                    help="multiply a parameter's value by FACTOR in every run (to see --check "
                         "fail)")
    ap.add_argument("--only", action="append", default=[], help="run only these runs")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="a start value set in every run, as text (a String parameter of a later "
                         "FMU, e.g. solver.modalIntegration=newmark: the baseline's scheme)")
    args = ap.parse_args(argv)
    settings = dict(item.split("=", 1) for item in args.set)

    golden = args.out or args.check
    scenario_dir = args.scenarios or (golden / "scenarios")
    perturb = {}
    for p in args.perturb:
        name, factor = p.split("=")
        perturb[name] = float(factor)
    runs = all_runs(scenario_dir)
    if args.only:
        runs = [r for r in runs if r.name in args.only]
    model = Model(args.fmu)
    n_fail = 0
    try:
        for run in runs:
            names, rows = simulate(run, model, perturb, settings)
            if not np.all(np.isfinite(rows)):
                raise RuntimeError(f"{run.name}: non-finite outputs")
            table = kept(rows)
            if args.out:
                args.out.mkdir(parents=True, exist_ok=True)
                path = args.out / f"fmu_{run.name}.csv"
                write_csv(path, names, table)
                print(f"wrote {path}: {len(rows)} communication points, {len(table)} rows, "
                      f"t_end = {rows[-1, 0]!r}  ({run.description})")
            else:
                stats, failures, notes = compare(run.name, names, table, args.check)
                print_stats(run.name, stats, failures, notes)
                n_fail += bool(failures)
    finally:
        model.close()
    if args.check:
        print(f"check: {len(runs) - n_fail} of {len(runs)} runs pass"
              + (f", {n_fail} FAIL" if n_fail else ""))
        return 1 if n_fail else 0
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
