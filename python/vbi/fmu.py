"""The one step-by-step driver of the VehicleBridge FMU (fmpy's FMU2Slave), used by the tools
and by the tests.

Value references come from the modelDescription by name, never from constants. One extracted
copy of the FMU is shared by all instances of a process (`Model`), so sweeps do not unzip once
per run. The FMU's log messages are captured (fmpy's logger proxy formats the variadic
arguments): a failing FMI call raises `FMUError`, which carries what the FMU said.
"""
from __future__ import annotations

import shutil
import tempfile
import threading
from ctypes import byref
from pathlib import Path

import numpy as np
from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy

from .errors import UserError, did_you_mean, integer, number

STATUS = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"]

# FMU2Slave loads the library from inside its binaries folder: it changes the process's
# working directory there and back. Two threads doing so at once (a dask worker with several
# threads) can leave the process inside an FMU's folder, which close_models then removes.
LOADING = threading.Lock()


class FMUError(FMICallException):
    """An FMI call returned fmi2Error/fmi2Fatal. `messages`: the FMU's ERROR/FATAL log lines
    of that call (the cause a user can act on)."""

    def __init__(self, function: str, status: int, messages: list[str]):
        super().__init__(function, status)
        self.messages = messages
        self.context = ""  # what was being run (a scenario file), set by the caller

    def __str__(self):
        said = "; ".join(self.messages) if self.messages else "no message from the FMU"
        return f"{self.function} failed: {said}"


class Model:
    """The FMU's model description plus one extracted copy (removed by close())."""

    def __init__(self, fmu: str | Path, unzipdir: str | None = None):
        self.fmu = str(fmu)
        try:
            self.md = read_model_description(self.fmu, validate=False)
        except Exception as e:  # not a zip, no modelDescription.xml, broken XML, ...
            raise UserError(f"{fmu}: not a readable FMU ({type(e).__name__}: {e})") from None
        self._own_dir = unzipdir is None
        self.unzipdir = unzipdir or extract(self.fmu, unzipdir=tempfile.mkdtemp(prefix="vbi_fmu_"))
        self.var = {v.name: v for v in self.md.modelVariables}
        self.outputs = [v.name for v in self.md.modelVariables if v.causality == "output"]
        self.settable = [v.name for v in self.md.modelVariables
                         if v.causality in ("parameter", "input")]
        self.parameters = [v.name for v in self.md.modelVariables if v.causality == "parameter"]

    def unit(self, name: str) -> str:
        """The variable's unit ('' when dimensionless or unset)."""
        v = self.var[name]
        if v.unit:
            return v.unit
        if v.declaredType is not None and getattr(v.declaredType, "unit", None):
            return v.declaredType.unit
        return ""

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

    def check_start_values(self, values: dict, where: str) -> dict:
        """Start values by name, checked against the modelDescription: the name is a parameter
        (did-you-mean among the parameters otherwise), the value has the variable's type (an
        Integer parameter needs an integer). The input a0 is refused: the schedule sets it
        every step, so a start value would be overridden. Returns them converted; UserError
        otherwise."""
        out = {}
        for name, value in values.items():
            if name not in self.var:
                raise UserError(f"{where}: {name!r} is not a variable of the FMU"
                                f"{did_you_mean(name, self.parameters)}")
            v = self.var[name]
            if v.causality == "input":
                raise UserError(f"{where}: {name!r} is the FMU's input, set every step by the "
                                "a0 schedule ([[segment]] a0 or the [drive_cycle]); a start "
                                "value would be overridden")
            if name not in self.parameters:
                raise UserError(f"{where}: {name!r} is an {v.causality}, not a parameter; it "
                                "cannot be set")
            w = f'{where}: "{name}"'
            if v.type == "Real":
                out[name] = number(w, value)
            elif v.type in ("Integer", "Enumeration"):
                out[name] = integer(w, value)
            elif v.type == "Boolean":
                if not isinstance(value, bool):
                    raise UserError(f"{w} = {value!r}: needs true or false")
                out[name] = value
            else:
                if not isinstance(value, str):
                    raise UserError(f"{w} = {value!r}: needs a string")
                out[name] = value
        return out

    def close(self) -> None:
        if self._own_dir:
            shutil.rmtree(self.unzipdir, ignore_errors=True)


class Slave:
    """One co-simulation instance. Context manager: terminate + free on exit.
    `log`: every (status, message) the FMU logged; `t`: the current communication point."""

    def __init__(self, model: Model, name: str = "vbi"):
        self.model = model
        self.var = model.var
        self.vr = {n: v.valueReference for n, v in model.var.items()}
        self.out_names = list(model.outputs)
        self.out_vrs = [self.vr[n] for n in self.out_names]
        self.log: list[tuple[str, str]] = []

        def logger(_env, _instance, status, _category, message):
            self.log.append((STATUS[status] if 0 <= status < len(STATUS) else str(status),
                             message.decode("utf-8", "replace")))

        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(logger)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(cb))
        self._callbacks = cb  # the ctypes callbacks must live as long as the instance
        self._logger = logger
        with LOADING:
            self.fmu = FMU2Slave(guid=model.md.guid, unzipDirectory=model.unzipdir,
                                 modelIdentifier=model.md.coSimulation.modelIdentifier,
                                 instanceName=name)
        self.fmu.instantiate(callbacks=cb, loggingOn=False)
        self.t = 0.0
        self._initialized = False
        self._freed = False

    def _call(self, function, *args, **kwargs):
        """An FMI call; on failure FMUError with the ERROR/FATAL messages logged during it."""
        n = len(self.log)
        try:
            return function(*args, **kwargs)
        except FMICallException as e:
            said = [m for s, m in self.log[n:] if s in ("ERROR", "FATAL")]
            raise FMUError(e.function, e.status, said) from None

    def set(self, values: dict) -> None:
        """Sets start values / inputs by name, converted to the variable's type."""
        for name, value in values.items():
            if name not in self.var:
                raise UserError(f"{name!r} is not a variable of the FMU"
                                f"{did_you_mean(name, self.var)}")
            v = self.var[name]
            vr = [v.valueReference]
            if v.type == "Real":
                self._call(self.fmu.setReal, vr, [float(value)])
            elif v.type in ("Integer", "Enumeration"):
                self._call(self.fmu.setInteger, vr, [int(value)])
            elif v.type == "Boolean":
                self._call(self.fmu.setBoolean, vr, [bool(value)])
            else:
                self._call(self.fmu.setString, vr, [str(value)])

    def initialize(self, start_values: dict | None = None, t0: float = 0.0,
                   stop_time: float | None = None) -> None:
        self.set(start_values or {})
        self._call(self.fmu.setupExperiment, startTime=t0, stopTime=stop_time)
        self._call(self.fmu.enterInitializationMode)
        self._initialized = True  # terminate() is due from here on, even if exit fails
        self._call(self.fmu.exitInitializationMode)
        self.t = t0

    def step(self, h: float, a0: float, slope: float | None = None) -> None:
        """One communication step of size h from self.t with a0 held (or ramped with `slope`,
        m/s^3, through fmi2SetRealInputDerivatives)."""
        self._call(self.fmu.setReal, [self.vr["a0"]], [float(a0)])
        if slope is not None:
            self._call(self.fmu.setRealInputDerivatives, [self.vr["a0"]], [1], [float(slope)])
        self._call(self.fmu.doStep, currentCommunicationPoint=self.t, communicationStepSize=h)
        self.t += h

    def step_inputs_to(self, t_next: float, inputs: dict) -> None:
        """One communication step from self.t to exactly t_next with the inputs by name held
        (an FMU with vehicle slots: vehicle[k].a0 each)."""
        for name, value in inputs.items():
            self._call(self.fmu.setReal, [self.vr[name]], [float(value)])
        self._call(self.fmu.doStep, currentCommunicationPoint=self.t,
                   communicationStepSize=t_next - self.t)
        self.t = t_next

    def step_from(self, t: float, h: float, a0: float) -> None:
        """One communication step with a master's own pair (t, h), for replaying another
        master's call sequence, in which t + h need not equal the next t to the last bit."""
        self.t = t
        self.step(h, a0)

    def step_to(self, t_next: float, a0: float, slope: float | None = None) -> None:
        """One communication step from self.t to exactly t_next (a grid point k * interval
        stays k * interval, not a sum of step sizes)."""
        self.step(t_next - self.t, a0, slope)
        self.t = t_next

    def run(self, times, a0_of_t) -> np.ndarray:
        """Steps from times[0] through times[1:], a0 = a0_of_t(t) held over each step; returns
        the outputs after each step (one row per times[1:]). times[0] is taken as the
        instance's time (it may have been restored by fmi2SetFMUstate directly)."""
        self.t = float(times[0])
        return np.array([(self.step_to(t_next, a0_of_t(self.t)), self.outputs())[1]
                         for t_next in times[1:]])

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
                try:
                    self.fmu.terminate()
                except FMICallException:  # an instance in the error state may refuse it
                    pass
        finally:
            self.fmu.freeInstance()
            self._freed = True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False
