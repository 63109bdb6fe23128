"""A thin co-simulation master on fmpy's low-level FMU2Slave, for the tests.

It keeps what the tests need close at hand: variables by name, typed setters, a logger
callback that records every message the FMU logs, and a fixed-step run loop whose inputs are
given per communication step.
"""

from __future__ import annotations

import ctypes
from dataclasses import dataclass

import numpy as np
from fmpy import calloc, free
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

STATUS = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"]


@dataclass
class LogMessage:
    instance: str
    status: int
    category: str
    message: str

    def __str__(self):
        label = STATUS[self.status] if 0 <= self.status < len(STATUS) else str(self.status)
        return f"[{label}] {self.category}: {self.message}"


class Logger:
    """An fmi2CallbackFunctions struct whose logger appends to ``self.messages``."""

    def __init__(self):
        self.messages: list[LogMessage] = []

        def log(_env, instance, status, category, message):
            dec = lambda b: b.decode("utf-8", "replace") if b else ""  # noqa: E731
            self.messages.append(LogMessage(dec(instance), status, dec(category), dec(message)))

        # keep every ctypes object alive as long as the instance
        self._log = fmi2CallbackLoggerTYPE(log)
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = self._log
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        # the C logger is variadic: fmpy's native proxy formats the message first
        from fmpy.logging import addLoggerProxy
        addLoggerProxy(ctypes.byref(self.callbacks))

    def clear(self):
        self.messages.clear()

    def errors(self):
        return [m for m in self.messages if m.status >= 3]

    def __str__(self):
        return "\n".join(str(m) for m in self.messages) or "(no messages)"


class Slave:
    """One instance of a co-simulation FMU (already unzipped)."""

    def __init__(self, unzipdir, model_description, instance_name="inst", guid=None,
                 logging_on=False):
        self.md = model_description
        self.vars = {v.name: v for v in model_description.modelVariables}
        self.logger = Logger()
        self.fmu = FMU2Slave(guid=guid if guid is not None else model_description.guid,
                             unzipDirectory=unzipdir,
                             modelIdentifier=model_description.coSimulation.modelIdentifier,
                             instanceName=instance_name)
        self._freed = False
        try:
            self.fmu.instantiate(callbacks=self.logger.callbacks, loggingOn=logging_on)
        except Exception:
            self.fmu.freeLibrary()
            self._freed = True
            raise

    # ---- values by name ------------------------------------------------------------------
    def vr(self, name):
        try:
            return self.vars[name].valueReference
        except KeyError:
            raise KeyError(f"the FMU has no variable named {name!r}") from None

    def set(self, values: dict):
        """Set values by name, with the setter of each variable's type."""
        for name, value in values.items():
            v = self.vars[name]
            if v.type == "Real":
                self.fmu.setReal([v.valueReference], [float(value)])
            elif v.type in ("Integer", "Enumeration"):
                self.fmu.setInteger([v.valueReference], [int(value)])
            elif v.type == "Boolean":
                self.fmu.setBoolean([v.valueReference], [bool(value)])
            else:
                raise TypeError(f"cannot set {name} of type {v.type}")

    def get_real(self, names):
        return np.array(self.fmu.getReal([self.vr(n) for n in names]))

    def get(self, name):
        v = self.vars[name]
        if v.type == "Real":
            return self.fmu.getReal([v.valueReference])[0]
        if v.type in ("Integer", "Enumeration"):
            return self.fmu.getInteger([v.valueReference])[0]
        if v.type == "Boolean":
            return bool(self.fmu.getBoolean([v.valueReference])[0])
        raise TypeError(name)

    # ---- life cycle ------------------------------------------------------------------------
    def initialize(self, start_values=None, t0=0.0, stop_time=None):
        self.fmu.setupExperiment(startTime=t0, stopTime=stop_time)
        if start_values:
            self.set(start_values)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def step(self, t, h):
        return self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def free(self):
        if not self._freed:
            self._freed = True
            self.fmu.freeInstance()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.free()

    def run(self, n_steps, h, outputs, inputs=None, t0=0.0):
        """Step n_steps times from t0 (the instance is already initialized).

        inputs: None, or a callable (k, t_k) -> dict of Real input values held on step k
        (set only when they change). At each communication point t_k the inputs of step k are
        set first, then the outputs are read (so outputs with direct feedthrough describe the
        step about to be taken), then the step is taken. Returns (t, Y): Y[k] are the outputs
        at t[k], k = 0..n_steps; the last row is read after the last step."""
        vrs = [self.vr(n) for n in outputs]
        Y = np.empty((n_steps + 1, len(vrs)))
        t = t0 + h * np.arange(n_steps + 1)
        last = {}
        for k in range(n_steps):
            if inputs is not None:
                u = inputs(k, t[k])
                changed = {n: val for n, val in u.items() if last.get(n) != val}
                if changed:
                    self.fmu.setReal([self.vr(n) for n in changed],
                                     [float(x) for x in changed.values()])
                    last.update(changed)
            Y[k] = self.fmu.getReal(vrs)
            self.step(t[k], h)
        Y[n_steps] = self.fmu.getReal(vrs)
        return t, Y


def expect_error(call, *args, **kwargs):
    """Run an fmpy call that must fail; return the FMI status it failed with."""
    try:
        call(*args, **kwargs)
    except FMICallException as e:
        return e.status
    raise AssertionError(f"{getattr(call, '__name__', call)}{args} returned OK, expected an error status")


def bits(a):
    """The exact bit patterns of a float64 array (for bit-for-bit comparisons)."""
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)
