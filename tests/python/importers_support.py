"""Runs of the FMU in two FMI 2.0 masters other than fmpy, for tests/python/test_importers.py:

- libcosim, the Open Simulation Platform's co-simulation library (package libcosimpy; it loads
  the FMU with the FMI Library, FMIL), fixed-step algorithm, time in integer nanoseconds;
- Ecos (package ecospy; it loads the FMU with fmi4c), fixed-step algorithm.

Both are driven the same way: the FMU's start values, each input (the default FMU's a0, a slot
build's vehicle[k].a0) set to its value at t = 0 as an initial value, then one communication
step at a time from Python; before the step that starts at t_n, an input is set to its value
at t_n when that differs from the one in force (libcosim: an override manipulator, Ecos:
`set_real`). After every step all outputs are read (libcosim: a last-value
observer; Ecos: `get_real`). The result is a numpy structured array with a `time` column and
one column per output, like fmpy's `simulate_fmu` result, without fmpy's row at t = 0.

What runs: a paper case (vbi.cases, scenarios/*.toml) on the default FMU, or a run of RUNS
(here: two vehicles in a slot build). The tests run each master in a child process (`python
importers_support.py MASTER FMU RUN OUT.npz`, see `main`): an FMU error inside libcosim ends in std::terminate (the process aborts),
and that must fail one test, not take the pytest session down. The child also gives each
master's log (its C++ loggers write to file descriptors 1 and 2) to the test as plain text.
Each master is imported inside its run function, so that a missing package or system library
fails the test that needs it with the ImportError or OSError (never a skip).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

INSTANCE = "vb"  # instance name of the FMU in both masters


# --- the input signal ------------------------------------------------------------------------
def piecewise_constant(table: np.ndarray, name: str = "a0"):
    """a(t) of an fmpy input table that is piecewise constant (its steps are duplicated time
    points), with fmpy's convention at a step: from the step's time on, the right-hand value
    (fmpy's `Input.apply(time, after_event=True)` before each `doStep`). Returns f(t)."""
    times = np.asarray(table["time"], dtype=float)
    values = np.asarray(table[name], dtype=float)
    assert np.all(np.diff(times) >= 0.0), "input table times must not decrease"
    for i in range(len(times) - 1):
        if times[i + 1] > times[i]:
            assert values[i + 1] == values[i], (
                f"{name} ramps between t = {times[i]} and {times[i + 1]}: not piecewise constant")

    def value(t: float) -> float:
        # the last row at or before t (within 1e-9 s: the grid times are sums of floats)
        i = int(np.searchsorted(times, t + 1e-9, side="right")) - 1
        return float(values[max(i, 0)])

    return value


def inputs_of(table: np.ndarray) -> dict:
    """{input name: piecewise_constant f(t)} of every column of an fmpy input table but time."""
    return {name: piecewise_constant(table, name) for name in table.dtype.names if name != "time"}


class SlotRun:
    """A run of a slot build (scripts/build_fmu.py --vehicles N ...) with the interface of a
    vbi.cases.Case that the runners use (name, t_end, start_values(), input_table()): start
    values by name, and each input vehicle[k].a0 piecewise constant, switched at given times
    (the slots not named keep a0 = 0)."""

    def __init__(self, name: str, t_end: float, start: dict, switches: dict, slots: int):
        self.name, self.t_end, self._start, self.slots = name, t_end, dict(start), slots
        self.switches = switches  # {input: [(from time, value), ...]}, the first at t = 0

    def start_values(self) -> dict:
        return dict(self._start)

    def input_table(self) -> np.ndarray:
        """fmpy's input table: every switch a duplicated time point (fmpy applies the
        right-hand value from that time on), one column per slot's vehicle[k].a0."""
        names = [f"vehicle[{k}].a0" for k in range(1, self.slots + 1)]
        times = sorted({t for sw in self.switches.values() for t, _ in sw if t > 0.0})

        def at(name: str, t: float, right: bool) -> float:
            value = 0.0
            for t_k, v in self.switches.get(name, [(0.0, 0.0)]):
                if t_k < t or (right and t_k == t):
                    value = v
            return value

        rows = [(0.0, [at(n, 0.0, True) for n in names])]
        for t in times:
            rows += [(t, [at(n, t, False) for n in names]), (t, [at(n, t, True) for n in names])]
        end = max(self.t_end, times[-1] if times else 0.0) + 1.0
        rows.append((end, rows[-1][1]))
        table = np.zeros(len(rows), dtype=[("time", np.float64)] + [(n, np.float64) for n in names])
        for i, (t, values) in enumerate(rows):
            table[i] = (t, *values)
        return table


# Two two-axle vehicles in slots 1 and 2 of a 3-slot build (slot 3 empty), each with its own x0,
# v0 and a0: slot 1 starts on the deck at x = 25 m, 30 m/s, and brakes at 4 m/s2 from t = 0.5 s
# (102.5 m, 20 m/s at 3 s); slot 2 enters the deck at t = 0 at 25 m/s and accelerates at
# 1.5 m/s2 from t = 0.25 s (80.7 m, 29.125 m/s at 3 s). The deck (3 spans of 40 m) carries
# the two of them together throughout.
TWO_VEHICLES = SlotRun(
    "two_vehicles", 3.0,
    {"vehicle[1].kind": "two_axle", "vehicle[2].kind": "two_axle", "vehicle[3].kind": "none",
     "vehicle[1].x0": 25.0, "vehicle[1].v0": 30.0, "vehicle[2].x0": 0.0,
     "vehicle[2].v0": 25.0},
    {"vehicle[1].a0": [(0.0, 0.0), (0.5, -4.0)], "vehicle[2].a0": [(0.0, 0.0), (0.25, 1.5)]},
    slots=3)
RUNS = {TWO_VEHICLES.name: TWO_VEHICLES}


def run_named(name: str):
    """The run `name`: one of RUNS, else the paper case of that name (vbi.cases)."""
    if name in RUNS:
        return RUNS[name]
    from vbi import cases as vbi_cases

    return vbi_cases.CASES[name]


def step_count(stop_time: float, h: float) -> int:
    """The number of whole steps of h that fit in [0, stop_time]: the last grid point at or
    before stop_time (a fixed-step master cannot land on a stop time off its grid)."""
    return int(math.floor(stop_time / h + 1e-9))


def _start_value_setters(model_description, start_values: dict):
    """[(name, type, value)] with the value converted to the variable's FMI type."""
    by_name = {v.name: v for v in model_description.modelVariables}
    out = []
    for name, value in start_values.items():
        kind = by_name[name].type
        value = {"Real": float, "Integer": int, "Boolean": bool, "String": str}[kind](value)
        out.append((name, kind, value))
    return out


def _as_table(times: list[float], rows: list[list[float]], outputs: list[str]) -> np.ndarray:
    table = np.zeros(len(times), dtype=[("time", np.float64)] + [(n, np.float64) for n in outputs])
    table["time"] = times
    data = np.asarray(rows, dtype=np.float64)
    for j, name in enumerate(outputs):
        table[name] = data[:, j]
    return table


# --- libcosim ----------------------------------------------------------------------------------
def run_libcosim(fmu_path, model_description, start_values: dict, inputs: dict, n_steps: int,
                 h_ns: int = 1_000_000, log_level: str = "WARNING"):
    """The FMU in a libcosim execution with a fixed step of h_ns nanoseconds, n_steps steps,
    each input of `inputs` ({name: f(t)}) set as the module docstring says; libcosim logs (to
    stdout) from log_level up, the FMU's own messages included.
    Returns (table, info): info has the variables libcosim read from the modelDescription
    ({name: (value reference, causality)}) and the values of the start-value variables that
    libcosim's observer reports after the first step."""
    from libcosimpy.CosimEnums import CosimVariableCausality
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel[log_level])
    execution = CosimExecution.from_step_size(step_size=h_ns)
    slave = CosimLocalSlave(fmu_path=str(fmu_path), instance_name=INSTANCE)
    index = execution.add_local_slave(local_slave=slave)
    assert index >= 0, "libcosim could not add the FMU"
    variables = {v.name.decode(): (v.reference, CosimVariableCausality(v.causality).name)
                 for v in execution.slave_variables(index)}
    outputs = [n for n, (_, c) in variables.items() if c == "OUTPUT"]
    out_vrs = [variables[n][0] for n in outputs]

    observer = CosimObserver.create_last_value()
    assert execution.add_observer(observer=observer)
    manipulator = CosimManipulator.create_override()
    assert execution.add_manipulator(manipulator=manipulator)

    setters = {"Real": execution.real_initial_value, "Integer": execution.integer_initial_value,
               "Boolean": execution.boolean_initial_value, "String": execution.string_initial_value}
    for name, kind, value in _start_value_setters(model_description, start_values):
        assert setters[kind](index, variables[name][0], value), f"libcosim: initial value {name}"
    held = {name: f(0.0) for name, f in inputs.items()}
    for name, value in held.items():
        assert execution.real_initial_value(index, variables[name][0], value), name

    times, rows, readback = [], [], {}
    for n in range(n_steps):
        t_n = n * h_ns / 1e9  # libcosim's own conversion of its nanosecond time points
        for name, f in inputs.items():
            value = f(t_n)
            if value != held[name]:
                assert manipulator.slave_real_values(index, [variables[name][0]], [value]), \
                    f"libcosim: override {name}"
                held[name] = value
        assert execution.step(), f"libcosim: step {n} failed"
        times.append(execution.status().current_time / 1e9)
        rows.append(observer.last_real_values(index, out_vrs))
        if n == 0:
            for name, kind, _ in _start_value_setters(model_description, start_values):
                if kind == "Real":
                    readback[name] = observer.last_real_values(index, [variables[name][0]])[0]
    del execution, slave, observer, manipulator  # frees the instance (libcosim's destroy)
    from libcosimpy.__about__ import __version__

    return _as_table(times, rows, outputs), {"variables": variables, "readback": readback,
                                             "version": __version__}


# --- Ecos --------------------------------------------------------------------------------------
def run_ecos(fmu_path, model_description, start_values: dict, inputs: dict, n_steps: int,
             h: float = 1e-3, log_level: str = "debug"):
    """The FMU in an Ecos simulation with a fixed step h, n_steps steps, each input of `inputs`
    ({name: f(t)}) set as the module docstring says; Ecos logs (to stdout) from log_level up
    (trace, debug, info, warn, err, off). Ecos 0.7.2 does not act on an FMI
    status: an fmi2Error of the FMU only shows as a *debug* line "[...] fmi2Error <message>" and
    the run goes on (init returns true, get_real returns stale values), hence "debug" by
    default, so that the caller can look for fmi2Warning/fmi2Error in the log.
    Returns (table, info): info has the Ecos library version and the start-value variables
    read back after init (Ecos's cached values: not proof that the FMU accepted them)."""
    from ecospy import EcosLib, EcosSimulation, EcosSimulationStructure

    EcosLib.set_log_level(log_level)
    outputs = [v.name for v in model_description.modelVariables if v.causality == "output"]
    ident = {n: f"{INSTANCE}::{n}" for n in outputs}
    params = {f"{INSTANCE}::{name}": value
              for name, _, value in _start_value_setters(model_description, start_values)}
    held = {name: f(0.0) for name, f in inputs.items()}
    for name, value in held.items():
        params[f"{INSTANCE}::{name}"] = float(value)

    times, rows, readback = [], [], {}
    with EcosSimulationStructure() as structure:
        structure.add_model(INSTANCE, str(fmu_path))
        assert structure.add_parameter_set("start", params), EcosLib.get_last_error()
        with EcosSimulation(structure=structure, step_size=h) as sim:
            assert sim.init(parameter_set="start"), EcosLib.get_last_error()
            for name, kind, _ in _start_value_setters(model_description, start_values):
                if kind == "Real":
                    readback[name] = sim.get_real(f"{INSTANCE}::{name}")
            for n in range(n_steps):
                t_n = sim.get_time()
                for name, f in inputs.items():
                    value = f(t_n)
                    if value != held[name]:
                        sim.set_real(f"{INSTANCE}::{name}", value)
                        held[name] = value
                times.append(sim.step(1))
                rows.append([sim.get_real(ident[name]) for name in outputs])
            sim.terminate()
    return _as_table(times, rows, outputs), {"version": repr(EcosLib.version()),
                                             "readback": readback}


# --- comparison --------------------------------------------------------------------------------
def compare_on_grid(reference: np.ndarray, other: np.ndarray, time_tol: float = 1e-9):
    """Every output channel that both record, on the common time grid (the times of `other`,
    each matched to the reference row at the same time within time_tol). Returns
    (rows matched, {channel: (max |difference|, peak |reference|)})."""
    t_ref = reference["time"]
    idx = np.searchsorted(t_ref, other["time"] - time_tol)
    idx = np.clip(idx, 0, len(t_ref) - 1)
    matched = np.abs(t_ref[idx] - other["time"]) <= time_tol
    ref, oth = reference[idx[matched]], other[matched]
    common = [c for c in other.dtype.names if c != "time" and c in reference.dtype.names]
    stats = {}
    for c in common:
        peak = float(np.max(np.abs(ref[c])))
        stats[c] = (float(np.max(np.abs(ref[c] - oth[c]))), peak)
    return int(np.count_nonzero(matched)), stats


def worst(stats: dict) -> tuple[str, float]:
    """(channel, max |difference| / peak) of the worst channel (a peak of 0 counts as 1e-300)."""
    rel = {c: d / max(p, 1e-300) for c, (d, p) in stats.items()}
    name = max(rel, key=rel.get)
    return name, rel[name]


# --- the same FMI calls through fmpy's FMU2Slave ------------------------------------------------
def replay(model_description, unzipdir, start_values: dict, inputs, points, steps,
           outputs: list[str]) -> np.ndarray:
    """The FMU driven call by call (vbi.fmu.Slave: set start values, setupExperiment,
    enter/exitInitializationMode, then per step setReal of each input, doStep(points[n],
    steps[n]), getReal): the outputs after each step, columns in the order of `outputs`.
    `inputs`: {name: f(t)}, or f(t) alone for the default FMU's a0."""
    from vbi.fmu import Model, Slave

    if callable(inputs):
        inputs = {"a0": inputs}
    with Slave(Model(unzipdir, unzipdir=unzipdir), "replay") as inst:
        inst.initialize(start_values)
        vrs = [inst.vr[n] for n in outputs]
        rows = []
        for t, h in zip(points, steps):
            for name, f in inputs.items():
                inst.fmu.setReal([inst.vr[name]], [float(f(t))])
            inst.fmu.doStep(currentCommunicationPoint=float(t), communicationStepSize=float(h))
            rows.append(inst.fmu.getReal(vrs))
    return np.asarray(rows, dtype=np.float64)


# --- the child process of the tests ------------------------------------------------------------
RUNNERS = {"libcosim": run_libcosim, "ecos": run_ecos}


def main(argv: list[str]) -> int:
    """python importers_support.py {libcosim,ecos} FMU RUN OUT.npz [--h 0.001]: runs RUN (one
    of RUNS, or the validation case of that name: vbi.cases, from scenarios/RUN.toml) in the
    master, 1 ms steps to the last grid point at or before its end, and saves the table and the
    info (JSON) to OUT.npz."""
    ap = argparse.ArgumentParser(description=main.__doc__.split(":")[0])
    ap.add_argument("master", choices=sorted(RUNNERS))
    ap.add_argument("fmu", type=Path)
    ap.add_argument("run")
    ap.add_argument("out", type=Path)
    ap.add_argument("--h", type=float, default=1e-3, help="communication step (s)")
    args = ap.parse_args(argv)

    from fmpy import read_model_description

    case = run_named(args.run)
    md = read_model_description(str(args.fmu), validate=False)
    inputs = inputs_of(case.input_table())
    n = step_count(case.t_end, args.h)
    if args.master == "libcosim":
        table, info = run_libcosim(args.fmu, md, case.start_values(), inputs, n,
                                   h_ns=round(args.h * 1e9))
    else:
        table, info = run_ecos(args.fmu, md, case.start_values(), inputs, n, h=args.h)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    np.savez(args.out, table=table, info=json.dumps(info))
    return 0


def load(path) -> tuple[np.ndarray, dict]:
    """(table, info) saved by main."""
    with np.load(path) as data:
        return data["table"], json.loads(str(data["info"]))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
