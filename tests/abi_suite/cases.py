"""The cases of the C-ABI suite. Each case is tiny and runs in its own process (runner.py), so
that a crash is seen as a crash. A case returns a dict of observations (for the report) and
raises AssertionError when a status differs from what the FMI 2.0 standard (spec.py) or
docs/fmi-layer.md requires.

Case ids: ``<group>/<FMU>/...``; ``cases()`` lists them all.
"""

from __future__ import annotations

import ctypes as C
import math
import os
import random
import struct

import fmi2
import spec
from fmi2 import DISCARD, ERROR, OK, STATUS_NAMES, Inst

S = STATUS_NAMES
FMUS = {"plant": "QuadrotorPlant", "controller": "QuadrotorController", "wind": "QuadrotorWind"}
# the FMU whose GUID, instances and states are "another FMU's" (other_fmu cases)
OTHER = {"plant": "controller", "controller": "plant", "wind": "plant"}


def fmu(key):
    return fmi2.Fmu.get(FMUS[key])


def check(cond, msg):
    if not cond:
        raise AssertionError(msg)


def eq_status(got, want, what):
    check(got == want, f"{what}: returned {S[got] if 0 <= got < 6 else got}, "
                       f"expected {S[want]}")


# per-FMU variables used by the cases
VARS = {
    "plant": dict(input="omega1", tunable="dist_gain_x", fixed="mass", fixed_int="disturbance_seed",
                  fixed_bool="disturbances", output="x", out_bool="on_ground"),
    "controller": dict(input="meas_x", tunable=None, fixed="mass", fixed_int="control_law",
                       fixed_bool="use_state_observer", output="omega1",
                       out_bool="rotor_saturated", enum="control_law"),
    # the wind: no tunable parameter, no Boolean output (the Boolean reads take its fixed
    # Boolean parameter, allowed in the same states), an enumeration besides its Integer
    "wind": dict(input="z", tunable=None, fixed="mean_wind_speed", fixed_int="seed",
                 fixed_bool="turbulence", output="wind_x", out_bool=None, enum="intensity"),
}


def bool_var(key):
    """A Boolean variable to read: the output if the FMU has one, else its fixed parameter."""
    return VARS[key]["out_bool"] or VARS[key]["fixed_bool"]


# The input that makes the next step diverge, so that the model discards it (state
# StepFailed), per FMU; None: the FMU has no step it discards (the wind: its filters are
# discretized exactly for any step, the altitude is clamped, non-finite inputs are refused when
# set), so its StepFailed row and its discard checks are left out.
DIVERGING = {"plant": ("d_ext_x", 1e12), "controller": ("meas_psi", 1e300), "wind": None}
# A step the model refuses (fmi2Error, state Error) by its own limit: 1e9 internal steps of the
# plant and the controller; the wind has no such limit (exact for any h: fmi2DoStep(h = 1e6)
# is fmi2OK), its way to state Error is an argument error (h = -1).
REFUSED_STEP = {"plant": 1e6, "controller": 1e6, "wind": -1.0}


def states(key):
    """The states the matrix drives ``key`` to (no StepFailed for an FMU that never discards)."""
    return [s for s in spec.STATES if s != spec.SF or DIVERGING[key]]


# ------------------------------------------------------------------------- driving to a state
def drive(key: str, state: str, **kw) -> Inst:
    """A new instance brought into ``state`` by legal calls only."""
    i = Inst(fmu(key), **kw)
    check(bool(i.c), "fmi2Instantiate returned NULL")
    if state == spec.INST:
        pass
    elif state == spec.INIT:
        eq_status(i.setup(), OK, "fmi2SetupExperiment")
        eq_status(i.enter(), OK, "fmi2EnterInitializationMode")
    else:
        eq_status(i.init(), OK, "fmi2ExitInitializationMode")
        eq_status(i.step(0.01), OK, "fmi2DoStep(0, 0.01)")
        if state == spec.TERM:
            eq_status(i.terminate(), OK, "fmi2Terminate")
        elif state == spec.ERR:
            # a step the model refuses (1e9 internal steps; the wind: h = -1): fmi2Error,
            # state Error
            h = REFUSED_STEP[key]
            eq_status(i.step(h), ERROR, f"fmi2DoStep(h = {h})")
        elif state == spec.SF:
            to_step_failed(i, key)
    got = i.phase()
    check(got == state, f"driving to {state}: the probe says {got}")
    return i


def error_state_after(i: Inst, what: str, saved=None, back=spec.SC):
    """After an fmi2Error: the instance is in state error (FMI 2.0, 2.1.3: "The simulation
    cannot be continued with this FMU instance"); getters answer (4.2.4, column "error"),
    fmi2DoStep is refused naming the state; ``saved`` (an FMU state taken before the error, in
    state ``back``) restores a usable instance, or, without one, fmi2Reset does."""
    got = i.phase()
    check(got == spec.ERR, f"{what}: state after fmi2Error {got}, expected {spec.ERR}")
    n0 = len(i.messages)
    eq_status(i.call("fmi2DoStep", i.t, 0.01, 1), ERROR, f"fmi2DoStep after {what}")
    errs = " ".join(i.errors_since(n0))
    check("not allowed in state Error, entered when a call returned fmi2Error" in errs,
          f"the refused step does not say why: {errs!r}")
    if saved is not None:
        eq_status(i.set_state(saved), OK, f"fmi2SetFMUstate(saved) after {what}")
        check(i.phase() == back, f"fmi2SetFMUstate did not bring back {back}")
    else:
        eq_status(i.reset(), OK, f"fmi2Reset after {what}")
        check(i.phase() == spec.INST, "fmi2Reset did not bring back Instantiated")


def to_step_failed(i: Inst, key: str):
    """StepFailed the way a flight gets there: an input that makes the next step diverge, so
    the model discards it (plant: d_ext_x = 1e12 m/s2, vx beyond its bound; controller:
    meas_psi = 1e300, a non-finite rotor command; the wind has none, see DIVERGING)."""
    check(DIVERGING[key] is not None, f"{key} has no step it discards")
    name, x = DIVERGING[key]
    eq_status(i.set_reals([name], [x]), OK, f"fmi2SetReal({name} = {x})")
    eq_status(i.step(0.01), DISCARD, f"fmi2DoStep after {name} = {x}")


# ------------------------------------------------------------------------- valid calls
def call_valid(i: Inst, key: str, fn: str, kind: str | None):
    """Call ``fn`` with valid arguments; returns its status."""
    v = VARS[key]
    md = i.fmu.md
    vr1 = (fmi2.vr_t * 1)()
    if fn == "fmi2SetDebugLogging":
        return i.call(fn, 1, 0, None)
    if fn == "fmi2SetupExperiment":
        return i.setup()
    if fn == "fmi2EnterInitializationMode":
        return i.enter()
    if fn == "fmi2ExitInitializationMode":
        return i.exit()
    if fn == "fmi2Terminate":
        return i.terminate()
    if fn == "fmi2Reset":
        return i.reset()
    if fn == "fmi2DoStep":
        return i.step(0.01)
    if fn == "fmi2CancelStep":
        return i.call(fn)
    if fn == "fmi2GetReal":
        return i.get_reals([v["output"]])[0]
    if fn == "fmi2GetInteger":
        return i.get_ints([v["fixed_int"]])[0]
    if fn == "fmi2GetBoolean":
        return i.get_ints([bool_var(key)], "fmi2GetBoolean")[0]
    if fn in ("fmi2GetString", "fmi2SetString"):
        return i.call(fn, vr1, 0, (C.c_char_p * 1)())
    if fn == "fmi2SetReal":
        if kind == "empty":
            return i.call(fn, vr1, 0, (fmi2.real_t * 1)())
        name = v[kind]
        var = md.by_name[name]
        val = float(var.start) if var.start is not None else 0.0
        return i.set_reals([name], [val])
    if fn == "fmi2SetInteger":
        var = md.by_name[v["fixed_int"]]
        return i.set_ints([var.name], [int(var.start)])
    if fn == "fmi2SetBoolean":
        var = md.by_name[v["fixed_bool"]]
        return i.set_ints([var.name], [1 if var.start == "true" else 0], "fmi2SetBoolean")
    if fn == "fmi2GetFMUstate":
        return i.get_state()[0]
    if fn in ("fmi2SetFMUstate", "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize",
              "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate"):
        st, s = i.get_state()
        eq_status(st, OK, "fmi2GetFMUstate (preparing)")
        if fn == "fmi2SetFMUstate":
            return i.set_state(s)
        if fn == "fmi2FreeFMUstate":
            st, after = i.free_state(s)
            check(st != OK or after is None, "fmi2FreeFMUstate did not set *FMUstate to NULL")
            return st
        size = C.c_size_t()
        if fn == "fmi2SerializedFMUstateSize":
            return i.call(fn, s, C.byref(size))
        eq_status(i.call("fmi2SerializedFMUstateSize", s, C.byref(size)), OK,
                  "fmi2SerializedFMUstateSize (preparing)")
        buf = (C.c_ubyte * size.value)()
        st = i.call("fmi2SerializeFMUstate", s, buf, size.value)
        if fn == "fmi2SerializeFMUstate":
            return st
        return i.deserialize(bytes(buf))[0]
    if fn == "fmi2GetDirectionalDerivative":
        z = (fmi2.vr_t * 1)(md.by_name[v["output"]].vr)
        u = (fmi2.vr_t * 1)(md.by_name[v["input"]].vr)
        dv = (fmi2.real_t * 1)(1.0)
        dz = (fmi2.real_t * 1)()
        return i.call(fn, z, 1, u, 1, dv, dz)
    if fn == "fmi2SetRealInputDerivatives":
        u = (fmi2.vr_t * 1)(md.by_name[v["input"]].vr)
        return i.call(fn, u, 1, (fmi2.int_t * 1)(1), (fmi2.real_t * 1)(0.0))
    if fn == "fmi2GetRealOutputDerivatives":
        z = (fmi2.vr_t * 1)(md.by_name[v["output"]].vr)
        return i.call(fn, z, 1, (fmi2.int_t * 1)(1), (fmi2.real_t * 1)())
    if fn == "fmi2GetStatus":
        return i.call(fn, fmi2.DO_STEP_STATUS, C.byref(C.c_int()))
    if fn == "fmi2GetRealStatus":
        st, t = i.real_status()
        if st == OK:
            check(t == i.t, f"fmi2LastSuccessfulTime = {t}, expected {i.t}")
        return st
    if fn == "fmi2GetIntegerStatus":
        return i.call(fn, fmi2.DO_STEP_STATUS, C.byref(C.c_int()))
    if fn == "fmi2GetBooleanStatus":
        return i.bool_status()[0]
    if fn == "fmi2GetStringStatus":
        return i.call(fn, fmi2.PENDING_STATUS, C.byref(C.c_char_p()))
    raise KeyError(fn)


MATRIX_FUNCTIONS = [f for f in fmi2.ALL_FUNCTIONS
                    if f not in ("fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2Instantiate")]


def case_state(key, state, fn, kind=None):
    i = drive(key, state)
    if fn == "fmi2FreeInstance":
        i.free()
        return {"returned": "(void)", "expected": "(void)"}
    want, nxt = spec.expect(fn, state, kind)
    st = call_valid(i, key, fn, kind)
    eq_status(st, want, f"{fn} in {state}")
    got = i.phase()
    check(got == nxt, f"{fn} in {state}: state afterwards {got}, expected {nxt}")
    i.free()
    return {"returned": S[st], "expected": S[want], "after": got}


# ------------------------------------------------------------------------- NULL and foreign components
def comp_call(f: fmi2.Fmu, fn: str, c):
    """Call ``fn`` with component ``c`` and otherwise valid-looking arguments."""
    lib = f.fn
    vr = (fmi2.vr_t * 1)(0)
    rv = (fmi2.real_t * 1)()
    iv = (fmi2.int_t * 1)()
    st = C.c_void_p()
    size = C.c_size_t()
    args = {
        "fmi2SetDebugLogging": (1, 0, None),
        "fmi2SetupExperiment": (0, 0.0, 0.0, 0, 0.0),
        "fmi2GetReal": (vr, 1, rv), "fmi2SetReal": (vr, 1, rv),
        "fmi2GetInteger": (vr, 1, iv), "fmi2SetInteger": (vr, 1, iv),
        "fmi2GetBoolean": (vr, 1, iv), "fmi2SetBoolean": (vr, 1, iv),
        "fmi2GetString": (vr, 1, (C.c_char_p * 1)()), "fmi2SetString": (vr, 1, (C.c_char_p * 1)(b"x")),
        "fmi2GetFMUstate": (C.byref(st),), "fmi2SetFMUstate": (None,),
        "fmi2FreeFMUstate": (C.byref(st),),
        "fmi2SerializedFMUstateSize": (None, C.byref(size)),
        "fmi2SerializeFMUstate": (None, (C.c_ubyte * 8)(), 8),
        "fmi2DeSerializeFMUstate": ((C.c_ubyte * 8)(), 8, C.byref(st)),
        "fmi2GetDirectionalDerivative": (vr, 1, vr, 1, rv, rv),
        "fmi2SetRealInputDerivatives": (vr, 1, iv, rv),
        "fmi2GetRealOutputDerivatives": (vr, 1, iv, rv),
        "fmi2DoStep": (0.0, 0.01, 1),
        "fmi2GetStatus": (0, C.byref(C.c_int())), "fmi2GetRealStatus": (2, C.byref(C.c_double())),
        "fmi2GetIntegerStatus": (0, C.byref(C.c_int())),
        "fmi2GetBooleanStatus": (3, C.byref(C.c_int())),
        "fmi2GetStringStatus": (1, C.byref(C.c_char_p())),
    }.get(fn, ())
    return lib(fn)(c, *args)


def case_bad_component(key, how, fn):
    f = fmu(key)
    keep = None
    if how == "null":
        c = None
    elif how == "zeros":
        keep = C.create_string_buffer(1 << 16)
        c = C.cast(keep, C.c_void_p).value
    elif how == "other_fmu":
        keep = drive(OTHER[key], spec.SC)
        c = keep.c
    elif how == "freed":
        i = drive(key, spec.SC)
        c = i.c
        i.free()  # a use after free by the master: the registry answers fmi2Error (docs)
    elif how == "mid_slot":
        keep = drive(key, spec.SC)
        c = keep.c + 4  # inside the registry slot of a live instance, not on its boundary
    elif how == "random":
        rng = random.Random(f"{key}/{fn}")
        cs = [rng.getrandbits(64) or 1 for _ in range(8)] + [0x10, 0xdeadbeef, 2**64 - 8]
        for c in cs:
            r = comp_call(f, fn, c)
            if fn != "fmi2FreeInstance":
                eq_status(r, ERROR, f"{fn}(random component {c:#x})")
        return {"pointers": len(cs), "returned": "fmi2Error" if fn != "fmi2FreeInstance"
                else "(void)"}
    else:
        raise KeyError(how)
    r = comp_call(f, fn, c)
    if how == "mid_slot":  # the live instance behind the slot is untouched
        eq_status(keep.step(), OK, f"a step of the instance after {fn}(its handle + 4)")
    if fn != "fmi2FreeInstance":
        eq_status(r, ERROR, f"{fn}({how} component)")
        return {"returned": S[r], "expected": "fmi2Error"}
    return {"returned": "(void)", "expected": "(void), no crash"}


# ------------------------------------------------------------------------- fmi2Instantiate
def case_instantiate(key, variant):
    f = fmu(key)
    kw = {}
    expect_null = True
    if variant == "valid":
        expect_null = False
    elif variant == "null_resource":
        kw = dict(resource=None)
        expect_null = False  # the standard: "may be NULL"? (FMI 2.0 requires a URI); docs: accepted
    elif variant == "empty_name":
        kw = dict(name="")
    elif variant == "blank_name":
        # FMI 2.0, 2.1.5: "must have at least one character that is no white space"
        kw = dict(name="   ")
    elif variant == "blank_name_tabs":
        kw = dict(name=" \t\r\n ")
    elif variant == "null_name":
        kw = dict(name=None)
    elif variant == "wrong_guid":
        kw = dict(guid="{00000000-0000-0000-0000-000000000000}")
    elif variant == "other_fmu_guid":
        kw = dict(guid=fmi2.other(f).guid)
    elif variant == "empty_guid":
        kw = dict(guid="")
    elif variant == "model_exchange":
        kw = dict(fmu_type=fmi2.ME)
    elif variant == "type_99":
        kw = dict(fmu_type=99)
    elif variant.startswith("uri_"):
        kw = dict(resource={"uri_http": "http://example.invalid/r", "uri_relative": "resources",
                            "uri_empty": "", "uri_garbage": "\x01\x02%s%n",
                            "uri_path": "/tmp/resources"}[variant])
    elif variant in ("null_functions", "null_logger", "null_guid"):
        pass
    else:
        raise KeyError(variant)

    if variant in ("null_functions", "null_logger", "null_guid"):
        i = Inst(f, instantiate=False)
        inst = f.fn("fmi2Instantiate")
        if variant == "null_functions":
            c = inst(b"x", fmi2.CS, f.guid.encode(), f.resource_uri.encode(), None, 0, 0)
        elif variant == "null_logger":
            cb = fmi2.Callbacks()  # every member NULL
            c = inst(b"x", fmi2.CS, f.guid.encode(), f.resource_uri.encode(), C.byref(cb), 0, 0)
        else:
            c = inst(b"x", fmi2.CS, None, f.resource_uri.encode(), C.byref(i.callbacks), 0, 0)
        check(not c, f"fmi2Instantiate({variant}) returned an instance")
        if variant == "null_guid":
            check(any(m.status == ERROR for m in i.messages), "no log message")
        return {"returned": "NULL"}
    i = Inst(f, **kw)
    if variant == "model_exchange" and fmu_md(key).has_model_exchange:
        # the plant is also a Model Exchange FMU (cases_me.py flies it): an instance
        check(bool(i.c), f"fmi2Instantiate(fmi2ModelExchange) returned NULL: "
                         f"{[m.message for m in i.messages]}")
        i.free()
        return {"returned": "instance (Model Exchange)"}
    if expect_null:
        check(not i.c, f"fmi2Instantiate({variant}) returned an instance, expected NULL")
        errs = [m for m in i.messages if m.status == ERROR and m.category == "logStatusError"
                and "fmi2Instantiate" in m.message]
        check(errs, f"fmi2Instantiate({variant}): NULL without an error log line naming it")
        return {"returned": "NULL", "log": errs[0].message}
    check(bool(i.c), f"fmi2Instantiate({variant}) returned NULL: {[m.message for m in i.messages]}")
    eq_status(i.init(), OK, "initialization")
    eq_status(i.step(), OK, "a step")
    i.free()
    return {"returned": "instance"}


# ------------------------------------------------------------------------- NULL arrays
def case_null_array(key, fn, which):
    i = drive(key, spec.INIT if fn.startswith("fmi2Set") else spec.SC)
    v = VARS[key]
    vr = (fmi2.vr_t * 1)(i.fmu.md.by_name[v["input"] if fn.startswith("fmi2Set") else v["output"]].vr)
    vals = {"Real": (fmi2.real_t * 1)(0.0), "Integer": (fmi2.int_t * 1)(0),
            "Boolean": (fmi2.int_t * 1)(0), "String": (C.c_char_p * 1)(b"")}[
        fn.replace("fmi2Get", "").replace("fmi2Set", "")]
    a, b = (None, vals) if which == "vr" else (vr, None)
    n0 = len(i.messages)
    st = i.call(fn, a, 1, b)
    eq_status(st, ERROR, f"{fn}({which} = NULL, nvr = 1)")
    error_state_after(i, f"{fn}({which} = NULL)")
    return {"returned": S[st], "log": (i.errors_since(n0) or [""])[0]}


def case_null_pointer(key, fn):
    """NULL output pointers of the status and FMU-state functions, NULL category list."""
    i = drive(key, spec.SC)
    st, s = i.get_state()
    n0 = len(i.messages)
    if fn == "fmi2SetDebugLogging":
        r = i.call(fn, 1, 2, None)
    elif fn == "fmi2SetDebugLogging_null_entry":
        fn = "fmi2SetDebugLogging"
        r = i.call(fn, 1, 1, (C.c_char_p * 1)())
    elif fn in ("fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus",
                "fmi2GetBooleanStatus", "fmi2GetStringStatus"):
        r = i.call(fn, fmi2.LAST_SUCCESSFUL_TIME if "Real" in fn else fmi2.TERMINATED_KIND, None)
    elif fn == "fmi2GetFMUstate":
        r = i.call(fn, None)
    elif fn == "fmi2SetFMUstate":
        r = i.call(fn, None)
    elif fn == "fmi2FreeFMUstate":
        r = i.call(fn, None)  # FMI 2.0: freeing NULL is a no-op -> fmi2OK
        eq_status(r, OK, "fmi2FreeFMUstate(NULL)")
        return {"returned": S[r]}
    elif fn == "fmi2SerializedFMUstateSize":
        r = i.call(fn, s, None)
    elif fn == "fmi2SerializedFMUstateSize_null_state":
        fn = "fmi2SerializedFMUstateSize"
        r = i.call(fn, None, C.byref(C.c_size_t()))
    elif fn == "fmi2SerializeFMUstate":
        size = C.c_size_t()
        i.call("fmi2SerializedFMUstateSize", s, C.byref(size))
        r = i.call(fn, s, None, size.value)
    elif fn == "fmi2DeSerializeFMUstate":
        r = i.call(fn, None, 100, C.byref(C.c_void_p()))
    elif fn == "fmi2DeSerializeFMUstate_null_state":
        fn = "fmi2DeSerializeFMUstate"
        r = i.call(fn, (C.c_ubyte * 4)(), 4, None)
    else:
        raise KeyError(fn)
    eq_status(r, ERROR, f"{fn}(NULL pointer)")
    error_state_after(i, f"{fn}(NULL pointer)", saved=s)
    return {"returned": S[r], "log": (i.errors_since(n0) or [""])[0]}


# ------------------------------------------------------------------------- value references
def case_vr(key, variant):
    v = VARS[key]
    i = drive(key, spec.SC)
    md = i.fmu.md
    n0 = len(i.messages)
    if variant == "get_unknown":
        st = i.get_reals([len(md.variables) + 1000])[0]
    elif variant == "get_vr_max":
        st = i.get_reals([0xFFFFFFFF])[0]
    elif variant == "set_unknown":
        st = i.set_reals([len(md.variables)], [0.0])[0] if False else i.set_reals([len(md.variables)], [0.0])
    elif variant == "get_real_on_boolean":
        st = i.get_reals([md.by_name[bool_var(key)].vr])[0]
    elif variant == "get_real_on_integer":
        st = i.get_reals([md.by_name[v["fixed_int"]].vr])[0]
    elif variant == "get_integer_on_real":
        st = i.get_ints([v["output"]])[0]
    elif variant == "get_boolean_on_real":
        st = i.get_ints([v["output"]], "fmi2GetBoolean")[0]
    elif variant == "set_boolean_on_real_input":
        st = i.set_ints([v["input"]], [1], "fmi2SetBoolean")
    elif variant == "get_string_vr0":
        st = i.call("fmi2GetString", (fmi2.vr_t * 1)(0), 1, (C.c_char_p * 1)())
    elif variant == "set_string_vr0":
        st = i.call("fmi2SetString", (fmi2.vr_t * 1)(0), 1, (C.c_char_p * 1)(b"x"))
    elif variant == "set_output":
        st = i.set_reals([v["output"]], [1.0])
    elif variant == "set_fixed_after_init":
        st = i.set_reals([v["fixed"]], [1.0])
    elif variant == "set_enum_undeclared":
        i = drive(key, spec.INIT)
        n0 = len(i.messages)
        st = i.set_ints([v["enum"]], [77]) if v.get("enum") else \
            i.set_ints([v["fixed_int"]], [2 ** 31 - 1])
        if not v.get("enum"):  # the plant: an Integer without min/max: any int is legal
            eq_status(st, OK, "fmi2SetInteger(disturbance_seed = 2^31-1)")
            return {"returned": S[st]}
    elif variant == "partial_invalid_changes_nothing":
        before = i.get_reals([v["input"]])[1][0]
        st = i.set_reals([v["input"], len(md.variables) + 5], [before + 1.0, 0.0])
        after = i.get_reals([v["input"]])[1][0]
        check(after == before, f"a rejected fmi2SetReal applied a value ({before} -> {after})")
    else:
        raise KeyError(variant)
    eq_status(st, ERROR, variant)
    eq_status(i.get_reals([v["output"]])[0], OK, "getters answer after fmi2Error")
    error_state_after(i, variant)
    return {"returned": S[st], "log": (i.errors_since(n0) or [""])[0]}


# ------------------------------------------------------------------------- inputs: NaN, inf, absurd
BAD_VALUES = {"nan": math.nan, "pinf": math.inf, "ninf": -math.inf, "p1e300": 1e300,
              "n1e300": -1e300}


def case_input(key, name, which):
    x = BAD_VALUES[which]
    i = drive(key, spec.SC)
    st0, before = i.outputs()
    eq_status(st0, OK, "outputs before")
    prev = i.get_reals([name])[1][0]
    n0 = len(i.messages)
    st = i.set_reals([name], [x])
    obs = {"set": S[st]}
    if not math.isfinite(x):
        eq_status(st, ERROR, f"fmi2SetReal({name} = {x})")
        msg = " ".join(i.errors_since(n0))
        check(name in msg, f"the error does not name {name}: {msg!r}")
        check(i.get_reals([name])[1][0] == prev, "a rejected value was applied")
        error_state_after(i, f"fmi2SetReal({name} = {x})")
        obs["log"] = msg
        return obs
    # finite but absurd: accepted (inputs have no min/max); what follows must be a clean
    # status: outputs either finite with fmi2OK, or an error/discard that keeps the last values
    n0 = len(i.messages)
    g, out = i.outputs()
    obs["get"] = S[g]
    if g == OK:
        check(all(math.isfinite(y) for y in out), "a non-finite output with fmi2OK")
    s = i.step()
    obs["step"] = S[s]
    if s == OK:
        g2, out2 = i.outputs()
        check(g2 != OK or all(math.isfinite(y) for y in out2), "non-finite output after fmi2OK")
    else:
        check(s in (DISCARD, ERROR), f"step returned {S[s]}")
        check(i.errors_since(n0) or any(m.status == DISCARD for m in i.messages[n0:]),
              "failure without a log message")
        g3, out3 = i.outputs()
        if g3 == OK:
            check(out3 == before or g != OK or out3 == out,
                  "outputs changed by a failed step")
        obs["after"] = i.phase()
        obs["log"] = (i.errors_since(n0) or [""])[0]
    return obs


# ------------------------------------------------------------------------- parameters
PARAMS = {
    "plant": [("mass", 0.0), ("mass", -1.0), ("Ix", 0.0), ("Iy", -1e-3), ("Iz", 0.0),
              ("arm_length", 0.0), ("thrust_coeff", 0.0), ("torque_coeff", -1.0),
              ("rotor_inertia", -1.0), ("Ax", -1.0), ("g", -9.81),
              ("omega_max", 0.0), ("omega_max", -100.0),
              ("max_internal_step", 0.0), ("max_internal_step", -1e-3),
              ("noise_std_pos", -0.1), ("noise_std_att", -0.1), ("mass", math.nan),
              ("mass", math.inf), ("z0", -1.0), ("max_pitch", 0.0), ("max_pitch", -1.0),
              ("theta0", 1.6)],
    "controller": [("mass", 0.0), ("mass", -1.0), ("Ix", 0.0), ("Iy", 0.0), ("Iz", -1.0),
                   ("eps_phi", 0.0), ("eps_theta", -1e-5), ("eps_psi", 0.0), ("eps_x", 0.0),
                   ("eps_y", -1.0), ("eps_z", 0.0),
                   ("omega_max", 0.0), ("omega_max", -1.0), ("max_internal_step", 0.0),
                   ("max_internal_step", -1e-3), ("tau", 0.0), ("thrust_coeff", 0.0),
                   ("tilt_max", 2.0), ("accel_z_max", 1.0), ("g", 0.0), ("mass", math.nan)],
    # fmu-wind/src/variables.rs: the declared bounds (min 0 refused when set; > 0 and < 304.8 m
    # at initialization), finiteness, the Intensity enumeration's items
    "wind": [("mean_wind_speed", -1.0), ("mean_wind_speed", math.nan),
             ("mean_wind_speed", math.inf), ("wind_speed_6m", -1.0),
             ("mean_wind_direction", math.inf), ("mean_wind_direction", math.nan),
             ("min_airspeed", 0.0), ("min_airspeed", -1.0), ("min_altitude", 0.0),
             ("min_altitude", -1.0), ("min_altitude", 304.8), ("min_altitude", 400.0),
             ("intensity", 0), ("intensity", 5), ("intensity", -1)],
}
# pairs: (param, value, other param, other value) -> omega_max below omega_min
PAIRS = {"controller": [("omega_max", 500.0, "omega_min", 1000.0),
                        ("omega_max", 1000.0, "omega_min", 1000.0)],
         # an initial pitch beyond a lowered validity limit
         "plant": [("theta0", 1.0, "max_pitch", 0.5)]}


def case_param(key, name, value, other=None, other_value=None):
    i = drive(key, spec.INIT)
    n0 = len(i.messages)
    if other is not None:
        eq_status(i.set(other, other_value), OK, f"fmi2SetReal({other} = {other_value})")
    st = i.set(name, value)
    obs = {"param": name, "value": value}
    if st == ERROR:  # rejected at set time (min/max, finiteness)
        msg = " ".join(i.errors_since(n0))
        check(name in msg, f"the set-time error does not name {name}: {msg!r}")
        error_state_after(i, f"fmi2Set({name} = {value})")
        obs.update(rejected_at="fmi2Set (set time)", log=msg)
        return obs
    eq_status(st, OK, f"fmi2SetReal({name} = {value})")
    n0 = len(i.messages)
    st = i.exit()
    eq_status(st, ERROR, f"fmi2ExitInitializationMode with {name} = {value}")
    msg = " ".join(i.errors_since(n0))
    check(name in msg, f"the error does not name {name}: {msg!r}")
    obs.update(rejected_at="fmi2ExitInitializationMode", log=msg, after=i.phase())
    check(obs["after"] == spec.ERR, f"state after a failed initialization: {obs['after']}")
    # the documented way on: fmi2Reset, then a valid initialization
    eq_status(i.reset(), OK, "fmi2Reset")
    eq_status(i.init(), OK, "re-initialization after fmi2Reset")
    return obs


# a parameter value accepted when set and refused at initialization, and a valid one
READ_IN_INIT = {"plant": ("mass", 0.0, 0.65), "controller": ("mass", 0.0, 0.65),
                "wind": ("min_airspeed", 0.0, 1.0)}


def case_param_read_in_init(key):
    """docs: an invalid parameter is also reported by a read in initialization mode; that is
    an fmi2Error, so state error: corrected after fmi2SetFMUstate of the state saved before
    (or fmi2Reset)."""
    name, bad, good = READ_IN_INIT[key]
    i = drive(key, spec.INIT)
    _, saved = i.get_state()
    eq_status(i.set(name, bad), OK, f"fmi2SetReal({name} = {bad})")
    n0 = len(i.messages)
    st = i.get_reals([VARS[key]["output"]])[0]
    eq_status(st, ERROR, f"fmi2GetReal of an output with {name} = {bad} in initialization mode")
    check(name in " ".join(i.errors_since(n0)), f"the error does not name {name}")
    error_state_after(i, f"fmi2GetReal with {name} = {bad}", saved=saved, back=spec.INIT)
    eq_status(i.set(name, good), OK, f"a valid {name}")
    eq_status(i.exit(), OK, "fmi2ExitInitializationMode after the correction")
    return {"returned": S[st]}


# ------------------------------------------------------------------------- step sizes
STEPS = {"near_limit": 9999.0, "zero": 0.0, "neg": -0.01, "negzero": -0.0, "tiny": 1e-12, "huge": 1e6, "nan": math.nan,
         "inf": math.inf, "ninf": -math.inf, "big_ok": 10.0, "t_mismatch": "t", "t_nan": "tn",
         "past_stop": "stop"}


def case_step(key, which):
    h = STEPS[which]
    i = drive(key, spec.SC)
    t_before = i.t
    st0, before = i.outputs()
    stop = None
    n0 = len(i.messages)
    _, saved = i.get_state()
    if h == "t":
        st = i.step(0.01, t=i.t + 0.5)
        want = ERROR
    elif h == "tn":
        st = i.step(0.01, t=math.nan)
        want = ERROR
    elif h == "stop":
        i = Inst(fmu(key))
        i.setup(stop=0.05)
        i.enter()
        i.exit()
        st0, before = i.outputs()
        n0 = len(i.messages)
        _, saved = i.get_state()
        st = i.step(0.1)
        want = ERROR
        stop = True
    else:
        st = i.step(h)
        # h = 1e6: beyond the plant's and controller's internal-step limit; the wind is exact
        # for any h (REFUSED_STEP)
        want = OK if which in ("tiny", "big_ok", "near_limit") or \
            (which == "huge" and REFUSED_STEP[key] != h) else ERROR
    obs = {"h": repr(h), "returned": S[st], "log": (i.errors_since(n0) or [""])[0]}
    eq_status(st, want, f"fmi2DoStep(h = {h!r})")
    after = i.phase()
    obs["after"] = after
    if st == ERROR:
        # an argument error and the step the model refuses alike: state error
        check(after == spec.ERR, f"state after the refused step {after}")
        check(i.t == t_before or stop, "time advanced")
        g, out = i.outputs()
        check(g == OK and out == before, "outputs changed by the refused step")
        error_state_after(i, f"fmi2DoStep(h = {h!r})", saved=saved)
        eq_status(i.step(0.01), OK, "stepping goes on from the saved state")
    return obs


# ------------------------------------------------------------------------- FMU states
def case_fmustate(key, variant):
    i = drive(key, spec.SC)
    st, s = i.get_state()
    st, data = i.serialize(s)
    eq_status(st, OK, "serialize")
    rng = random.Random(1234)
    n0 = len(i.messages)
    want = ERROR
    if variant.startswith("trunc_"):
        n = {"trunc_0": 0, "trunc_1": 1, "trunc_8": 8, "trunc_13": 13, "trunc_half": len(data) // 2,
             "trunc_minus1": len(data) - 1}[variant]
        bad = data[:n]
    elif variant == "pad_1":
        bad = data + b"\0"
    elif variant == "pad_100":
        bad = data + bytes(100)
    elif variant == "random_same_size":
        bad = bytes(rng.randrange(256) for _ in range(len(data)))
    elif variant == "random_with_magic":
        bad = data[:8] + bytes(rng.randrange(256) for _ in range(len(data) - 8))
    elif variant == "bitflip_payload":
        b = bytearray(data)
        b[len(b) // 2] ^= 0x10
        bad = bytes(b)
    elif variant == "bad_version":
        bad = fmi2.with_crc(data[:8] + struct.pack("<I", 99) + data[12:-4])
    elif variant == "other_fmu":
        o = drive(OTHER[key], spec.SC)
        _, so = o.get_state()
        _, bad = o.serialize(so)
    elif variant == "forged_random_payload":
        bad = fmi2.forge_payload(data, bytes(rng.randrange(256) for _ in range(200)))
    elif variant == "forged_phase_7":
        _, p, _ = fmi2.split_state(data)
        bad = fmi2.forge_payload(data, bytes([7]) + p[1:])
    elif variant == "forged_short_payload":
        _, p, _ = fmi2.split_state(data)
        bad = fmi2.forge_payload(data, p[:-9])
    elif variant == "wrong_size_serialize":
        size = len(data)
        buf = (C.c_ubyte * (size + 16))()
        st = i.call("fmi2SerializeFMUstate", s, buf, size + 16)
        eq_status(st, ERROR, "fmi2SerializeFMUstate with a buffer size != the state size")
        st2 = i.call("fmi2SerializeFMUstate", s, buf, size - 1)
        eq_status(st2, ERROR, "fmi2SerializeFMUstate with a buffer one byte short")
        return {"returned": S[st], "log": (i.errors_since(n0) or [""])[0]}
    elif variant == "foreign_state_pointer":
        o = drive(key, spec.SC)
        _, so = o.get_state()
        r = [i.set_state(so), i.free_state(so)[0], i.serialize(so)[0],
             i.call("fmi2SetFMUstate", C.cast(C.create_string_buffer(64), C.c_void_p).value)]
        for k, x in enumerate(r):
            eq_status(x, ERROR, f"another instance's FMU state ({k})")
        return {"returned": S[r[0]], "log": (i.errors_since(n0) or [""])[0]}
    elif variant == "freed_state_pointer":
        st, p = i.free_state(s)
        eq_status(st, OK, "fmi2FreeFMUstate")
        eq_status(i.set_state(s), ERROR, "fmi2SetFMUstate with a freed state")
        eq_status(i.free_state(s)[0], ERROR, "fmi2FreeFMUstate twice")
        return {"returned": "fmi2Error", "log": (i.errors_since(n0) or [""])[0]}
    elif variant == "roundtrip_other_instance":
        o = drive(key, spec.INST)
        st, so = o.deserialize(data)
        eq_status(st, OK, "deserialize in another instance")
        eq_status(o.set_state(so), OK, "set it")
        check(o.phase() == spec.SC, "phase restored")
        o.t = i.t
        check(o.outputs() == i.outputs(), "outputs differ after the round trip")
        eq_status(o.step(), OK, "step")
        eq_status(i.step(), OK, "step")
        check(o.outputs() == i.outputs(), "outputs differ one step after the round trip")
        return {"returned": "fmi2OK"}
    elif variant == "forged_nan_values":
        # a state with a correct checksum whose stored output value is NaN
        _, p, _ = fmi2.split_state(data)
        out_name = VARS[key]["output"]
        x = i.get_reals([out_name])[1][0]
        vr = i.fmu.md.by_name[out_name].vr
        # the value store: varint(n) then n f64 LE, one per variable (values.rs); rebuild it
        # from reads and find it in the payload
        # (up to the first derivative: the derivatives and event indicators of Model Exchange
        # are computed when read, their slots in a state are not what a read returns)
        allv = []
        for var in i.fmu.md.variables:
            if var.name.startswith("der("):
                break
            allv.append(float(i.get(var.name)[1]))
        block = b"".join(struct.pack("<d", y) for y in allv)
        k = p.find(block)
        check(k >= 0 and p.find(block, k + 1) < 0, "could not locate the value block")
        pos = k + 8 * vr
        check(pos >= 0, "could not locate the value block")
        p2 = p[:pos] + struct.pack("<d", math.nan) + p[pos + 8:]
        st, s2 = i.deserialize(fmi2.forge_payload(data, p2))
        obs = {"deserialize": S[st]}
        if st == OK:
            st2 = i.set_state(s2)
            g, y = i.get_reals([out_name])
            obs.update(set=S[st2], get=S[g], value=repr(y[0]))
            check(not (g == OK and math.isnan(y[0])),
                  f"{out_name} read as NaN with fmi2OK after fmi2SetFMUstate of a state "
                  "with a valid checksum (docs: an output is never NaN with fmi2OK)")
        return obs
    else:
        raise KeyError(variant)
    st, s2 = i.deserialize(bad)
    eq_status(st, want, f"fmi2DeSerializeFMUstate({variant})")
    check(s2 is None, "a state pointer was returned with an error")
    error_state_after(i, f"fmi2DeSerializeFMUstate({variant})", saved=s)
    eq_status(i.step(), OK, "stepping on from the state saved before")
    return {"returned": S[st], "log": (i.errors_since(n0) or [""])[0]}


# ------------------------------------------------------------------------- logger, logging
def case_logger_percent(key):
    """'%' in a message reaches the logger escaped as '%%' (the format argument), and a
    printf-style logger prints the original text."""
    name = "in%st%d%%x"
    i = Inst(fmu(key), name=name, guid="{wrong-%s-guid}")
    check(not i.c, "wrong GUID accepted")
    m = [x for x in i.messages if x.status == ERROR]
    check(m, "no message")
    raw = m[0].message
    check("%%s" in raw and "%s" not in raw.replace("%%", ""), f"'%' not escaped: {raw!r}")
    printed = fmi2.printf_format(raw)
    check("{wrong-%s-guid}" in printed, f"printf-formatted message wrong: {printed!r}")
    check(m[0].instance == name, f"instanceName argument {m[0].instance!r} (not a format)")
    return {"raw": raw, "printed": printed, "instance_arg": m[0].instance}


def case_debug_logging(key, variant):
    i = drive(key, spec.SC)
    n0 = len(i.messages)
    if variant == "unknown_category":
        st = i.call("fmi2SetDebugLogging", 1, 1, (C.c_char_p * 1)(b"noSuchCategory"))
        eq_status(st, ERROR, "fmi2SetDebugLogging(unknown category)")
    elif variant == "all_calls":
        st = i.call("fmi2SetDebugLogging", 1, 1, (C.c_char_p * 1)(b"logFmiCalls"))
        eq_status(st, OK, "fmi2SetDebugLogging(logFmiCalls)")
        i.step()
        check(any("fmi2DoStep" in m.message for m in i.messages[n0:]), "no call log")
    elif variant in ("off_then_error", "instantiated_off"):
        # fmi2SetDebugLogging(fmi2False, 0, NULL) switches every category off (2.1.5: "If
        # nCategories == 0, loggingOn applies to all log categories"; the logger "should only
        # be called for log categories that were enabled"): no message, errors included.
        # loggingOn = fmi2False at instantiation leaves the status categories on (FMI 2.0
        # leaves which to the FMU): the error and the discard are reported with their reason
        if variant == "off_then_error":
            st = i.call("fmi2SetDebugLogging", 0, 0, None)
            eq_status(st, OK, "fmi2SetDebugLogging(off)")
        else:
            st = OK
        eq_status(i.step(), OK, "a step")
        check(len(i.messages) == n0, f"messages from a good step: {i.messages[n0:]}")
        _, saved = i.get_state()
        eq_status(i.call("fmi2DoStep", i.t, -1.0, 1), ERROR, "fmi2DoStep(h = -1)")
        errs = i.errors_since(n0)
        eq_status(i.set_state(saved), OK, "fmi2SetFMUstate")
        n1 = len(i.messages)
        disc = None
        if DIVERGING[key]:  # the wind has no step it discards: the error only
            name, x = DIVERGING[key]
            want = {"plant": "state vx", "controller": "rotor command"}[key]
            eq_status(i.set_reals([name], [x]), OK, f"fmi2SetReal({name})")
            eq_status(i.step(), DISCARD, "the diverging step")
            disc = [m.message for m in i.messages[n1:] if m.status == DISCARD]
        if variant == "off_then_error":
            check(len(i.messages) == n0,
                  f"the logger called after fmi2SetDebugLogging(off): {i.messages[n0:]}")
            return {"returned": S[st], "messages_after_off": 0}
        check(len(errs) == 1 and "communicationStepSize" in errs[0],
              f"expected one error naming communicationStepSize, got {i.messages[n0:]}")
        if disc is None:
            return {"returned": S[st], "log": errs[0]}
        check(len(disc) == 1 and want in disc[0],
              f"expected one discard naming {want!r}, got {i.messages[n1:]}")
        return {"returned": S[st], "log": errs[0], "discard_log": disc[0]}
    return {"returned": S[st], "log": (i.errors_since(n0) or [""])[0]}


# ------------------------------------------------------------------------- divergence
def case_diverge(key, variant):
    i = drive(key, spec.SC)
    st, s_good = i.get_state()
    g, before = i.outputs()
    t_before = i.t
    if key == "plant":
        name, x = {"d_ext_x": ("d_ext_x", 1e12), "d_ext_phi": ("d_ext_phi", 1e12),
                   "d_ext_z": ("d_ext_z", -1e300), "omega": ("omega1", 1e300),
                   "pitch": ("d_ext_theta", 50.0)}[variant]
        if variant == "pitch":
            # in the air (ground contact would hold the attitude): theta = 25 t^2 reaches
            # pi/2 at t = 0.25 s, the model's validity limit max_pitch
            i = Inst(fmu(key))
            eq_status(i.init(z0=1.0, ground_contact=False, disturbances=False), OK, "init")
            eq_status(i.step(0.01), OK, "fmi2DoStep(0, 0.01)")
            st, s_good = i.get_state()
            g, before = i.outputs()
            t_before = i.t
        eq_status(i.set_reals([name], [x]), OK, f"fmi2SetReal({name} = {x})")
    else:
        name, x = {"meas_x": ("meas_x", 1e300), "x_ref": ("x_ref", 1e300),
                   "meas_phi": ("meas_phi", 1e300), "meas_psi": ("meas_psi", 1e300),
                   # the wind: absurd inputs it must survive (altitude clamped, filters exact
                   # for any V h / L): 200 steps, finite outputs, fmi2OK
                   "airspeed": ("airspeed", 1e300), "z": ("z", 1e300),
                   "z_neg": ("z", -1e300)}[variant]
        eq_status(i.set_reals([name], [x]), OK, f"fmi2SetReal({name} = {x})")
    g1, mid = i.outputs()  # direct-feedthrough outputs may be recomputed
    n0 = len(i.messages)
    steps = 0
    st = OK
    while st == OK and steps < 200:
        _, last_good = i.outputs()
        t_last = i.t
        st = i.step(0.01)
        steps += 1
    obs = {"input": f"{name} = {x}", "steps": steps, "returned": S[st]}
    if st == OK:
        g2, out = i.outputs()
        check(all(math.isfinite(y) for y in out), "non-finite outputs with fmi2OK")
        obs["outcome"] = "no divergence within 2 s (outputs finite)"
        if key == "wind":  # it never discards (DIVERGING): bounded outputs, fmi2OK
            check(steps == 200 and max(abs(y) for y in out) < 1e3,
                  f"wind outputs after {name} = {x}: {out}")
        return obs
    # a numerical failure is fmi2Discard: the instance stays consistent at the last good point
    check(st == DISCARD, f"the failing step returned {S[st]}, expected fmi2Discard")
    msgs = [m.message for m in i.messages[n0:] if m.status in (DISCARD, ERROR)]
    check(msgs, "no log message for the failed step")
    obs["log"] = msgs[0]
    want = {"d_ext_x": "state vx", "d_ext_phi": "state phi_dot", "d_ext_z": "state z",
            "pitch": "state theta", "meas_psi": "rotor command"}.get(variant)
    if want:
        check(want in msgs[0], f"the message does not name {want!r}: {msgs[0]}")
    if variant == "pitch":
        check("max_pitch" in msgs[0], f"the message does not name max_pitch: {msgs[0]}")
        names = [v.name for v in i.fmu.md.of(causality="output", type="Real")]
        theta = last_good[names.index("theta")]
        check(abs(theta) < math.pi / 2, f"last good theta {theta}")
        obs["last_good_theta"] = theta
    ph = i.phase()
    obs["after"] = ph
    g3, after = i.outputs()
    eq_status(g3, OK, "fmi2GetReal after the failure")
    check(after == last_good, "outputs after the failure differ from the last good values")
    check(ph == spec.SF, f"state after fmi2Discard: {ph}")
    s, t = i.real_status()
    eq_status(s, OK, "fmi2GetRealStatus(fmi2LastSuccessfulTime)")
    check(t == t_last, f"last successful time {t}, expected {t_last}")
    obs["last_successful_time"] = t
    s, term = i.bool_status()
    eq_status(s, OK, "fmi2GetBooleanStatus(fmi2Terminated)")
    check(term == 1, "fmi2Terminated is false after the discard")
    eq_status(i.step(), ERROR, "fmi2DoStep in StepFailed (not allowed)")
    check(i.phase() == spec.ERR, "fmi2Error in StepFailed did not lead to state error")
    # the way on: fmi2SetFMUstate with a state saved before
    eq_status(i.set_state(s_good), OK, "fmi2SetFMUstate(saved state) in StepFailed")
    check(i.phase() == spec.SC, "not back in StepComplete")
    i.t = t_before
    check(i.outputs()[1] == before, "outputs of the saved state")
    eq_status(i.step(), OK, "stepping on from the saved state")
    eq_status(i.terminate(), OK, "fmi2Terminate")
    return obs


# ------------------------------------------------------------------------- misc
def case_platform(key):
    f = fmu(key)
    tp = f.fn("fmi2GetTypesPlatform")()
    ver = f.fn("fmi2GetVersion")()
    check(tp == b"default", f"fmi2GetTypesPlatform = {tp!r}")
    check(ver == b"2.0", f"fmi2GetVersion = {ver!r}")
    return {"types_platform": tp.decode(), "version": ver.decode()}


def case_many_instances(key):
    insts = [drive(key, spec.SC) for _ in range(50)]
    for i in insts:
        eq_status(i.step(), OK, "step")
    for i in insts[::2]:
        i.free()
    for i in insts[1::2]:
        eq_status(i.step(), OK, "step after others were freed")
        i.free()
    return {"instances": 50}


def case_capacity(key):
    """Instantiate until fmi2Instantiate returns NULL: it must say it is full and how many
    instances it holds, and that is how many it gave; freeing one makes room again."""
    f = fmu(key)
    insts = []
    while len(insts) < 100_000:
        i = Inst(f)
        if not i.c:
            break
        insts.append(i)
    check(not i.c, "no limit within 100000 instances")
    full = next((m.message for m in i.messages if m.status == ERROR and
                 "instances are alive" in m.message), None)
    check(full is not None, f"NULL without a reason: {[m.message for m in i.messages]}")
    cap = int(full.split("fmi2Instantiate: ")[1].split()[0])
    check(cap == len(insts), f"{len(insts)} instances given, the message says {cap}: {full}")
    handles = {j.c for j in insts}
    check(len(handles) == cap, "two live instances share a handle")
    insts[cap // 2].free()
    again = drive(key, spec.SC)
    check(again.c == insts[cap // 2].c, "the freed slot is not the one reused")
    eq_status(again.step(), OK, "a step of the instance in the reused slot")
    check(not Inst(f).c, "full again")
    eq_status(insts[0].call("fmi2EnterInitializationMode"), OK, "the first instance still works")
    return {"capacity": cap, "message": full}


def case_setup_bad(key, variant):
    i = Inst(fmu(key))
    n0 = len(i.messages)
    st = {"stop_before_start": lambda: i.setup(start=1.0, stop=0.5),
          "nan_start": lambda: i.setup(start=math.nan),
          "inf_stop": lambda: i.setup(start=0.0, stop=math.inf),
          "neg_tol": lambda: i.setup(tol=-1.0)}[variant]()
    eq_status(st, ERROR, f"fmi2SetupExperiment({variant})")
    error_state_after(i, f"fmi2SetupExperiment({variant})")
    eq_status(i.init(), OK, "initialization after fmi2Reset")
    return {"returned": S[st], "log": (i.errors_since(n0) or [""])[0]}


# ------------------------------------------------------------------------- the wind's edges
def case_wind_edge(key, variant):
    """The wind at the edges of its arithmetic (fmu-wind/src/dryden.rs), each fmi2OK with
    finite outputs: an airspeed whose V h / L is infinite (the filters' limit exp(A h) = 0,
    Q = I, not NaN); an airspeed of 1e300, whose noise must stay (Q = I, not 0); a restored
    FMU state whose model copy of min_altitude is above 1000 ft (the altitude clamp must not
    panic: the step is not an internal error)."""
    i = drive(key, spec.SC)
    if variant == "forged_min_altitude":
        st, s = i.get_state()
        st, data = i.serialize(s)
        _, p, _ = fmi2.split_state(data)
        three = struct.pack("<d", 3.0)   # min_altitude's start value
        k = p.find(three)                # the model's own copy (serde), before the value store
        check(k >= 0 and p.find(three, k + 1) > k, "could not locate the two copies")
        st, s2 = i.deserialize(fmi2.forge_payload(data, p[:k] + struct.pack("<d", 1000.0)
                                                 + p[k + 8:]))
        eq_status(st, OK, "deserialize (the model's copy is not checked against the table)")
        eq_status(i.set_state(s2), OK, "set it")
        n0 = len(i.messages)
        st = i.step()
        eq_status(st, OK, f"a step with the restored min_altitude = 1000 m: {i.errors_since(n0)}")
        g, out = i.outputs()
        check(g == OK and all(math.isfinite(y) for y in out), f"outputs {out}")
        return {"returned": S[st]}
    x, h, n = {"airspeed_max_long_step": (1.7e308, 10.0, 1),
               "airspeed_1e300_noise": (1e300, 0.01, 5)}[variant]
    eq_status(i.set_reals(["airspeed"], [x]), OK, f"airspeed = {x}")
    seen = []
    for _ in range(n):
        eq_status(i.step(h), OK, f"a step of {h} s with airspeed = {x}")
        g, out = i.get_reals(["u_g", "v_g", "w_g"])
        check(g == OK and all(math.isfinite(y) for y in out), f"u_g v_g w_g {out}")
        seen.append(out)
    # a fresh stationary draw at every step (the correlation time is 0): never all zero, and
    # different from step to step
    check(all(y != 0.0 for out in seen for y in out), f"a component without noise: {seen}")
    check(len({tuple(o) for o in seen}) == n, f"repeated values: {seen}")
    return {"returned": S[OK], "turbulence": seen[-1]}


# ------------------------------------------------------------------------- registry
def cases() -> dict[str, tuple]:
    out: dict[str, tuple] = {}
    for key in FMUS:
        md = fmu_md(key)
        for state in states(key):
            for fn in MATRIX_FUNCTIONS:
                kinds = [None]
                if fn == "fmi2SetReal":
                    kinds = ["input", "fixed", "output", "empty"] + \
                        (["tunable"] if VARS[key]["tunable"] else [])
                elif fn in ("fmi2SetInteger", "fmi2SetBoolean"):
                    kinds = ["fixed"]
                elif fn == "fmi2SetString":
                    kinds = ["empty"]
                elif fn == "fmi2GetRealOutputDerivatives" and md.max_output_derivative_order:
                    kinds = ["differentiable"]   # VARS' output: the plant's x
                elif fn == "fmi2GetDirectionalDerivative" and md.provides_directional_derivative:
                    kinds = ["differentiable"]   # d x / d omega1 of the plant
                for kind in kinds:
                    cid = f"state/{key}/{state}/{fn}" + (f"/{kind}" if kind else "")
                    out[cid] = (case_state, key, state, fn, kind)
        for how in ("null", "zeros", "other_fmu", "freed", "mid_slot", "random"):
            for fn in MATRIX_FUNCTIONS:
                out[f"component/{key}/{how}/{fn}"] = (case_bad_component, key, how, fn)
        for variant in ("valid", "null_resource", "empty_name", "blank_name", "blank_name_tabs",
                        "null_name", "wrong_guid",
                        "other_fmu_guid", "empty_guid", "null_guid", "model_exchange", "type_99",
                        "uri_http", "uri_relative", "uri_empty", "uri_garbage", "uri_path",
                        "null_functions", "null_logger"):
            out[f"instantiate/{key}/{variant}"] = (case_instantiate, key, variant)
        for fn in ("fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString",
                   "fmi2SetReal", "fmi2SetInteger", "fmi2SetBoolean", "fmi2SetString"):
            for which in ("vr", "value"):
                out[f"null_array/{key}/{fn}/{which}"] = (case_null_array, key, fn, which)
        for fn in ("fmi2SetDebugLogging", "fmi2SetDebugLogging_null_entry", "fmi2GetStatus",
                   "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus",
                   "fmi2GetStringStatus", "fmi2GetFMUstate", "fmi2SetFMUstate",
                   "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize",
                   "fmi2SerializedFMUstateSize_null_state", "fmi2SerializeFMUstate",
                   "fmi2DeSerializeFMUstate", "fmi2DeSerializeFMUstate_null_state"):
            out[f"null_pointer/{key}/{fn}"] = (case_null_pointer, key, fn)
        for variant in ("get_unknown", "get_vr_max", "set_unknown", "get_real_on_boolean",
                        "get_real_on_integer", "get_integer_on_real", "get_boolean_on_real",
                        "set_boolean_on_real_input", "get_string_vr0", "set_string_vr0",
                        "set_output", "set_fixed_after_init", "set_enum_undeclared",
                        "partial_invalid_changes_nothing"):
            out[f"vr/{key}/{variant}"] = (case_vr, key, variant)
        for v in md.of(causality="input"):
            for which in BAD_VALUES:
                out[f"input/{key}/{v.name}/{which}"] = (case_input, key, v.name, which)
        for name, value in PARAMS[key]:
            out[f"param/{key}/{name}={value}"] = (case_param, key, name, value)
        for name, value, o, ov in PAIRS.get(key, []):
            out[f"param/{key}/{name}={value},{o}={ov}"] = (case_param, key, name, value, o, ov)
        out[f"param/{key}/read_in_init"] = (case_param_read_in_init, key)
        for which in [w for w in STEPS if w != "near_limit"]:
            out[f"step/{key}/{which}"] = (case_step, key, which)
        for variant in ("trunc_0", "trunc_1", "trunc_8", "trunc_13", "trunc_half", "trunc_minus1",
                        "pad_1", "pad_100", "random_same_size", "random_with_magic",
                        "bitflip_payload", "bad_version", "other_fmu", "forged_random_payload",
                        "forged_phase_7", "forged_short_payload", "wrong_size_serialize",
                        "foreign_state_pointer", "freed_state_pointer",
                        "roundtrip_other_instance", "forged_nan_values"):
            out[f"fmustate/{key}/{variant}"] = (case_fmustate, key, variant)
        out[f"slowstep/{key}/near_limit"] = (case_step, key, "near_limit")
        out[f"logger/{key}/percent"] = (case_logger_percent, key)
        for variant in ("unknown_category", "all_calls", "off_then_error", "instantiated_off"):
            out[f"logging/{key}/{variant}"] = (case_debug_logging, key, variant)
        for variant in {"plant": ("d_ext_x", "d_ext_phi", "d_ext_z", "omega", "pitch"),
                        "controller": ("meas_x", "x_ref", "meas_phi", "meas_psi"),
                        "wind": ("airspeed", "z", "z_neg")}[key]:
            out[f"diverge/{key}/{variant}"] = (case_diverge, key, variant)
        if key == "wind":
            for variant in ("airspeed_max_long_step", "airspeed_1e300_noise", "forged_min_altitude"):
                out[f"edge/{key}/{variant}"] = (case_wind_edge, key, variant)
        out[f"misc/{key}/platform"] = (case_platform, key)
        out[f"misc/{key}/many_instances"] = (case_many_instances, key)
        out[f"misc/{key}/capacity"] = (case_capacity, key)
        for variant in ("stop_before_start", "nan_start", "inf_stop", "neg_tol"):
            out[f"setup/{key}/{variant}"] = (case_setup_bad, key, variant)
    return out


def fmu_md(key):
    """The model description without loading the binary (case listing in the driver)."""
    root = fmi2.fmu_root()
    return fmi2.read_description(os.path.join(root, FMUS[key], "modelDescription.xml"))


# the cases run under valgrind by scripts/memcheck.sh (one process for all)
# The wind only where its own code runs (the layer's paths are the plant's and the
# controller's): its StepComplete row, its FMU states, the absurd inputs and edges, an
# initialization error, every function on a freed component (94 cases, about 4 s)
CORE_PREFIXES = ("state/plant/StepComplete/", "state/controller/StepComplete/",
                 "state/plant/Error/",
                 *(f"{g}/{k}/" for g in ("fmustate", "null_array", "null_pointer", "vr", "step",
                                         "instantiate", "logger") for k in ("plant", "controller")),
                 "diverge/plant/d_ext_x", "param/controller/eps_phi",
                 "component/plant/freed/", "component/controller/freed/",
                 "state/wind/StepComplete/", "fmustate/wind/", "diverge/wind/", "edge/wind/",
                 "param/wind/min_airspeed", "component/wind/freed/")
