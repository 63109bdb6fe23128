"""The Model Exchange cases of the C-ABI suite, FMI 2.0 (ids ``me/...``; the FMI 3.0 ones are
cases_me3.py, built from the same functions with ``Face("3")``). Each case runs in its own
process (runner.py, which merges ``cases()`` into the table of cases.py); a case returns its
observations and raises AssertionError when a status or a state differs from spec_me.py.

Groups (per FMI version):
  me/plant/state/<state>/<fn>[/<kind>]  every Model Exchange and common function, valid
                                   arguments, in every ME state: status and next state
  me/<fmu>/cs_refuses/<fn>         a Co-Simulation instance (plant, controller, wind) refuses
                                   every ME function: an error, a message naming the function
  me/<fmu>/instantiate_me          the CS-only controller and wind refuse an ME instance
  me/plant/null_array/<fn>/<arg>   NULL arrays / output pointers with n > 0
  me/plant/wrong_n/<fn>/<n>        a wrong nx / ni: an error naming the count
  me/plant/nonfinite/...           NaN, +-inf states and NaN, inf, before-start times
  me/plant/component/<how>/<fn>    NULL, zero-filled, freed, foreign, mid-handle, random
                                   components on every ME function
  me/plant/fmustate/<variant>      FMU state get/set/serialize in event and continuous-time
                                   mode; an ME state refused by a CS instance
  me/plant/flight/<variant>        hover for 1 s by explicit Euler through the C ABI (the
                                   sampled sensor's time events); a drop from z0 = 0.2 m
                                   landed by the event update; the disturbance profile's time
                                   events; the pitch limit ending the run (terminateSimulation)
  me/plant/discard/<how>           a non-finite derivative: Discard, the instance usable

Every call answered with Error on a live instance must have delivered a log line with status
Error naming the function (the bindings' ``Inst.call`` records violations; runner.py fails the
case).
"""

from __future__ import annotations

import ctypes as C
import functools
import math
import os
import random
import tempfile

import fmi2
import spec_me as S
from spec_me import CT, ERR, EVENT, INIT, INST, TERM

FMUS = {"plant": "QuadrotorPlant", "controller": "QuadrotorController", "wind": "QuadrotorWind"}
NX, NZ = 16, 3
# the 16 states in the paper's order, then the rotors (the derivative variables' order)
STATE_NAMES = ["phi", "phi_dot", "theta", "theta_dot", "psi", "psi_dot", "x", "vx", "y", "vy",
               "z", "vz", "omega1_rotor", "omega2_rotor", "omega3_rotor", "omega4_rotor"]
IZ = STATE_NAMES.index("z")
IVZ = STATE_NAMES.index("vz")
# a valid, finite state vector (the start: y = 2 m, everything else 0)
X_VALID = [0.0] * NX
X_VALID[STATE_NAMES.index("y")] = 2.0


def check(cond, msg):
    if not cond:
        raise AssertionError(msg)


class EventInfo2(C.Structure):
    _fields_ = [("newDiscreteStatesNeeded", C.c_int), ("terminateSimulation", C.c_int),
                ("nominalsOfContinuousStatesChanged", C.c_int),
                ("valuesOfContinuousStatesChanged", C.c_int),
                ("nextEventTimeDefined", C.c_int), ("nextEventTime", C.c_double)]


ME2_SIGNATURES = {
    "fmi2EnterEventMode": (C.c_int, [C.c_void_p]),
    "fmi2NewDiscreteStates": (C.c_int, [C.c_void_p, C.c_void_p]),
    "fmi2EnterContinuousTimeMode": (C.c_int, [C.c_void_p]),
    "fmi2CompletedIntegratorStep": (C.c_int, [C.c_void_p, C.c_int, C.c_void_p, C.c_void_p]),
    "fmi2SetTime": (C.c_int, [C.c_void_p, C.c_double]),
    "fmi2SetContinuousStates": (C.c_int, [C.c_void_p, C.c_void_p, C.c_size_t]),
    "fmi2GetDerivatives": (C.c_int, [C.c_void_p, C.c_void_p, C.c_size_t]),
    "fmi2GetEventIndicators": (C.c_int, [C.c_void_p, C.c_void_p, C.c_size_t]),
    "fmi2GetContinuousStates": (C.c_int, [C.c_void_p, C.c_void_p, C.c_size_t]),
    "fmi2GetNominalsOfContinuousStates": (C.c_int, [C.c_void_p, C.c_void_p, C.c_size_t]),
}


def declare_me2(fmu):
    """Declare the FMI 2.0 ME entry points (fmi2.SIGNATURES has the CS ones only)."""
    if getattr(fmu, "_me2", False):
        return fmu
    for name, (res, args) in ME2_SIGNATURES.items():
        f = getattr(fmu.lib, name)
        f.restype = res
        f.argtypes = args
    fmu._me2 = True
    return fmu


class Face:
    """The version-dependent half of the ME cases: the names, the bindings, the calls."""

    def __init__(self, v: str):
        self.v = v
        if v == "2":
            import cases as base
            import fmi2 as B
            self.ME = S.ME_FUNCTIONS2
            self.N = dict(enter_event="fmi2EnterEventMode", update="fmi2NewDiscreteStates",
                          enter_ct="fmi2EnterContinuousTimeMode",
                          completed="fmi2CompletedIntegratorStep", set_time="fmi2SetTime",
                          set_x="fmi2SetContinuousStates", dx="fmi2GetDerivatives",
                          z="fmi2GetEventIndicators", x="fmi2GetContinuousStates",
                          nominal="fmi2GetNominalsOfContinuousStates",
                          terminate="fmi2Terminate", reset="fmi2Reset", exit="fmi2ExitInitializationMode",
                          do_step="fmi2DoStep", get_state="fmi2GetFMUstate",
                          set_state="fmi2SetFMUstate", free_state="fmi2FreeFMUstate",
                          instantiate="fmi2Instantiate", free="fmi2FreeInstance",
                          nx="nx", ni="ni")
        else:
            import cases3 as base
            import fmi3 as B
            self.ME = S.ME_FUNCTIONS3
            self.N = dict(enter_event="fmi3EnterEventMode", update="fmi3UpdateDiscreteStates",
                          enter_ct="fmi3EnterContinuousTimeMode",
                          completed="fmi3CompletedIntegratorStep", set_time="fmi3SetTime",
                          set_x="fmi3SetContinuousStates",
                          dx="fmi3GetContinuousStateDerivatives", z="fmi3GetEventIndicators",
                          x="fmi3GetContinuousStates",
                          nominal="fmi3GetNominalsOfContinuousStates",
                          terminate="fmi3Terminate", reset="fmi3Reset", exit="fmi3ExitInitializationMode",
                          do_step="fmi3DoStep", get_state="fmi3GetFMUState",
                          set_state="fmi3SetFMUState", free_state="fmi3FreeFMUState",
                          instantiate="fmi3InstantiateModelExchange", free="fmi3FreeInstance",
                          nx="nContinuousStates", ni="nEventIndicators")
        self.base, self.B = base, B
        self.SN = B.STATUS_NAMES

    # ------------------------------------------------------------------ statuses
    def sname(self, st):
        return self.SN[st] if 0 <= st < len(self.SN) else str(st)

    def eq(self, got, want, what):
        check(got == want, f"{what}: returned {self.sname(got)}, expected {self.sname(want)}")

    # ------------------------------------------------------------------ instances
    def fmu(self, key="plant"):
        f = self.B.Fmu.get(FMUS[key])
        if self.v == "2":
            declare_me2(f)
        return f

    def me_inst(self, key="plant", name="me", logging_on=False):
        """A Model Exchange instance (None's .c when the FMU refuses)."""
        f = self.fmu(key)
        if self.v == "2":
            return fmi2.Inst(f, name=name, fmu_type=fmi2.ME, logging_on=logging_on)
        i = self.B.Inst(f, name=name, instantiate=False)
        i.c = f.fn("fmi3InstantiateModelExchange")(
            name.encode(), f.token.encode(), f.resource_path.encode(), 0, 1, None,
            C.cast(i._logger, C.c_void_p))
        if i.c:
            i.reset_categories()
        return i

    def enter(self, i, start=0.0, stop=None):
        if self.v == "2":
            st = i.setup(start, stop)
            return st if st != 0 else i.enter()
        return i.enter_with(start, stop)

    # ------------------------------------------------------------------ ME calls
    def arr(self, n, vals=()):
        return (C.c_double * max(n, 1))(*vals)

    def set_time(self, i, t):
        return i.call(self.N["set_time"], t)

    def set_x(self, i, xs, n=None, null=False):
        a = None if null else self.arr(len(xs), xs)
        return i.call(self.N["set_x"], a, len(xs) if n is None else n)

    def get(self, i, which, n=None, null=False, size=None):
        """(status, values) of fmi2GetDerivatives/EventIndicators/ContinuousStates/Nominals
        (``which``: dx, z, x, nominal)."""
        k = NZ if which == "z" else NX
        n = k if n is None else n
        a = self.arr(max(size or 0, n, k) + 8)
        st = i.call(self.N[which], None if null else a, n)
        return st, list(a)[:k]

    def update(self, i, null=None):
        """(status, (newDiscreteStatesNeeded, terminateSimulation, nominalsChanged,
        valuesChanged, nextEventTimeDefined, nextEventTime))."""
        if self.v == "2":
            e = EventInfo2(7, 7, 7, 7, 7, -1.0)
            st = i.call(self.N["update"], None if null else C.byref(e))
            return st, (e.newDiscreteStatesNeeded, e.terminateSimulation,
                        e.nominalsOfContinuousStatesChanged, e.valuesOfContinuousStatesChanged,
                        e.nextEventTimeDefined, e.nextEventTime)
        b = (C.c_uint8 * 5)(7, 7, 7, 7, 7)
        t = C.c_double(-1.0)
        names = ["discreteStatesNeedUpdate", "terminateSimulation",
                 "nominalsOfContinuousStatesChanged", "valuesOfContinuousStatesChanged",
                 "nextEventTimeDefined", "nextEventTime"]
        ptrs = [C.byref(b, k) for k in range(5)] + [C.byref(t)]
        ptrs = [None if null == nm else p for nm, p in zip(names, ptrs)]
        st = i.call(self.N["update"], *ptrs)
        return st, (*list(b), t.value)

    def completed(self, i, null=None):
        if self.v == "2":
            a, b = C.c_int(7), C.c_int(7)
        else:
            a, b = C.c_uint8(7), C.c_uint8(7)
        pa = None if null == "enterEventMode" else C.byref(a)
        pb = None if null == "terminateSimulation" else C.byref(b)
        st = i.call(self.N["completed"], 1, pa, pb)
        return st, a.value, b.value

    def number(self, i, which, null=False):
        fn = {"states": "fmi3GetNumberOfContinuousStates",
              "indicators": "fmi3GetNumberOfEventIndicators"}[which]
        n = C.c_size_t(12345)
        st = i.call(fn, None if null else C.byref(n))
        return st, n.value

    def event_iteration(self, i, max_iter=100):
        """fmi2NewDiscreteStates until newDiscreteStatesNeeded is false; the last info."""
        for _ in range(max_iter):
            st, info = self.update(i)
            self.eq(st, 0, self.N["update"])
            check(info[1] == 0, f"terminateSimulation at the event: {info}")
            if not info[0]:
                return info
        raise AssertionError(f"no convergence of the event iteration in {max_iter} updates")

    def refuse(self, i):
        """A call the standard never allows for ME (DoStep): Error, state Error."""
        if self.v == "2":
            return i.call("fmi2DoStep", 0.0, 0.01, 1)
        return i.do_step(0.0, 0.01)[0]

    def terminate(self, i):
        return i.call(self.N["terminate"])

    # ------------------------------------------------------------------ the state probe
    def phase(self, i) -> str:
        """Which ME state ``i`` is in, from five calls each undone by restoring an FMU state
        (i.probe): a setter with nvr = 0 (Instantiated, InitializationMode, EventMode,
        ContinuousTimeMode), a getter with nvr = 0 (all but Instantiated),
        EnterContinuousTimeMode (EventMode only), CompletedIntegratorStep
        (ContinuousTimeMode only) and Terminate (EventMode, ContinuousTimeMode), whose refusal
        names the state: Terminated and Error differ in nothing else."""
        vr = (self.B.vr_t * 1)()
        n0 = []
        if self.v == "2":
            sets = lambda: i.call("fmi2SetReal", vr, 0, (C.c_double * 1)())  # noqa: E731
            gets = lambda: i.call("fmi2GetString", vr, 0, (C.c_char_p * 1)())  # noqa: E731
        else:
            sets = lambda: i.call("fmi3SetFloat64", vr, 0, (C.c_double * 1)(), 0)  # noqa: E731
            gets = lambda: i.call("fmi3GetString", vr, 0, (C.c_char_p * 1)(), 0)  # noqa: E731

        def term():
            n0.append(len(i.messages))
            return self.terminate(i)
        a, b, c, d, e = i.probe([sets, gets, lambda: i.call(self.N["enter_ct"]),
                                 lambda: self.completed(i)[0], term])
        key = tuple(s == 0 for s in (a, b, c, d, e))
        named = None
        if e != 0:
            msg = " ".join(i.errors_since(n0[0]))
            if "not allowed in state " in msg:
                named = msg.split("not allowed in state ")[1].split()[0].rstrip(":;,.")
        want = {INST: (True, False, False, False, False),
                INIT: (True, True, False, False, False),
                EVENT: (True, True, True, False, True),
                CT: (True, True, False, True, True),
                TERM: (False, True, False, False, False),
                ERR: (False, True, False, False, False)}
        for state, k in want.items():
            if k == key and (e == 0 or named == state):
                return state
        return f"unknown{key}/{named}"

    # ------------------------------------------------------------------ driving
    def drive(self, state, start=0.0, **params):
        """A new ME plant instance brought into ``state`` by legal calls only."""
        i = self.me_inst()
        check(bool(i.c), f"{self.N['instantiate']} (ME) returned NULL: "
                         f"{[m.message for m in i.messages]}")
        if state != INST:
            self.eq(self.enter(i, start), 0, "enter initialization mode")
            for k, val in params.items():
                self.eq(i.set(k, val), 0, f"set {k} = {val}")
        if state not in (INST, INIT):
            self.eq(i.call(self.N["exit"]), 0, self.N["exit"])
            if state == CT:
                self.event_iteration(i)
                self.eq(i.call(self.N["enter_ct"]), 0, self.N["enter_ct"])
            elif state == TERM:
                self.eq(self.terminate(i), 0, self.N["terminate"])
            elif state == ERR:
                self.eq(self.refuse(i), 3, f"{self.N['do_step']} on an ME instance")
        got = self.phase(i)
        check(got == state, f"driving to {state}: the probe says {got}")
        return i

    def after_error(self, i, what):
        got = self.phase(i)
        check(got == ERR, f"{what}: state after the error {got}, expected {ERR}")


FACES = {}


def face(v):
    if v not in FACES:
        FACES[v] = Face(v)
    return FACES[v]


# ------------------------------------------------------------------------- valid ME calls
def call_me_valid(F: Face, i, fn: str):
    """Call the ME function ``fn`` with valid arguments; returns its status (and checks the
    outputs of an OK call)."""
    N = F.N
    if fn in (N["enter_event"], N["enter_ct"]):
        return i.call(fn)
    if fn == N["update"]:
        st, info = F.update(i)
        if st == 0:
            check(all(b in (0, 1) for b in info[:5]), f"{fn}: flags {info[:5]} not booleans")
            check(not info[4] or info[5] > i.t, f"{fn}: next event time {info[5]} not after t")
        return st
    if fn == N["completed"]:
        st, a, b = F.completed(i)
        if st == 0:
            check((a, b) == (0, 0), f"{fn}: enterEventMode/terminateSimulation = {(a, b)} "
                                    "at the start of a hover")
        return st
    if fn == N["set_time"]:
        return F.set_time(i, i.t)
    if fn == N["set_x"]:
        return F.set_x(i, X_VALID)
    for which in ("dx", "z", "x", "nominal"):
        if fn == N[which]:
            st, vals = F.get(i, which)
            if st == 0:
                check(all(math.isfinite(v) for v in vals), f"{fn}: {vals}")
                if which == "nominal":
                    check(all(v > 0 for v in vals), f"{fn}: nominals {vals}")
            return st
    if fn in ("fmi3GetNumberOfContinuousStates", "fmi3GetNumberOfEventIndicators"):
        st, n = F.number(i, "states" if "States" in fn else "indicators")
        if st == 0:
            check(n == (NX if "States" in fn else NZ), f"{fn}: {n}")
        return st
    raise KeyError(fn)


def matrix_functions(F: Face):
    common = [f for f in F.base.MATRIX_FUNCTIONS if f not in F.ME]
    return F.ME + common


@functools.lru_cache(maxsize=None)
def _me_capabilities(path: str) -> tuple:
    import xml.etree.ElementTree as ET
    return tuple(ET.parse(path).getroot().find("ModelExchange").attrib.items())


def me_capabilities(F: Face) -> dict:
    """The attributes of the plant's <ModelExchange> element (the directional and adjoint
    derivatives are declared there, apart from Co-Simulation's)."""
    return dict(_me_capabilities(os.path.join(F.fmu().dir, "modelDescription.xml")))


def differentiable(F: Face, fn: str) -> bool:
    cap = me_capabilities(F)
    return {"fmi2GetDirectionalDerivative": cap.get("providesDirectionalDerivative"),
            "fmi3GetDirectionalDerivative": cap.get("providesDirectionalDerivatives"),
            "fmi3GetAdjointDerivative": cap.get("providesAdjointDerivatives")}.get(fn) == "true"


def matrix_kinds(F: Face, fn: str):
    if fn in F.ME:
        return [None]
    if fn in S.DIRECTIONAL:
        return ["differentiable" if differentiable(F, fn) else None]
    if F.v == "2":
        if fn == "fmi2SetReal":
            return ["input", "tunable", "fixed", "output", "empty"]
        if fn in ("fmi2SetInteger", "fmi2SetBoolean"):
            return ["fixed"]
        if fn == "fmi2SetString":
            return ["empty"]
        return [None]
    kinds = F.base.matrix_kinds("plant", fn)
    return [None if k == "differentiable" else k for k in kinds]   # CS's output derivatives


def case_state(v, state, fn, kind=None):
    F = face(v)
    i = F.drive(state)
    if fn == F.N["free"]:
        i.free()
        return {"returned": "(void)", "expected": "(void)"}
    want, nxt = S.expect(v, fn, state, kind)
    if fn in F.ME:
        st = call_me_valid(F, i, fn)
    else:
        st = F.base.call_valid(i, "plant", fn, kind)
    F.eq(st, want, f"{fn} in {state}" + (f" ({kind})" if kind else ""))
    got = F.phase(i)
    check(got == nxt, f"{fn} in {state}: state afterwards {got}, expected {nxt}")
    i.free()
    return {"returned": F.sname(st), "expected": F.sname(want), "after": got}


# ------------------------------------------------------------------------- CS instances
def case_cs_refuses(v, key, fn):
    """A co-simulation instance in StepComplete: every ME function is an error naming it and
    saying the instance is Co-Simulation; the instance is in state Error after."""
    F = face(v)
    F.fmu(key)
    i = F.base.drive(key, "StepComplete")
    n0 = len(i.messages)
    st = call_me_valid(F, i, fn)
    F.eq(st, 3, f"{fn} on a Co-Simulation instance of {key}")
    errs = " ".join(i.errors_since(n0))
    check(fn in errs and "Co-Simulation" in errs,
          f"{fn}: the error does not name the function and Co-Simulation: {errs!r}")
    got = i.phase()
    check(got == "Error", f"{fn} on a CS instance: state afterwards {got}, expected Error")
    return {"returned": F.sname(st), "log": errs[:200]}


def case_instantiate_me(v, key):
    """The CS-only controller and wind: an ME instance is refused (NULL, an error naming the
    instantiate function); the plant: an instance."""
    F = face(v)
    i = F.me_inst(key)
    if key == "plant":
        check(bool(i.c), f"ME instance of the plant refused: {[m.message for m in i.messages]}")
        return {"returned": "instance"}
    check(not i.c, f"{F.N['instantiate']}: an ME instance of the CS-only {key}")
    errs = [m.message for m in i.messages if m.status == 3]
    check(any(F.N["instantiate"] in m for m in errs),
          f"{F.N['instantiate']}({key}, ME): NULL without an error naming it: {errs}")
    return {"returned": "NULL", "log": errs[0][:200]}


# ------------------------------------------------------------------------- misuse of arguments
def me_state_for(F: Face, fn):
    """A state in which ``fn`` is allowed (the argument check is what is tested)."""
    if fn in (F.N["update"], F.N["enter_ct"]):
        return EVENT
    return CT


def case_null_array(v, fn, arg):
    F = face(v)
    i = F.drive(me_state_for(F, fn))
    n0 = len(i.messages)
    if fn == F.N["set_x"]:
        st = F.set_x(i, X_VALID, null=True)
    elif fn == F.N["update"]:
        st = F.update(i, null=arg)[0]
    elif fn == F.N["completed"]:
        st = F.completed(i, null=arg)[0]
    elif fn.startswith("fmi3GetNumberOf"):
        st = F.number(i, "states" if "States" in fn else "indicators", null=True)[0]
    else:
        which = [k for k in ("dx", "z", "x", "nominal") if F.N[k] == fn][0]
        st = F.get(i, which, null=True)[0]
    F.eq(st, 3, f"{fn}({arg} = NULL)")
    errs = " ".join(i.errors_since(n0))
    check(fn in errs and (arg in errs or "NULL" in errs), f"{fn}: the error does not name "
                                                          f"the NULL argument: {errs!r}")
    F.after_error(i, f"{fn}({arg} = NULL)")
    return {"returned": F.sname(st), "log": errs[:200]}


def case_wrong_n(v, fn, n):
    F = face(v)
    i = F.drive(CT)
    which = "set_x" if fn == F.N["set_x"] else \
        [k for k in ("dx", "z", "x", "nominal") if F.N[k] == fn][0]
    expected = NZ if which == "z" else NX
    n0 = len(i.messages)
    if which == "set_x":
        st = F.set_x(i, X_VALID + [0.0] * 8, n=n)   # the array holds max(n, 16) values
    else:
        st = F.get(i, which, n=n, size=n + 8)[0]
    F.eq(st, 3, f"{fn}(n = {n}, the model has {expected})")
    errs = " ".join(i.errors_since(n0))
    what = F.N["ni"] if which == "z" else F.N["nx"]
    check(f"{what} = {n}" in errs and str(expected) in errs,
          f"{fn}: the error does not name the count ({what} = {n} vs {expected}): {errs!r}")
    F.after_error(i, f"{fn}(n = {n})")
    return {"returned": F.sname(st), "log": errs[:200]}


NONFINITE = {"nan": math.nan, "pinf": math.inf, "ninf": -math.inf}


def case_nonfinite_state(v, which, k):
    """fmi2SetContinuousStates with x[k] non-finite: an error naming x[k] and its variable,
    state Error, no state set (the states read back in state Error are the ones before)."""
    F = face(v)
    i = F.drive(CT, z0=1.0)
    st, before = F.get(i, "x")
    F.eq(st, 0, "get the states before")
    xs = list(before)
    xs[k] = NONFINITE[which]
    xs[(k + 1) % NX] += 0.5        # a finite change next to it must not be applied either
    n0 = len(i.messages)
    st = F.set_x(i, xs)
    F.eq(st, 3, f"{F.N['set_x']}(x[{k}] = {xs[k]})")
    errs = " ".join(i.errors_since(n0))
    check(f"x[{k}]" in errs and STATE_NAMES[k] in errs,
          f"the error does not name x[{k}] ({STATE_NAMES[k]}): {errs!r}")
    F.after_error(i, "a non-finite state")
    st, after = F.get(i, "x")
    F.eq(st, 0, f"{F.N['x']} in state Error")
    check(after == before, f"states changed by a refused call: {before} -> {after}")
    return {"returned": "Error", "log": errs[:200]}


def case_nonfinite_time(v, state, which):
    """fmi2SetTime(NaN / inf / -inf / before the start time 1.0): an error naming the time,
    state Error, the states unchanged (and, FMI 3.0, `time` unchanged)."""
    F = face(v)
    i = F.drive(state, start=1.0)
    st, before = F.get(i, "x")
    F.eq(st, 0, "get the states before")
    t = {"nan": math.nan, "pinf": math.inf, "ninf": -math.inf, "before_start": 0.5,
         "neg": -1.0}[which]
    n0 = len(i.messages)
    st = F.set_time(i, t)
    F.eq(st, 3, f"{F.N['set_time']}({t}) in {state}, start time 1.0")
    errs = " ".join(i.errors_since(n0))
    check("time" in errs and ("not finite" in errs or "before the start time" in errs),
          f"the error does not say why: {errs!r}")
    F.after_error(i, f"{F.N['set_time']}({t})")
    st, after = F.get(i, "x")
    F.eq(st, 0, f"{F.N['x']} in state Error")
    check(after == before, f"states changed by a refused call: {before} -> {after}")
    obs = {"returned": "Error", "log": errs[:200]}
    if v == "3":
        st, tnow = i.time()
        F.eq(st, 0, "fmi3GetFloat64(time) in state Error")
        check(tnow == 1.0, f"time after the refused fmi3SetTime: {tnow}, expected 1.0")
        obs["time"] = tnow
    return obs


# ------------------------------------------------------------------------- bad components
class StderrCapture:
    """fd 2 redirected into a file for the duration (the layer's message for an unknown
    component goes to stderr: there is no logger to tell)."""

    def __enter__(self):
        import sys
        sys.stderr.flush()
        self.f = tempfile.TemporaryFile()
        self.saved = os.dup(2)
        os.dup2(self.f.fileno(), 2)
        return self

    def __exit__(self, *exc):
        os.dup2(self.saved, 2)
        os.close(self.saved)
        self.f.seek(0)
        self.text = self.f.read().decode("utf-8", "replace")
        self.f.close()
        return False


def me_args(F: Face, fn):
    """Valid-looking arguments (after the component) of the ME function ``fn``."""
    a = (C.c_double * 64)()
    if fn in (F.N["enter_event"], F.N["enter_ct"]):
        return ()
    if fn == F.N["update"]:
        if F.v == "2":
            return (C.byref(EventInfo2()),)
        b = (C.c_uint8 * 8)()
        return tuple(C.byref(b, k) for k in range(5)) + (C.byref(C.c_double()),)
    if fn == F.N["completed"]:
        t = C.c_int if F.v == "2" else C.c_uint8
        return (1, C.byref(t()), C.byref(t()))
    if fn == F.N["set_time"]:
        return (0.0,)
    if fn.startswith("fmi3GetNumberOf"):
        return (C.byref(C.c_size_t()),)
    return (a, NZ if fn == F.N["z"] else NX)


def case_bad_component(v, how, fn):
    F = face(v)
    f = F.fmu("plant")
    keep = None
    if how == "null":
        c = None
    elif how == "zeros":
        keep = C.create_string_buffer(1 << 16)
        c = C.cast(keep, C.c_void_p).value
    elif how == "other_fmu":   # a live instance of the controller (another FMU's handle)
        F.fmu("controller")
        keep = F.base.drive("controller", "StepComplete")
        c = keep.c
    elif how == "freed":
        i = F.drive(CT)
        c = i.c
        i.free()
    elif how == "mid_slot":
        keep = F.drive(CT)
        c = keep.c + 4
    elif how == "random":
        rng = random.Random(f"me{v}/{fn}")
        cs = [rng.getrandbits(64) or 1 for _ in range(8)] + [0x10, 0xdeadbeef, 2**64 - 8]
        for c in cs:
            with StderrCapture() as cap:
                r = f.fn(fn)(c, *me_args(F, fn))
            F.eq(r, 3, f"{fn}(random component {c:#x})")
            check(f"{fn}:" in cap.text, f"{fn}(random component): no reason on stderr: "
                                        f"{cap.text[-300:]!r}")
        return {"pointers": len(cs), "returned": "Error"}
    else:
        raise KeyError(how)
    with StderrCapture() as cap:
        r = f.fn(fn)(c, *me_args(F, fn))
    F.eq(r, 3, f"{fn}({how} component)")
    check(f"{fn}:" in cap.text, f"{fn}({how} component): no reason on stderr: "
                                f"{cap.text[-300:]!r}")
    if how == "mid_slot":      # the live instance behind the slot is untouched
        check(F.phase(keep) == CT, "the instance behind the handle + 4 left ContinuousTimeMode")
    if how == "other_fmu":
        check(keep.phase() == "StepComplete", "the controller instance changed state")
    return {"returned": F.sname(r), "stderr": cap.text.strip()[-200:]}


# ------------------------------------------------------------------------- FMU states
def case_fmustate(v, variant):
    F = face(v)
    if variant in ("roundtrip_event", "roundtrip_ct"):
        state = EVENT if variant == "roundtrip_event" else CT
        i = F.drive(state, z0=1.0)
        st, s = i.get_state()
        F.eq(st, 0, "get the FMU state")
        _, x0 = F.get(i, "x")
        _, dx0 = F.get(i, "dx")
        # change the instance: time and states (CT), a tunable parameter and time (event)
        if state == CT:
            F.eq(F.set_time(i, 0.25), 0, "set time 0.25")
            F.eq(F.set_x(i, [xi + 0.1 for xi in x0]), 0, "set changed states")
        else:
            F.eq(F.set_time(i, 0.25), 0, "set time 0.25")
            F.eq(i.set("dist_gain_x", 2.0), 0, "set dist_gain_x in event mode")
        check(F.get(i, "x")[1] != x0 or state == EVENT, "the change did not change the states")
        F.eq(i.set_state(s), 0, "restore the FMU state")
        check(F.phase(i) == state, f"restored state: {F.phase(i)}, expected {state}")
        _, x1 = F.get(i, "x")
        _, dx1 = F.get(i, "dx")
        check((x1, dx1) == (x0, dx0), f"restored states/derivatives differ: {x0} {dx0} -> "
                                      f"{x1} {dx1}")
        st, data = i.serialize(s)
        F.eq(st, 0, "serialize")
        j = F.me_inst(name="other")
        st, s2 = j.deserialize(data)
        F.eq(st, 0, "deserialize in a new ME instance")
        F.eq(j.set_state(s2), 0, "set the deserialized state in the new instance")
        check(F.phase(j) == state, f"new instance after the state: {F.phase(j)}")
        _, x2 = F.get(j, "x")
        _, dx2 = F.get(j, "dx")
        check((x2, dx2) == (x0, dx0), "a deserialized state gives other states/derivatives")
        if state == CT:        # the copy integrates on identically
            for inst in (i, j):
                F.eq(F.set_time(inst, 0.001), 0, "set time")
                F.eq(F.completed(inst)[0], 0, "completed step")
            check(F.get(i, "dx")[1] == F.get(j, "dx")[1], "copies diverge")
        return {"bytes": len(data), "returned": "fmi OK"}
    if variant in ("cs_refuses_me_state", "cs_refuses_serialized_me_state"):
        i = F.drive(CT)
        st, s = i.get_state()
        F.eq(st, 0, "get the ME FMU state")
        cs = F.base.drive("plant", "StepComplete")
        n0 = len(cs.messages)
        if variant == "cs_refuses_me_state":
            st = cs.set_state(s)
        else:
            st, data = i.serialize(s)
            F.eq(st, 0, "serialize the ME state")
            st, s2 = cs.deserialize(data)
            if st == 0:
                st = cs.set_state(s2)
        F.eq(st, 3, "a CS instance given an ME state")
        errs = " ".join(cs.errors_since(n0))
        # a state handle belongs to the instance that made it (the registry); the serialized
        # state is the one that reaches the interface check
        why = ("not an FMU state of this instance",) if variant == "cs_refuses_me_state" \
            else ("Model Exchange", "Co-Simulation")
        check(any(w in errs for w in why), f"the refusal does not say why: {errs!r}")
        got = cs.phase()
        check(got == "Error", f"CS instance after an ME state: {got}, expected Error")
        return {"returned": "Error", "log": errs[:200]}
    if variant == "me_refuses_cs_state":
        cs = F.base.drive("plant", "StepComplete")
        st, s = cs.get_state()
        F.eq(st, 0, "get the CS FMU state")
        i = F.drive(CT)
        st, data = cs.serialize(s)
        F.eq(st, 0, "serialize the CS state")
        n0 = len(i.messages)
        st, s2 = i.deserialize(data)
        if st == 0:
            st = i.set_state(s2)
        F.eq(st, 3, "an ME instance given a CS state")
        errs = " ".join(i.errors_since(n0))
        check("Model Exchange" in errs or "Co-Simulation" in errs,
              f"the refusal does not say why: {errs!r}")
        F.after_error(i, "a CS state")
        return {"returned": "Error", "log": errs[:200]}
    if variant == "restore_after_error":
        i = F.drive(CT)
        st, s = i.get_state()
        F.eq(F.set_x(i, [math.nan] * NX), 3, "NaN states")
        F.after_error(i, "NaN states")
        F.eq(i.set_state(s), 0, "restore a state saved in ContinuousTimeMode")
        check(F.phase(i) == CT, f"after the restore: {F.phase(i)}")
        F.eq(F.set_x(i, X_VALID), 0, "set states after the restore")
        return {"returned": "fmi OK"}
    raise KeyError(variant)


# ------------------------------------------------------------------------- flights
def integrate(F: Face, i, t0, t_end, h, info, stop_when=None, log=None):
    """Explicit Euler through the C ABI from t0 to t_end: derivatives, states, time, event
    indicators, completed integrator step; time events (nextEventTime) and state events
    (an indicator changes sign) handled by an event iteration. Returns (t, x, events)."""
    t = t0
    st, x = F.get(i, "x")
    F.eq(st, 0, "get the states")
    st, z = F.get(i, "z")
    F.eq(st, 0, "get the event indicators")
    events = []
    next_t = info[5] if info[4] else math.inf
    while t < t_end - 1e-12:
        st, dx = F.get(i, "dx")
        F.eq(st, 0, f"derivatives at t = {t}")
        if log is not None:
            log(t, x, dx)
        hh = min(h, t_end - t, next_t - t)
        x = [xi + hh * di for xi, di in zip(x, dx)]
        t = t + hh
        F.eq(F.set_time(i, t), 0, f"set time {t}")
        F.eq(F.set_x(i, x), 0, f"set the states at t = {t}")
        st, z_new = F.get(i, "z")
        F.eq(st, 0, f"event indicators at t = {t}")
        st, enter, term = F.completed(i)
        F.eq(st, 0, f"completed integrator step at t = {t}")
        check(not term, f"terminateSimulation at t = {t}")
        crossed = [k for k in range(NZ) if (z[k] > 0) != (z_new[k] > 0)]
        time_event = t >= next_t
        if crossed or time_event or enter:
            events.append({"t": t, "crossed": crossed, "time_event": time_event,
                           "step_event": bool(enter)})
            if stop_when and stop_when(crossed):
                return t, x, events
            F.eq(i.call(F.N["enter_event"]), 0, f"enter event mode at t = {t}")
            info = F.event_iteration(i)
            if info[3]:
                x = F.get(i, "x")[1]
            next_t = info[5] if info[4] else math.inf
            F.eq(i.call(F.N["enter_ct"]), 0, "enter continuous-time mode")
            z_new = F.get(i, "z")[1]
        z = z_new
    return t, x, events


HOVER = dict(disturbances=False, z0=1.0, noise_std_pos=0.01)   # noise: sensor samples (time events)


def case_flight(v, variant):
    F = face(v)
    if variant == "hover":
        i = F.drive(INIT, **HOVER)
        F.eq(i.call(F.N["exit"]), 0, "exit initialization")
        info = F.event_iteration(i)
        F.eq(i.call(F.N["enter_ct"]), 0, "enter continuous-time mode")
        worst = [0.0]

        def log(t, x, dx):
            worst[0] = max(worst[0], max(abs(d) for d in dx))
        t, x, events = integrate(F, i, 0.0, 1.0, 1e-3, info, log=log)
        check(worst[0] < 1e-9, f"hover: the largest derivative is {worst[0]}, expected ~0")
        check(abs(x[IZ] - 1.0) < 1e-9 and abs(x[IVZ]) < 1e-9, f"hover drifted: z = {x[IZ]}, "
                                                               f"vz = {x[IVZ]}")
        check(not any(e["crossed"] for e in events), f"state events at hover: {events[:3]}")
        check(sum(e["time_event"] for e in events) >= 900,
              f"the sampled sensor (1 ms) gave {sum(e['time_event'] for e in events)} time "
              f"events in 1 s")
        F.eq(F.terminate(i), 0, "terminate")
        return {"t_end": t, "max_abs_derivative": worst[0], "z": x[IZ],
                "time_events": sum(e["time_event"] for e in events)}
    if variant == "drop":
        params = dict(disturbances=False, z0=0.2, omega1=0.0, omega2=0.0, omega3=0.0,
                      omega4=0.0)
        i = F.drive(INIT, **params)
        F.eq(i.call(F.N["exit"]), 0, "exit initialization")
        info = F.event_iteration(i)
        F.eq(i.call(F.N["enter_ct"]), 0, "enter continuous-time mode")
        st, z0 = F.get(i, "z")
        check(z0[0] > 0, f"event_ground at z0 = 0.2: {z0[0]}, expected > 0")
        t, x, events = integrate(F, i, 0.0, 1.0, 1e-3, info,
                                 stop_when=lambda crossed: 0 in crossed)
        check(events and 0 in events[-1]["crossed"], f"no ground crossing by t = {t}")
        # the same explicit Euler of the vertical channel: der(z) = vz, der(vz) = -g - Az/m vz
        zr, vr, n = 0.2, 0.0, 0
        while zr > 0:
            zr, vr, n = zr + 1e-3 * vr, vr + 1e-3 * (-9.81 - 0.25 / 0.65 * vr), n + 1
        check(abs(t - n * 1e-3) < 1e-9, f"touchdown at t = {t}, the Euler reference (linear "
                                        f"drag Az = 0.25 kg/s) at {n * 1e-3}")
        check(x[IZ] < 0, f"the step past the ground has z = {x[IZ]}")
        F.eq(i.call(F.N["enter_event"]), 0, "enter event mode at the crossing")
        st, info = F.update(i)
        F.eq(st, 0, "the event update at touchdown")
        check(info[3] == 1, f"valuesOfContinuousStatesChanged = {info[3]} at touchdown")
        info = F.event_iteration(i) if info[0] else info
        st, xl = F.get(i, "x")
        F.eq(st, 0, "get the states after the landing")
        check(xl[IZ] == 0.0 and xl[IVZ] == 0.0, f"landed: z = {xl[IZ]}, vz = {xl[IVZ]}")
        st, og = i.get("on_ground")
        F.eq(st, 0, "get on_ground")
        check(og, "on_ground false after the landing")
        F.eq(i.call(F.N["enter_ct"]), 0, "enter continuous-time mode after the landing")
        st, dx = F.get(i, "dx")
        check(dx[IZ] == 0.0 and dx[IVZ] == 0.0, f"on the ground: der(z) = {dx[IZ]}, "
                                                f"der(vz) = {dx[IVZ]}")
        # rests there
        t2, x2, ev2 = integrate(F, i, t, t + 0.1, 1e-3, info)
        check(x2[IZ] == 0.0, f"sank into the ground: z = {x2[IZ]}")
        return {"touchdown_t": t, "z_before": x[IZ], "z_after": xl[IZ]}
    if variant == "disturbance_time_events":
        # disturbances on, noise off: the profile jumps are the only time events (1 s apart)
        i = F.drive(INIT, z0=1.0)
        F.eq(i.call(F.N["exit"]), 0, "exit initialization")
        info = F.event_iteration(i)
        check(info[4] and info[5] > 0, f"no next time event after initialization: {info}")
        first = info[5]
        F.eq(i.call(F.N["enter_ct"]), 0, "enter continuous-time mode")
        t, x, events = integrate(F, i, 0.0, 2.5, 1e-3, info)
        times = [e["t"] for e in events if e["time_event"]]
        check(times and times[0] == first, f"time events at {times[:5]}, the first announced "
                                           f"at {first}")
        check(all(math.isfinite(v) for v in x), f"states {x}")
        return {"time_events": times, "t_end": t}
    if variant == "pitch_limit":
        # a pitch torque from hover: theta reaches max_pitch; the run must end with
        # terminateSimulation (the event update at event_pitch_up's crossing, or the
        # completed step's validity check |theta| < max_pitch), a warning naming it
        i = F.drive(INIT, disturbances=False, z0=5.0, d_ext_theta=20.0)
        F.eq(i.call(F.N["exit"]), 0, "exit initialization")
        info = F.event_iteration(i)
        F.eq(i.call(F.N["enter_ct"]), 0, "enter continuous-time mode")
        ith = STATE_NAMES.index("theta")
        st, x = F.get(i, "x")
        st, z = F.get(i, "z")
        t, h, how = 0.0, 1e-3, None
        while t < 2.0 and how is None:
            st, dx = F.get(i, "dx")
            F.eq(st, 0, f"derivatives at t = {t}")
            x = [xi + h * di for xi, di in zip(x, dx)]
            t += h
            F.eq(F.set_time(i, t), 0, "set time")
            F.eq(F.set_x(i, x), 0, "set states")
            st, zn = F.get(i, "z")
            F.eq(st, 0, "event indicators")
            st, enter, term = F.completed(i)
            F.eq(st, 0, f"completed integrator step at t = {t}")
            if term:
                how = "completed step"
            elif (z[1] > 0) != (zn[1] > 0) or enter:
                F.eq(i.call(F.N["enter_event"]), 0, "enter event mode")
                st, info = F.update(i)
                F.eq(st, 0, "the event update at the pitch limit")
                check(info[1] == 1, f"no terminateSimulation at the pitch limit: {info}, "
                                    f"theta = {x[ith]}")
                how = "event update"
            z = zn
        check(how is not None, f"theta = {x[ith]} at t = {t}: no pitch limit")
        max_pitch = math.pi / 2
        check(x[ith] >= max_pitch * (1 - 1e-9) and x[ith] - max_pitch < 0.1,
              f"terminated at theta = {x[ith]}")
        warn = [m.message for m in i.messages if m.status == 1]
        check(any("pitch" in w.lower() or "theta" in w for w in warn),
              f"no warning naming the pitch limit: {warn[-3:]}")
        F.eq(F.terminate(i), 0, "terminate after terminateSimulation")
        check(F.phase(i) == TERM, "not Terminated")
        return {"t": t, "theta": x[ith], "by": how, "warning": warn[-1][:160]}
    raise KeyError(variant)


def case_discard(v, which):
    """A non-finite derivative (the rates at 1e200: the gyroscopic products overflow) is
    Discard naming the variable, with a log line of status Discard (FMI 2.0 2.1.3: for Model
    Exchange fmi2Discard tells the integrator to retry with a smaller step; docs/
    model-exchange.md: "A non-finite derivative or indicator is fmi2Discard ... naming the
    variable"), through fmi2GetDerivatives and through a getter of the der() variable alike;
    the instance stays in ContinuousTimeMode and goes on with finite states."""
    F = face(v)
    i = F.drive(CT, z0=1.0)
    st, x = F.get(i, "x")
    for k in ("phi_dot", "theta_dot", "psi_dot"):
        x[STATE_NAMES.index(k)] = 1e200
    F.eq(F.set_x(i, x), 0, "set huge (finite) rates")
    n0 = len(i.messages)
    if which == "derivatives":
        st, dx = F.get(i, "dx")
        fn = F.N["dx"]
    else:   # a getter of the derivative variable: fmi2GetReal(der(phi_dot))
        fn = "fmi2GetReal" if v == "2" else "fmi3GetFloat64"
        st, dx = i.get_reals(["der(phi_dot)"])
    F.eq(st, DISCARD, f"{fn} with non-finite derivatives")
    disc = [m for m in i.messages[n0:] if m.status == DISCARD]
    check(disc and fn in disc[0].message and "der(" in disc[0].message,
          f"no Discard log line naming {fn} and the derivative: "
          f"{[(m.status, m.message) for m in i.messages[n0:]]}")
    check(F.phase(i) == CT, f"after the Discard: {F.phase(i)}, expected {CT}")
    F.eq(F.set_x(i, X_VALID), 0, "finite states again")
    st, dx = F.get(i, "dx")
    F.eq(st, 0, "derivatives after the retry")
    return {"returned": F.sname(DISCARD), "log": disc[0].message[:200]}


DISCARD = 2


# ------------------------------------------------------------------------- the table
def build(v: str) -> dict[str, tuple]:
    F = face(v)
    out: dict[str, tuple] = {}
    kinds = {fn: matrix_kinds(F, fn) for fn in matrix_functions(F)}
    for state in S.STATES:
        for fn in matrix_functions(F):
            for kind in kinds[fn]:
                cid = f"me/plant/state/{state}/{fn}" + (f"/{kind}" if kind else "")
                out[cid] = (case_state, v, state, fn, kind)
    for key in FMUS:
        for fn in F.ME:
            out[f"me/{key}/cs_refuses/{fn}"] = (case_cs_refuses, v, key, fn)
        out[f"me/{key}/instantiate_me"] = (case_instantiate_me, v, key)
    N = F.N
    nulls = [(N["set_x"], "x" if v == "2" else "continuousStates")] + \
        [(N[k], a) for k, a in (("dx", "derivatives"), ("z", "eventIndicators"),
                                ("x", "x" if v == "2" else "continuousStates"),
                                ("nominal", "x_nominal" if v == "2" else "nominals"))] + \
        [(N["completed"], "enterEventMode"), (N["completed"], "terminateSimulation")]
    if v == "2":
        nulls.append((N["update"], "fmi2eventInfo"))
    else:
        nulls += [(N["update"], a) for a in (
            "discreteStatesNeedUpdate", "terminateSimulation",
            "nominalsOfContinuousStatesChanged", "valuesOfContinuousStatesChanged",
            "nextEventTimeDefined", "nextEventTime")]
        nulls += [("fmi3GetNumberOfContinuousStates", "nContinuousStates"),
                  ("fmi3GetNumberOfEventIndicators", "nEventIndicators")]
    for fn, arg in nulls:
        out[f"me/plant/null_array/{fn}/{arg}"] = (case_null_array, v, fn, arg)
    for k in ("set_x", "dx", "x", "nominal"):
        for n in (0, 1, 15, 17, 1000):
            out[f"me/plant/wrong_n/{N[k]}/{n}"] = (case_wrong_n, v, N[k], n)
    for n in (0, 2, 4, 16):
        out[f"me/plant/wrong_n/{N['z']}/{n}"] = (case_wrong_n, v, N["z"], n)
    for which in NONFINITE:
        for k in (0, IZ, NX - 1):
            out[f"me/plant/nonfinite/state/{which}/x{k}"] = (case_nonfinite_state, v, which, k)
    for state in (EVENT, CT):
        for which in ("nan", "pinf", "ninf", "before_start", "neg"):
            out[f"me/plant/nonfinite/time/{state}/{which}"] = \
                (case_nonfinite_time, v, state, which)
    for how in ("null", "zeros", "freed", "other_fmu", "mid_slot", "random"):
        for fn in F.ME:
            out[f"me/plant/component/{how}/{fn}"] = (case_bad_component, v, how, fn)
    for variant in ("roundtrip_event", "roundtrip_ct", "cs_refuses_me_state",
                    "cs_refuses_serialized_me_state", "me_refuses_cs_state",
                    "restore_after_error"):
        out[f"me/plant/fmustate/{variant}"] = (case_fmustate, v, variant)
    for variant in ("hover", "drop", "disturbance_time_events", "pitch_limit"):
        out[f"me/plant/flight/{variant}"] = (case_flight, v, variant)
    for which in ("derivatives", "getter"):
        out[f"me/plant/discard/{which}"] = (case_discard, v, which)
    return out


def cases() -> dict[str, tuple]:
    return build("2")


# under valgrind (scripts/memcheck.sh --python): the ME rows of the layer's own code paths
CORE_PREFIXES = ("me/plant/state/ContinuousTimeMode/", "me/plant/state/Error/",
                 "me/plant/null_array/", "me/plant/wrong_n/", "me/plant/nonfinite/",
                 "me/plant/component/freed/", "me/plant/fmustate/", "me/plant/flight/")
