"""The cases of the FMI 3.0 C-ABI suite (dist/fmi3/*.fmu). Each case is tiny and runs in its
own process (runner.py --fmi 3, driven by suite.py --fmi 3), returns a dict of observations
and raises AssertionError when a status differs from what the FMI 3.0 standard (spec3.py) or
the documented behaviour of the FMI 3.0 face requires.

Case ids: ``<group>/<FMU>/...``; ``cases()`` lists them all. Groups: state (every fmi3
function with valid arguments in every state), component (NULL, garbage, freed, foreign and
FMI 2.0 instances), cross (fmi2 functions on an FMI 3.0 instance), instantiate, null_array,
nvalues, null_pointer, vr, novar, input, param, step, diverge, fmustate, logging, logger,
enter_init, misc.
"""

from __future__ import annotations

import ctypes as C
import math
import os
import random
import struct

import fmi2
import fmi3
import spec3 as spec
from fmi3 import DISCARD, ERROR, OK, STATUS_NAMES, Inst

S = STATUS_NAMES
FMUS = {"plant": "QuadrotorPlant", "controller": "QuadrotorController", "wind": "QuadrotorWind"}
OTHER = {"plant": "controller", "controller": "plant", "wind": "plant"}


def fmu(key):
    return fmi3.Fmu.get(FMUS[key])


def check(cond, msg):
    if not cond:
        raise AssertionError(msg)


def sname(st):
    return S[st] if isinstance(st, int) and 0 <= st < len(S) else repr(st)


def eq_status(got, want, what):
    check(got == want, f"{what}: returned {sname(got)}, expected {S[want]}")


# per-FMU variables used by the cases (None: the FMU has no variable of that kind)
VARS = {
    "plant": dict(input="omega1", tunable="dist_gain_x", fixed="mass", int32="disturbance_seed",
                  int64=None, bool_fixed="disturbances", output="x", out_bool="on_ground"),
    "controller": dict(input="meas_x", tunable=None, fixed="mass", int32=None,
                       int64="control_law", bool_fixed="use_state_observer", output="omega1",
                       out_bool="rotor_saturated"),
    # the wind: no tunable parameter, no Boolean output (the Boolean reads take its fixed
    # Boolean parameter, allowed in the same states); an Int32 and an Enumeration (Int64)
    "wind": dict(input="z", tunable=None, fixed="mean_wind_speed", int32="seed",
                 int64="intensity", bool_fixed="turbulence", output="wind_x", out_bool=None),
}


def bool_var(key):
    """A Boolean variable to read: the output if the FMU has one, else its fixed parameter."""
    return VARS[key]["out_bool"] or VARS[key]["bool_fixed"]


# The input that makes the next step diverge (fmi3Discard, StepFailed); None: the FMU has no
# step it discards (the wind: exact for any step, altitude clamped, non-finite inputs refused
# when set), so its StepFailed row and its discard checks are left out.
DIVERGING = {"plant": ("d_ext_x", 1e12), "controller": ("meas_psi", 1e300), "wind": None}
# A step the model refuses by its own limit (1e9 internal steps); the wind has none (h = 1e6
# is fmi3OK): its way to Terminated is an argument error (h = -1).
REFUSED_STEP = {"plant": 1e6, "controller": 1e6, "wind": -1.0}


def states(key):
    """The states the matrix drives ``key`` to (no StepFailed for an FMU that never discards)."""
    return [s for s in spec.STATES if s != spec.SF or DIVERGING[key]]


# ------------------------------------------------------------------------- driving to a state
def drive(key: str, state: str, **kw) -> Inst:
    """A new instance brought into ``state`` by legal calls only."""
    i = Inst(fmu(key), **kw)
    check(bool(i.c), f"fmi3InstantiateCoSimulation returned NULL: {i.messages}")
    if state == spec.INST:
        pass
    elif state == spec.INIT:
        eq_status(i.enter_with(), OK, "fmi3EnterInitializationMode")
    else:
        eq_status(i.init(), OK, "fmi3ExitInitializationMode")
        eq_status(i.step(0.01), OK, "fmi3DoStep(0, 0.01)")
        if state == spec.TERM:
            eq_status(i.terminate(), OK, "fmi3Terminate")
        elif state == spec.ERR:
            # a step the model refuses (1e9 internal steps; the wind: h = -1): fmi3Error,
            # state Error
            h = REFUSED_STEP[key]
            eq_status(i.step(h), ERROR, f"fmi3DoStep(h = {h})")
        elif state == spec.SF:
            to_step_failed(i, key)
    got = i.phase()
    check(got == state, f"driving to {state}: the probe says {got}")
    return i


def diverging_input(key):
    check(DIVERGING[key] is not None, f"{key} has no step it discards")
    return DIVERGING[key]


def to_step_failed(i: Inst, key: str):
    """StepFailed as a flight gets there: an input that makes the next step diverge."""
    name, x = diverging_input(key)
    eq_status(i.set_reals([name], [x]), OK, f"fmi3SetFloat64({name} = {x})")
    st, ehn, term, early, last = i.do_step(i.t, 0.01)
    eq_status(st, DISCARD, f"fmi3DoStep after {name} = {x}")
    check(term == 1, f"terminateSimulation = {term} after a discarded step, expected true")
    check(last == i.t, f"lastSuccessfulTime = {last} after a discarded step, expected {i.t}")
    check(ehn == 0 and early == 0, f"eventHandlingNeeded = {ehn}, earlyReturn = {early}")


def terminated_after_error(i: Inst, what: str, saved=None, back=spec.SC):
    """After an fmi3Error: the instance is in Terminated (state Error, FMI 3.0 2.3.1: "If any
    function called in super state FMU State Settable returns fmi3Error, the FMU enters state
    Terminated"); getters answer, fmi3DoStep is refused naming the state; ``saved`` (an FMU
    state taken before the error, in state ``back``) restores a usable instance (2.2.4), or,
    without one, fmi3Reset does."""
    got = i.phase()
    check(got == spec.ERR, f"{what}: state after fmi3Error {got}, expected {spec.ERR}")
    n0 = len(i.messages)
    eq_status(i.call("fmi3DoStep", i.t, 0.01, 0, *([C.byref(arr("Boolean"))] * 3),
                     C.byref(arr("Float64"))), ERROR, f"fmi3DoStep after {what}")
    errs = " ".join(i.errors_since(n0))
    check("not allowed in state Error (FMI 3.0's Terminated)" in errs,
          f"the refused step does not say why: {errs!r}")
    if saved is not None:
        eq_status(i.set_state(saved), OK, f"fmi3SetFMUState(saved) after {what}")
        check(i.phase() == back, f"fmi3SetFMUState did not bring back {back}")
    else:
        eq_status(i.reset(), OK, f"fmi3Reset after {what}")
        check(i.phase() == spec.INST, "fmi3Reset did not bring back Instantiated")


def arr(ty, n=1, *vals):
    return (fmi3.CTYPES[ty] * max(n, 1))(*vals)


def vrs(*v):
    return (fmi3.vr_t * max(len(v), 1))(*v)


# ------------------------------------------------------------------------- valid calls
def unsupported_args(fn):
    """Valid-looking arguments for the functions the FMUs do not support."""
    v, r, u64, b = vrs(0), arr("Float64", 4), arr("UInt64", 4), arr("Boolean", 8)
    sz = C.byref(C.c_size_t())
    q = (C.c_int * 4)()
    return {
        "fmi3UpdateDiscreteStates": (C.byref(b, 0), C.byref(b, 1), C.byref(b, 2), C.byref(b, 3),
                                     C.byref(b, 4), C.byref(r)),
        "fmi3GetIntervalDecimal": (v, 1, r, q), "fmi3GetIntervalFraction": (v, 1, u64, u64, q),
        "fmi3GetShiftDecimal": (v, 1, r), "fmi3GetShiftFraction": (v, 1, u64, u64),
        "fmi3SetIntervalDecimal": (v, 1, r), "fmi3SetIntervalFraction": (v, 1, u64, u64),
        "fmi3SetShiftDecimal": (v, 1, r), "fmi3SetShiftFraction": (v, 1, u64, u64),
        "fmi3GetDirectionalDerivative": (v, 1, v, 1, r, 1, r, 1),
        "fmi3GetAdjointDerivative": (v, 1, v, 1, r, 1, r, 1),
        "fmi3GetNumberOfVariableDependencies": (10, sz),
        "fmi3GetVariableDependencies": (10, (C.c_size_t * 4)(), vrs(0, 0, 0, 0),
                                        (C.c_size_t * 4)(), (C.c_int * 4)(), 0),
        "fmi3GetOutputDerivatives": (v, 1, (C.c_int32 * 1)(1), r, 1),
        "fmi3CompletedIntegratorStep": (1, C.byref(b, 0), C.byref(b, 1)),
        "fmi3SetTime": (0.0,), "fmi3SetContinuousStates": (r, 1),
        "fmi3GetContinuousStateDerivatives": (r, 1), "fmi3GetEventIndicators": (r, 1),
        "fmi3GetContinuousStates": (r, 1), "fmi3GetNominalsOfContinuousStates": (r, 1),
        "fmi3GetNumberOfEventIndicators": (sz,), "fmi3GetNumberOfContinuousStates": (sz,),
        "fmi3ActivateModelPartition": (0, 0.0),
    }.get(fn, ())


def no_var_call(i: Inst, fn: str, n: int, vr=0, nvals=None):
    """A getter / setter of a type without variables with ``n`` value references."""
    ty = fn[7:]
    nv = n if nvals is None else nvals
    vr_a = vrs(*([vr] * n)) if n else None
    if ty == "Binary":
        return i.call(fn, vr_a, n, (C.c_size_t * max(nv, 1))(), (C.c_void_p * max(nv, 1))(), nv)
    if ty == "Clock":
        return i.call(fn, vr_a, n, arr("Clock", max(n, 1)))
    vals = arr(ty, max(nv, 1))
    if ty == "String" and fn.startswith("fmi3Set"):
        vals = (C.c_char_p * max(nv, 1))(*([b"x"] * max(nv, 1)))
    return i.call(fn, vr_a, n, vals, nv)


def call_valid(i: Inst, key: str, fn: str, kind: str | None):
    """Call ``fn`` with valid arguments; returns its status."""
    v = VARS[key]
    md = i.fmu.md
    if fn == "fmi3SetDebugLogging":
        return i.call(fn, 1, 0, None)
    if fn == "fmi3EnterInitializationMode":
        return i.enter_with()
    if fn == "fmi3ExitInitializationMode":
        return i.exit()
    if fn == "fmi3Terminate":
        return i.terminate()
    if fn == "fmi3Reset":
        return i.reset()
    if fn == "fmi3DoStep":
        t = i.t
        st, ehn, term, early, last = i.do_step(t, 0.01)
        if st == OK:
            check((ehn, term, early) == (0, 0, 0),
                  f"fmi3DoStep OK with eventHandlingNeeded/terminateSimulation/earlyReturn = "
                  f"{(ehn, term, early)}")
            check(last == t + 0.01, f"lastSuccessfulTime = {last}, expected {t + 0.01}")
            i.t = t + 0.01
        return st
    if kind == "differentiable" and fn == "fmi3GetOutputDerivatives":   # of the output, order 1
        return i.call(fn, vrs(md.by_name[v["output"]].vr), 1, (C.c_int32 * 1)(1),
                      arr("Float64", 1), 1)
    if kind == "differentiable":   # d output / d input, one seed, one sensitivity
        return i.call(fn, vrs(md.by_name[v["output"]].vr), 1, vrs(md.by_name[v["input"]].vr), 1,
                      arr("Float64", 1, 1.0), 1, arr("Float64", 1), 1)
    if fn in spec.UNSUPPORTED:
        return i.call(fn, *unsupported_args(fn))
    ty = fn[7:]
    if fn.startswith("fmi3Get") and ty in fmi3.TYPED:
        if kind == "empty":
            return i.call(fn, None, 0, None, 0)
        if ty == "Float64":
            name = md.by_name[v["output"]].vr if kind != "time" else i.fmu.time_vr
            st, val = i.get_reals([name])
            if st == OK and kind == "time":
                check(val[0] == i.t, f"time = {val[0]}, expected {i.t}")
            return st
        name = {"Int32": v["int32"], "Int64": v["int64"], "Boolean": bool_var(key)}[ty]
        return i.get_typed(ty, [name])[0]
    if fn.startswith("fmi3Set") and ty in fmi3.TYPED:
        if kind == "empty":
            return i.call(fn, None, 0, None, 0)
        if ty == "Float64":
            if kind == "time":
                return i.set_reals([i.fmu.time_vr], [0.0])
            var = md.by_name[v[kind]]
            return i.set_reals([var.name], [float(var.start) if var.start else 0.0])
        name = {"Int32": v["int32"], "Int64": v["int64"], "Boolean": v["bool_fixed"]}[ty]
        var = md.by_name[name]
        val = (1 if var.start == "true" else 0) if ty == "Boolean" else int(var.start)
        return i.set_typed(ty, [name], [val])
    if ty in fmi3.NO_VARIABLE_TYPES:
        return no_var_call(i, fn, 0)
    if fn == "fmi3GetFMUState":
        return i.get_state()[0]
    if fn in spec.FMU_STATE:
        st, s = i.get_state()
        eq_status(st, OK, "fmi3GetFMUState (preparing)")
        if fn == "fmi3SetFMUState":
            return i.set_state(s)
        if fn == "fmi3FreeFMUState":
            st, after = i.free_state(s)
            check(st != OK or after is None, "fmi3FreeFMUState did not set *FMUState to NULL")
            return st
        size = C.c_size_t()
        if fn == "fmi3SerializedFMUStateSize":
            return i.call(fn, s, C.byref(size))
        eq_status(i.call("fmi3SerializedFMUStateSize", s, C.byref(size)), OK,
                  "fmi3SerializedFMUStateSize (preparing)")
        buf = (C.c_ubyte * size.value)()
        st = i.call("fmi3SerializeFMUState", s, buf, size.value)
        if fn == "fmi3SerializeFMUState":
            return st
        return i.deserialize(bytes(buf))[0]
    raise KeyError(fn)


MATRIX_FUNCTIONS = [f for f in fmi3.ALL_FUNCTIONS
                    if f not in ("fmi3GetVersion", "fmi3InstantiateModelExchange",
                                 "fmi3InstantiateCoSimulation",
                                 "fmi3InstantiateScheduledExecution")]


def matrix_kinds(key, fn):
    v = VARS[key]
    ty = fn[7:] if fn[4:7] in ("Get", "Set") else None
    if fn == "fmi3GetFloat64":
        return ["output", "time"]
    if fn == "fmi3SetFloat64":
        return ["input", "fixed", "output", "empty", "time"] + (["tunable"] if v["tunable"] else [])
    if ty in ("Int32", "Int64"):
        return ["fixed" if v[ty.lower()] else "empty"] if fn.startswith("fmi3Set") else \
            ["value" if v[ty.lower()] else "empty"]
    if fn == "fmi3SetBoolean":
        return ["fixed"]
    if ty in fmi3.NO_VARIABLE_TYPES:
        return ["empty"]
    if fn == "fmi3GetOutputDerivatives" and fmu_md(key).max_output_derivative_order:
        return ["differentiable"]   # VARS' output: the plant's x
    if fn in ("fmi3GetDirectionalDerivative", "fmi3GetAdjointDerivative") \
            and fmu_md(key).provides_directional_derivatives:
        return ["differentiable"]   # d x / d omega1 of the plant
    return [None]


def case_state(key, state, fn, kind=None):
    i = drive(key, state)
    if fn == "fmi3FreeInstance":
        i.free()
        return {"returned": "(void)", "expected": "(void)"}
    want, nxt = spec.expect(fn, state, kind)
    st = call_valid(i, key, fn, kind)
    eq_status(st, want, f"{fn} in {state}")
    got = i.phase()
    check(got == nxt, f"{fn} in {state}: state afterwards {got}, expected {nxt}")
    if fn in spec.UNSUPPORTED and st != OK:
        m = i.messages[-4:]
        check(any("not supported" in x.message or "not allowed" in x.message for x in m),
              f"{fn}: no reason given: {m}")
    i.free()
    return {"returned": S[st], "expected": S[want], "after": got}


# ------------------------------------------------------------------------- bad instances
def comp_call(f: fmi3.Fmu, fn: str, c):
    """Call ``fn`` with instance ``c`` and otherwise valid-looking arguments."""
    v, r = vrs(0), arr("Float64")
    st = C.c_void_p()
    size = C.c_size_t()
    b = arr("Boolean", 4)
    ty = fn[7:]
    if fn in spec.UNSUPPORTED:
        args = unsupported_args(fn)
    elif fn == "fmi3SetDebugLogging":
        args = (1, 0, None)
    elif fn == "fmi3EnterInitializationMode":
        args = (0, 0.0, 0.0, 0, 0.0)
    elif fn == "fmi3DoStep":
        args = (0.0, 0.01, 0, C.byref(b, 0), C.byref(b, 1), C.byref(b, 2), C.byref(r))
    elif fn[4:7] in ("Get", "Set") and ty in fmi3.CTYPES:
        if ty == "Binary":
            args = (v, 1, (C.c_size_t * 1)(), (C.c_void_p * 1)(), 1)
        elif ty == "Clock":
            args = (v, 1, arr("Clock"))
        else:
            args = (v, 1, arr(ty), 1)
    else:
        args = {
            "fmi3GetFMUState": (C.byref(st),), "fmi3SetFMUState": (None,),
            "fmi3FreeFMUState": (C.byref(st),),
            "fmi3SerializedFMUStateSize": (None, C.byref(size)),
            "fmi3SerializeFMUState": (None, (C.c_ubyte * 8)(), 8),
            "fmi3DeserializeFMUState": ((C.c_ubyte * 8)(), 8, C.byref(st)),
        }.get(fn, ())
    return f.fn(fn)(c, *args)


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
        i.free()
    elif how == "mid_slot":
        keep = drive(key, spec.SC)
        c = keep.c + 4
    elif how == "fmi2_instance":
        msgs = []
        c, keep = fmi3.fmi2_instantiate(f, msgs)
        check(bool(c), f"fmi2Instantiate (the FMI 2.0 face of the same binary) failed: {msgs}")
        r = comp_call(f, fn, c)
        if fn != "fmi3FreeInstance":
            eq_status(r, ERROR, f"{fn}(an FMI 2.0 instance)")
        errs = [m.message for m in msgs if m.status == fmi2.ERROR and fn in m.message]
        check(errs and "FMI 2.0" in errs[0],
              f"{fn}(FMI 2.0 instance): no error through the instance's logger: {msgs}")
        # the FMI 2.0 instance is untouched (not freed, not moved)
        st2 = f.fn("fmi2SetupExperiment")(c, 0, 0.0, 0.0, 0, 0.0)
        check(st2 == fmi2.OK, f"the FMI 2.0 instance after {fn}: fmi2SetupExperiment -> {st2}")
        f.fn("fmi2FreeInstance")(c)
        return {"returned": "(void)" if fn == "fmi3FreeInstance" else S[r], "log": errs[0]}
    elif how == "random":
        rng = random.Random(f"{key}/{fn}")
        cs = [rng.getrandbits(64) or 1 for _ in range(8)] + [0x10, 0xdeadbeef, 2**64 - 8]
        for c in cs:
            r = comp_call(f, fn, c)
            if fn != "fmi3FreeInstance":
                eq_status(r, ERROR, f"{fn}(random instance {c:#x})")
        return {"pointers": len(cs),
                "returned": "fmi3Error" if fn != "fmi3FreeInstance" else "(void)"}
    else:
        raise KeyError(how)
    r = comp_call(f, fn, c)
    if how in ("mid_slot", "other_fmu"):
        eq_status(keep.step(), OK, f"a step of the live instance after {fn}({how})")
    if fn != "fmi3FreeInstance":
        eq_status(r, ERROR, f"{fn}({how} instance)")
        return {"returned": S[r], "expected": "fmi3Error"}
    return {"returned": "(void)", "expected": "(void), no crash"}


FMI2_COMPONENT_FUNCTIONS = [fn for fn in fmi2.ALL_FUNCTIONS
                            if fn not in ("fmi2GetTypesPlatform", "fmi2GetVersion",
                                          "fmi2Instantiate")]


def case_cross(key, fn):
    """An FMI 3.0 instance handed to an fmi2 function of the same binary: fmi2Error, and
    the instance is untouched."""
    import cases as cases2
    i = drive(key, spec.SC)
    n0 = len(i.messages)
    r = cases2.comp_call(i.fmu, fn, i.c)
    if fn != "fmi2FreeInstance":
        eq_status(r, fmi2.ERROR, f"{fn}(an FMI 3.0 instance)")
    errs = i.errors_since(n0)
    check(errs and fn in errs[0] and "FMI 3.0" in errs[0],
          f"{fn}(FMI 3.0 instance): no error naming it through logMessage: {i.messages[n0:]}")
    check(i.phase() == spec.SC, "state changed")
    eq_status(i.step(), OK, f"a step after {fn}")
    return {"returned": "(void)" if fn == "fmi2FreeInstance" else fmi2.STATUS_NAMES[r],
            "log": errs[0]}


# ------------------------------------------------------------------------- instantiation
INSTANTIATE = ("valid", "null_resource", "visible", "early_return_allowed", "logging_on",
               "required_zero_null", "empty_name", "null_name", "wrong_token",
               "other_fmu_token", "fmi2_guid", "empty_token", "null_token", "event_mode_used",
               "required_intermediate", "null_logger", "null_logger_bad_token",
               "model_exchange", "scheduled_execution", "model_exchange_null_logger",
               "blank_name", "blank_name_logging_off", "blank_name_null_logger")


def case_instantiate(key, variant):
    f = fmu(key)
    kw = {}
    expect_null = True
    if variant in ("valid", "null_resource", "visible", "early_return_allowed", "logging_on",
                   "required_zero_null", "null_logger"):
        expect_null = False
        kw = {"null_resource": dict(resource=None), "early_return_allowed":
              dict(early_return=True), "logging_on": dict(logging_on=True),
              "required_zero_null": dict(required=None, n_required=0),
              "null_logger": dict(logger=False)}.get(variant, {})
    elif variant == "empty_name":
        kw = dict(name="")
    elif variant == "blank_name":
        # FMI 3.0, 2.3.1: "must have at least one character that is not a white space"
        kw = dict(name="   ")
    elif variant == "blank_name_logging_off":
        # the reason reaches logMessage although loggingOn = false: "If a NULL pointer is
        # returned, then instantiation failed. In that case, the FMU must call logMessage"
        kw = dict(name=" \t\n ", logging_on=False)
    elif variant == "blank_name_null_logger":
        kw = dict(name="  ", logger=False)
    elif variant == "null_name":
        kw = dict(name=None)
    elif variant == "wrong_token":
        kw = dict(token="{00000000-0000-0000-0000-000000000000}")
    elif variant == "other_fmu_token":
        kw = dict(token=fmi3.other(f).token)
    elif variant == "fmi2_guid":
        kw = dict(token=fmi3.fmi2_guid(f.id))
    elif variant == "empty_token":
        kw = dict(token="")
    elif variant == "event_mode_used":
        kw = dict(event_mode=True)
    elif variant == "required_intermediate":
        kw = dict(required=[f.md.by_name[VARS[key]["input"]].vr])
    elif variant == "null_logger_bad_token":
        kw = dict(logger=False, token="{bad}")
    elif variant in ("null_token", "model_exchange", "scheduled_execution",
                     "model_exchange_null_logger"):
        i = Inst(f, instantiate=False)
        lg = C.cast(i._logger, C.c_void_p)
        if variant == "null_token":
            c = f.fn("fmi3InstantiateCoSimulation")(b"x", None, f.resource_path.encode(), 0, 0,
                                                    0, 0, None, 0, None, lg, None)
        elif variant.startswith("model_exchange"):
            c = f.fn("fmi3InstantiateModelExchange")(
                b"x", f.token.encode(), f.resource_path.encode(), 0, 0, None,
                None if variant.endswith("null_logger") else lg)
        else:
            c = f.fn("fmi3InstantiateScheduledExecution")(
                b"x", f.token.encode(), f.resource_path.encode(), 0, 0, None, lg, None, None,
                None)
        if variant.startswith("model_exchange") and f.md.has_model_exchange:
            # the plant is also a Model Exchange FMU (cases_me3.py flies it): an instance
            check(bool(c), f"{variant}: NULL, expected a Model Exchange instance")
            f.fn("fmi3FreeInstance")(c)
            return {"returned": "instance (Model Exchange)"}
        check(not c, f"{variant}: an instance was returned, expected NULL")
        if not variant.endswith("null_logger"):
            errs = [m for m in i.messages if m.status == ERROR]
            check(errs, f"{variant}: NULL without a log message")
            return {"returned": "NULL", "log": errs[0].message}
        return {"returned": "NULL"}
    else:
        raise KeyError(variant)
    i = Inst(f, **kw)
    if expect_null:
        check(not i.c, f"fmi3InstantiateCoSimulation({variant}) returned an instance")
        if not i.has_logger:
            return {"returned": "NULL"}
        errs = [m for m in i.messages if m.status == ERROR and m.category == "logStatusError"
                and "fmi3InstantiateCoSimulation" in m.message]
        check(errs, f"{variant}: NULL without an error log line naming the function")
        return {"returned": "NULL", "log": errs[0].message}
    check(bool(i.c), f"fmi3InstantiateCoSimulation({variant}) returned NULL: {i.messages}")
    eq_status(i.init(), OK, "initialization")
    eq_status(i.step(), OK, "a step")
    if variant == "null_logger":
        # errors still return fmi3Error, no logger to call (and no crash); Terminated after
        eq_status(i.call("fmi3DoStep", i.t, -1.0, 0, None, None, None, None), ERROR,
                  "a bad call without a logger")
        eq_status(i.step(), ERROR, "a step after it (Terminated)")
        eq_status(i.reset(), OK, "fmi3Reset")
        eq_status(i.init(), OK, "initialization after fmi3Reset")
        i.t = 0.0
        eq_status(i.step(), OK, "a step after fmi3Reset")
    i.free()
    return {"returned": "instance"}


# ------------------------------------------------------------------------- NULL arrays, nValues
TYPED_FUNCTIONS = [f"fmi3{gs}{t}" for t in fmi3.TYPED for gs in ("Get", "Set")]


def typed_var(key, fn):
    """A variable that ``fn`` may address, for the argument checks."""
    v, ty = VARS[key], fn[7:]
    setter = fn.startswith("fmi3Set")
    if ty == "Float64":
        return v["input"] if setter else v["output"]
    if ty == "Boolean":
        return v["bool_fixed"] if setter else bool_var(key)
    return v[ty.lower()]


def case_null_array(key, fn, which):
    state = spec.INIT if fn.startswith("fmi3Set") else spec.SC
    i = drive(key, state)
    ty = fn[7:]
    if ty in fmi3.NO_VARIABLE_TYPES:
        # vr NULL with nValueReferences = 1 (there are no values to be NULL for)
        n0 = len(i.messages)
        if ty == "Clock":
            st = i.call(fn, None, 1, arr("Clock"))
        elif ty == "Binary":
            st = i.call(fn, None, 1, (C.c_size_t * 1)(), (C.c_void_p * 1)(), 1)
        else:
            st = i.call(fn, None, 1, arr(ty), 1)
    else:
        name = typed_var(key, fn) or VARS[key]["output"]
        vr = vrs(i.fmu.md.by_name[name].vr)
        a, b = (None, arr(ty)) if which == "vr" else (vr, None)
        n0 = len(i.messages)
        st = i.call(fn, a, 1, b, 1)
    eq_status(st, ERROR, f"{fn}({which} = NULL, n = 1)")
    terminated_after_error(i, f"{fn}({which} = NULL)")
    return {"returned": S[st], "log": (i.errors_since(n0) or [""])[0]}


def case_nvalues(key, fn, variant):
    """nValues != nValueReferences: fmi3Error, nothing read or applied."""
    setter = fn.startswith("fmi3Set")
    i = drive(key, spec.INIT if setter else spec.SC)
    ty = fn[7:]
    n0 = len(i.messages)
    if ty in fmi3.NO_VARIABLE_TYPES:
        nvr, nv = (0, 1) if variant == "more" else (1, 0)
        st = no_var_call(i, fn, nvr, nvals=nv)
    else:
        name = typed_var(key, fn)
        if name is None:
            name = VARS[key]["output"] if not setter else VARS[key]["input"]
            ty_ok = False
        else:
            ty_ok = True
        vr = i.fmu.md.by_name[name].vr
        nvr, nv = {"more": (1, 2), "fewer": (2, 1), "zero": (1, 0), "vr_zero": (0, 1)}[variant]
        a = vrs(*([vr] * max(nvr, 1)))
        vals = arr(ty, 4)
        if setter and ty_ok:
            var = i.fmu.md.by_name[name]
            start = float(var.start) if var.start and var.start not in ("true", "false") else 0
            start = start if ty == "Float64" else int(start)
            before = i.get(name)[1]
            vals = arr(ty, 4, *([start + (1 if ty == "Float64" else 0)] * 4)) \
                if ty != "Boolean" else arr(ty, 4, *([0 if var.start == "true" else 1] * 4))
        elif not setter:
            vals = arr(ty, 4, *([77] * 4)) if ty != "Float64" else arr(ty, 4, *([77.5] * 4))
        st = i.call(fn, a, nvr, vals, nv)
        if not setter:
            check(list(vals)[:4] == list(arr(ty, 4, *([77] * 4) if ty != "Float64"
                                             else [77.5] * 4)),
                  f"{fn} wrote values although it failed")
        elif ty_ok:
            check(i.get(name)[1] == before, f"{fn} applied a value although it failed")
    eq_status(st, ERROR, f"{fn}({variant}: nValueReferences = {nvr}, nValues = {nv})")
    return {"returned": S[st], "log": (i.errors_since(n0) or [""])[0]}


NULL_POINTERS = ("fmi3SetDebugLogging", "fmi3SetDebugLogging_null_entry",
                 "fmi3DoStep_eventHandlingNeeded", "fmi3DoStep_terminateSimulation",
                 "fmi3DoStep_earlyReturn", "fmi3DoStep_lastSuccessfulTime",
                 "fmi3GetFMUState", "fmi3SetFMUState", "fmi3FreeFMUState",
                 "fmi3FreeFMUState_null_inner", "fmi3SerializedFMUStateSize",
                 "fmi3SerializedFMUStateSize_null_state", "fmi3SerializeFMUState",
                 "fmi3SerializeFMUState_null_state", "fmi3DeserializeFMUState",
                 "fmi3DeserializeFMUState_null_state")


def case_null_pointer(key, which):
    i = drive(key, spec.SC)
    st, s = i.get_state()
    n0 = len(i.messages)
    fn = which.split("_")[0]
    t_before = i.t
    if which == "fmi3SetDebugLogging":
        r = i.call(fn, 1, 2, None)
    elif which == "fmi3SetDebugLogging_null_entry":
        r = i.call(fn, 1, 1, (C.c_char_p * 1)())
    elif fn == "fmi3DoStep":
        r = i.do_step(i.t, 0.01, null=which.split("_")[1])[0]
    elif which == "fmi3GetFMUState":
        r = i.call(fn, None)
    elif which == "fmi3SetFMUState":
        r = i.call(fn, None)
    elif which.startswith("fmi3FreeFMUState"):
        # FMI 3.0: "If *FMUState is NULL, the call is ignored"; a NULL FMUState pointer too
        r = i.call(fn, None) if which == "fmi3FreeFMUState" else \
            i.call(fn, C.byref(C.c_void_p()))
        eq_status(r, OK, f"{which}")
        return {"returned": S[r]}
    elif which == "fmi3SerializedFMUStateSize":
        r = i.call(fn, s, None)
    elif which == "fmi3SerializedFMUStateSize_null_state":
        r = i.call(fn, None, C.byref(C.c_size_t()))
    elif which == "fmi3SerializeFMUState":
        size = C.c_size_t()
        i.call("fmi3SerializedFMUStateSize", s, C.byref(size))
        r = i.call(fn, s, None, size.value)
    elif which == "fmi3SerializeFMUState_null_state":
        r = i.call(fn, None, (C.c_ubyte * 8)(), 8)
    elif which == "fmi3DeserializeFMUState":
        r = i.call(fn, None, 100, C.byref(C.c_void_p()))
    elif which == "fmi3DeserializeFMUState_null_state":
        r = i.call(fn, (C.c_ubyte * 4)(), 4, None)
    else:
        raise KeyError(which)
    eq_status(r, ERROR, f"{which} (NULL pointer)")
    check(i.time()[1] == t_before, "time changed")
    terminated_after_error(i, f"{which} (NULL pointer)", saved=s)
    return {"returned": S[r], "log": (i.errors_since(n0) or [""])[0]}


# ------------------------------------------------------------------------- value references
VR_VARIANTS = ("get_unknown", "get_vr_max", "set_unknown", "get_past_time", "get_f64_on_boolean",
               "get_f64_on_int", "get_int32_on_f64", "get_int64_on_f64", "get_boolean_on_f64",
               "get_int_wrong_width", "set_boolean_on_f64_input", "get_time", "get_time_init",
               "get_time_int32", "get_time_int64", "set_time", "set_time_instantiated",
               "set_time_init", "set_output", "set_fixed_after_init", "set_enum_undeclared",
               "set_int64_huge", "partial_invalid_changes_nothing", "set_int32_range",
               "get_mixed_with_time")


def case_vr(key, variant):
    v = VARS[key]
    i = drive(key, spec.SC)
    md = i.fmu.md
    nvars = len(md.variables)  # includes `time`
    n0 = len(i.messages)
    want = ERROR
    state_after = spec.SC
    if variant == "get_unknown":
        st = i.get_reals([nvars + 1000])[0]
    elif variant == "get_vr_max":
        st = i.get_reals([0xFFFFFFFF])[0]
    elif variant == "set_unknown":
        st = i.set_reals([nvars + 1], [0.0])
    elif variant == "get_past_time":
        st = i.get_reals([i.fmu.time_vr + 1])[0]
    elif variant == "get_f64_on_boolean":
        st = i.get_reals([bool_var(key)])[0]
    elif variant == "get_f64_on_int":
        st = i.get_reals([v["int32"] or v["int64"]])[0]
    elif variant == "get_int32_on_f64":
        st = i.get_typed("Int32", [v["output"]])[0]
    elif variant == "get_int64_on_f64":
        st = i.get_typed("Int64", [v["output"]])[0]
    elif variant == "get_boolean_on_f64":
        st = i.get_typed("Boolean", [v["output"]])[0]
    elif variant == "get_int_wrong_width":
        # FMI 3.0: an Int32 variable is read with fmi3GetInt32 only, an Enumeration with
        # fmi3GetInt64 only
        st = (i.get_typed("Int64", [v["int32"]]) if v["int32"]
              else i.get_typed("Int32", [v["int64"]]))[0]
    elif variant == "set_boolean_on_f64_input":
        st = i.set_typed("Boolean", [v["input"]], [1])
    elif variant in ("get_time", "get_time_init"):
        if variant == "get_time_init":
            i = drive(key, spec.INIT)
            state_after = spec.INIT
        st, t = i.time()
        eq_status(st, OK, "fmi3GetFloat64(time)")
        check(t == i.t, f"time = {t}, expected {i.t}")
        return {"returned": S[st], "time": t}
    elif variant == "get_time_int32":
        st = i.get_typed("Int32", [i.fmu.time_vr])[0]
    elif variant == "get_time_int64":
        st = i.get_typed("Int64", [i.fmu.time_vr])[0]
    elif variant in ("set_time", "set_time_instantiated", "set_time_init"):
        if variant != "set_time":
            state_after = spec.INST if variant == "set_time_instantiated" else spec.INIT
            i = drive(key, state_after)
            n0 = len(i.messages)
        st = i.set_reals([i.fmu.time_vr], [5.0])
        if state_after != spec.INST:
            check(i.time()[1] == i.t, "time changed by a refused set")
    elif variant == "set_output":
        st = i.set_reals([v["output"]], [1.0])
    elif variant == "set_fixed_after_init":
        st = i.set_reals([v["fixed"]], [1.0])
    elif variant in ("set_enum_undeclared", "set_int64_huge", "set_int32_range"):
        i = drive(key, spec.INIT)
        state_after = spec.INIT
        n0 = len(i.messages)
        if variant == "set_int32_range":
            if key != "plant":
                return {"skipped": "no Int32 variable with min/max"}
            st = i.set_typed("Int32", ["sensor_delay_samples"], [1001])  # max = 1000
        elif v["int64"]:
            x = 77 if variant == "set_enum_undeclared" else 2**40 + 1
            st = i.set_typed("Int64", [v["int64"]], [x])
        else:  # plant: an Int32 without min/max: any int32 is legal
            st = i.set_typed("Int32", [v["int32"]], [2**31 - 1])
            eq_status(st, OK, "fmi3SetInt32(disturbance_seed = 2^31-1)")
            return {"returned": S[st]}
    elif variant == "partial_invalid_changes_nothing":
        before = i.get_reals([v["input"]])[1][0]
        st = i.set_reals([v["input"], nvars + 5], [before + 1.0, 0.0])
        after = i.get_reals([v["input"]])[1][0]
        check(after == before, f"a rejected fmi3SetFloat64 applied a value ({before} -> {after})")
    elif variant == "get_mixed_with_time":
        st, vals = i.get_reals([v["output"], i.fmu.time_vr, v["output"]])
        eq_status(st, OK, "fmi3GetFloat64([output, time, output])")
        check(vals[1] == i.t and vals[0] == vals[2], f"values {vals}")
        return {"returned": S[st]}
    else:
        raise KeyError(variant)
    eq_status(st, want, variant)
    if state_after != spec.INST:
        eq_status(i.get_reals([v["output"]])[0], OK, "getters answer after fmi3Error")
    terminated_after_error(i, variant)
    return {"returned": S[st], "log": (i.errors_since(n0) or [""])[0]}


def case_novar(key, fn, variant):
    """A type without variables: any value reference is fmi3Error naming the type."""
    i = drive(key, spec.INIT if fn.startswith("fmi3Set") else spec.SC)
    n0 = len(i.messages)
    vr = {"vr0": 0, "vr_output": i.fmu.md.by_name[VARS[key]["output"]].vr,
          "vr_time": i.fmu.time_vr}[variant]
    st = no_var_call(i, fn, 1, vr=vr)
    eq_status(st, ERROR, f"{fn}(vr = {vr})")
    errs = i.errors_since(n0)
    check(errs and fn[7:] in errs[0], f"the error does not name the type: {errs}")
    return {"returned": S[st], "log": errs[0]}


# ------------------------------------------------------------------------- inputs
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
        eq_status(st, ERROR, f"fmi3SetFloat64({name} = {x})")
        msg = " ".join(i.errors_since(n0))
        check(name in msg, f"the error does not name {name}: {msg!r}")
        check(i.get_reals([name])[1][0] == prev, "a rejected value was applied")
        terminated_after_error(i, f"fmi3SetFloat64({name} = {x})")
        obs["log"] = msg
        return obs
    g, out = i.outputs()
    if g == OK:
        check(all(math.isfinite(y) for y in out), "a non-finite output with fmi3OK")
    t0 = i.t
    s, ehn, term, early, last = i.do_step(i.t, 0.01)
    obs["step"] = S[s]
    if s == OK:
        i.t += 0.01
        g2, out2 = i.outputs()
        check(g2 != OK or all(math.isfinite(y) for y in out2), "non-finite output after fmi3OK")
        check(term == 0, "terminateSimulation with fmi3OK")
    else:
        check(s in (DISCARD, ERROR), f"step returned {sname(s)}")
        if s == DISCARD:
            check(term == 1 and last == t0, f"discard: terminateSimulation {term}, last {last}")
        g3, out3 = i.outputs()
        if g3 == OK:
            check(out3 == before or out3 == out, "outputs changed by a failed step")
        obs["after"] = i.phase()
    return obs


# ------------------------------------------------------------------------- parameters
PARAMS = {"plant": [("mass", 0.0), ("mass", -1.0), ("mass", math.nan), ("theta0", 1.6),
                    ("sensor_delay_samples", -1)],
          "controller": [("mass", 0.0), ("eps_phi", 0.0), ("tilt_max", 2.0),
                         ("mass", math.inf)],
          # fmu-wind/src/variables.rs: min 0 refused when set, > 0 and < 304.8 m at
          # initialization, finiteness, the Intensity items
          "wind": [("mean_wind_speed", -1.0), ("mean_wind_speed", math.nan), ("min_airspeed", 0.0),
                   ("min_altitude", 0.0), ("min_altitude", 304.8), ("min_altitude", 400.0),
                   ("mean_wind_direction", math.inf), ("intensity", 5)]}


def case_param(key, name, value):
    i = drive(key, spec.INIT)
    n0 = len(i.messages)
    st = i.set(name, value)
    obs = {"param": name, "value": value}
    if st == ERROR:
        msg = " ".join(i.errors_since(n0))
        check(name in msg, f"the set-time error does not name {name}: {msg!r}")
        terminated_after_error(i, f"fmi3Set({name} = {value})")
        obs.update(rejected_at="fmi3Set (set time)", log=msg)
        return obs
    eq_status(st, OK, f"fmi3Set({name} = {value})")
    n0 = len(i.messages)
    eq_status(i.exit(), ERROR, f"fmi3ExitInitializationMode with {name} = {value}")
    msg = " ".join(i.errors_since(n0))
    check(name in msg, f"the error does not name {name}: {msg!r}")
    obs.update(rejected_at="fmi3ExitInitializationMode", log=msg, after=i.phase())
    check(obs["after"] == spec.ERR, f"state after a failed initialization: {obs['after']}")
    eq_status(i.reset(), OK, "fmi3Reset")
    eq_status(i.init(), OK, "re-initialization after fmi3Reset")
    eq_status(i.step(), OK, "a step")
    return obs


# ------------------------------------------------------------------------- step sizes
STEPS = {"zero": 0.0, "neg": -0.01, "negzero": -0.0, "tiny": 1e-12, "huge": 1e6,
         "nan": math.nan, "inf": math.inf, "ninf": -math.inf, "big_ok": 10.0,
         "t_mismatch": "t", "t_nan": "tn", "t_inf": "ti", "past_stop": "stop",
         "no_prior": "np", "stop_exact": "stop_ok"}


def case_step(key, which):
    h = STEPS[which]
    i = drive(key, spec.SC)
    t_before = i.t
    st0, before = i.outputs()
    n0 = len(i.messages)
    t, hh, no_prior = i.t, h, False
    if h == "t":
        t, hh = i.t + 0.5, 0.01
    elif h == "tn":
        t, hh = math.nan, 0.01
    elif h == "ti":
        t, hh = math.inf, 0.01
    elif h == "np":
        hh, no_prior = 0.01, True
    elif h in ("stop", "stop_ok"):
        i = Inst(fmu(key))
        eq_status(i.enter_with(stop=0.05), OK, "fmi3EnterInitializationMode(stop = 0.05)")
        eq_status(i.exit(), OK, "exit")
        st0, before = i.outputs()
        n0 = len(i.messages)
        t, hh, t_before = 0.0, (0.1 if h == "stop" else 0.05), 0.0
    _, saved = i.get_state()
    st, ehn, term, early, last = i.do_step(t, hh, no_prior)
    # h = 1e6: beyond the plant's and controller's internal-step limit, not the wind's
    want = OK if which in ("tiny", "big_ok", "no_prior", "stop_exact") or \
        (which == "huge" and REFUSED_STEP[key] != hh) else ERROR
    obs = {"h": repr(h), "returned": sname(st), "log": (i.errors_since(n0) or [""])[0]}
    eq_status(st, want, f"fmi3DoStep(t = {t}, h = {hh!r})")
    after = i.phase()
    obs["after"] = after
    if st == OK:
        check(last == t + hh and term == 0 and ehn == 0 and early == 0,
              f"outputs of a good step: last {last}, term {term}, ehn {ehn}, early {early}")
        check(i.time()[1] == t + hh, "time after the step")
    else:
        # an argument error and the step the model refuses alike: Terminated
        check(after == spec.ERR, f"state after the refused step {after}")
        g, out = i.outputs()
        check(g == OK, "outputs readable")
        check(out == before, "outputs changed by the refused step")
        terminated_after_error(i, f"fmi3DoStep(t = {t}, h = {hh!r})", saved=saved)
        i.t = t_before
        eq_status(i.step(0.01), OK, "stepping goes on from the saved state")
    return obs


# ------------------------------------------------------------------------- divergence
def case_diverge(key):
    i = drive(key, spec.SC)
    st, s_good = i.get_state()
    _, before = i.outputs()
    t_before = i.t
    name, x = diverging_input(key)
    eq_status(i.set_reals([name], [x]), OK, f"fmi3SetFloat64({name} = {x})")
    _, last_good = i.outputs()
    n0 = len(i.messages)
    st, ehn, term, early, last = i.do_step(i.t, 0.01)
    eq_status(st, DISCARD, "the diverging step")
    check(term == 1, "terminateSimulation is false after the discard")
    check(last == t_before, f"lastSuccessfulTime {last}, expected {t_before}")
    msgs = [m.message for m in i.messages[n0:] if m.status == DISCARD]
    check(msgs and "fmi3DoStep" in msgs[0], f"no discard message naming fmi3DoStep: {msgs}")
    check(i.phase() == spec.SF, "not in StepFailed")
    g, after = i.outputs()
    eq_status(g, OK, "fmi3GetFloat64 after the failure")
    check(after == last_good, "outputs after the failure differ from the last good values")
    check(i.time()[1] == t_before, "time after the failure")
    eq_status(i.step(), ERROR, "fmi3DoStep in StepFailed")
    check(i.phase() == spec.ERR, "fmi3Error in StepFailed did not enter Terminated")
    eq_status(i.set_reals([name], [0.0]), ERROR, "fmi3SetFloat64 after it")
    eq_status(i.set_state(s_good), OK, "fmi3SetFMUState(saved state) in StepFailed")
    check(i.phase() == spec.SC, "not back in StepComplete")
    check(i.outputs()[1] == before, "outputs of the saved state")
    eq_status(i.step(), OK, "stepping on from the saved state")
    eq_status(i.terminate(), OK, "fmi3Terminate")
    # and the standard's way: discard, then fmi3Terminate
    j = drive(key, spec.SF)
    eq_status(j.terminate(), OK, "fmi3Terminate in StepFailed")
    check(j.phase() == spec.TERM, "not Terminated")
    return {"input": f"{name} = {x}", "returned": S[st], "log": msgs[0],
            "last_successful_time": last}


# ------------------------------------------------------------------------- FMU states
FMUSTATE = ("trunc_0", "trunc_13", "trunc_half", "trunc_minus1", "pad_1", "pad_100",
            "random_same_size", "random_with_magic", "bitflip_payload", "bad_version",
            "other_fmu", "fmi2_serialized", "forged_random_payload", "forged_phase_7",
            "forged_nan_values", "wrong_size_serialize", "foreign_state_pointer",
            "fmi2_state_pointer", "freed_state_pointer", "roundtrip_other_instance",
            "get_into_existing", "restore_into_reset", "garbage_state_pointer")


def case_fmustate(key, variant):
    i = drive(key, spec.SC)
    st, s = i.get_state()
    st, data = i.serialize(s)
    eq_status(st, OK, "serialize")
    rng = random.Random(1234)
    n0 = len(i.messages)
    if variant.startswith("trunc_"):
        n = {"trunc_0": 0, "trunc_13": 13, "trunc_half": len(data) // 2,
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
        bad = fmi3.with_crc(data[:8] + struct.pack("<I", 99) + data[12:-4])
    elif variant == "other_fmu":
        o = drive(OTHER[key], spec.SC)
        _, so = o.get_state()
        _, bad = o.serialize(so)
    elif variant == "fmi2_serialized":
        # a state serialized by the FMI 2.0 face of the same model: observed, not judged
        # (either refused with a message, or accepted and then consistent)
        msgs = []
        c, keep = fmi3.fmi2_instantiate(i.fmu, msgs)
        f = i.fmu.fn
        check(f("fmi2SetupExperiment")(c, 0, 0.0, 0.0, 0, 0.0) == 0, "fmi2 setup")
        check(f("fmi2EnterInitializationMode")(c) == 0, "fmi2 enter")
        check(f("fmi2ExitInitializationMode")(c) == 0, "fmi2 exit")
        p = C.c_void_p()
        check(f("fmi2GetFMUstate")(c, C.byref(p)) == 0, "fmi2GetFMUstate")
        size = C.c_size_t()
        check(f("fmi2SerializedFMUstateSize")(c, p, C.byref(size)) == 0, "size")
        buf = (C.c_ubyte * size.value)()
        check(f("fmi2SerializeFMUstate")(c, p, buf, size.value) == 0, "serialize")
        f("fmi2FreeInstance")(c)
        st, s2 = i.deserialize(bytes(buf))
        check(st in (OK, ERROR), f"fmi3DeserializeFMUState(FMI 2.0 bytes): {sname(st)}")
        obs = {"returned": S[st], "log": (i.errors_since(n0) or [""])[0]}
        if st == OK:
            eq_status(i.set_state(s2), OK, "fmi3SetFMUState of it")
            i.t = 0.0
            check(i.phase() == spec.SC, "phase after restoring the FMI 2.0 state")
            eq_status(i.step(), OK, "a step from it")
        return obs
    elif variant == "forged_random_payload":
        bad = fmi3.forge_payload(data, bytes(rng.randrange(256) for _ in range(200)))
    elif variant == "forged_phase_7":
        _, p, _ = fmi3.split_state(data)
        bad = fmi3.forge_payload(data, bytes([7]) + p[1:])
    elif variant == "forged_nan_values":
        _, p, _ = fmi3.split_state(data)
        model_vars = [x for x in i.fmu.md.variables if x.name != "time"]
        model_vars.sort(key=lambda x: x.vr)
        # up to the first derivative: Model Exchange's derivatives and event indicators are
        # computed when read, their slots in a state are not what a read returns
        first_der = next((n for n, x in enumerate(model_vars) if x.name.startswith("der(")),
                         len(model_vars))
        model_vars = model_vars[:first_der]
        block = b"".join(struct.pack("<d", float(i.get(x.name)[1])) for x in model_vars)
        k = p.find(block)
        check(k >= 0 and p.find(block, k + 1) < 0, "could not locate the value block")
        vr = i.fmu.md.by_name[VARS[key]["output"]].vr
        bad = fmi3.forge_payload(data, p[:k + 8 * vr] + struct.pack("<d", math.nan)
                                 + p[k + 8 * vr + 8:])
    elif variant == "wrong_size_serialize":
        buf = (C.c_ubyte * (len(data) + 16))()
        eq_status(i.call("fmi3SerializeFMUState", s, buf, len(data) + 16), ERROR,
                  "fmi3SerializeFMUState with a buffer size != the state size")
        eq_status(i.call("fmi3SerializeFMUState", s, buf, len(data) - 1), ERROR,
                  "one byte short")
        return {"returned": "fmi3Error", "log": (i.errors_since(n0) or [""])[0]}
    elif variant == "foreign_state_pointer":
        o = drive(key, spec.SC)
        _, so = o.get_state()
        r = [i.set_state(so), i.free_state(so)[0], i.serialize(so)[0]]
        for k, x in enumerate(r):
            eq_status(x, ERROR, f"another instance's FMU state ({k})")
        eq_status(o.set_state(so), OK, "its own instance still has it")
        return {"returned": S[r[0]], "log": (i.errors_since(n0) or [""])[0]}
    elif variant == "fmi2_state_pointer":
        msgs = []
        c, keep = fmi3.fmi2_instantiate(i.fmu, msgs)
        p = C.c_void_p()
        check(i.fmu.fn("fmi2GetFMUstate")(c, C.byref(p)) == 0, "fmi2GetFMUstate")
        r = [i.set_state(p.value), i.free_state(p.value)[0], i.serialize(p.value)[0]]
        for k, x in enumerate(r):
            eq_status(x, ERROR, f"an FMI 2.0 instance's FMU state ({k})")
        i.fmu.fn("fmi2FreeInstance")(c)
        return {"returned": S[r[0]], "log": (i.errors_since(n0) or [""])[0]}
    elif variant == "garbage_state_pointer":
        g = C.create_string_buffer(256)
        r = [i.set_state(C.cast(g, C.c_void_p).value), i.serialize(0xdeadbeef)[0],
             i.free_state(C.cast(g, C.c_void_p).value)[0]]
        for k, x in enumerate(r):
            eq_status(x, ERROR, f"a garbage FMU state pointer ({k})")
        return {"returned": S[r[0]], "log": (i.errors_since(n0) or [""])[0]}
    elif variant == "freed_state_pointer":
        st, _ = i.free_state(s)
        eq_status(st, OK, "fmi3FreeFMUState")
        eq_status(i.set_state(s), ERROR, "fmi3SetFMUState with a freed state")
        eq_status(i.free_state(s)[0], ERROR, "fmi3FreeFMUState twice")
        return {"returned": "fmi3Error", "log": (i.errors_since(n0) or [""])[0]}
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
        return {"returned": "fmi3OK"}
    elif variant == "get_into_existing":
        _, x0 = i.outputs()
        eq_status(i.step(), OK, "step")
        t1 = i.t
        st, s2 = i.get_state(into=s)
        eq_status(st, OK, "fmi3GetFMUState into the existing state")
        check(s2 == s, "the state was not updated in place")
        eq_status(i.step(), OK, "step")
        _, x1 = i.outputs()
        eq_status(i.set_state(s), OK, "restore")
        check(i.time()[1] == t1, "time of the updated state")
        i.t = t1
        eq_status(i.step(), OK, "step again")
        check(i.outputs()[1] == x1, "not the same step after the in-place update")
        return {"returned": "fmi3OK"}
    elif variant == "restore_into_reset":
        eq_status(i.reset(), OK, "reset")
        eq_status(i.set_state(s), OK, "fmi3SetFMUState after fmi3Reset")
        check(i.phase() == spec.SC, "phase restored")
        i.t = 0.01
        eq_status(i.step(), OK, "step")
        return {"returned": "fmi3OK"}
    else:
        raise KeyError(variant)
    st, s2 = i.deserialize(bad)
    eq_status(st, ERROR, f"fmi3DeserializeFMUState({variant})")
    check(s2 is None, "a state pointer was returned with an error")
    terminated_after_error(i, f"fmi3DeserializeFMUState({variant})", saved=s)
    eq_status(i.step(), OK, "stepping on from the state saved before")
    return {"returned": S[st], "log": (i.errors_since(n0) or [""])[0]}


# ------------------------------------------------------------------------- logging
def case_logger_percent(key):
    """FMI 3.0 messages are plain text: '%' reaches logMessage as it is (not '%%')."""
    i = Inst(fmu(key), name="in%st%d", token="{wrong-%s-guid%%}")
    check(not i.c, "wrong token accepted")
    m = [x for x in i.messages if x.status == ERROR]
    check(m, "no message")
    check("{wrong-%s-guid%%}" in m[0].message, f"'%' altered: {m[0].message!r}")
    return {"raw": m[0].message}


def case_debug_logging(key, variant):
    i = drive(key, spec.SC)
    n0 = len(i.messages)
    if variant == "unknown_category":
        st = i.call("fmi3SetDebugLogging", 1, 1, (C.c_char_p * 1)(b"noSuchCategory"))
        eq_status(st, ERROR, "fmi3SetDebugLogging(unknown category)")
    elif variant == "all_calls":
        st = i.call("fmi3SetDebugLogging", 1, 1, (C.c_char_p * 1)(b"logFmiCalls"))
        eq_status(st, OK, "fmi3SetDebugLogging(logFmiCalls)")
        i.step()
        check(any("fmi3DoStep" in m.message for m in i.messages[n0:]), "no call log")
        check(not any("fmi2" in m.message for m in i.messages[n0:]),
              f"FMI 2.0 names in FMI 3.0 call logs: {i.messages[n0:]}")
    elif variant in ("off_then_error", "instantiated_off", "instantiated_on"):
        # FMI 3.0, 2.3.1: "If loggingOn = fmi3False, then any logging is disabled and the
        # logMessage callback function must not be called by the FMU"; fmi3SetDebugLogging
        # (false, 0, NULL) switches every category off, logStatusError included
        if variant == "off_then_error":
            st = i.call("fmi3SetDebugLogging", 0, 0, None)
            eq_status(st, OK, "fmi3SetDebugLogging(off)")
        else:
            i = drive(key, spec.SC, logging_on=(variant == "instantiated_on"))
            st = OK
        n0 = len(i.messages)
        eq_status(i.step(), OK, "a step")
        _, saved = i.get_state()
        b = arr("Boolean", 4)
        r = arr("Float64")
        eq_status(i.call("fmi3DoStep", i.t, -1.0, 0, C.byref(b, 0), C.byref(b, 1),
                         C.byref(b, 2), C.byref(r)), ERROR, "fmi3DoStep(h = -1)")
        eq_status(i.call("fmi3SetFloat64", vrs(10 ** 6), 1, arr("Float64"), 1), ERROR,
                  "fmi3SetFloat64(unknown value reference)")
        eq_status(i.set_state(saved), OK, "fmi3SetFMUState")
        if DIVERGING[key]:  # the wind has no step it discards: the errors only
            to_step_failed(i, key)
        if variant == "instantiated_on":
            errs = i.errors_since(n0)
            check(len(errs) == 2 and "communicationStepSize" in errs[0],
                  f"expected the errors with their reasons, got {i.messages[n0:]}")
            disc = [m.message for m in i.messages[n0:] if m.status == DISCARD]
            check(len(disc) == (1 if DIVERGING[key] else 0),
                  f"expected one discard message, got {i.messages[n0:]}")
            if not disc:
                return {"returned": S[st], "log": errs[0]}
            return {"returned": S[st], "log": errs[0], "discard_log": disc[0]}
        check(len(i.messages) == n0,
              f"logMessage called with logging off: {i.messages[n0:]}")
        return {"returned": S[st], "messages_after_off": 0}
    else:
        raise KeyError(variant)
    return {"returned": S[st], "log": (i.errors_since(n0) or [""])[0]}


def case_enter_init(key, variant):
    i = Inst(fmu(key))
    n0 = len(i.messages)
    ok = variant in ("stop_undefined_nan", "tol_undefined_nan", "tol_ok", "stop_eq_start")
    st = {"stop_before_start": lambda: i.enter_with(start=1.0, stop=0.5),
          "nan_start": lambda: i.enter_with(start=math.nan),
          "inf_start": lambda: i.enter_with(start=math.inf),
          "inf_stop": lambda: i.enter_with(start=0.0, stop=math.inf),
          "nan_stop": lambda: i.enter_with(start=0.0, stop=math.nan),
          "neg_tol": lambda: i.enter_with(tol=-1.0),
          "zero_tol": lambda: i.enter_with(tol=0.0),
          "nan_tol": lambda: i.enter_with(tol=math.nan),
          "tol_ok": lambda: i.enter_with(tol=1e-6),
          "stop_eq_start": lambda: i.enter_with(start=1.0, stop=1.0),
          "stop_undefined_nan": lambda: i.call("fmi3EnterInitializationMode", 0, 0.0, 0.0, 0,
                                               math.nan),
          "tol_undefined_nan": lambda: i.call("fmi3EnterInitializationMode", 0, math.nan, 0.0,
                                              0, 0.0)}[variant]()
    if ok:
        eq_status(st, OK, f"fmi3EnterInitializationMode({variant})")
        check(i.phase() == spec.INIT, "not in initialization mode")
        return {"returned": S[st]}
    eq_status(st, ERROR, f"fmi3EnterInitializationMode({variant})")
    terminated_after_error(i, f"fmi3EnterInitializationMode({variant})")
    eq_status(i.init(), OK, "initialization after fmi3Reset")
    return {"returned": S[st], "log": (i.errors_since(n0) or [""])[0]}


# ------------------------------------------------------------------------- misc
def case_version(key):
    v = fmu(key).fn("fmi3GetVersion")()
    check(v == b"3.0", f"fmi3GetVersion = {v!r}")
    return {"version": v.decode()}


def case_symbols(key):
    """The binary exports exactly the 75 fmi3 functions of fmi3Functions.h (and the FMI 2.0
    ones), each bound here."""
    import subprocess
    f = fmu(key)
    out = subprocess.run(["nm", "-D", "--defined-only", f.so_path], capture_output=True,
                         text=True).stdout
    syms = {ln.split()[-1] for ln in out.splitlines() if ln.split()[-1].startswith("fmi3")}
    check(syms == set(fmi3.SIGNATURES), f"exported vs bound: {sorted(syms ^ set(fmi3.SIGNATURES))}")
    covered = set(MATRIX_FUNCTIONS) | {"fmi3GetVersion", "fmi3InstantiateCoSimulation",
                                       "fmi3InstantiateModelExchange",
                                       "fmi3InstantiateScheduledExecution"}
    check(covered == syms, f"not in the matrix: {sorted(syms - covered)}")
    check(set(MATRIX_FUNCTIONS) - {"fmi3FreeInstance"} <= set(spec.ALLOWED) | {
        f for f in MATRIX_FUNCTIONS if spec.is_setter(f)}, "spec3 misses a function")
    return {"fmi3_symbols": len(syms)}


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


def case_mixed_faces(key):
    """FMI 2.0 and FMI 3.0 instances of the same binary side by side, each stepping."""
    f = fmu(key)
    msgs = []
    c2, keep = fmi3.fmi2_instantiate(f, msgs)
    i3 = drive(key, spec.SC)
    fn = f.fn
    check(fn("fmi2SetupExperiment")(c2, 0, 0.0, 0.0, 0, 0.0) == 0, "fmi2 setup")
    check(fn("fmi2EnterInitializationMode")(c2) == 0 and fn("fmi2ExitInitializationMode")(c2) == 0,
          "fmi2 init")
    check(fn("fmi2DoStep")(c2, 0.0, 0.01, 1) == 0, "fmi2 step")
    eq_status(i3.step(), OK, "fmi3 step")
    vr = fmi2.vr_t(f.md.by_name[VARS[key]["output"]].vr)
    x2 = fmi2.real_t()
    check(fn("fmi2GetReal")(c2, C.byref(vr), 1, C.byref(x2)) == 0, "fmi2GetReal")
    # both at t = 0.02 after two 10 ms steps? the FMI 3.0 one stepped twice, step the other
    check(fn("fmi2DoStep")(c2, 0.01, 0.01, 1) == 0, "fmi2 step 2")
    check(fn("fmi2GetReal")(c2, C.byref(vr), 1, C.byref(x2)) == 0, "fmi2GetReal")
    x3 = i3.get_reals([VARS[key]["output"]])[1][0]
    check(x2.value == x3, f"FMI 2.0 and FMI 3.0 faces differ: {x2.value} vs {x3}")
    fn("fmi2FreeInstance")(c2)
    return {"same_bits": True}


# ------------------------------------------------------------------------- the wind's edges
def case_wind_edge(key, variant):
    """The wind at the edges of its arithmetic (fmu-wind/src/dryden.rs), each fmi3OK with
    finite outputs: an airspeed whose V h / L is infinite (the filters' limit exp(A h) = 0,
    Q = I, not NaN); an airspeed of 1e300, whose noise must stay (Q = I, not 0); a restored
    FMU state whose model copy of min_altitude is above 1000 ft (the altitude clamp must not
    panic: the step is not an internal error)."""
    i = drive(key, spec.SC)
    if variant == "forged_min_altitude":
        st, s = i.get_state()
        st, data = i.serialize(s)
        _, p, _ = fmi3.split_state(data)
        three = struct.pack("<d", 3.0)   # min_altitude's start value
        k = p.find(three)                # the model's own copy (serde), before the value store
        check(k >= 0 and p.find(three, k + 1) > k, "could not locate the two copies")
        st, s2 = i.deserialize(fmi3.forge_payload(data, p[:k] + struct.pack("<d", 1000.0)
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
                for kind in matrix_kinds(key, fn):
                    cid = f"state/{key}/{state}/{fn}" + (f"/{kind}" if kind else "")
                    out[cid] = (case_state, key, state, fn, kind)
        for how in ("null", "zeros", "other_fmu", "freed", "mid_slot", "random",
                    "fmi2_instance"):
            for fn in MATRIX_FUNCTIONS:
                out[f"component/{key}/{how}/{fn}"] = (case_bad_component, key, how, fn)
        for fn in FMI2_COMPONENT_FUNCTIONS:
            out[f"cross/{key}/fmi3_instance/{fn}"] = (case_cross, key, fn)
        for variant in INSTANTIATE:
            out[f"instantiate/{key}/{variant}"] = (case_instantiate, key, variant)
        for fn in TYPED_FUNCTIONS:
            for which in ("vr", "value"):
                out[f"null_array/{key}/{fn}/{which}"] = (case_null_array, key, fn, which)
            for variant in ("more", "fewer", "zero", "vr_zero"):
                out[f"nvalues/{key}/{fn}/{variant}"] = (case_nvalues, key, fn, variant)
        for t in fmi3.NO_VARIABLE_TYPES:
            for gs in ("Get", "Set"):
                fn = f"fmi3{gs}{t}"
                out[f"null_array/{key}/{fn}/vr"] = (case_null_array, key, fn, "vr")
                for variant in ("vr0", "vr_output", "vr_time"):
                    out[f"novar/{key}/{fn}/{variant}"] = (case_novar, key, fn, variant)
                if t != "Clock":  # fmi3Get/SetClock have no nValues
                    for variant in ("more", "fewer"):
                        out[f"nvalues/{key}/{fn}/{variant}"] = (case_nvalues, key, fn, variant)
        for which in NULL_POINTERS:
            out[f"null_pointer/{key}/{which}"] = (case_null_pointer, key, which)
        for variant in VR_VARIANTS:
            out[f"vr/{key}/{variant}"] = (case_vr, key, variant)
        for v in md.of(causality="input"):
            for which in BAD_VALUES:
                out[f"input/{key}/{v.name}/{which}"] = (case_input, key, v.name, which)
        for name, value in PARAMS[key]:
            out[f"param/{key}/{name}={value}"] = (case_param, key, name, value)
        for which in STEPS:
            out[f"step/{key}/{which}"] = (case_step, key, which)
        if DIVERGING[key]:
            out[f"diverge/{key}/discard"] = (case_diverge, key)
        for variant in FMUSTATE:
            out[f"fmustate/{key}/{variant}"] = (case_fmustate, key, variant)
        out[f"logger/{key}/percent"] = (case_logger_percent, key)
        for variant in ("unknown_category", "all_calls", "off_then_error", "instantiated_off",
                        "instantiated_on"):
            out[f"logging/{key}/{variant}"] = (case_debug_logging, key, variant)
        for variant in ("stop_before_start", "nan_start", "inf_start", "inf_stop", "nan_stop",
                        "neg_tol", "zero_tol", "nan_tol", "tol_ok", "stop_eq_start",
                        "stop_undefined_nan", "tol_undefined_nan"):
            out[f"enter_init/{key}/{variant}"] = (case_enter_init, key, variant)
        if key == "wind":
            for variant in ("airspeed_max_long_step", "airspeed_1e300_noise", "forged_min_altitude"):
                out[f"edge/{key}/{variant}"] = (case_wind_edge, key, variant)
        out[f"misc/{key}/version"] = (case_version, key)
        out[f"misc/{key}/symbols"] = (case_symbols, key)
        out[f"misc/{key}/many_instances"] = (case_many_instances, key)
        out[f"misc/{key}/mixed_faces"] = (case_mixed_faces, key)
    return out


def fmu_md(key):
    root = fmi3.fmu_root()
    return fmi3.read_description(os.path.join(root, FMUS[key], "modelDescription.xml"))


# the cases run under valgrind by scripts/memcheck.sh --fmi3 --python (one process for all)
CORE_PREFIXES = ("state/plant/StepComplete/", "state/controller/StepFailed/",
                 "state/plant/Error/",
                 *(f"{g}/{k}/" for g in ("fmustate", "null_array", "null_pointer", "nvalues",
                                         "vr", "step", "instantiate", "diverge", "logger")
                   for k in ("plant", "controller")),
                 "novar/plant/", "param/plant/",
                 "component/plant/freed/", "component/controller/freed/",
                 "component/plant/fmi2_instance/", "cross/plant/",
                 # the wind only where its own code runs (the layer's paths are the plant's
                 # and the controller's): its StepComplete row, FMU states, parameters and
                 # edges, every function on a freed instance
                 "state/wind/StepComplete/", "fmustate/wind/", "param/wind/", "edge/wind/",
                 "component/wind/freed/")
