"""Plain ctypes bindings of the FMI 2.0 C API for the ABI suite (stdlib only: no fmpy, so a
case process starts in a few tens of milliseconds).

An FMU is unzipped once (``extract``); ``Fmu`` loads ``binaries/linux64/<id>.so`` with
``ctypes.CDLL`` and declares the 34 entry points; ``Inst`` is one instance with a recording
logger (a ``CFUNCTYPE`` with the five fixed arguments of ``fmi2CallbackLogger``: the FMUs pass
the message as the format argument with '%' escaped and no variadic arguments).
"""

from __future__ import annotations

import ctypes as C
import os
import struct
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"
FMU_IDS = ("QuadrotorPlant", "QuadrotorController", "QuadrotorWind")

OK, WARNING, DISCARD, ERROR, FATAL, PENDING = range(6)
STATUS_NAMES = ["fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal", "fmi2Pending"]
ME, CS = 0, 1
DO_STEP_STATUS, PENDING_STATUS, LAST_SUCCESSFUL_TIME, TERMINATED_KIND = range(4)

comp_t = C.c_void_p
state_t = C.c_void_p
vr_t = C.c_uint
real_t = C.c_double
int_t = C.c_int
bool_t = C.c_int
str_t = C.c_char_p
status_t = C.c_int

# fmi2CallbackLogger with the five fixed arguments (the variadic part is never used).
LOGGER_T = C.CFUNCTYPE(None, C.c_void_p, C.c_char_p, C.c_int, C.c_char_p, C.c_char_p)
ALLOC_T = C.CFUNCTYPE(C.c_void_p, C.c_size_t, C.c_size_t)
FREE_T = C.CFUNCTYPE(None, C.c_void_p)
STEP_FINISHED_T = C.CFUNCTYPE(None, C.c_void_p, C.c_int)


class Callbacks(C.Structure):
    _fields_ = [
        ("logger", LOGGER_T),
        ("allocateMemory", ALLOC_T),
        ("freeMemory", FREE_T),
        ("stepFinished", STEP_FINISHED_T),
        ("componentEnvironment", C.c_void_p),
    ]


P = C.POINTER
SIGNATURES = {
    "fmi2GetTypesPlatform": (C.c_char_p, []),
    "fmi2GetVersion": (C.c_char_p, []),
    "fmi2SetDebugLogging": (status_t, [comp_t, bool_t, C.c_size_t, C.c_void_p]),
    "fmi2Instantiate": (comp_t, [str_t, C.c_int, str_t, str_t, C.c_void_p, bool_t, bool_t]),
    "fmi2FreeInstance": (None, [comp_t]),
    "fmi2SetupExperiment": (status_t, [comp_t, bool_t, real_t, real_t, bool_t, real_t]),
    "fmi2EnterInitializationMode": (status_t, [comp_t]),
    "fmi2ExitInitializationMode": (status_t, [comp_t]),
    "fmi2Terminate": (status_t, [comp_t]),
    "fmi2Reset": (status_t, [comp_t]),
    "fmi2GetReal": (status_t, [comp_t, C.c_void_p, C.c_size_t, C.c_void_p]),
    "fmi2GetInteger": (status_t, [comp_t, C.c_void_p, C.c_size_t, C.c_void_p]),
    "fmi2GetBoolean": (status_t, [comp_t, C.c_void_p, C.c_size_t, C.c_void_p]),
    "fmi2GetString": (status_t, [comp_t, C.c_void_p, C.c_size_t, C.c_void_p]),
    "fmi2SetReal": (status_t, [comp_t, C.c_void_p, C.c_size_t, C.c_void_p]),
    "fmi2SetInteger": (status_t, [comp_t, C.c_void_p, C.c_size_t, C.c_void_p]),
    "fmi2SetBoolean": (status_t, [comp_t, C.c_void_p, C.c_size_t, C.c_void_p]),
    "fmi2SetString": (status_t, [comp_t, C.c_void_p, C.c_size_t, C.c_void_p]),
    "fmi2GetFMUstate": (status_t, [comp_t, C.c_void_p]),
    "fmi2SetFMUstate": (status_t, [comp_t, state_t]),
    "fmi2FreeFMUstate": (status_t, [comp_t, C.c_void_p]),
    "fmi2SerializedFMUstateSize": (status_t, [comp_t, state_t, C.c_void_p]),
    "fmi2SerializeFMUstate": (status_t, [comp_t, state_t, C.c_void_p, C.c_size_t]),
    "fmi2DeSerializeFMUstate": (status_t, [comp_t, C.c_void_p, C.c_size_t, C.c_void_p]),
    "fmi2GetDirectionalDerivative": (status_t, [comp_t, C.c_void_p, C.c_size_t, C.c_void_p,
                                                C.c_size_t, C.c_void_p, C.c_void_p]),
    "fmi2SetRealInputDerivatives": (status_t, [comp_t, C.c_void_p, C.c_size_t, C.c_void_p,
                                               C.c_void_p]),
    "fmi2GetRealOutputDerivatives": (status_t, [comp_t, C.c_void_p, C.c_size_t, C.c_void_p,
                                                C.c_void_p]),
    "fmi2DoStep": (status_t, [comp_t, real_t, real_t, bool_t]),
    "fmi2CancelStep": (status_t, [comp_t]),
    "fmi2GetStatus": (status_t, [comp_t, C.c_int, C.c_void_p]),
    "fmi2GetRealStatus": (status_t, [comp_t, C.c_int, C.c_void_p]),
    "fmi2GetIntegerStatus": (status_t, [comp_t, C.c_int, C.c_void_p]),
    "fmi2GetBooleanStatus": (status_t, [comp_t, C.c_int, C.c_void_p]),
    "fmi2GetStringStatus": (status_t, [comp_t, C.c_int, C.c_void_p]),
}
ALL_FUNCTIONS = list(SIGNATURES)


def extract(dest: str | None = None) -> str:
    """Unzip the packed FMUs into ``dest`` (a new temp dir by default); returns it."""
    dest = dest or tempfile.mkdtemp(prefix="abi_suite-")
    for fid in FMU_IDS:
        fmu = DIST / f"{fid}.fmu"
        if not fmu.is_file():
            raise FileNotFoundError(f"{fmu} is missing: run scripts/build_fmus.sh first")
        with zipfile.ZipFile(fmu) as z:
            z.extractall(os.path.join(dest, fid))
    return dest


def fmu_root() -> str:
    """The folder the FMUs were unzipped to (ABI_SUITE_FMUS, set by the suite driver)."""
    d = os.environ.get("ABI_SUITE_FMUS")
    if not d:
        import atexit
        import shutil
        d = extract()
        os.environ["ABI_SUITE_FMUS"] = d
        atexit.register(shutil.rmtree, d, True)
    return d


@dataclass
class Var:
    name: str
    vr: int
    type: str
    causality: str
    variability: str
    start: str | None
    min: float | None
    max: float | None


@dataclass
class Description:
    guid: str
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
        t = sv[0]
        mn, mx = t.get("min"), t.get("max")
        out.append(Var(sv.get("name"), int(sv.get("valueReference")), t.tag,
                       sv.get("causality", "local"), sv.get("variability", "continuous"),
                       t.get("start"), float(mn) if mn else None, float(mx) if mx else None))
    d = Description(root.get("guid"), out)
    d.by_name = {v.name: v for v in out}
    cs = root.find("CoSimulation")
    d.max_output_derivative_order = int(cs.get("maxOutputDerivativeOrder", "0"))
    d.provides_directional_derivative = cs.get("providesDirectionalDerivative") == "true"
    d.has_model_exchange = root.find("ModelExchange") is not None
    return d


_LIBS: dict[str, "Fmu"] = {}


class Fmu:
    """One loaded FMU binary and its model description."""

    def __init__(self, fid: str, root: str | None = None):
        root = root or fmu_root()
        self.id = fid
        self.dir = os.path.join(root, fid)
        self.so_path = os.path.join(self.dir, "binaries", "linux64", f"{fid}.so")
        self.lib = C.CDLL(self.so_path)
        self.md = read_description(os.path.join(self.dir, "modelDescription.xml"))
        self.guid = self.md.guid
        self.resource_uri = Path(self.dir, "resources").as_uri()
        for name, (res, args) in SIGNATURES.items():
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
    """Another FMU than ``fmu`` (its GUID, instances and states): the plant's is the
    controller, the controller's and the wind's is the plant."""
    return controller() if fmu.id == "QuadrotorPlant" else plant()


@dataclass
class Msg:
    instance: str
    status: int
    category: str
    message: str


class FmiCheckError(AssertionError):
    pass


def printf_format(msg: str) -> str:
    """What a formatting (printf-style) logger prints for ``msg`` used as the format string
    with no variadic arguments: ``%%`` -> ``%`` (any other conversion would be UB)."""
    libc = C.CDLL(None)
    buf = C.create_string_buffer(len(msg.encode()) * 2 + 16)
    libc.snprintf.argtypes = [C.c_char_p, C.c_size_t, C.c_char_p]
    libc.snprintf(buf, len(buf), msg.encode())
    return buf.value.decode()


class Inst:
    """An FMI 2.0 co-simulation instance driven through the raw C API.

    Every call goes through ``call``: it records the status and checks that a call answered
    with fmi2Error delivered at least one log line with status fmi2Error, category
    logStatusError, naming the function.
    """

    # fmi2Error answers without the required log line, collected over the process
    error_log_violations: list[str] = []
    # instances not yet freed: the runner frees them after each case (no leak is the test's)
    live: list["Inst"] = []

    def __init__(self, fmu: Fmu, name: str = "abi", logging_on: bool = False,
                 guid: str | None = None, resource: str | None = "default",
                 fmu_type: int = CS, instantiate: bool = True):
        self.fmu = fmu
        self.messages: list[Msg] = []
        self.t = 0.0
        self.freed = False
        # whether logStatusError / logAll are on: with loggingOn = fmi2False the FMU keeps the
        # status categories on (FMI 2.0 leaves which to the FMU); fmi2SetDebugLogging switches
        # them (see call), fmi2Reset restores the instantiation's
        self.logging_on = logging_on
        self.cats = {"logStatusError": True, "logAll": logging_on}

        def log(_env, instance, status, category, message):
            dec = (lambda b: b.decode("utf-8", "replace") if b else "")
            self.messages.append(Msg(dec(instance), status, dec(category), dec(message)))

        self._logger = LOGGER_T(log)
        self.callbacks = Callbacks()
        self.callbacks.logger = self._logger
        self.callbacks.componentEnvironment = None
        self.c = None
        Inst.live.append(self)
        if instantiate:
            res = fmu.resource_uri if resource == "default" else resource
            self.c = fmu.fn("fmi2Instantiate")(
                name.encode() if name is not None else None, fmu_type,
                (guid if guid is not None else fmu.guid).encode(),
                res.encode() if res is not None else None,
                C.byref(self.callbacks), 0, 1 if logging_on else 0)

    # ------------------------------------------------------------------ generic call
    def call(self, fname: str, *args, check_log: bool = True):
        n0 = len(self.messages)
        st = self.fmu.fn(fname)(self.c, *args)
        if st == OK:
            track_categories(self, fname, args)
        logs_errors = self.cats["logStatusError"] or self.cats["logAll"]
        if st == ERROR and check_log and self.c and logs_errors:
            new = self.messages[n0:]
            if not any(m.status == ERROR and m.category == "logStatusError" and fname in m.message
                       for m in new):
                v = (f"{self.fmu.id}.{fname} returned fmi2Error without a log line "
                     f"(status fmi2Error, category logStatusError) naming it; got "
                     f"{[(m.status, m.category, m.message) for m in new]}")
                Inst.error_log_violations.append(v)
        return st

    def errors_since(self, n0: int) -> list[str]:
        return [m.message for m in self.messages[n0:] if m.status == ERROR]

    # ------------------------------------------------------------------ life cycle
    def setup(self, start=0.0, stop=None, tol=None):
        self.t = start
        return self.call("fmi2SetupExperiment", 1 if tol is not None else 0, tol or 0.0,
                         start, 1 if stop is not None else 0, stop or 0.0)

    def enter(self):
        return self.call("fmi2EnterInitializationMode")

    def exit(self):
        return self.call("fmi2ExitInitializationMode")

    def init(self, **params):
        assert self.setup() == OK
        assert self.enter() == OK
        for k, v in params.items():
            assert self.set(k, v) == OK, (k, v, self.messages[-3:])
        return self.exit()

    def step(self, h=0.01, t=None):
        st = self.call("fmi2DoStep", self.t if t is None else t, h, 1)
        if st == OK:
            self.t = (self.t if t is None else t) + h
        return st

    def terminate(self):
        return self.call("fmi2Terminate")

    def reset(self):
        self.t = 0.0
        return self.call("fmi2Reset")

    def reset_categories(self):
        """After fmi2Reset: the categories of the instantiation."""
        self.cats = {"logStatusError": True, "logAll": self.logging_on}

    def free(self):
        if not self.freed and self.c:
            self.fmu.fn("fmi2FreeInstance")(self.c)
        self.freed = True

    @classmethod
    def free_all(cls):
        for i in cls.live:
            i.free()
        cls.live.clear()

    # ------------------------------------------------------------------ values
    def _vr(self, names):
        return [self.fmu.md.by_name[n].vr if isinstance(n, str) else n for n in names]

    def get_reals(self, names):
        vrs = self._vr(names)
        a = (vr_t * len(vrs))(*vrs)
        out = (real_t * len(vrs))()
        st = self.call("fmi2GetReal", a, len(vrs), out)
        return st, list(out)

    def set_reals(self, names, values):
        vrs = self._vr(names)
        a = (vr_t * len(vrs))(*vrs)
        v = (real_t * len(vrs))(*values)
        return self.call("fmi2SetReal", a, len(vrs), v)

    def get_ints(self, names, fn="fmi2GetInteger"):
        vrs = self._vr(names)
        a = (vr_t * len(vrs))(*vrs)
        out = (int_t * len(vrs))()
        st = self.call(fn, a, len(vrs), out)
        return st, list(out)

    def set_ints(self, names, values, fn="fmi2SetInteger"):
        vrs = self._vr(names)
        a = (vr_t * len(vrs))(*vrs)
        v = (int_t * len(vrs))(*values)
        return self.call(fn, a, len(vrs), v)

    def set(self, name, value):
        var = self.fmu.md.by_name[name]
        if var.type == "Real":
            return self.set_reals([name], [value])
        if var.type == "Boolean":
            return self.set_ints([name], [int(bool(value))], "fmi2SetBoolean")
        return self.set_ints([name], [int(value)])

    def get(self, name):
        var = self.fmu.md.by_name[name]
        if var.type == "Real":
            st, v = self.get_reals([name])
        elif var.type == "Boolean":
            st, v = self.get_ints([name], "fmi2GetBoolean")
        else:
            st, v = self.get_ints([name])
        return st, v[0]

    def outputs(self):
        names = [v.name for v in self.fmu.md.of(causality="output", type="Real")]
        return self.get_reals(names)

    # ------------------------------------------------------------------ FMU state
    def get_state(self, into=None):
        s = C.c_void_p(into) if into else C.c_void_p()
        st = self.call("fmi2GetFMUstate", C.byref(s))
        return st, s.value

    def set_state(self, s):
        return self.call("fmi2SetFMUstate", s)

    def free_state(self, s):
        p = C.c_void_p(s)
        st = self.call("fmi2FreeFMUstate", C.byref(p))
        return st, p.value

    def serialize(self, s):
        size = C.c_size_t()
        st = self.call("fmi2SerializedFMUstateSize", s, C.byref(size))
        if st != OK:
            return st, None
        buf = (C.c_ubyte * size.value)()
        st = self.call("fmi2SerializeFMUstate", s, buf, size.value)
        return st, bytes(buf)

    def deserialize(self, data: bytes, into=None):
        buf = (C.c_ubyte * max(len(data), 1)).from_buffer_copy(data + b"\0")
        s = C.c_void_p(into) if into else C.c_void_p()
        st = self.call("fmi2DeSerializeFMUstate", buf, len(data), C.byref(s))
        return st, s.value

    # ------------------------------------------------------------------ status
    def real_status(self, kind=LAST_SUCCESSFUL_TIME):
        v = real_t()
        st = self.call("fmi2GetRealStatus", kind, C.byref(v))
        return st, v.value

    def bool_status(self, kind=TERMINATED_KIND):
        v = bool_t()
        st = self.call("fmi2GetBooleanStatus", kind, C.byref(v))
        return st, v.value

    # ------------------------------------------------------------------ state probe
    def probe(self, calls):
        """The statuses of ``calls`` (functions of this instance), each made from the state the
        instance is in now and undone after: every fmi2Error puts the instance in state Error
        (FMI 2.0, 2.1.3), so the state is saved with fmi2GetFMUstate first, restored with
        fmi2SetFMUstate after each call (both allowed in every state) and freed at the end."""
        s = C.c_void_p()
        assert self.fmu.fn("fmi2GetFMUstate")(self.c, C.byref(s)) == OK, "probe: no FMU state"
        out = []
        for f in calls:
            out.append(f())
            assert self.fmu.fn("fmi2SetFMUstate")(self.c, s) == OK, "probe: state not restored"
        assert self.fmu.fn("fmi2FreeFMUstate")(self.c, C.byref(s)) == OK
        return out

    def phase(self) -> str:
        """Which state the instance is in, from three calls that change nothing:
        fmi2GetString(nvr=0) (not in Instantiated), fmi2SetReal(nvr=0) (Instantiated,
        InitializationMode, StepComplete) and fmi2GetBooleanStatus(fmi2Terminated)
        (StepComplete, StepFailed, Terminated; true only in StepFailed)."""
        empty_vr = (vr_t * 1)()
        empty_v = (real_t * 1)()
        # fmi2GetString(nvr = 0), not fmi2GetReal: a Real read in initialization mode
        # recomputes the outputs (and reports invalid parameters); each probe undone (probe)
        g, s, (b, term) = self.probe([
            lambda: self.call("fmi2GetString", empty_vr, 0, (C.c_char_p * 1)()),
            lambda: self.call("fmi2SetReal", empty_vr, 0, empty_v),
            self.bool_status])
        key = (g == OK, s == OK, b == OK, bool(term) if b == OK else None)
        return {
            (False, True, False, None): "Instantiated",
            (True, True, False, None): "InitializationMode",
            (True, True, True, False): "StepComplete",
            (True, False, True, True): "StepFailed",
            (True, False, True, False): "Terminated",
            (True, False, False, None): "Error",
        }.get(key, f"unknown{key}")


def track_categories(inst, fname: str, args) -> None:
    """Follow what a successful call did to the categories that carry errors (``inst.cats``):
    SetDebugLogging (nCategories = 0: all; else the ones named) and Reset (back to the
    instantiation's, ``inst.reset_categories``)."""
    if fname.endswith("SetDebugLogging"):
        on, n, cats = bool(args[0]), args[1], args[2] if len(args) > 2 else None
        names = list(inst.cats) if n == 0 else [cats[k].decode() for k in range(n)]
        for k in names:
            if k in inst.cats:
                inst.cats[k] = on
    elif fname.endswith("Reset"):
        inst.reset_categories()


# ---------------------------------------------------------------------- serialized states
def split_state(data: bytes):
    """(header incl. GUID and length, payload, crc) of a serialized FMU state (state.rs)."""
    glen = struct.unpack_from("<H", data, 12)[0]
    off = 14 + glen
    n = struct.unpack_from("<Q", data, off)[0]
    return data[:off + 8], data[off + 8:off + 8 + n], data[off + 8 + n:]


def with_crc(body: bytes) -> bytes:
    import zlib
    return body + struct.pack("<I", zlib.crc32(body) & 0xFFFFFFFF)


def forge_payload(data: bytes, payload: bytes) -> bytes:
    """A serialized state with the payload replaced (length and CRC-32 recomputed)."""
    header, _, _ = split_state(data)
    header = header[:-8] + struct.pack("<Q", len(payload))
    return with_crc(header + payload)


PHASE_INDEX = {"Instantiated": 0, "InitializationMode": 1, "StepComplete": 2,
               "StepFailed": 3, "Terminated": 4, "Error": 5}
