"""The two FMUs seen through fmpy's low-level ``FMU2Slave`` (FMI 2.0) or ``FMU3Slave`` (FMI 3.0).

* :func:`fmu_info` reads a modelDescription.xml once and extracts the FMU once per process
  (cached by path and modification time; the folders are removed at exit), or into a folder the
  caller owns.
* :class:`Slave` is one instance: a logger callback that keeps the FMU's log lines, status-aware
  wrappers of the FMI calls (any status other than OK is reported, not hidden), and
  preallocated ctypes buffers so the stepping loop never looks a name up.
* The few calls that differ between FMI 2.0 and FMI 3.0 (instantiation and the logger, the
  experiment's times, the get/set function of each type, fmi3DoStep's out-arguments) are behind
  a small per-version adapter, :class:`Fmi2Api` or :class:`Fmi3Api`, chosen from the FMU's
  modelDescription (``fmiVersion``); the loop of :class:`quadsim.master.Session` is written once
  over it.
"""

from __future__ import annotations

import atexit
import ctypes
import os
import platform
import shutil
import sys
import tempfile
import zipfile
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path

from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Model,
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.fmi3 import FMU3Model, FMU3Slave
from fmpy.logging import addLoggerProxy

STATUS_SUFFIXES = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"]
STATUS_NAMES = [f"fmi2{s}" for s in STATUS_SUFFIXES]
# the FMI versions a Slave speaks (modelDescription fmiVersion, as fmpy reads it)
FMI_VERSIONS = ("2.0", "3.0")
# what an FMI 3.0 fmi3DoStep that returned fmi3OK but set terminateSimulation is reported as
# (it ends the flight as a status other than OK does)
TERMINATED = -1


def status_name(status: int, prefix: str = "fmi2") -> str:
    """The name of an FMI status (``fmi2Discard``; ``prefix="fmi3"``: ``fmi3Discard``)."""
    if status == TERMINATED:
        return f"{prefix}OK with terminateSimulation"
    return f"{prefix}{STATUS_SUFFIXES[status]}" if 0 <= status < len(STATUS_SUFFIXES) \
        else f"status {status}"


class FMUCallError(Exception):
    """An FMI call returned a status other than OK (``status_text``: its name, e.g.
    ``fmi2Discard`` or ``fmi3Discard``)."""

    def __init__(self, fmu: str, call: str, status: int, detail: str = "",
                 status_text: str | None = None):
        self.fmu, self.call, self.status, self.detail = fmu, call, status, detail
        self.status_text = status_text or status_name(status)
        super().__init__(f"{fmu}: {call}{detail} returned {self.status_text}")


_DIST = Path(__file__).resolve().parents[2] / "dist"   # where scripts/build_fmus.sh packs


def missing_fmu(path) -> str:
    """"<path> does not exist", with the hint to build the FMUs only when it is one of the
    repository's own (a mistyped --plant is not helped by building)."""
    p = Path(path).absolute()
    ours = p.parent in (_DIST, _DIST / "fmi3")
    return f"{path} does not exist" + (": build the FMUs with `bash scripts/build_fmus.sh`"
                                       if ours else "")


class FMULoadError(ValueError):
    """An FMU that cannot be flown at all, found before anything flies: not there, not a
    readable FMU, no binary for this platform, a damaged binary, or an instantiation it
    refuses. Bad input (the commands exit 2); the message names the file and the problem."""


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

    @property
    def fmi_version(self) -> str:
        """"2.0" or "3.0" (the modelDescription's fmiVersion)."""
        return self.model_description.fmiVersion


# FMI 3.0 type names as the FMI 2.0 kinds the scenarios and the loop speak of
_KINDS = {"Float64": "Real", "Float32": "Real", "Int32": "Integer", "Int64": "Integer",
          "Int16": "Integer", "Int8": "Integer", "UInt32": "Integer", "UInt64": "Integer",
          "UInt16": "Integer", "UInt8": "Integer"}


def value_kind(var) -> str:
    """A variable's type as FMI 2.0 names it: Real, Integer, Boolean, Enumeration (FMI 3.0's
    Float64 is Real, Int32 is Integer; String, Binary ... keep their names)."""
    return _KINDS.get(var.type, var.type)


_CACHE: dict = {}
_TMPDIRS: list = []


@atexit.register
def _cleanup():
    for d in _TMPDIRS:
        shutil.rmtree(d, ignore_errors=True)


def fmi_version(path) -> str:
    """The FMI version of an FMU file, as its modelDescription says ("2.0", "3.0", ...)."""
    return read_model_description(str(path), validate=False).fmiVersion


def _read_description(path: Path):
    """The modelDescription of an FMU file whose archive is whole (FMULoadError otherwise)."""
    try:
        with zipfile.ZipFile(path) as z:
            bad = z.testzip()   # every member's CRC: a damaged archive is refused here
    except (zipfile.BadZipFile, OSError, EOFError) as e:
        raise FMULoadError(f"{path} cannot be read as an FMU (a zip archive; damaged or "
                           f"truncated?): {e}") from None
    if bad is not None:
        raise FMULoadError(f"{path} is damaged: its member {bad} fails its CRC check")
    try:
        return read_model_description(str(path), validate=False)
    except Exception as e:   # fmpy raises bare Exceptions, lxml its own
        raise FMULoadError(f"{path}: cannot read its modelDescription.xml: {e}") from None


def fmu_info(path, unzipdir=None) -> FMUInfo:
    """The FMU's model description and its extracted folder (each done once per process).

    ``unzipdir``: extract into this folder instead (the caller owns and removes it; no cache).
    Raises ValueError for an FMU that is not co-simulation or of an FMI version other than
    2.0 and 3.0."""
    path = Path(path).resolve()
    if not path.is_file():
        raise FMULoadError(missing_fmu(path))
    key = (str(path), os.stat(path).st_mtime_ns)
    info = _CACHE.get(key) if unzipdir is None else None
    if info is None:
        md = _read_description(path)
        if md.fmiVersion not in FMI_VERSIONS:
            raise FMULoadError(f"{path} is an FMI {md.fmiVersion} FMU: quadsim flies FMI "
                               f"{' and '.join(FMI_VERSIONS)}")
        if md.coSimulation is None:
            raise FMULoadError(f"{path} is not a co-simulation FMU")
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
    """Keeps one instance's log messages (the last ``keep`` lines, counts, first warnings);
    ``prefix`` names the statuses (``fmi2`` or ``fmi3``)."""

    def __init__(self, keep: int = 200, prefix: str = "fmi2"):
        self.lines: deque = deque(maxlen=keep)
        self.prefix = prefix
        self.counts = {"warning": 0, "error": 0}
        self.first_warnings: list = []

    def clear(self):
        """Forget everything (a new flight on the same instance)."""
        self.lines.clear()
        self.counts = {"warning": 0, "error": 0}
        self.first_warnings = []

    def add(self, status, category, message):
        """One message: ``[<status>] <category>: <message>``, counted by status."""
        line = f"[{status_name(status, self.prefix)}] {category}: {message}"
        self.lines.append(line)
        if status == 1:
            self.counts["warning"] += 1
            if len(self.first_warnings) < 10:
                self.first_warnings.append(line)
        elif status >= 2:
            self.counts["error"] += 1


def _dec(b) -> str:
    return b.decode("utf-8", "replace") if b else ""


# fmpy's native logger proxy (it formats the variadic message) keeps ONE Python logger in a
# process-wide global: the last addLoggerProxy wins. So all FMI 2.0 instances share one callback
# that dispatches on the instance name, and it is registered again before every instantiation.
# (FMI 3.0's logMessage gets a formatted message and no instance name: one callback per instance.)
_SINKS: dict = {}
_COUNTER = [0]


def _dispatch(_env, instance, status, category, message):
    sink = _SINKS.get(_dec(instance))
    if sink is not None:
        sink.add(status, _dec(category), _dec(message))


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


class Fmi2Api:
    """The FMI 2.0 calls of one instance, in the shapes :class:`Slave` and the loop use:
    getters/setters ``f(c, vrs, n, buf) -> status`` per kind (Real, Integer, Enumeration,
    Boolean), ``do_step(c, t, h, noSetFMUStatePriorToCurrentPoint) -> status`` (the raw
    functions themselves: no extra Python call per FMI call)."""

    version, prefix, slave_class, model_class = "2.0", "fmi2", FMU2Slave, FMU2Model
    # kind -> (the type's name in the call, the C element type)
    TYPES = {"Real": ("Real", ctypes.c_double), "Integer": ("Integer", ctypes.c_int),
             "Enumeration": ("Integer", ctypes.c_int), "Boolean": ("Boolean", ctypes.c_int)}

    def __init__(self, fmu, logger: Logger, instance_name: str):
        self.fmu, self.logger, self.instance_name = fmu, logger, instance_name
        d = fmu.dll
        self.do_step = d.fmi2DoStep
        self.do_step_name = "fmi2DoStep"
        self.reset, self.terminate = d.fmi2Reset, fmu.fmi2Terminate

    def getter(self, kind):
        """(call name, f(c, vrs, n, buf) -> status, C element type) for a kind of variable."""
        name, ctype = self.TYPES[kind]
        return f"fmi2Get{name}", getattr(self.fmu.dll, f"fmi2Get{name}"), ctype

    def setter(self, kind):
        """(call name, f(c, vrs, n, buf) -> status, C element type) for a kind of variable."""
        name, ctype = self.TYPES[kind]
        return f"fmi2Set{name}", getattr(self.fmu.dll, f"fmi2Set{name}"), ctype

    instantiate_name = "fmi2Instantiate"

    def instantiate(self):
        """fmi2Instantiate with the shared logger (raises when it returns NULL)."""
        _SINKS[self.instance_name] = self.logger
        self._cb = _callbacks()  # kept alive as long as the instance
        self.fmu.instantiate(callbacks=self._cb, loggingOn=False)

    def setup_experiment(self, c, start_time, stop_time):
        """fmi2SetupExperiment(tolerance undefined, start, stop) -> (call name, detail, status)."""
        return ("fmi2SetupExperiment", f"(start={start_time!r}, stop={stop_time!r})",
                self.fmu.fmi2SetupExperiment(c, 0, 0.0, start_time, 1, stop_time))

    def enter_initialization_mode(self, c):
        """fmi2EnterInitializationMode -> (call name, detail, status)."""
        return "fmi2EnterInitializationMode", "()", self.fmu.fmi2EnterInitializationMode(c)

    def exit_initialization_mode(self, c):
        """fmi2ExitInitializationMode -> (call name, detail, status)."""
        return "fmi2ExitInitializationMode", "()", self.fmu.fmi2ExitInitializationMode(c)

    def free_instance(self, c):
        self.fmu.fmi2FreeInstance(c)

    def forget(self):
        """The instance is done: no more log messages for it."""
        _SINKS.pop(self.instance_name, None)


class Fmi3Api:
    """The FMI 3.0 calls of one instance, in the shapes of :class:`Fmi2Api`: Real is Float64,
    Integer Int32, Enumeration Int64 (fmi3Get/SetInt64), Boolean fmi3Boolean (one byte); the
    start and stop time go with fmi3EnterInitializationMode (fmi2SetupExperiment's place does
    nothing); fmi3DoStep's terminateSimulation ends the flight like a status other than OK
    (reported as its status, or :data:`TERMINATED` after fmi3OK). Instantiated with
    eventModeUsed and earlyReturnAllowed false, and with loggingOn false: then an FMU never
    calls logMessage (FMI 3.0, 2.3.1), so the status categories it declares
    (``log_categories``, from the modelDescription) are switched on with fmi3SetDebugLogging,
    after the instantiation and after each fmi3Reset (which restores the instantiation's)."""

    version, prefix, slave_class, model_class = "3.0", "fmi3", FMU3Slave, FMU3Model
    STATUS_CATEGORIES = ("logStatusWarning", "logStatusDiscard", "logStatusError")
    TYPES = {"Real": ("Float64", ctypes.c_double), "Integer": ("Int32", ctypes.c_int32),
             "Enumeration": ("Int64", ctypes.c_int64), "Boolean": ("Boolean", ctypes.c_bool)}

    def __init__(self, fmu, logger: Logger, instance_name: str, log_categories=()):
        self.fmu, self.logger, self.instance_name = fmu, logger, instance_name
        d = fmu.dll
        self.terminate = fmu.fmi3Terminate
        self.categories = [c for c in self.STATUS_CATEGORIES if c in set(log_categories)]
        raw_reset = d.fmi3Reset

        def reset(c):
            st = raw_reset(c)
            if st == 0:
                self.select_categories(c)
            return st
        self.reset = reset
        self.do_step_name = "fmi3DoStep"
        self._times = (0.0, None)
        raw_step = d.fmi3DoStep
        event, terminate, early = ctypes.c_bool(), ctypes.c_bool(), ctypes.c_bool()
        last = ctypes.c_double()
        outs = (ctypes.byref(event), ctypes.byref(terminate), ctypes.byref(early),
                ctypes.byref(last))

        def do_step(c, t, h, no_set_prior):
            st = raw_step(c, t, h, no_set_prior, *outs)
            if st == 0 and terminate.value:
                return TERMINATED
            return st
        self.do_step = do_step

    def _raw(self, call):
        """The raw get/set function in FMI 2.0's shape (nValues = nValueReferences: every
        variable of ours is a scalar)."""
        f = getattr(self.fmu.dll, call)
        return lambda c, vrs, n, buf: f(c, vrs, n, buf, n)

    def getter(self, kind):
        """(call name, f(c, vrs, n, buf) -> status, C element type) for a kind of variable."""
        name, ctype = self.TYPES[kind]
        return f"fmi3Get{name}", self._raw(f"fmi3Get{name}"), ctype

    def setter(self, kind):
        """(call name, f(c, vrs, n, buf) -> status, C element type) for a kind of variable."""
        name, ctype = self.TYPES[kind]
        return f"fmi3Set{name}", self._raw(f"fmi3Set{name}"), ctype

    @property
    def instantiate_name(self):
        return ("fmi3InstantiateModelExchange" if isinstance(self.fmu, FMU3Model)
                else "fmi3InstantiateCoSimulation")

    def instantiate(self):
        """fmi3InstantiateCoSimulation (or, for a Model Exchange instance,
        fmi3InstantiateModelExchange) with this instance's logMessage callback (fmpy keeps it
        alive; raises when it returns NULL)."""
        logger = self.logger

        def log(_env, status, category, message):
            logger.add(status, _dec(category), _dec(message))
        if isinstance(self.fmu, FMU3Model):
            self.fmu.instantiate(visible=False, loggingOn=False, logMessage=log)
        else:
            self.fmu.instantiate(visible=False, loggingOn=False, eventModeUsed=False,
                                 earlyReturnAllowed=False, logMessage=log)
        self.select_categories(self.fmu.component)

    def select_categories(self, c):
        """fmi3SetDebugLogging(true) for the status categories the FMU declares (its status:
        a refusal is seen at the next call)."""
        if not self.categories:
            return 0
        names = (ctypes.c_char_p * len(self.categories))(*[x.encode() for x in self.categories])
        return self.fmu.dll.fmi3SetDebugLogging(c, True, len(self.categories), names)

    def setup_experiment(self, c, start_time, stop_time):
        """No call: keeps the times for fmi3EnterInitializationMode."""
        self._times = (start_time, stop_time)
        return "", "", 0

    def enter_initialization_mode(self, c):
        """fmi3EnterInitializationMode(tolerance undefined, start, stop)."""
        t0, t1 = self._times
        return ("fmi3EnterInitializationMode", f"(startTime={t0!r}, stopTime={t1!r})",
                self.fmu.fmi3EnterInitializationMode(c, False, 0.0, t0, t1 is not None,
                                                     0.0 if t1 is None else t1))

    def exit_initialization_mode(self, c):
        """fmi3ExitInitializationMode -> (call name, detail, status)."""
        return "fmi3ExitInitializationMode", "()", self.fmu.fmi3ExitInitializationMode(c)

    def free_instance(self, c):
        self.fmu.fmi3FreeInstance(c)

    def forget(self):
        """The instance is done (its logger went with fmpy's FMU3Slave)."""


def fmi2_library_path(unzipdir, model_identifier: str, machine: str | None = None,
                      system: str | None = None) -> str | None:
    """The shared library of an extracted FMI 2.0 FMU for this host when fmpy would look in the
    wrong folder, else None (fmpy's own choice is right).

    FMI 2.0.4 section 2.3 standardizes ``linux64``, ``win64``, ``darwin64`` for 64-bit x86 only;
    "for any other platforms" it names the FMI 3.0 platform tuple: ``aarch64-linux``. fmpy
    (0.3.32), FMI Library and the ``fmi`` crate look in ``linux64`` on ARM64 Linux instead, which
    holds the x86-64 binary. On an ARM64 host this returns
    ``binaries/aarch64-<system>/<id>.<ext>`` when the FMU holds it (docs/platforms.md)."""
    machine = (machine or platform.machine()).lower()
    system = system or sys.platform
    if machine not in ("aarch64", "arm64"):
        return None
    for prefix, tuple_os, ext in (("linux", "linux", ".so"), ("darwin", "darwin", ".dylib"),
                                  ("win", "windows", ".dll")):
        if system.startswith(prefix):
            lib = Path(unzipdir) / "binaries" / f"aarch64-{tuple_os}" / f"{model_identifier}{ext}"
            return str(lib) if lib.is_file() else None
    return None


def library_path(info: FMUInfo) -> str:
    """The shared library fmpy loads from an extracted FMU on this host (binaries/<fmpy's
    platform name>/<modelIdentifier><ext>)."""
    import fmpy
    folder = fmpy.platform if info.fmi_version == "2.0" else fmpy.platform_tuple
    return os.path.join(info.unzipdir, "binaries", folder,
                        info.identifier + fmpy.sharedLibraryExtension)


def check_binary(info: FMUInfo, lib: str):
    """The library `lib` of `info` checked before fmpy loads it (FMULoadError): there, and, with
    the native module installed, whole for this platform (crate fmu-binary: format,
    instruction set, size against its own headers, exports), so that a damaged binary is a
    message and not a SIGBUS of the process. Without quadsim_native only its presence is
    checked."""
    if lib in _BINARIES_CHECKED:   # each extracted library once per process
        return
    rel = os.path.relpath(lib, info.unzipdir)
    if not os.path.isfile(lib):
        d = os.path.join(info.unzipdir, "binaries")
        have = sorted(os.listdir(d)) if os.path.isdir(d) else []
        raise FMULoadError(f"{info.path}: it has no binary for this platform ({rel}); its "
                           f"binaries/ holds: {', '.join(have) or 'nothing'}")
    try:
        from quadsim_native import check_binary as native_check
    except ImportError:
        return
    try:
        native_check(lib, info.fmi_version)
    except ValueError as e:
        raise FMULoadError(f"{info.path}: its binary {rel} {e}") from None
    _BINARIES_CHECKED.add(lib)


_BINARIES_CHECKED: set = set()   # libraries check_binary found whole (an extraction never changes)


_PREFLIGHTED: dict = {}


def preflight(path) -> FMUInfo:
    """An FMU checked as far as it can be without flying: readable, co-simulation, FMI 2.0 or
    3.0, its binary for this platform whole, and one instance made and freed (a wrong GUID, a
    binary that cannot load, an instantiation it refuses). FMULoadError names the file and the
    problem (with the FMU's own log line, when it gave one). Once per FMU file per process."""
    info = fmu_info(path)
    key = (str(info.path), os.stat(info.path).st_mtime_ns)
    if key in _PREFLIGHTED:
        return info
    try:
        s = Slave(info, "check", instance_name=f"preflight-{info.identifier}")
    except FMULoadError:
        raise
    except Exception as e:   # fmpy: the library does not load, a function is missing  # noqa: BLE001
        raise FMULoadError(f"{info.path}: cannot load its binary: {e}") from None
    try:
        s.instantiate()
    except FMUCallError as e:
        log = "; ".join(list(s.logger.lines)[-3:])
        raise FMULoadError(f"{info.path}: {e.call} refused to make an instance"
                           + (f": {log}" if log else "")) from None
    finally:
        s.terminate_and_free()
    _PREFLIGHTED[key] = True
    return info


class Slave:
    """One instance of a co-simulation FMU, FMI 2.0 or 3.0 (``api``: :class:`Fmi2Api` or
    :class:`Fmi3Api`, from the modelDescription). Every call raises :class:`FMUCallError` on a
    status other than OK (fmpy's own wrappers let a warning pass silently).

    The instance can fly several times: :meth:`reset` (fmi2Reset / fmi3Reset) when it is
    healthy, else :meth:`free_instance` and :meth:`instantiate` again; :meth:`terminate_and_free`
    at the end. The stepping loop calls the raw functions ``f_*`` (status as int) itself:
    ``f_get_real(c, vrs, n, buf)``, ``f_set_real(c, vrs, n, buf)``, ``f_do_step(c, t, h, 1)``,
    named ``n_get_real``, ``n_set_real``, ``n_do_step`` in error messages."""

    model_exchange = False   # the instance's interface (MeSlave: Model Exchange)

    def __init__(self, info: FMUInfo, role: str, instance_name: str | None = None):
        self.info, self.role = info, role
        md = info.model_description
        api_class = Fmi3Api if md.fmiVersion == "3.0" else Fmi2Api
        self.logger = Logger(prefix=api_class.prefix)
        _COUNTER[0] += 1
        self.instance_name = instance_name or f"{role}-{_COUNTER[0]}"
        me = self.model_exchange
        ident = (md.modelExchange if me else md.coSimulation).modelIdentifier
        lib = fmi2_library_path(info.unzipdir, ident) if api_class is Fmi2Api else None
        check_binary(info, lib or library_path(info))
        fmu_class = api_class.model_class if me else api_class.slave_class
        self.fmu = fmu_class(guid=md.guid, unzipDirectory=info.unzipdir,
                                         modelIdentifier=ident, instanceName=self.instance_name,
                                         **({"libraryPath": lib} if lib else {}))
        extra = {"log_categories": [c.name for c in md.logCategories]} \
            if api_class is Fmi3Api else {}
        self.api = api_class(self.fmu, self.logger, self.instance_name, **extra)
        self.instantiated = False
        self.initialized = False
        self.failed = False     # a call returned Discard or worse: no fmi2Terminate at the end
        self.errored = False    # ... Error or Fatal: freed and made anew, not reset
        self.c = None
        # the raw functions (fmpy set their argtypes): status as int
        self.n_get_real, self.f_get_real, _ = self.api.getter("Real")
        self.n_set_real, self.f_set_real, _ = self.api.setter("Real")
        self.n_do_step, self.f_do_step = self.api.do_step_name, self.api.do_step

    @property
    def fmi_version(self) -> str:
        """"2.0" or "3.0"."""
        return self.api.version

    # ---- status handling --------------------------------------------------------------------
    def _check(self, call, detail, fn, *args):
        try:
            status = fn(*args)
        except FMICallException as e:
            status = e.status
        if status != 0:
            self.fail(call, status, detail)

    def _check_named(self, fn, *args):
        """A call of the api that returns (call name, detail, status)."""
        try:
            call, detail, status = fn(*args)
        except FMICallException as e:
            call, detail, status = e.function, "", e.status
        if status != 0:
            self.fail(call, status, detail)

    def fail(self, call, status, detail=""):
        """Raise :class:`FMUCallError` for a status other than OK (and mark the instance)."""
        if status >= 2 or status == TERMINATED:
            self.failed = True
        if status >= 3:
            self.errored = True
        raise FMUCallError(self.role, call, status, detail, status_name(status, self.api.prefix))

    # ---- life cycle -------------------------------------------------------------------------
    def instantiate(self):
        try:
            self.api.instantiate()
        except Exception as e:  # fmpy raises a bare Exception when instantiation returns NULL
            self.failed = True
            raise FMUCallError(self.role, self.api.instantiate_name, 3, f" ({e})",
                               status_name(3, self.api.prefix)) from None
        self.instantiated = True
        self.failed = self.errored = False
        self.c = self.fmu.component

    def reset(self) -> bool:
        """fmi2Reset / fmi3Reset for another flight; False (nothing done) when the instance must
        be made anew instead: there is none, a call returned Error or Fatal, or the reset
        fails."""
        if not self.instantiated or self.errored:
            return False
        if self.api.reset(self.c) != 0:
            self.failed = self.errored = True
            return False
        self.initialized = self.failed = False
        return True

    def setup_experiment(self, start_time: float, stop_time: float):
        """fmi2SetupExperiment; under FMI 3.0 the times wait for fmi3EnterInitializationMode."""
        self._check_named(self.api.setup_experiment, self.c, start_time, stop_time)

    def enter_initialization_mode(self):
        self._check_named(self.api.enter_initialization_mode, self.c)

    def exit_initialization_mode(self):
        self._check_named(self.api.exit_initialization_mode, self.c)
        self.initialized = True

    def set_start_values(self, values):
        """values: list of (ScalarVariable, python value), set batched per set function, Real
        first, then Integer, Enumeration (FMI 2.0: with the Integers) and Boolean."""
        groups = {}   # call name -> (f, C element type, [(variable, value)])
        for kind in ("Real", "Integer", "Enumeration", "Boolean"):
            for v, x in values:
                if value_kind(v) == kind:
                    x = float(x) if kind == "Real" else bool(x) if kind == "Boolean" else int(x)
                    call, fn, ctype = self.api.setter(kind)
                    groups.setdefault(call, (fn, ctype, []))[2].append((v, x))
        for call, (fn, ctype, items) in groups.items():
            n = len(items)
            names = ", ".join(v.name for v, _ in items)
            self._check(call, f"({names})", fn, self.c, vr_array([v.valueReference for v, _ in items]),
                        n, (ctype * n)(*[x for _, x in items]))

    def free_instance(self):
        """Best effort: terminate when the instance is healthy, then free it."""
        if self.instantiated:
            if self.initialized and not self.failed:
                try:
                    self.api.terminate(self.c)
                except Exception:
                    pass
            try:
                self.api.free_instance(self.c)
            except Exception:
                pass
            self.instantiated = self.initialized = False
            self.c = None

    def terminate_and_free(self):
        """:meth:`free_instance`, then unload the FMU's library (the Slave is done)."""
        self.free_instance()
        self.api.forget()
        try:
            self.fmu.freeLibrary()
        except Exception:
            pass

    # ---- fast access (the stepping loop) ----------------------------------------------------
    def get_real_into(self, vrs, buf):
        self._check(self.n_get_real, "", self.f_get_real, self.c, vrs, len(vrs), buf)

    def set_real_from(self, vrs, buf):
        self._check(self.n_set_real, "", self.f_set_real, self.c, vrs, len(vrs), buf)

    def do_step(self, t: float, h: float):
        self._check(self.n_do_step, f"(currentCommunicationPoint={t!r}, communicationStepSize={h!r})",
                    self.f_do_step, self.c, t, h, 1)


DEFAULT_TOLERANCE = 1e-8   # the integrator's relative tolerance when a scenario gives none


def _close(a: float, b: float) -> bool:
    """Two times are the same instant (as fmpy's ME loop compares them)."""
    return abs(a - b) <= 1e-12 * max(1.0, abs(a), abs(b))


def _cvode_counters():
    """CVodeGetNumSteps and CVodeGetNumRhsEvals of the SUNDIALS library fmpy ships (its
    wrapper leaves them out)."""
    from fmpy.sundials.libraries import sundials_cvode
    fs = []
    for name in ("CVodeGetNumSteps", "CVodeGetNumRhsEvals"):
        fn = getattr(sundials_cvode, name)
        fn.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_long)]
        fn.restype = ctypes.c_int
        fs.append(fn)
    return fs


def _cvode_set_stop_time():
    """CVodeSetStopTime of the SUNDIALS library fmpy ships (its wrapper leaves it out)."""
    from fmpy.sundials.libraries import sundials_cvode
    from fmpy.sundials.sundials_types import sunrealtype
    fn = sundials_cvode.CVodeSetStopTime
    fn.argtypes = [ctypes.c_void_p, sunrealtype]
    fn.restype = ctypes.c_int
    return fn


class _Held:
    """The solver's input hook: the inputs are held over each communication step."""

    def apply(self, *args, **kwargs):
        pass


class MeSlave(Slave):
    """One Model Exchange instance of an FMU (FMI 2.0 ``FMU2Model`` or 3.0 ``FMU3Model``)
    behind the step interface of :class:`Slave`: the loop calls ``f_do_step(c, t, h, 1)``,
    ``f_get_real`` and ``f_set_real`` as for a co-simulation slave, and does not know
    (docs/scenario-format.md "Model Exchange").

    ``f_do_step`` integrates the FMU over ``[t, t + h]`` with fmpy's CVode wrapper
    (``fmpy.sundials.CVodeSolver``: BDF, relative tolerance ``tolerance``, absolute tolerance
    ``tolerance`` x the FMU's nominals, root finding on the event indicators), following the
    event handling of fmpy's own ME loop (``fmpy.simulation.simulateME``): integration ends
    at time events (``nextEventTime``) and at located state events, ``CompletedIntegratorStep``
    after each solver call, then event mode, ``NewDiscreteStates`` / ``UpdateDiscreteStates``
    until no new, continuous-time mode and a solver reset. ``f_set_real`` in continuous-time
    mode (the inputs set at a communication point) is an external event: event mode first,
    the event iteration at the next step. ``terminateSimulation`` ends the flight (status
    :data:`TERMINATED`)."""

    model_exchange = True
    _set_stop = None   # CVodeSetStopTime, loaded with the first solver

    def __init__(self, info: FMUInfo, role: str, instance_name: str | None = None):
        super().__init__(info, role, instance_name)
        md = info.model_description
        self.tolerance = DEFAULT_TOLERANCE
        self.nx = md.numberOfContinuousStates
        self.nz = md.numberOfEventIndicators
        self.needs_completed = bool(md.modelExchange.needsCompletedIntegratorStep)
        self.is3 = self.api.version == "3.0"
        self.mode = "setup"
        self.time = 0.0
        self.next_event = None
        self.solver = None
        self.stats = {}
        raw_set = self.f_set_real
        fmu = self.fmu

        def set_real(c, vrs, n, buf):
            if self.mode == "continuous":
                # a continuous input changes at a sample instant: an external event
                try:
                    fmu.enterEventMode()
                except FMICallException as e:
                    return e.status
                self.mode = "event"
                self.stats["input_events"] += 1
            return raw_set(c, vrs, n, buf)
        self.f_set_real = set_real
        self.f_do_step = self._do_step

    def _reset_stats(self):
        self.stats = dict(steps=0, evaluations=0, calls=0, input_events=0, time_events=0,
                          state_events=0, step_events=0)

    def _tally(self):
        """Add the solver's counters since its last (re)initialization to the stats."""
        if self.solver is None:
            return
        if not hasattr(MeSlave, "_counters"):
            MeSlave._counters = _cvode_counters()
        n = ctypes.c_long()
        for key, fn in zip(("steps", "evaluations"), MeSlave._counters):
            if fn(self.solver.cvode_mem, ctypes.byref(n)) == 0:
                self.stats[key] += n.value

    def me_stats(self) -> dict:
        """What the integration of this flight did: CVode's steps and derivative
        evaluations, solver calls, and the events by kind."""
        saved = dict(self.stats)
        self._tally()
        out, self.stats = self.stats, saved
        return out

    def reset(self) -> bool:
        self.solver = None
        self.mode = "setup"
        return super().reset()

    def free_instance(self):
        self.solver = None
        super().free_instance()

    def setup_experiment(self, start_time: float, stop_time: float):
        self.time, self.next_event, self.mode = start_time, None, "setup"
        self._reset_stats()
        super().setup_experiment(start_time, stop_time)

    def exit_initialization_mode(self):
        super().exit_initialization_mode()
        # the FMU is in event mode: the initial event iteration, continuous time, the solver
        self.mode = "event"
        st = self._event_iteration()
        if st:
            self.fail(self.api.prefix + ("UpdateDiscreteStates" if self.is3
                                         else "NewDiscreteStates"), st)
        from fmpy.sundials import CVodeSolver
        if MeSlave._set_stop is None:
            MeSlave._set_stop = _cvode_set_stop_time()
        f = self.fmu
        self.solver = CVodeSolver(
            nx=self.nx, nz=self.nz, get_x=f.getContinuousStates, set_x=f.setContinuousStates,
            get_dx=f.getContinuousStateDerivatives if self.is3 else f.getDerivatives,
            get_z=f.getEventIndicators, get_nominals=f.getNominalsOfContinuousStates,
            set_time=f.setTime, input=_Held(), startTime=self.time,
            relativeTolerance=self.tolerance)

    def _event_iteration(self) -> int:
        """In event mode: NewDiscreteStates / UpdateDiscreteStates until no new, then
        continuous-time mode; the status (TERMINATED for terminateSimulation)."""
        f = self.fmu
        try:
            need, terminate = True, False
            while need and not terminate:
                r = f.updateDiscreteStates() if self.is3 else f.newDiscreteStates()
                need, terminate = r[0], r[1]
                self.next_event = r[5] if r[4] else None
            if terminate:
                self.mode = "terminated"
                return TERMINATED
            f.enterContinuousTimeMode()
        except FMICallException as e:
            return e.status
        self.mode = "continuous"
        return 0

    def _do_step(self, c, t, h, _no_set_prior):
        """Integrate over [t, t + h] (the raw step of the loop: a status as int)."""
        if self.mode == "terminated":
            return TERMINATED
        f, solver = self.fmu, self.solver
        set_stop = MeSlave._set_stop
        try:
            if self.mode == "event":
                st = self._event_iteration()
                if st:
                    return st
                self._tally()
                solver.reset(self.time)
            t_end = t + h
            time = max(self.time, t)
            while time < t_end and not _close(time, t_end):
                t_next = t_end
                te = self.next_event
                if te is not None and t_next > te and not _close(t_next, te):
                    t_next = te
                time_event = te is not None and _close(t_next, te)
                # CVode does not step past the interval's end (fmpy's own loop lets it overshoot
                # and interpolate back): past it the held inputs are the next interval's, and
                # an FMU whose derivatives change at a time event would be evaluated after it
                set_stop(solver.cvode_mem, t_next)
                _, roots, time = solver.step(time, t_next)
                state_event = bool(roots.any())   # (not CVode's return at the stop time)
                self.stats["calls"] += 1
                f.setTime(time)
                step_event = False
                if self.needs_completed:
                    step_event, terminate = f.completedIntegratorStep()
                    if terminate:
                        self.mode = "terminated"
                        return TERMINATED
                time_event = time_event and _close(time, t_next)
                if time_event or state_event or step_event:
                    self.stats["time_events"] += time_event
                    self.stats["state_events"] += bool(state_event)
                    self.stats["step_events"] += bool(step_event)
                    f.enterEventMode()
                    self.mode = "event"
                    st = self._event_iteration()
                    if st:
                        return st
                    self._tally()
                    solver.reset(time)
            self.time = time
            return 0
        except FMICallException as e:
            return e.status
        except RuntimeError:   # CVode failed (its message is in solver.error_info)
            return 3
