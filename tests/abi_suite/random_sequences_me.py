"""Random Model Exchange call sequences against spec_me.py's state machine (hypothesis), FMI 2.0
and FMI 3.0 (the plant, the one FMU with Model Exchange).

    python tests/abi_suite/random_sequences_me.py [--fmi 2|3|both] [--examples N] [--steps K]

Each example is one ME instance driven by up to K random calls: initialization, event mode,
the event update, continuous-time mode, time (monotone, NaN, inf, before the start time),
states (valid, non-finite, wrong count), derivatives / event indicators / states / nominals
(right and wrong counts, FMI 3.0 the counts), completed integrator steps, inputs and
parameters of every kind, terminate, reset, FMU states saved, restored, serialized,
deserialized and corrupted. The model predicts the status of every call (spec_me.expect plus
the argument rules: a refused call is Error and state Error) and the state afterwards; the
instance's state is checked with the side-effect-free probe (cases_me.Face.phase) after every
call. The Co-Simulation-only functions are left to the state matrix (me/plant/state/...),
which calls each of them in every state.

N defaults to $ABI_HYPOTHESIS_EXAMPLES or 200 (per FMI version).
"""

from __future__ import annotations

import argparse
import math
import os
import random
import sys

HERE = os.path.dirname(os.path.abspath(__file__))

from hypothesis import HealthCheck, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from hypothesis.stateful import (Bundle, RuleBasedStateMachine, consumes, initialize,  # noqa: E402
                                 invariant, multiple, rule)

import cases_me  # noqa: E402
import spec_me as S  # noqa: E402
from cases_me import NX, NZ, X_VALID  # noqa: E402

OK, ERROR = 0, 3


def mostly(common, *rare, per=3):
    """``common``, and each of ``rare`` about ``per`` times in 100 draws, decided by the
    example's own random generator (hypothesis' strategies favour the boundary elements, so
    misuse would be every other call and every sequence would end in state Error at once)."""
    return st.just((common, rare, per))


MIS = mostly(False, True, per=3)   # a call the state does not allow: about 3 in 100


class Model:
    def __init__(self):
        self.phase = S.INST
        self.start = 0.0
        self.t = 0.0
        self.x = list(X_VALID)   # the last states set (None: unknown to the model)

    def copy(self):
        m = Model()
        m.__dict__.update({k: (list(v) if isinstance(v, list) else v)
                           for k, v in self.__dict__.items()})
        return m


def make_machine(v: str, max_steps: int):
    F = cases_me.face(v)
    N = F.N

    class MeMachine(RuleBasedStateMachine):
        states = Bundle("states")
        blobs = Bundle("blobs")

        @initialize(seed=st.integers(0, 2**32 - 1))
        def seed(self, seed):
            self.rng = random.Random(seed)

        def pick(self, spec):
            common, rare, per = spec
            k = self.rng.randrange(100) - 40
            return rare[k // per] if 0 <= k < per * len(rare) else common

        def __init__(self):
            super().__init__()
            self.inst = F.me_inst(name="hyp")
            assert self.inst.c
            self.m = Model()

        def teardown(self):
            self.inst.free()

        # ------------------------------------------------------------ helpers
        def expect(self, what, got, want):
            assert got == want, (f"{what} in {self.m.phase}: {F.sname(got)}, expected "
                                 f"{F.sname(want)}; log: "
                                 f"{[m.message for m in self.inst.messages[-3:]]}")
            if want == ERROR:
                self.m.phase = S.ERR

        def std(self, fn, got, kind=None, args_ok=True):
            """The standard's answer for ``fn`` now; illegal arguments (args_ok = False) are
            Error in a state that allows the call."""
            want, nxt = S.expect(v, fn, self.m.phase, kind)
            if want == OK and not args_ok:
                want, nxt = ERROR, S.ERR
            self.expect(fn, got, want)
            if want == OK:
                self.m.phase = nxt
            return want

        def skip(self, fn, misuse, kind=None):
            """Most calls are legal ones (a call the state does not allow only when ``misuse``
            is drawn, about one in eight): else every sequence ends in state Error at once."""
            return not self.pick(misuse) and not S.allowed(v, fn, self.m.phase, kind)

        @invariant()
        def state_matches(self):
            got = F.phase(self.inst)
            assert got == self.m.phase, f"the FMU is in {got}, the model says {self.m.phase}"
            assert not F.B.Inst.error_log_violations, F.B.Inst.error_log_violations

        # ------------------------------------------------------------ life cycle
        @rule(start=st.sampled_from([0.0, 0.0, 1.0]), misuse=MIS)
        def enter_init(self, start, misuse):
            if self.skip("fmi2SetupExperiment" if v == "2" else "fmi3EnterInitializationMode", misuse):
                return
            if v == "2":
                r = self.inst.setup(start)
                if self.std("fmi2SetupExperiment", r) != OK:
                    return
                r = self.inst.enter()
                fn = "fmi2EnterInitializationMode"
            else:
                r = self.inst.enter_with(start)
                fn = "fmi3EnterInitializationMode"
            if self.std(fn, r) == OK:
                self.m.start = self.m.t = start

        @rule(misuse=MIS)
        def exit_init(self, misuse):
            if self.skip(N["exit"], misuse):
                return
            self.std(N["exit"], self.inst.call(N["exit"]))

        @rule(misuse=MIS)
        def enter_event(self, misuse):
            if self.skip(N["enter_event"], misuse):
                return
            self.std(N["enter_event"], self.inst.call(N["enter_event"]))

        @rule(misuse=MIS)
        def update(self, misuse):
            if self.skip(N["update"], misuse):
                return
            r, info = F.update(self.inst)
            if self.std(N["update"], r) == OK:
                assert all(b in (0, 1) for b in info[:5]), info
                assert not info[4] or info[5] > self.m.t, (info, self.m.t)

        @rule(misuse=MIS)
        def enter_ct(self, misuse):
            if self.skip(N["enter_ct"], misuse):
                return
            self.std(N["enter_ct"], self.inst.call(N["enter_ct"]))

        @rule(misuse=MIS)
        def completed(self, misuse):
            if self.skip(N["completed"], misuse):
                return
            r, a, b = F.completed(self.inst)
            if self.std(N["completed"], r) == OK:
                assert a in (0, 1) and b in (0, 1), (a, b)

        @rule(misuse=MIS)
        def terminate(self, misuse):
            if self.skip(N["terminate"], misuse):
                return
            self.std(N["terminate"], F.terminate(self.inst))

        @rule()
        def advance(self):
            """The next legal transition: Instantiated -> InitializationMode -> EventMode
            (after the event iteration) -> ContinuousTimeMode; Terminated, Error -> reset."""
            p = self.m.phase
            if p == S.INST:
                self.enter_init(0.0, (False, (), 1))
            elif p == S.INIT:
                self.std(N["exit"], self.inst.call(N["exit"]))
            elif p == S.EVENT:
                for _ in range(20):
                    r, info = F.update(self.inst)
                    if self.std(N["update"], r) != OK or not info[0]:
                        break
                if self.m.phase == S.EVENT:
                    self.std(N["enter_ct"], self.inst.call(N["enter_ct"]))
            elif p == S.CT:
                self.set_time(("step", (), 1), 0.001, (False, (), 1))
                self.completed((False, (), 1))
            else:
                self.reset()

        @rule()
        def reset(self):
            if self.std(N["reset"], self.inst.reset()) == OK:
                self.m = Model()

        # ------------------------------------------------------------ time and states
        @rule(how=mostly("step", "same", "nan", "inf", "ninf", "before_start"),
              dt=st.floats(1e-6, 0.05), misuse=MIS)
        def set_time(self, how, dt, misuse):
            if self.skip(N["set_time"], misuse):
                return
            how = self.pick(how)
            t = {"step": self.m.t + dt, "same": self.m.t, "nan": math.nan, "inf": math.inf,
                 "ninf": -math.inf, "before_start": self.m.start - 0.5}[how]
            r = F.set_time(self.inst, t)
            if self.std(N["set_time"], r, args_ok=how in ("step", "same")) == OK:
                self.m.t = t

        @rule(how=mostly("valid", "nan", "inf", "n_short", "n_long", "null"),
              k=st.integers(0, NX - 1), d=st.floats(-0.01, 0.01), misuse=MIS)
        def set_x(self, how, k, d, misuse):
            if self.skip(N["set_x"], misuse):
                return
            how = self.pick(how)
            xs = list(X_VALID)
            xs[k] += d
            n = NX
            if how == "nan":
                xs[k] = math.nan
            elif how == "inf":
                xs[k] = math.inf
            elif how == "n_short":
                n = NX - 1
            elif how == "n_long":
                xs += [0.0]
                n = NX + 1
            r = F.set_x(self.inst, xs, n=n, null=how == "null")
            self.std(N["set_x"], r, args_ok=how == "valid")

        @rule(which=st.sampled_from(["dx", "z", "x", "nominal"]),
              wrong=mostly(False, True, per=8), misuse=MIS)
        def get_array(self, which, wrong, misuse):
            if self.skip(N[which], misuse):
                return
            wrong = self.pick(wrong)
            k = NZ if which == "z" else NX
            r, vals = F.get(self.inst, which, n=k + 1 if wrong else k, size=k + 1)
            if self.std(N[which], r, args_ok=not wrong) == OK:
                assert all(math.isfinite(x) for x in vals), (which, vals)

        @rule(which=st.sampled_from(["states", "indicators"]))
        def numbers(self, which):
            if v != "3":
                return
            fn = {"states": "fmi3GetNumberOfContinuousStates",
                  "indicators": "fmi3GetNumberOfEventIndicators"}[which]
            r, n = F.number(self.inst, which)
            if self.std(fn, r) == OK:
                assert n == (NX if which == "states" else NZ), n

        # ------------------------------------------------------------ values
        @rule(kind=st.sampled_from(["input", "tunable", "input", "fixed", "input", "output"]),
              x=st.floats(0.5, 1.5), misuse=MIS)
        def set_real(self, kind, x, misuse):
            if self.skip("fmi2SetReal" if v == "2" else "fmi3SetFloat64", misuse, kind):
                return
            name = {"input": "omega1", "tunable": "dist_gain_x", "fixed": "mass",
                    "output": "x"}[kind]
            val = {"input": 731.4 * x, "tunable": x, "fixed": 0.65 * x, "output": x}[kind]
            fn = "fmi2SetReal" if v == "2" else "fmi3SetFloat64"
            self.std(fn, self.inst.set_reals([name], [val]), kind=kind)

        @rule(misuse=MIS)
        def set_fixed_bool(self, misuse):
            if self.skip("fmi2SetBoolean" if v == "2" else "fmi3SetBoolean", misuse, "fixed"):
                return
            fn = "fmi2SetBoolean" if v == "2" else "fmi3SetBoolean"
            self.std(fn, self.inst.set("disturbances", True), kind="fixed")

        @rule(misuse=MIS)
        def get_output(self, misuse):
            if self.skip("fmi2GetReal" if v == "2" else "fmi3GetFloat64", misuse):
                return
            fn = "fmi2GetReal" if v == "2" else "fmi3GetFloat64"
            self.std(fn, self.inst.get_reals(["z", "der(z)", "event_ground"])[0])

        # ------------------------------------------------------------ FMU states
        @rule(target=states)
        def get_state(self):
            r, h = self.inst.get_state()
            self.std(N["get_state"], r)
            return (h, self.m.copy()) if r == OK else multiple()

        @rule(s=states)
        def set_state(self, s):
            h, m = s
            r = self.inst.set_state(h)
            if self.std(N["set_state"], r) == OK:
                self.m = m.copy()

        @rule(s=consumes(states))
        def free_state(self, s):
            r, after = self.inst.free_state(s[0])
            self.std(N["free_state"], r)
            assert after is None

        @rule(target=blobs, s=states)
        def serialize(self, s):
            h, m = s
            r, data = self.inst.serialize(h)
            fn = "fmi2SerializeFMUstate" if v == "2" else "fmi3SerializeFMUState"
            self.std(fn, r)
            return (data, m.copy()) if r == OK else multiple()

        @rule(target=states, b=blobs, how=mostly("as_is", "truncate", "flip", per=10),
              data=st.data())
        def deserialize(self, b, how, data):
            blob, m = b
            how = self.pick(how)
            fn = "fmi2DeSerializeFMUstate" if v == "2" else "fmi3DeserializeFMUState"
            if how == "truncate":
                blob = blob[:data.draw(st.integers(0, len(blob) - 1))]
            elif how == "flip":
                k = data.draw(st.integers(0, len(blob) - 1))
                blob = blob[:k] + bytes([blob[k] ^ 0x41]) + blob[k + 1:]
            r, h = self.inst.deserialize(blob)
            if how == "as_is":
                self.std(fn, r)
                return (h, m.copy()) if r == OK else multiple()
            self.expect(f"{fn}({how})", r, ERROR)
            return multiple()

    MeMachine.TestCase.settings = settings(
        max_examples=int(os.environ.get("ABI_HYPOTHESIS_EXAMPLES", "200")),
        stateful_step_count=max_steps, deadline=None, database=None,
        suppress_health_check=list(HealthCheck), print_blob=True)
    return MeMachine


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--examples", type=int, default=None)
    ap.add_argument("--steps", type=int, default=50)
    ap.add_argument("--fmi", choices=("2", "3", "both"), default="both")
    a = ap.parse_args(argv)
    if a.examples:
        os.environ["ABI_HYPOTHESIS_EXAMPLES"] = str(a.examples)
    versions = ["2", "3"] if a.fmi == "both" else [a.fmi]
    import unittest
    suite = unittest.TestSuite()
    for v in versions:
        m = make_machine(v, a.steps)
        case = type(f"TestME_FMI{v}", (m.TestCase,), {})
        suite.addTest(unittest.defaultTestLoader.loadTestsFromTestCase(case))
    res = unittest.TextTestRunner(verbosity=2).run(suite)
    n = os.environ.get("ABI_HYPOTHESIS_EXAMPLES", "200")
    print(f"random ME sequences: FMI {'+'.join(versions)} x {n} examples x up to {a.steps} "
          f"calls: {'ok' if res.wasSuccessful() else 'FAILED'}")
    return 0 if res.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
