"""A thin step-by-step driver of the VehicleBridge FMU through fmpy's FMU2Slave.

Value references come from the modelDescription by name. One extracted copy of the FMU is
shared by all instances of a process (`Model`), so sweeps do not unzip once per run.
"""
from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_FMU = ROOT / "dist" / "VehicleBridge.fmu"


class Model:
    """The FMU's model description plus one extracted copy (removed by close())."""

    def __init__(self, fmu: str | Path = DEFAULT_FMU, unzipdir: str | None = None):
        self.fmu = str(fmu)
        self.md = read_model_description(self.fmu, validate=False)
        self._own_dir = unzipdir is None
        self.unzipdir = unzipdir or extract(self.fmu, unzipdir=tempfile.mkdtemp(prefix="vbi_fmu_"))
        self.var = {v.name: v for v in self.md.modelVariables}
        self.outputs = [v.name for v in self.md.modelVariables if v.causality == "output"]

    def start(self, name: str):
        """The modelDescription's start value of `name`, converted to its type."""
        v = self.var[name]
        if v.type == "Real":
            return float(v.start)
        if v.type == "Integer":
            return int(v.start)
        if v.type == "Boolean":
            return v.start in (True, "true", "1", 1)
        return v.start

    def close(self) -> None:
        if self._own_dir:
            shutil.rmtree(self.unzipdir, ignore_errors=True)


class Slave:
    """One co-simulation instance. Context manager: terminate + free on exit."""

    def __init__(self, model: Model, name: str = "vbi"):
        self.model = model
        self.vr = {n: v.valueReference for n, v in model.var.items()}
        self.out_names = list(model.outputs)
        self.out_vrs = [self.vr[n] for n in self.out_names]
        self.fmu = FMU2Slave(guid=model.md.guid, unzipDirectory=model.unzipdir,
                             modelIdentifier=model.md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.fmu.instantiate(loggingOn=False)
        self.t = 0.0
        self._initialized = False
        self._freed = False

    def set(self, values: dict) -> None:
        """Sets start values / inputs by name, converted to the variable's type."""
        for name, value in values.items():
            if name not in self.model.var:
                raise KeyError(f"{name!r} is not a variable of the FMU")
            v = self.model.var[name]
            vr = [v.valueReference]
            if v.type == "Real":
                self.fmu.setReal(vr, [float(value)])
            elif v.type in ("Integer", "Enumeration"):
                self.fmu.setInteger(vr, [int(value)])
            elif v.type == "Boolean":
                self.fmu.setBoolean(vr, [bool(value)])
            else:
                self.fmu.setString(vr, [str(value)])

    def initialize(self, start_values: dict | None = None, t0: float = 0.0,
                   stop_time: float | None = None) -> None:
        self.set(start_values or {})
        self.fmu.setupExperiment(startTime=t0, stopTime=stop_time)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.t = t0
        self._initialized = True

    def step(self, h: float, a0: float, slope: float | None = None) -> None:
        """One communication step of size h with a0 held (or ramped with `slope`, m/s^3, through
        fmi2SetRealInputDerivatives)."""
        self.fmu.setReal([self.vr["a0"]], [float(a0)])
        if slope is not None:
            self.fmu.setRealInputDerivatives([self.vr["a0"]], [1], [float(slope)])
        self.fmu.doStep(currentCommunicationPoint=self.t, communicationStepSize=h)
        self.t += h

    def get(self, name: str) -> float:
        return self.fmu.getReal([self.vr[name]])[0]

    def outputs(self) -> np.ndarray:
        return np.array(self.fmu.getReal(self.out_vrs), dtype=np.float64)

    # FMU state (canGetAndSetFMUstate): the instance time is kept alongside.
    def get_state(self):
        return (self.fmu.getFMUstate(), self.t)

    def set_state(self, state) -> None:
        self.fmu.setFMUstate(state[0])
        self.t = state[1]

    def free_state(self, state) -> None:
        self.fmu.freeFMUstate(state[0])

    def close(self) -> None:
        if self._freed:
            return
        try:
            if self._initialized:
                self.fmu.terminate()
        finally:
            self.fmu.freeInstance()
            self._freed = True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False
