"""Plain ctypes bindings of the FMI 3.0 C API for the ABI suite (stdlib only, like fmi2.py).

``extract`` unzips ``dist/fmi3/<id>.fmu`` (and, for the cross-version cases, reads the FMI 2.0
GUID from ``dist/<id>.fmu``); ``Fmu`` loads ``binaries/x86_64-linux/<id>.so`` with
``ctypes.CDLL`` and declares every fmi3 entry point (and the fmi2 ones the same binary
exports); ``Inst`` is one co-simulation instance with a recording ``logMessage`` (FMI 3.0
messages are plain text, not format strings). ``Inst`` has the method names of
``fmi2.Inst`` (setup/enter/exit/init/step/set/get/get_reals/...), so version-independent
tools (threads.py) drive either.
"""

from __future__ import annotations

import ctypes as C
import os
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import fmi2  # the FMI 2.0 side of the same binaries (cross-version cases), shared helpers

ROOT = fmi2.ROOT
DIST3 = ROOT / "dist" / "fmi3"
FMU_IDS = fmi2.FMU_IDS
PLATFORM = "x86_64-linux"

OK, WARNING, DISCARD, ERROR, FATAL = range(5)
STATUS_NAMES = ["fmi3OK", "fmi3Warning", "fmi3Discard", "fmi3Error", "fmi3Fatal"]

inst_t = C.c_void_p
state_t = C.c_void_p
vr_t = C.c_uint32
bool_t = C.c_uint8          # fmi3Boolean: C99 bool, one byte
status_t = C.c_int
str_t = C.c_char_p
size_t = C.c_size_t
f64 = C.c_double
P = C.c_void_p              # any pointer argument (arrays, output pointers)

# fmi3LogMessageCallback(instanceEnvironment, status, category, message)
LOGGER_T = C.CFUNCTYPE(None, C.c_void_p, C.c_int, C.c_char_p, C.c_char_p)

_VR_ARRAY = [inst_t, P, size_t, P, size_t]            # Get/Set<Type>(inst, vr[], nvr, v[], nv)
SIGNATURES = {
    "fmi3GetVersion": (C.c_char_p, []),
    "fmi3SetDebugLogging": (status_t, [inst_t, bool_t, size_t, P]),
    "fmi3InstantiateModelExchange": (inst_t, [str_t, str_t, str_t, bool_t, bool_t, P, P]),
    "fmi3InstantiateCoSimulation": (inst_t, [str_t, str_t, str_t, bool_t, bool_t, bool_t, bool_t,
                                             P, size_t, P, P, P]),
    "fmi3InstantiateScheduledExecution": (inst_t, [str_t, str_t, str_t, bool_t, bool_t, P, P,
                                                   P, P, P]),
    "fmi3FreeInstance": (None, [inst_t]),
    "fmi3EnterInitializationMode": (status_t, [inst_t, bool_t, f64, f64, bool_t, f64]),
    "fmi3ExitInitializationMode": (status_t, [inst_t]),
    "fmi3EnterEventMode": (status_t, [inst_t]),
    "fmi3Terminate": (status_t, [inst_t]),
    "fmi3Reset": (status_t, [inst_t]),
    **{f"fmi3{gs}{t}": (status_t, _VR_ARRAY)
       for gs in ("Get", "Set")
       for t in ("Float32", "Float64", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32",
                 "Int64", "UInt64", "Boolean", "String")},
    "fmi3GetBinary": (status_t, [inst_t, P, size_t, P, P, size_t]),
    "fmi3SetBinary": (status_t, [inst_t, P, size_t, P, P, size_t]),
    "fmi3GetClock": (status_t, [inst_t, P, size_t, P]),
    "fmi3SetClock": (status_t, [inst_t, P, size_t, P]),
    "fmi3GetNumberOfVariableDependencies": (status_t, [inst_t, vr_t, P]),
    "fmi3GetVariableDependencies": (status_t, [inst_t, vr_t, P, P, P, P, size_t]),
    "fmi3GetFMUState": (status_t, [inst_t, P]),
    "fmi3SetFMUState": (status_t, [inst_t, state_t]),
    "fmi3FreeFMUState": (status_t, [inst_t, P]),
    "fmi3SerializedFMUStateSize": (status_t, [inst_t, state_t, P]),
    "fmi3SerializeFMUState": (status_t, [inst_t, state_t, P, size_t]),
    "fmi3DeserializeFMUState": (status_t, [inst_t, P, size_t, P]),
    "fmi3GetDirectionalDerivative": (status_t, [inst_t, P, size_t, P, size_t, P, size_t, P,
                                                size_t]),
    "fmi3GetAdjointDerivative": (status_t, [inst_t, P, size_t, P, size_t, P, size_t, P, size_t]),
    "fmi3EnterConfigurationMode": (status_t, [inst_t]),
    "fmi3ExitConfigurationMode": (status_t, [inst_t]),
    "fmi3GetIntervalDecimal": (status_t, [inst_t, P, size_t, P, P]),
    "fmi3GetIntervalFraction": (status_t, [inst_t, P, size_t, P, P, P]),
    "fmi3GetShiftDecimal": (status_t, [inst_t, P, size_t, P]),
    "fmi3GetShiftFraction": (status_t, [inst_t, P, size_t, P, P]),
    "fmi3SetIntervalDecimal": (status_t, [inst_t, P, size_t, P]),
    "fmi3SetIntervalFraction": (status_t, [inst_t, P, size_t, P, P]),
    "fmi3SetShiftDecimal": (status_t, [inst_t, P, size_t, P]),
    "fmi3SetShiftFraction": (status_t, [inst_t, P, size_t, P, P]),
    "fmi3EvaluateDiscreteStates": (status_t, [inst_t]),
    "fmi3UpdateDiscreteStates": (status_t, [inst_t, P, P, P, P, P, P]),
    "fmi3EnterContinuousTimeMode": (status_t, [inst_t]),
    "fmi3CompletedIntegratorStep": (status_t, [inst_t, bool_t, P, P]),
    "fmi3SetTime": (status_t, [inst_t, f64]),
    "fmi3SetContinuousStates": (status_t, [inst_t, P, size_t]),
    "fmi3GetContinuousStateDerivatives": (status_t, [inst_t, P, size_t]),
    "fmi3GetEventIndicators": (status_t, [inst_t, P, size_t]),
    "fmi3GetContinuousStates": (status_t, [inst_t, P, size_t]),
    "fmi3GetNominalsOfContinuousStates": (status_t, [inst_t, P, size_t]),
    "fmi3GetNumberOfEventIndicators": (status_t, [inst_t, P]),
    "fmi3GetNumberOfContinuousStates": (status_t, [inst_t, P]),
    "fmi3EnterStepMode": (status_t, [inst_t]),
    "fmi3GetOutputDerivatives": (status_t, [inst_t, P, size_t, P, P, size_t]),
    "fmi3DoStep": (status_t, [inst_t, f64, f64, bool_t, P, P, P, P]),
    "fmi3ActivateModelPartition": (status_t, [inst_t, vr_t, f64]),
}
ALL_FUNCTIONS = list(SIGNATURES)
# the C type of one value of each Get/Set<Type>
CTYPES = {"Float32": C.c_float, "Float64": C.c_double, "Int8": C.c_int8, "UInt8": C.c_uint8,
          "Int16": C.c_int16, "UInt16": C.c_uint16, "Int32": C.c_int32, "UInt32": C.c_uint32,
          "Int64": C.c_int64, "UInt64": C.c_uint64, "Boolean": C.c_uint8, "String": C.c_char_p,
          "Binary": C.c_void_p, "Clock": C.c_uint8}
# the types the models have variables of (Float64 also holds `time`); all others have none
TYPED = ("Float64", "Int32", "Int64", "Boolean")
NO_VARIABLE_TYPES = ("Float32", "Int8", "UInt8", "Int16", "UInt16", "UInt32", "UInt64",
                     "String", "Binary", "Clock")


def extract(dest: str | None = None) -> str:
    """Unzip the FMI 3.0 FMUs into ``dest`` (a new temp dir by default); returns it."""
    dest = dest or tempfile.mkdtemp(prefix="abi_suite3-")
    for fid in FMU_IDS:
        fmu = DIST3 / f"{fid}.fmu"
        if not fmu.is_file():
            raise FileNotFoundError(f"{fmu} is missing: run scripts/build_fmus.sh first")
        with zipfile.ZipFile(fmu) as z:
            z.extractall(os.path.join(dest, fid))
    return dest


def fmu_root() -> str:
    """The folder the FMI 3.0 FMUs were unzipped to (ABI_SUITE_FMUS3, set by the driver)."""
    d = os.environ.get("ABI_SUITE_FMUS3")
    if not d:
        import atexit
        import shutil
        d = extract()
        os.environ["ABI_SUITE_FMUS3"] = d
        atexit.register(shutil.rmtree, d, True)
    return d


def fmi2_guid(fid: str) -> str | None:
    """The FMI 2.0 GUID of the same model (dist/<id>.fmu), for the cross-version cases."""
    p = fmi2.DIST / f"{fid}.fmu"
    if not p.is_file():
        return None
    with zipfile.ZipFile(p) as z:
        return ET.fromstring(z.read("modelDescription.xml")).get("guid")


@dataclass
class Var:
    name: str
    vr: int
    type: str           # Float64, Int32, Enumeration, Boolean
    causality: str
    variability: str
    start: str | None
    min: float | None
    max: float | None


@dataclass
class Description:
    token: str
    variables: list[Var]
    by_name: dict[str, Var] = field(default_factory=dict)

    def of(self, causality=None, type=None, variability=None):
        return [v for v in self.variables
                if (causality is None or v.causality == causality)
                and (type is None or v.type == type)
                and (variability is None or v.variability == variability)]


def read_description(path: str) -> Description:
    root = ET.parse(path).getroot()
    out = []
    for sv in root.find("ModelVariables"):
        mn, mx = sv.get("min"), sv.get("max")
        var = "continuous" if sv.tag == "Float64" else "discrete"
        out.append(Var(sv.get("name"), int(sv.get("valueReference")), sv.tag,
                       sv.get("causality", "local"), sv.get("variability", var),
                       sv.get("start"), float(mn) if mn else None, float(mx) if mx else None))
    d = Description(root.get("instantiationToken"), out)
    d.by_name = {v.name: v for v in out}
    cs = root.find("CoSimulation")
    d.max_output_derivative_order = int(cs.get("maxOutputDerivativeOrder", "0"))
    d.provides_directional_derivatives = cs.get("providesDirectionalDerivatives") == "true"
    d.has_model_exchange = root.find("ModelExchange") is not None
    return d


_LIBS: dict[str, "Fmu"] = {}


class Fmu:
    """One loaded FMI 3.0 FMU binary and its model description."""

    def __init__(self, fid: str, root: str | None = None):
        root = root or fmu_root()
        self.id = fid
        self.dir = os.path.join(root, fid)
        self.so_path = os.path.join(self.dir, "binaries", PLATFORM, f"{fid}.so")
        self.lib = C.CDLL(self.so_path)
        self.md = read_description(os.path.join(self.dir, "modelDescription.xml"))
        self.token = self.md.token
        self.resource_path = os.path.join(self.dir, "resources") + os.sep
        # `time`: Float64 at value reference = number of model variables (read-only)
        self.time_vr = self.md.by_name["time"].vr
        for name, (res, args) in SIGNATURES.items():
            f = getattr(self.lib, name)
            f.restype = res
            f.argtypes = args
        # the FMI 2.0 face of the same binary (cross-version cases)
        for name, (res, args) in fmi2.SIGNATURES.items():
            f = getattr(self.lib, name)
            f.restype = res
            f.argtypes = args

    def fn(self, name):
        return getattr(self.lib, name)

    @classmethod
    def get(cls, fid: str) -> "Fmu":
        if fid not in _LIBS:
            _LIBS[fid] = cls(fid)
        return _LIBS[fid]


def plant() -> Fmu:
    return Fmu.get("QuadrotorPlant")


def controller() -> Fmu:
    return Fmu.get("QuadrotorController")


def wind() -> Fmu:
    return Fmu.get("QuadrotorWind")


def other(fmu: Fmu) -> Fmu:
    """Another FMU than ``fmu``: the plant's is the controller, the controller's and the
    wind's is the plant."""
    return controller() if fmu.id == "QuadrotorPlant" else plant()


Msg = fmi2.Msg


class Inst:
    """An FMI 3.0 co-simulation instance driven through the raw C API.

    Every call goes through ``call``: it records the status and checks that a call answered
    with fmi3Error delivered at least one log line with status fmi3Error, category
    logStatusError, naming the function (while that category is on).

    ``logging_on``: None (default) instantiates with loggingOn = true and then keeps only the
    categories logStatusWarning, logStatusDiscard and logStatusError on, as a master that
    wants to hear about problems must under FMI 3.0 (with loggingOn = false the FMU never calls
    logMessage, 2.3.1), again after each fmi3Reset; False / True: loggingOn as given.
    """

    STATUS_CATEGORIES = (b"logStatusWarning", b"logStatusDiscard", b"logStatusError")

    error_log_violations: list[str] = []
    live: list["Inst"] = []

    def __init__(self, fmu: Fmu, name: str | None = "abi3", logging_on: bool | None = None,
                 token: str | None = None, resource: str | None = "default",
                 event_mode: bool = False, early_return: bool = False,
                 required: list[int] | None = None, n_required: int | None = None,
                 logger: bool = True, instantiate: bool = True):
        self.fmu = fmu
        self.messages: list[Msg] = []
        self.t = 0.0
        self.freed = False
        self.has_logger = logger
        self.logging_on = logging_on
        self.reset_categories(narrow=False)

        def log(_env, status, category, message):
            dec = (lambda b: b.decode("utf-8", "replace") if b else "")
            self.messages.append(Msg(name or "", status, dec(category), dec(message)))

        self._logger = LOGGER_T(log)
        self.c = None
        Inst.live.append(self)
        if instantiate:
            res = fmu.resource_path if resource == "default" else resource
            req = (vr_t * max(1, len(required or [])))(*(required or []))
            n_req = len(required or []) if n_required is None else n_required
            self.c = fmu.fn("fmi3InstantiateCoSimulation")(
                name.encode() if name is not None else None,
                (token if token is not None else fmu.token).encode(),
                res.encode() if res is not None else None,
                0, 0 if logging_on is False else 1, 1 if event_mode else 0,
                1 if early_return else 0,
                C.cast(req, P) if required is not None else None, n_req, None,
                C.cast(self._logger, P) if logger else None, None)
            if self.c:
                self.reset_categories()

    def reset_categories(self, narrow=True):
        """The categories of the instantiation (also after fmi3Reset), narrowed to the status
        ones for ``logging_on = None`` (``narrow``: make the calls that do it)."""
        on = self.logging_on is not False
        self.cats = {"logStatusError": on, "logAll": on}
        if self.logging_on is None and narrow and self.has_logger:
            f = self.fmu.fn("fmi3SetDebugLogging")
            cats = (C.c_char_p * 3)(*self.STATUS_CATEGORIES)
            assert f(self.c, 0, 0, None) == OK and f(self.c, 1, 3, cats) == OK
            self.cats["logAll"] = False

    # ------------------------------------------------------------------ generic call
    def call(self, fname: str, *args, check_log: bool = True):
        n0 = len(self.messages)
        st = self.fmu.fn(fname)(self.c, *args)
        if st == OK:
            fmi2.track_categories(self, fname, args)
        logs_errors = self.cats["logStatusError"] or self.cats["logAll"]
        if st == ERROR and check_log and self.c and self.has_logger and logs_errors:
            new = self.messages[n0:]
            if not any(m.status == ERROR and m.category == "logStatusError" and fname in m.message
                       for m in new):
                v = (f"{self.fmu.id}.{fname} returned fmi3Error without a log line "
                     f"(status fmi3Error, category logStatusError) naming it; got "
                     f"{[(m.status, m.category, m.message) for m in new]}")
                Inst.error_log_violations.append(v)
        return st

    def errors_since(self, n0: int) -> list[str]:
        return [m.message for m in self.messages[n0:] if m.status == ERROR]

    # ------------------------------------------------------------------ life cycle
    def enter_with(self, start=0.0, stop=None, tol=None):
        self.t = start
        return self.call("fmi3EnterInitializationMode", 1 if tol is not None else 0,
                         tol if tol is not None else 0.0, start,
                         1 if stop is not None else 0, stop if stop is not None else 0.0)

    # the method names of fmi2.Inst: setup() only records the experiment, enter() enters
    def setup(self, start=0.0, stop=None, tol=None):
        self._exp = (start, stop, tol)
        return OK

    def enter(self):
        return self.enter_with(*getattr(self, "_exp", (0.0, None, None)))

    def exit(self):
        return self.call("fmi3ExitInitializationMode")

    def init(self, **params):
        assert self.enter_with() == OK
        for k, v in params.items():
            assert self.set(k, v) == OK, (k, v, self.messages[-3:])
        return self.exit()

    def do_step(self, t, h, no_prior=False, null=None):
        """fmi3DoStep; returns (status, eventHandlingNeeded, terminateSimulation,
        earlyReturn, lastSuccessfulTime); ``null`` names an output argument passed as NULL."""
        outs = [bool_t(7), bool_t(7), bool_t(7), f64(-12345.0)]
        names = ["eventHandlingNeeded", "terminateSimulation", "earlyReturn",
                 "lastSuccessfulTime"]
        ptrs = [None if null == n else C.byref(o) for n, o in zip(names, outs)]
        st = self.call("fmi3DoStep", t, h, 1 if no_prior else 0, *ptrs)
        return (st, outs[0].value, outs[1].value, outs[2].value, outs[3].value)

    def step(self, h=0.01, t=None):
        t0 = self.t if t is None else t
        st = self.do_step(t0, h)[0]
        if st == OK:
            self.t = t0 + h
        return st

    def terminate(self):
        return self.call("fmi3Terminate")

    def reset(self):
        self.t = 0.0
        return self.call("fmi3Reset")

    def free(self):
        if not self.freed and self.c:
            self.fmu.fn("fmi3FreeInstance")(self.c)
        self.freed = True

    @classmethod
    def free_all(cls):
        for i in cls.live:
            i.free()
        cls.live.clear()

    # ------------------------------------------------------------------ values
    def _vr(self, names):
        return [self.fmu.md.by_name[n].vr if isinstance(n, str) else n for n in names]

    def get_typed(self, ty, names, n_values=None):
        vrs = self._vr(names)
        a = (vr_t * max(1, len(vrs)))(*vrs)
        nv = len(vrs) if n_values is None else n_values
        out = (CTYPES[ty] * max(1, nv, len(vrs)))()
        st = self.call(f"fmi3Get{ty}", a, len(vrs), out, nv)
        return st, list(out)[:len(vrs)]

    def set_typed(self, ty, names, values, n_values=None):
        vrs = self._vr(names)
        a = (vr_t * max(1, len(vrs)))(*vrs)
        nv = len(values) if n_values is None else n_values
        v = (CTYPES[ty] * max(1, len(values)))(*values)
        return self.call(f"fmi3Set{ty}", a, len(vrs), v, nv)

    def get_reals(self, names):
        return self.get_typed("Float64", names)

    def set_reals(self, names, values):
        return self.set_typed("Float64", names, values)

    def type_of(self, name):
        t = self.fmu.md.by_name[name].type
        return {"Enumeration": "Int64"}.get(t, t)

    def set(self, name, value):
        ty = self.type_of(name)
        if ty == "Float64":
            return self.set_reals([name], [value])
        if ty == "Boolean":
            return self.set_typed(ty, [name], [1 if value else 0])
        return self.set_typed(ty, [name], [int(value)])

    def get(self, name):
        st, v = self.get_typed(self.type_of(name), [name])
        return st, v[0]

    def outputs(self):
        names = [v.name for v in self.fmu.md.of(causality="output", type="Float64")]
        return self.get_reals(names)

    def time(self):
        st, v = self.get_reals([self.fmu.time_vr])
        return st, v[0]

    # ------------------------------------------------------------------ FMU state
    def get_state(self, into=None):
        s = C.c_void_p(into) if into else C.c_void_p()
        st = self.call("fmi3GetFMUState", C.byref(s))
        return st, s.value

    def set_state(self, s):
        return self.call("fmi3SetFMUState", s)

    def free_state(self, s):
        p = C.c_void_p(s)
        st = self.call("fmi3FreeFMUState", C.byref(p))
        return st, p.value

    def serialize(self, s):
        size = C.c_size_t()
        st = self.call("fmi3SerializedFMUStateSize", s, C.byref(size))
        if st != OK:
            return st, None
        buf = (C.c_ubyte * size.value)()
        st = self.call("fmi3SerializeFMUState", s, buf, size.value)
        return st, bytes(buf)

    def deserialize(self, data: bytes, into=None):
        buf = (C.c_ubyte * max(len(data), 1)).from_buffer_copy(data + b"\0")
        s = C.c_void_p(into) if into else C.c_void_p()
        st = self.call("fmi3DeserializeFMUState", buf, len(data), C.byref(s))
        return st, s.value

    # ------------------------------------------------------------------ state probe
    def probe(self, calls):
        """As fmi2.Inst.probe, with fmi3GetFMUState / fmi3SetFMUState / fmi3FreeFMUState."""
        s = C.c_void_p()
        assert self.fmu.fn("fmi3GetFMUState")(self.c, C.byref(s)) == OK, "probe: no FMU state"
        out = []
        for f in calls:
            out.append(f())
            assert self.fmu.fn("fmi3SetFMUState")(self.c, s) == OK, "probe: state not restored"
        assert self.fmu.fn("fmi3FreeFMUState")(self.c, C.byref(s)) == OK
        return out

    def phase(self) -> str:
        """Which state the instance is in, from three calls that change nothing:
        fmi3GetString(nvr = 0) (every state but Instantiated; not fmi3GetFloat64, which in
        initialization mode recomputes the outputs), fmi3SetFloat64(nvr = 0) (Instantiated,
        InitializationMode, StepComplete) and fmi3DoStep(h = -1): refused in every state;
        in StepComplete for its step size, elsewhere "not allowed in state <state>" (FMI 3.0
        has no status query that would tell StepFailed, Terminated and Error apart)."""
        if not self.has_logger:
            return "unknown(no logger)"
        vr = (vr_t * 1)()
        n0 = []

        def step():
            n0.append(len(self.messages))
            return self.do_step(0.0, -1.0)[0]
        # each probe undone: every fmi3Error enters Terminated (fmi2.Inst.probe); the step's
        # message is needed, so logStatusError is on for the probe
        quiet = not (self.cats["logStatusError"] or self.cats["logAll"])
        log = self.fmu.fn("fmi3SetDebugLogging")
        err = (C.c_char_p * 1)(b"logStatusError")
        if quiet:
            assert log(self.c, 1, 1, err) == OK
        g, s, d = self.probe([lambda: self.call("fmi3GetString", vr, 0, (C.c_char_p * 1)(), 0),
                              lambda: self.call("fmi3SetFloat64", vr, 0, (f64 * 1)(), 0),
                              step])
        if quiet:
            assert log(self.c, 0, 1, err) == OK
        msg = " ".join(self.errors_since(n0[0]))
        named = None
        if d == ERROR and "fmi3DoStep: not allowed in state " in msg:
            named = msg.split("not allowed in state ")[1].split()[0].rstrip(":;,.")
        elif d == ERROR and "communicationStepSize = -1 must be > 0" in msg:
            named = "StepComplete"
        key = (g == OK, s == OK, named)
        want = {"Instantiated": (False, True), "InitializationMode": (True, True),
                "StepComplete": (True, True), "StepFailed": (True, False),
                "Terminated": (True, False), "Error": (True, False)}
        if named in want and want[named] == key[:2]:
            return named
        return f"unknown{key}"


# ---------------------------------------------------------------------- serialized states
split_state = fmi2.split_state
with_crc = fmi2.with_crc
forge_payload = fmi2.forge_payload


def fmi2_instantiate(fmu: Fmu, messages: list):
    """A live FMI 2.0 instance of the same binary (its fmi2 face), with a logger appending to
    ``messages``; returns (component, keep-alive objects)."""
    guid = fmi2_guid(fmu.id)
    if guid is None:
        raise FileNotFoundError(f"dist/{fmu.id}.fmu is missing (the FMI 2.0 GUID)")

    def log(_env, instance, status, category, message):
        messages.append(Msg("fmi2", status, (category or b"").decode(),
                            (message or b"").decode("utf-8", "replace")))

    cb = fmi2.Callbacks()
    lg = fmi2.LOGGER_T(log)
    cb.logger = lg
    c = fmu.fn("fmi2Instantiate")(b"fmi2-face", fmi2.CS, guid.encode(),
                                  Path(fmu.dir, "resources").as_uri().encode(),
                                  C.byref(cb), 0, 0)
    return c, (cb, lg)
