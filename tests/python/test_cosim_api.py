"""The FMI 2.0 Co-Simulation interface driven call by call through fmpy's FMU2Slave: a closed
braking loop, FMU-state get/set and serialization, reset, uneven communication steps, error
handling, and instances in parallel threads. Reference: FMI 2.0.4 standard, sections 2.1.8
(getting and setting the FMU state) and 4.2 (the co-simulation state machine)."""
from __future__ import annotations

import math
import os
import threading

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException

from vbi import cases as vbi_cases
from vbi.fmu import Slave

BRAKING = {"vehicle.v0": 40.0}
H = 1e-3


def braking_a0(a0: float, t_switch: float):
    """a0 until t_switch (exclusive, with a tolerance for float time stamps), then 0."""

    def f(t: float) -> float:
        return a0 if t < t_switch and not math.isclose(t, t_switch, abs_tol=1e-9) else 0.0

    return f


def grid(ticks, unit: float) -> list[float]:
    """Time stamps from integer tick counts (avoids accumulated rounding): ticks * unit."""
    return [k * unit for k in ticks]


def test_closed_loop_braking_to_target_speed(model):
    """A controller reads vehicle.v after every 1 ms step and brakes at -5 m/s2 while v > 30."""
    with Slave(model, "closed_loop") as inst:
        inst.initialize(BRAKING)
        v = inst.get("vehicle.v")
        assert v == 40.0
        speeds = []
        for k in range(3000):
            a0 = -5.0 if v > 30.0 else 0.0
            inst.step_to((k + 1) * H, a0)
            v = inst.get("vehicle.v")
            speeds.append(v)
    speeds = np.array(speeds)
    assert abs(speeds[-1] - 30.0) <= 0.01
    assert np.all(np.diff(speeds) <= 0.0)  # braking only, never speeding up
    assert speeds[1000] == pytest.approx(35.0, abs=0.006)  # -5 m/s2 for 1 s


def _ex2_case3_a0():
    return braking_a0(-5.0, 2.0)


def test_get_set_fmu_state_replays_bit_identically(model):
    a0 = _ex2_case3_a0()
    with Slave(model, "state") as inst:
        inst.initialize(BRAKING)
        inst.run(grid(range(0, 1001), H), a0)  # to t = 1
        state = inst.fmu.getFMUstate()
        at_1 = inst.outputs()
        first = inst.run(grid(range(1000, 2001), H), a0)  # t = 1 .. 2 (a0 switches at 2)
        inst.fmu.setFMUstate(state)
        assert np.array_equal(inst.outputs(), at_1)
        second = inst.run(grid(range(1000, 2001), H), a0)
        inst.fmu.freeFMUstate(state)
    assert np.array_equal(first, second)
    assert not np.array_equal(first[0], first[-1])  # something happened in between


def test_serialized_state_continues_in_a_new_instance(model):
    a0 = _ex2_case3_a0()
    with Slave(model, "uninterrupted") as ref:
        ref.initialize(BRAKING)
        uninterrupted = ref.run(grid(range(0, 2501), H), a0)  # t = 0 .. 2.5

    with Slave(model, "source") as src:
        src.initialize(BRAKING)
        src.run(grid(range(0, 1001), H), a0)
        state = src.fmu.getFMUstate()
        blob = src.fmu.serializeFMUstate(state)
        src.fmu.freeFMUstate(state)
        at_1 = src.outputs()
    assert isinstance(blob, (bytes, bytearray)) and len(blob) > 0

    with Slave(model, "target") as dst:
        dst.initialize(BRAKING)
        restored = dst.fmu.deSerializeFMUstate(blob)
        dst.fmu.setFMUstate(restored)
        dst.fmu.freeFMUstate(restored)
        assert np.array_equal(dst.outputs(), at_1)
        continued = dst.run(grid(range(1000, 2501), H), a0)
    assert np.array_equal(continued, uninterrupted[1000:])


def test_corrupt_serialized_state_is_rejected(model):
    with Slave(model, "corrupt") as inst:
        inst.initialize(BRAKING)
        state = inst.fmu.getFMUstate()
        blob = bytearray(inst.fmu.serializeFMUstate(state))
        inst.fmu.freeFMUstate(state)
        truncated = bytes(blob[: len(blob) // 2])
        with pytest.raises(FMICallException):
            inst.fmu.deSerializeFMUstate(truncated)


def test_reset_then_rerun_equals_a_fresh_run(model):
    a0 = _ex2_case3_a0()
    times = grid(range(0, 1501), H)
    with Slave(model, "fresh") as fresh:
        fresh.initialize({})
        expected = fresh.run(times, lambda t: 2.0)

    with Slave(model, "reused") as inst:
        inst.initialize({**BRAKING, "vehicle.m3": 25e3})
        inst.run(grid(range(0, 800), H), a0)
        inst.fmu.terminate()
        inst.fmu.reset()
        # after reset every variable is back at its start value (FMI 2.0, fmi2Reset)
        inst.fmu.setupExperiment(startTime=0.0)
        inst.fmu.enterInitializationMode()
        assert inst.get("vehicle.v0") == 30.0
        assert inst.get("vehicle.m3") == 18e3
        inst.fmu.exitInitializationMode()
        again = inst.run(times, lambda t: 2.0)
    assert np.array_equal(again, expected)


# Uneven communication steps. Times are integer multiples of 0.1 ms, so the grids share exact
# points: the uniform 1 ms grid, 1 ms / 2 ms alternating (shares every point of its own), and a
# 3.7 ms grid (shares every 37 ms). T = 2.997 s = 999 x 3 ms = 81 x 37 ms.
T_TICKS = 29970  # in 0.1 ms
TICK = 1e-4
SMOOTH = ["vehicle.x", "vehicle.v", "vehicle.v3", "vehicle.phi", "vehicle.u3"] + [
    f"sensor[{k}].{c}" for k in range(1, 5) for c in ("w", "u")]


def _run_ticks(model, ticks, name):
    with Slave(model, name) as inst:
        inst.initialize(BRAKING)
        out = inst.run(grid(ticks, TICK), lambda t: -5.0)
        names = inst.out_names
    return dict(zip(ticks[1:], out)), names


@pytest.fixture(scope="module")
def uniform_run(model):
    return _run_ticks(model, list(range(0, T_TICKS + 1, 10)), "uniform")


def test_alternating_1ms_2ms_steps_match_uniform(model, uniform_run):
    """h = 2 ms is split into two 1 ms substeps, the uniform run's own grid: agreement to
    round-off (1e-9 of each channel's peak)."""
    ticks, t = [0], 0
    while t < T_TICKS:
        t += 10 if len(ticks) % 2 == 1 else 20
        ticks.append(t)
    assert ticks[-1] == T_TICKS
    uneven, names = _run_ticks(model, ticks, "alternating")
    uniform, _ = uniform_run
    shared = sorted(set(uneven) & set(uniform))
    assert len(shared) == len(ticks) - 1
    a = np.array([uneven[k] for k in shared])
    b = np.array([uniform[k] for k in shared])
    full = np.array(list(uniform.values()))
    for j, name in enumerate(names):
        scale = max(np.max(np.abs(full[:, j])), 1e-30)
        assert np.max(np.abs(a[:, j] - b[:, j])) <= 1e-9 * scale, name


def test_steps_of_3_7ms_match_uniform_within_discretization(model,
                                                             uniform_run):
    """h = 3.7 ms is split into 4 substeps of 0.925 ms (at most solver.dt): a different Newmark
    grid, whose error is second order in dt. The smooth channels (body, deck at the sensors)
    agree with the 1 ms run to 1 % of their peak (measured: 0.3 % at most, the deck's
    longitudinal sway); x and v, integrated exactly for a0 held, to 1e-9 of their peak.
    Contact forces and wheel channels carry the 1 kHz wheel modes, which neither grid
    resolves: not compared sample by sample."""
    ticks = list(range(0, T_TICKS + 1, 37))
    assert ticks[-1] == T_TICKS
    coarse, names = _run_ticks(model, ticks, "h3.7ms")
    uniform, _ = uniform_run
    shared = sorted(set(coarse) & set(uniform))
    assert len(shared) == T_TICKS // 370
    full = np.array(list(uniform.values()))
    peak = {name: np.max(np.abs(full[:, names.index(name)])) for name in SMOOTH}
    # a sensor over a pier barely moves vertically: deck channels are measured against the
    # largest deck response of the same component
    for c in ("w", "u"):
        deck = max(peak[n] for n in SMOOTH if n.startswith("sensor[") and n.endswith("." + c))
        for n in SMOOTH:
            if n.startswith("sensor[") and n.endswith("." + c):
                peak[n] = deck
    report, bad = [], []
    for name in SMOOTH:
        j = names.index(name)
        a = np.array([coarse[k][j] for k in shared])
        b = np.array([uniform[k][j] for k in shared])
        tol = (1e-9 if name in ("vehicle.x", "vehicle.v") else 0.01) * peak[name]
        err = np.max(np.abs(a - b))
        report.append(f"{name}: max |diff| {err:.3e} ({err / peak[name]:.3%} of peak)")
        if err > tol:
            bad.append(report[-1])
    print("\n".join(report))
    assert not bad, "\n".join(bad)


def test_do_step_before_initialization_is_an_error(model):
    """doStep in the instantiated state and in initialization mode is refused with fmi2Error.
    After fmi2Error the standard allows only fmi2Reset (or fmi2SetFMUstate) or
    fmi2FreeInstance; after reset the instance runs normally."""
    with Slave(model, "too_early") as inst:
        inst.set(BRAKING)
        with pytest.raises(FMICallException):
            inst.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=H)
        inst.fmu.reset()
        inst.set(BRAKING)
        inst.fmu.setupExperiment(startTime=0.0)
        inst.fmu.enterInitializationMode()
        with pytest.raises(FMICallException):
            inst.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=H)
        inst.fmu.reset()
        inst.initialize(BRAKING)
        inst.step(H, -5.0)  # from t = 0
        assert inst.get("vehicle.v") == pytest.approx(40.0 - 5.0 * H, abs=1e-12)
    # the process and the library are fine: a new instance runs normally
    with Slave(model, "after_error") as inst:
        inst.initialize(BRAKING)
        inst.step(H, -5.0)  # from t = 0
        assert inst.get("vehicle.v") == pytest.approx(40.0 - 5.0 * H, abs=1e-12)


def test_negative_mass_is_rejected_with_its_name(model):
    with Slave(model, "bad_mass") as inst:
        with pytest.raises(FMICallException):
            inst.set({"vehicle.m1": -1.0})
            inst.fmu.setupExperiment(startTime=0.0)
            inst.fmu.enterInitializationMode()
            inst.fmu.exitInitializationMode()
        assert any("vehicle.m1" in message for _, message in inst.log), inst.log
        with pytest.raises(FMICallException):
            inst.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=H)


def test_two_instances_in_parallel_threads_match_sequential_runs(model_description, unzipdir):
    names = ["ex2_case3", "ex2_case1"]

    def run(name):
        case = vbi_cases.CASES[name]
        return simulate_fmu(unzipdir, model_description=model_description,
                            fmi_type="CoSimulation", stop_time=case.t_end,
                            input=case.input_table(), output_interval=H,
                            start_values=case.start_values())

    sequential = {name: run(name) for name in names}
    parallel: dict = {}
    errors: list = []

    def worker(name):
        try:
            parallel[name] = run(name)
        except BaseException as e:  # surfaced below
            errors.append(e)

    # fmpy changes the process's working directory while it loads a library; two loads racing
    # can leave it changed, so put it back
    cwd = os.getcwd()
    threads = [threading.Thread(target=worker, args=(n,)) for n in names]
    try:
        for th in threads:
            th.start()
        for th in threads:
            th.join()
    finally:
        os.chdir(cwd)
    assert not errors, errors
    for name in names:
        assert sequential[name].dtype == parallel[name].dtype
        for field in sequential[name].dtype.names:
            assert np.array_equal(sequential[name][field], parallel[name][field]), (name, field)


def test_input_derivative_ramps_a0_exactly(model):
    """canInterpolateInputs: a0(t) = a0 + s (t - t_n) over a step when its first derivative is
    set; x and v then follow the cubic and quadratic exactly (over 100 substeps: round-off)."""
    assert model.md.coSimulation.canInterpolateInputs
    a0, slope, h = -5.0, 2.0, 0.1
    with Slave(model, "ramp") as inst:
        inst.initialize(BRAKING)
        inst.fmu.setRealInputDerivatives([inst.vr["a0"]], [1], [slope])
        inst.step(h, a0)  # from t = 0
        assert inst.get("vehicle.v") == pytest.approx(40.0 + a0 * h + slope * h**2 / 2,
                                                           abs=1e-11)
        assert inst.get("vehicle.x") == pytest.approx(
            40.0 * h + a0 * h**2 / 2 + slope * h**3 / 6, abs=1e-11)


def test_output_derivatives_of_displacements(model):
    """maxOutputDerivativeOrder = 2 for the displacement outputs: d/dt vehicle.x = vehicle.v,
    d2/dt2 vehicle.v3 = vehicle.a3, d2/dt2 sensor[k].w = sensor[k].a."""
    assert model.md.coSimulation.maxOutputDerivativeOrder >= 2
    with Slave(model, "derivatives") as inst:
        inst.initialize(BRAKING)
        inst.run(grid(range(0, 301), H), lambda t: -5.0)
        vr = inst.vr
        dx, ddx = inst.fmu.getRealOutputDerivatives([vr["vehicle.x"]] * 2, [1, 2])
        assert dx == inst.get("vehicle.v") and ddx == -5.0
        _, ddv3 = inst.fmu.getRealOutputDerivatives([vr["vehicle.v3"]] * 2, [1, 2])
        assert ddv3 == inst.get("vehicle.a3")
        for k in range(1, 5):
            _, ddw = inst.fmu.getRealOutputDerivatives([vr[f"sensor[{k}].w"]] * 2, [1, 2])
            assert ddw == inst.get(f"sensor[{k}].a")
