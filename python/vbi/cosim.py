"""A small co-simulation master: the bridge FMU coupled to a braking controller FMU (pythonfmu,
vbi/brake_controller_fmu.py) with step rejection.

Gauss-Seidel per macro step [t, t + H]: the bridge steps with the controller's a0 (and its
slope, fmi2SetRealInputDerivatives), then the controller reads vehicle.x, vehicle.v at t + H and
steps. When the controller's `event` output flips (braking starts) inside the step and its
indicator has overshot (< -tol), both FMUs are rolled back with fmi2SetFMUstate to the states
saved at t (fmi2GetFMUstate) and the step is retaken shorter, to the event time estimated by
regula falsi on the indicator (exact in one retake while cruising: the indicator is linear in t
at constant speed). Then the master returns to its grid of multiples of H.
"""
from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from .extras import require
from .fmu import LOADING, Model, Slave

HERE = Path(__file__).resolve().parent
CONTROLLER_SRC = HERE / "brake_controller_fmu.py"
LAW_SRC = HERE / "braking_law.py"
CONTROLLER_FMU = Path("out") / "controller" / "BrakeController.fmu"


def build_controller(dest: Path = CONTROLLER_FMU, force: bool = False) -> Path:
    """Builds the controller FMU with pythonfmu (offline) unless it is up to date."""
    dest = Path(dest)
    newest = max(CONTROLLER_SRC.stat().st_mtime, LAW_SRC.stat().st_mtime)
    if force or not dest.is_file() or dest.stat().st_mtime < newest:
        require("pythonfmu", "building the controller FMU", " (or give --controller FMU)")
        dest.parent.mkdir(parents=True, exist_ok=True)
        exe = Path(sys.executable).with_name("pythonfmu")
        cmd = [str(exe) if exe.exists() else "pythonfmu", "build", "-f", str(CONTROLLER_SRC),
               str(LAW_SRC), "--handle-state", "-d", str(dest.parent)]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return dest


class Controller:
    """The controller FMU through FMU2Slave, values by name."""

    def __init__(self, fmu: Path, params: dict):
        self.md = read_model_description(str(fmu), validate=False)
        self.dir = extract(str(fmu))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        with LOADING:  # FMU2Slave changes the working directory (vbi.fmu)
            self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                                 modelIdentifier=self.md.coSimulation.modelIdentifier,
                                 instanceName="controller")
        self.fmu.instantiate()
        for k, v in params.items():
            self.fmu.setReal([self.vr[k]], [float(v)])
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()

    def set_inputs(self, x, v):
        self.fmu.setReal([self.vr["vehicle_x"], self.vr["vehicle_v"]], [x, v])

    def real(self, name):
        return self.fmu.getReal([self.vr[name]])[0]

    @property
    def event(self) -> bool:
        return bool(self.fmu.getBoolean([self.vr["event"]])[0])

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def run(model: Model, controller_fmu: Path, v0=20.0, x_target=100.0, a_brake=3.0, a_max=6.0,
        j_max=5.0, H=0.01, t_max=30.0, rollback=True, steps=None, tol=1e-6,
        after_stop=1.0, extra: dict | None = None):
    """Returns dict: time, a0, slope, every bridge output, plus `rejected` (the rejected step
    attempts: (t, h_tried, indicator after)), `steps` (the accepted step sizes) and `time`
    (the communication points). With `steps` given, takes exactly those step sizes (a replay;
    use with rollback=False)."""
    ctrl = Controller(controller_fmu, {"x_target": x_target, "a_brake": a_brake,
                                       "a_max": a_max, "j_max": j_max, "control_dt": H})
    rows, cmds, rejected, accepted, taken = [], [], [], [0.0], []
    try:
        with Slave(model, "bridge") as br:
            br.initialize({"vehicle.v0": v0, **(extra or {})})
            ix, iv = br.out_names.index("vehicle.x"), br.out_names.index("vehicle.v")
            y = br.outputs()
            ctrl.set_inputs(y[ix], y[iv])
            ctrl.fmu.exitInitializationMode()
            rows.append(y)
            t, k, t_stop = 0.0, 1, None
            schedule = list(steps) if steps is not None else None
            while t < t_max - 1e-12 and (schedule is None or schedule):
                h = schedule.pop(0) if schedule is not None else k * H - t
                a0, slope = ctrl.real("a0"), ctrl.real("a0_slope")
                ev0, g0 = ctrl.event, ctrl.real("indicator")
                for attempt in range(30):
                    if rollback:
                        sb, sc = br.get_state(), ctrl.fmu.getFMUstate()
                    # a step ending within 1e-9 H of the grid ends on it
                    t_next = k * H if abs(t + h - k * H) <= 1e-9 * H else t + h
                    br.step_to(t_next, a0, slope)
                    h = t_next - t
                    y = br.outputs()
                    ctrl.set_inputs(y[ix], y[iv])
                    ctrl.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
                    g1 = ctrl.real("indicator")
                    reject = rollback and not ev0 and ctrl.event and g1 < -tol
                    if reject:
                        rejected.append((t, h, g1))
                        br.set_state(sb)
                        ctrl.fmu.setFMUstate(sc)
                        h = h * g0 / (g0 - g1)
                    if rollback:
                        br.free_state(sb)
                        ctrl.fmu.freeFMUstate(sc)
                    if not reject:
                        break
                else:
                    raise RuntimeError(f"event at t = {t} not located in 30 retakes")
                taken.append(h)
                if t_next == k * H:
                    k += 1
                t = t_next
                rows.append(y)
                cmds.append((a0, slope))
                accepted.append(t)
                if y[iv] == 0.0:
                    t_stop = t if t_stop is None else t_stop
                    if t - t_stop >= after_stop and schedule is None:
                        break
        cmds.append(cmds[-1])
    finally:
        ctrl.close()
    data = np.array(rows)
    out = {n: data[:, i] for i, n in enumerate(model.outputs)}
    out["time"] = np.array(accepted)
    out["a0"] = np.array([c[0] for c in cmds])
    out["slope"] = np.array([c[1] for c in cmds])
    out["rejected"] = rejected
    out["steps"] = taken
    return out
