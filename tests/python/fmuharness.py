"""A thin driver of one FMI 2.0 Co-Simulation instance through fmpy's FMU2Slave.

Value references always come from the modelDescription (by name), never from constants.
Log messages of the FMU are captured (fmpy's logger proxy formats the variadic arguments) so
tests can check what the FMU said.
"""
from __future__ import annotations

import math
from ctypes import byref

import numpy as np
from fmpy import calloc, free
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy

LABELS = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"]


class Instance:
    """One instantiated FMU. Use as a context manager: terminate and free on exit."""

    def __init__(self, model_description, unzipdir, name: str = "instance"):
        self.md = model_description
        self.var = {v.name: v for v in model_description.modelVariables}
        self.vr = {v.name: v.valueReference for v in model_description.modelVariables}
        self.outputs = [v.name for v in model_description.modelVariables if v.causality == "output"]
        self.out_vrs = [self.vr[n] for n in self.outputs]
        self.log: list[tuple[str, str]] = []
        self.initialized = False

        def logger(_env, _instance, status, _category, message):
            self.log.append((LABELS[status] if 0 <= status < len(LABELS) else str(status),
                             message.decode("utf-8", "replace")))

        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(logger)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(cb))
        self._callbacks = cb  # keep the ctypes callbacks alive as long as the instance
        self._logger = logger

        self.fmu = FMU2Slave(
            guid=model_description.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=model_description.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate(callbacks=cb, loggingOn=False)
        self._freed = False

    # --- values by name --------------------------------------------------------------------
    def set(self, values: dict) -> None:
        for name, value in values.items():
            v = self.var[name]
            if v.type == "Real":
                self.fmu.setReal([v.valueReference], [float(value)])
            elif v.type in ("Integer", "Enumeration"):
                self.fmu.setInteger([v.valueReference], [int(value)])
            elif v.type == "Boolean":
                self.fmu.setBoolean([v.valueReference], [bool(value)])
            elif v.type == "String":
                self.fmu.setString([v.valueReference], [str(value)])
            else:
                raise TypeError(f"{name}: unsupported type {v.type}")

    def get_real(self, name: str) -> float:
        return self.fmu.getReal([self.vr[name]])[0]

    def read_outputs(self) -> np.ndarray:
        return np.array(self.fmu.getReal(self.out_vrs), dtype=np.float64)

    # --- life cycle ---------------------------------------------------------------------------
    def initialize(self, start_values: dict | None = None, t0: float = 0.0) -> None:
        self.set(start_values or {})
        self.fmu.setupExperiment(startTime=t0)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.initialized = True

    def step(self, t: float, h: float, a0: float) -> None:
        self.fmu.setReal([self.vr["a0"]], [float(a0)])
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def run(self, times, a0_of_t) -> np.ndarray:
        """Steps from times[0] through times[1:], a0 = a0_of_t(t) held over each step; returns
        the outputs after each step (one row per times[1:])."""
        rows = []
        for t, t_next in zip(times[:-1], times[1:]):
            self.step(t, t_next - t, a0_of_t(t))
            rows.append(self.read_outputs())
        return np.array(rows)

    def close(self) -> None:
        if self._freed:
            return
        try:
            if self.initialized:
                try:
                    self.fmu.terminate()
                except Exception:  # an instance in the error state may refuse terminate
                    pass
        finally:
            self.fmu.freeInstance()
            self._freed = True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


def braking_a0(a0: float, t_switch: float):
    """a0 until t_switch (exclusive, with a tolerance for float time stamps), then 0."""

    def f(t: float) -> float:
        return a0 if t < t_switch and not math.isclose(t, t_switch, abs_tol=1e-9) else 0.0

    return f


def grid(ticks, unit: float) -> list[float]:
    """Time stamps from integer tick counts (avoids accumulated rounding): ticks * unit."""
    return [k * unit for k in ticks]
