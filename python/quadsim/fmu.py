"""The two FMUs seen through fmpy's low-level ``FMU2Slave``.

* :func:`fmu_info` reads a modelDescription.xml once and extracts the FMU once per process
  (cached by path and modification time; the folders are removed at exit), or into a folder the
  caller owns.
* :class:`Slave` is one instance: a logger callback that keeps the FMU's log lines, status-aware
  wrappers of the FMI calls (any status other than fmi2OK is reported, not hidden), and
  preallocated ctypes buffers so the stepping loop never looks a name up.
"""

from __future__ import annotations

import atexit
import ctypes
import os
import shutil
import tempfile
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path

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

STATUS_NAMES = ["fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal", "fmi2Pending"]


def status_name(status: int) -> str:
    return STATUS_NAMES[status] if 0 <= status < len(STATUS_NAMES) else f"status {status}"


class FMUCallError(Exception):
    """An FMI call returned a status other than fmi2OK."""

    def __init__(self, fmu: str, call: str, status: int, detail: str = ""):
        self.fmu, self.call, self.status, self.detail = fmu, call, status, detail
        super().__init__(f"{fmu}: {call}{detail} returned {status_name(status)}")


@dataclass
class FMUInfo:
    path: Path
    model_description: object
    unzipdir: str
    variables: dict = field(default_factory=dict)   # name -> ScalarVariable
    outputs: list = field(default_factory=list)     # output ScalarVariables, modelDescription order

    @property
    def identifier(self) -> str:
        return self.model_description.coSimulation.modelIdentifier


_CACHE: dict = {}
_TMPDIRS: list = []


@atexit.register
def _cleanup():
    for d in _TMPDIRS:
        shutil.rmtree(d, ignore_errors=True)


def fmu_info(path, unzipdir=None) -> FMUInfo:
    """The FMU's model description and its extracted folder (each done once per process).

    ``unzipdir``: extract into this folder instead (the caller owns and removes it; no cache)."""
    path = Path(path).resolve()
    if not path.is_file():
        raise FileNotFoundError(f"{path} does not exist: build it with `bash scripts/build_fmus.sh`")
    key = (str(path), os.stat(path).st_mtime_ns)
    info = _CACHE.get(key) if unzipdir is None else None
    if info is None:
        md = read_model_description(str(path), validate=False)
        if md.coSimulation is None:
            raise ValueError(f"{path} is not a co-simulation FMU")
        if unzipdir is None:
            d = tempfile.mkdtemp(prefix=f"quadsim-{path.stem}-")
            _TMPDIRS.append(d)
        else:
            d = str(unzipdir)
        extract(str(path), unzipdir=d)
        info = FMUInfo(path=path, model_description=md, unzipdir=d,
                       variables={v.name: v for v in md.modelVariables},
                       outputs=[v for v in md.modelVariables if v.causality == "output"])
        if unzipdir is None:
            _CACHE[key] = info
    return info


class Logger:
    """Keeps one instance's log messages (the last ``keep`` lines, counts, first warnings)."""

    def __init__(self, keep: int = 200):
        self.lines: deque = deque(maxlen=keep)
        self.counts = {"warning": 0, "error": 0}
        self.first_warnings: list = []

    def clear(self):
        """Forget everything (a new flight on the same instance)."""
        self.lines.clear()
        self.counts = {"warning": 0, "error": 0}
        self.first_warnings = []

    def add(self, status, category, message):
        line = f"[{status_name(status)}] {category}: {message}"
        self.lines.append(line)
        if status == 1:
            self.counts["warning"] += 1
            if len(self.first_warnings) < 10:
                self.first_warnings.append(line)
        elif status >= 2:
            self.counts["error"] += 1


# fmpy's native logger proxy (it formats the variadic message) keeps ONE Python logger in a
# process-wide global: the last addLoggerProxy wins. So all instances share one callback that
# dispatches on the instance name, and it is registered again before every instantiation.
_SINKS: dict = {}
_COUNTER = [0]


def _dispatch(_env, instance, status, category, message):
    dec = lambda b: b.decode("utf-8", "replace") if b else ""  # noqa: E731
    sink = _SINKS.get(dec(instance))
    if sink is not None:
        sink.add(status, dec(category), dec(message))


_LOGGER_FN = fmi2CallbackLoggerTYPE(_dispatch)
_ALLOC = fmi2CallbackAllocateMemoryTYPE(calloc)
_FREE = fmi2CallbackFreeMemoryTYPE(free)


def _callbacks():
    cb = fmi2CallbackFunctions()
    cb.logger = _LOGGER_FN
    cb.allocateMemory = _ALLOC
    cb.freeMemory = _FREE
    addLoggerProxy(ctypes.byref(cb))
    return cb


def vr_array(vrs):
    return (ctypes.c_uint32 * len(vrs))(*vrs)


class Slave:
    """One instance of a co-simulation FMU. Every call raises :class:`FMUCallError` on a
    status other than fmi2OK (fmpy's own wrappers let fmi2Warning pass silently).

    The instance can fly several times: :meth:`reset` (fmi2Reset) when it is healthy, else
    :meth:`free_instance` and :meth:`instantiate` again; :meth:`terminate_and_free` at the end.
    The stepping loop calls the raw functions ``f_*`` (status as int) itself."""

    def __init__(self, info: FMUInfo, role: str, instance_name: str | None = None):
        self.info, self.role = info, role
        md = info.model_description
        self.logger = Logger()
        _COUNTER[0] += 1
        self.instance_name = instance_name or f"{role}-{_COUNTER[0]}"
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=info.unzipdir,
                             modelIdentifier=md.coSimulation.modelIdentifier,
                             instanceName=self.instance_name)
        self.instantiated = False
        self.initialized = False
        self.failed = False     # a call returned fmi2Discard or worse: no fmi2Terminate at the end
        self.errored = False    # ... fmi2Error or fmi2Fatal: freed and made anew, not reset
        self.c = None
        d = self.fmu.dll        # the raw functions (fmpy set their argtypes): status as int
        self.f_get_real, self.f_set_real, self.f_do_step = d.fmi2GetReal, d.fmi2SetReal, d.fmi2DoStep
        self._get_real, self._set_real, self._do_step = self.f_get_real, self.f_set_real, self.f_do_step
        self._reset = d.fmi2Reset

    # ---- status handling --------------------------------------------------------------------
    def _check(self, call, detail, fn, *args):
        try:
            status = fn(*args)
        except FMICallException as e:
            status = e.status
        if status != 0:
            self.fail(call, status, detail)

    def fail(self, call, status, detail=""):
        """Raise :class:`FMUCallError` for a status other than fmi2OK (and mark the instance)."""
        if status >= 2:
            self.failed = True
        if status >= 3:
            self.errored = True
        raise FMUCallError(self.role, call, status, detail)

    # ---- life cycle -------------------------------------------------------------------------
    def instantiate(self):
        _SINKS[self.instance_name] = self.logger
        self._cb = _callbacks()  # kept alive as long as the instance
        try:
            self.fmu.instantiate(callbacks=self._cb, loggingOn=False)
        except Exception as e:  # fmpy raises a bare Exception when fmi2Instantiate returns NULL
            self.failed = True
            raise FMUCallError(self.role, "fmi2Instantiate", 3, f" ({e})") from None
        self.instantiated = True
        self.failed = self.errored = False
        self.c = self.fmu.component

    def reset(self) -> bool:
        """fmi2Reset for another flight; False (nothing done) when the instance must be made
        anew instead: there is none, a call returned fmi2Error or fmi2Fatal, or the reset fails."""
        if not self.instantiated or self.errored:
            return False
        if self._reset(self.c) != 0:
            self.failed = self.errored = True
            return False
        self.initialized = self.failed = False
        return True

    def setup_experiment(self, start_time: float, stop_time: float):
        self._check("fmi2SetupExperiment", f"(start={start_time!r}, stop={stop_time!r})",
                    self.fmu.fmi2SetupExperiment, self.c, 0, 0.0, start_time, 1, stop_time)

    def enter_initialization_mode(self):
        self._check("fmi2EnterInitializationMode", "()", self.fmu.fmi2EnterInitializationMode, self.c)

    def exit_initialization_mode(self):
        self._check("fmi2ExitInitializationMode", "()", self.fmu.fmi2ExitInitializationMode, self.c)
        self.initialized = True

    def set_start_values(self, values):
        """values: list of (ScalarVariable, python value), set batched per type."""
        groups = {"Real": ([], []), "Integer": ([], []), "Boolean": ([], [])}
        for v, x in values:
            t = "Integer" if v.type == "Enumeration" else v.type
            groups[t][0].append(v.valueReference)
            groups[t][1].append(x)
        for t, (vrs, xs) in groups.items():
            if not vrs:
                continue
            n = len(vrs)
            names = ", ".join(v.name for v, _ in values
                              if ("Integer" if v.type == "Enumeration" else v.type) == t)
            if t == "Real":
                arr, fn = (ctypes.c_double * n)(*[float(x) for x in xs]), self.fmu.fmi2SetReal
            elif t == "Integer":
                arr, fn = (ctypes.c_int * n)(*[int(x) for x in xs]), self.fmu.fmi2SetInteger
            else:
                arr, fn = (ctypes.c_int * n)(*[1 if x else 0 for x in xs]), self.fmu.fmi2SetBoolean
            self._check(f"fmi2Set{t}", f"({names})", fn, self.c, vr_array(vrs), n, arr)

    def free_instance(self):
        """Best effort: fmi2Terminate when the instance is healthy, then fmi2FreeInstance."""
        if self.instantiated:
            if self.initialized and not self.failed:
                try:
                    self.fmu.fmi2Terminate(self.c)
                except Exception:
                    pass
            try:
                self.fmu.fmi2FreeInstance(self.c)
            except Exception:
                pass
            self.instantiated = self.initialized = False
            self.c = None

    def terminate_and_free(self):
        """:meth:`free_instance`, then unload the FMU's library (the Slave is done)."""
        self.free_instance()
        _SINKS.pop(self.instance_name, None)
        try:
            self.fmu.freeLibrary()
        except Exception:
            pass

    # ---- fast access (the stepping loop) ----------------------------------------------------
    def get_real_into(self, vrs, buf):
        self._check("fmi2GetReal", "", self._get_real, self.c, vrs, len(vrs), buf)

    def set_real_from(self, vrs, buf):
        self._check("fmi2SetReal", "", self._set_real, self.c, vrs, len(vrs), buf)

    def get_int_into(self, vrs, buf, boolean: bool):
        fn = self.fmu.fmi2GetBoolean if boolean else self.fmu.fmi2GetInteger
        self._check("fmi2GetBoolean" if boolean else "fmi2GetInteger", "", fn, self.c, vrs, len(vrs), buf)

    def do_step(self, t: float, h: float):
        self._check("fmi2DoStep", f"(currentCommunicationPoint={t!r}, communicationStepSize={h!r})",
                    self._do_step, self.c, t, h, 1)
