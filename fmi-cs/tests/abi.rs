//! The C entry points of the layer, driven through raw pointers as a master would: every
//! function in every state of the co-simulation state machine, and the misuse cases.

mod common;

use std::ptr::{null, null_mut};

use common::*;
use fmi_cs::abi;
use fmi_cs::sys::*;

#[derive(Clone, Copy, Debug, PartialEq)]
enum S {
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}
use S::*;

const ALL: &[S] = &[
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];

/// A Toy instance brought into state `s` through the C ABI.
fn in_state(s: S, msgs: &Messages) -> fmi2Component {
    let c = instantiate(msgs);
    assert!(!c.is_null());
    if s == Instantiated {
        return c;
    }
    unsafe {
        match s {
            StepFailed => assert_eq!(abi::set_real::<Toy>(c, &vr::DISCARD_AT, 1, &0.5), OK),
            Error => assert_eq!(abi::set_real::<Toy>(c, &vr::ERROR_AT, 1, &0.5), OK),
            _ => {}
        }
        assert_eq!(abi::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 1, 10.0), OK);
        assert_eq!(abi::enter_initialization_mode::<Toy>(c), OK);
        if s == Init {
            return c;
        }
        assert_eq!(abi::exit_initialization_mode::<Toy>(c), OK);
        match s {
            Terminated => assert_eq!(abi::terminate::<Toy>(c), OK),
            StepFailed => assert_eq!(abi::do_step::<Toy>(c, 0.0, 1.0, 0), DISCARD),
            Error => assert_eq!(abi::do_step::<Toy>(c, 0.0, 1.0, 0), ERROR),
            _ => {}
        }
    }
    c
}

type Call = fn(fmi2Component) -> fmi2Status;

/// `(name, call, states where the standard allows it)`. Outside those states the call must
/// return fmi2Error and log which function was called in which state.
fn calls() -> Vec<(&'static str, Call, &'static [S])> {
    const GET: &[S] = &[Init, StepComplete, StepFailed, Terminated, Error];
    const SET_INPUT: &[S] = &[Instantiated, Init, StepComplete];
    const SET_FIXED: &[S] = &[Instantiated, Init];
    const STATUS: &[S] = &[StepComplete, StepFailed, Terminated];
    unsafe {
        vec![
            (
                "fmi2SetDebugLogging",
                |c| abi::set_debug_logging::<Toy>(c, 1, 0, null()),
                ALL,
            ),
            (
                "fmi2SetupExperiment",
                |c| abi::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 0, 0.0),
                &[Instantiated],
            ),
            (
                "fmi2EnterInitializationMode",
                |c| abi::enter_initialization_mode::<Toy>(c),
                &[Instantiated],
            ),
            (
                "fmi2ExitInitializationMode",
                |c| abi::exit_initialization_mode::<Toy>(c),
                &[Init],
            ),
            (
                "fmi2Terminate",
                |c| abi::terminate::<Toy>(c),
                &[StepComplete, StepFailed],
            ),
            ("fmi2Reset", |c| abi::reset::<Toy>(c), ALL),
            (
                "fmi2GetReal",
                |c| {
                    let mut x = 0.0;
                    abi::get_real::<Toy>(c, &vr::Y, 1, &mut x)
                },
                GET,
            ),
            (
                "fmi2GetInteger",
                |c| {
                    let mut x = 0;
                    abi::get_integer::<Toy>(c, &vr::N, 1, &mut x)
                },
                GET,
            ),
            (
                "fmi2GetInteger(enum)",
                |c| {
                    let mut x = 0;
                    abi::get_integer::<Toy>(c, &vr::MODE, 1, &mut x)
                },
                GET,
            ),
            (
                "fmi2GetBoolean",
                |c| {
                    let mut x = 0;
                    abi::get_boolean::<Toy>(c, &vr::FLAG, 1, &mut x)
                },
                GET,
            ),
            (
                "fmi2GetString",
                |c| abi::get_string::<Toy>(c, null(), 0, null_mut()),
                GET,
            ),
            (
                "fmi2SetReal(input)",
                |c| abi::set_real::<Toy>(c, &vr::U, 1, &1.0),
                SET_INPUT,
            ),
            (
                "fmi2SetReal(tunable)",
                |c| abi::set_real::<Toy>(c, &vr::GAIN, 1, &3.0),
                SET_INPUT,
            ),
            (
                "fmi2SetReal(fixed)",
                |c| abi::set_real::<Toy>(c, &vr::K, 1, &3.0),
                SET_FIXED,
            ),
            (
                "fmi2SetInteger(fixed)",
                |c| abi::set_integer::<Toy>(c, &vr::N, 1, &4),
                SET_FIXED,
            ),
            (
                "fmi2SetBoolean(fixed)",
                |c| abi::set_boolean::<Toy>(c, &vr::FLAG, 1, &1),
                SET_FIXED,
            ),
            (
                "fmi2SetString",
                |c| abi::set_string::<Toy>(c, null(), 0, null()),
                SET_INPUT,
            ),
            (
                "fmi2GetFMUstate",
                |c| {
                    let mut s: fmi2FMUstate = null_mut();
                    let r = abi::get_fmu_state::<Toy>(c, &mut s);
                    abi::free_fmu_state::<Toy>(c, &mut s);
                    r
                },
                ALL,
            ),
            (
                "fmi2DoStep",
                |c| abi::do_step::<Toy>(c, 0.0, 0.1, 0),
                &[StepComplete],
            ),
            (
                "fmi2GetRealStatus",
                |c| {
                    let mut t = -1.0;
                    abi::get_real_status::<Toy>(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t)
                },
                STATUS,
            ),
            (
                "fmi2GetBooleanStatus",
                |c| {
                    let mut b = 0;
                    abi::get_boolean_status::<Toy>(c, fmi2StatusKind_fmi2Terminated, &mut b)
                },
                STATUS,
            ),
            ("fmi2CancelStep", |c| abi::cancel_step::<Toy>(c), &[]),
            (
                "fmi2GetDirectionalDerivative",
                |c| {
                    // the toy does not provide directional derivatives: refused in every state
                    let (vr, seed, mut out) = (0u32, 1.0, 0.0);
                    abi::get_directional_derivative::<Toy>(c, &vr, 1, &vr, 1, &seed, &mut out)
                },
                &[],
            ),
            (
                "fmi2SetRealInputDerivatives",
                |c| abi::set_real_input_derivatives::<Toy>(c),
                &[],
            ),
            (
                "fmi2GetRealOutputDerivatives",
                |c| {
                    // the toy declares maxOutputDerivativeOrder = 0: refused in every state
                    let (vr, order, mut v) = (0u32, 1i32, 0.0);
                    abi::get_real_output_derivatives::<Toy>(c, &vr, 1, &order, &mut v)
                },
                &[],
            ),
        ]
    }
}

#[test]
fn every_function_in_every_state() {
    let mut checked = 0;
    for (name, call, allowed) in calls() {
        for &s in ALL {
            let msgs = Messages::new();
            let c = in_state(s, &msgs);
            msgs.clear();
            let got = call(c);
            let want = if allowed.contains(&s) { OK } else { ERROR };
            assert_eq!(
                got, want,
                "{name} in state {s:?}: got status {got}, want {want}"
            );
            if want == ERROR {
                let log = msgs.all();
                assert!(
                    log.iter().any(|(st, cat, m)| *st == ERROR
                        && cat == "logStatusError"
                        && m.contains(name.split('(').next().unwrap())),
                    "{name} in {s:?}: no error line naming the function; log = {log:?}"
                );
                // an instance already in state Error keeps the error that brought it there
                let cause = if s == Error {
                    "toy fails the step"
                } else {
                    name.split('(').next().unwrap()
                };
                assert_in_error(c, &msgs, cause);
            }
            unsafe { abi::free_instance::<Toy>(c) };
            checked += 1;
        }
    }
    assert_eq!(checked, calls().len() * ALL.len());
}

/// `c` is in state Error, entered through an error whose message holds `cause`: `fmi2DoStep`
/// is refused naming the state and that error.
fn assert_in_error(c: fmi2Component, msgs: &Messages, cause: &str) {
    let n = msgs.all().len();
    assert_eq!(unsafe { abi::do_step::<Toy>(c, 0.0, 0.1, 0) }, ERROR);
    let new = msgs.all().split_off(n);
    assert!(
        new.iter().any(|(st, _, m)| *st == ERROR
            && m.contains(
                "fmi2DoStep: not allowed in state Error, entered when a call returned fmi2Error"
            )
            && m.contains(cause)),
        "not in state Error (cause {cause:?}): {new:?}"
    );
}

#[test]
fn illegal_call_names_function_and_state() {
    let msgs = Messages::new();
    let c = in_state(Instantiated, &msgs);
    assert_eq!(unsafe { abi::do_step::<Toy>(c, 0.0, 0.1, 0) }, ERROR);
    assert!(
        msgs.contains("fmi2DoStep: not allowed in state Instantiated"),
        "{:?}",
        msgs.all()
    );
    unsafe { abi::free_instance::<Toy>(c) };
}

#[test]
fn status_queries_that_are_not_available_discard() {
    let msgs = Messages::new();
    let c = in_state(StepComplete, &msgs);
    let mut st: fmi2Status = 0;
    let mut i = 0;
    let mut t = 0.0;
    unsafe {
        assert_eq!(
            abi::get_status::<Toy>(c, fmi2StatusKind_fmi2DoStepStatus, &mut st),
            DISCARD
        );
        assert_eq!(
            abi::get_integer_status::<Toy>(c, fmi2StatusKind_fmi2PendingStatus, &mut i),
            DISCARD
        );
        assert_eq!(
            abi::get_real_status::<Toy>(c, fmi2StatusKind_fmi2DoStepStatus, &mut t),
            DISCARD
        );
        assert_eq!(
            abi::get_status::<Toy>(c, fmi2StatusKind_fmi2DoStepStatus, null_mut()),
            ERROR
        );
        abi::free_instance::<Toy>(c);
    }
}

#[test]
fn null_component_is_an_error_everywhere() {
    let c: fmi2Component = null_mut();
    for (name, call, _) in calls() {
        assert_eq!(call(c), ERROR, "{name} with a NULL component");
    }
    unsafe { abi::free_instance::<Toy>(c) }; // must not crash
}

#[test]
fn component_of_another_model_is_refused() {
    let msgs = Messages::new();
    let c = instantiate(&msgs);
    unsafe {
        assert_eq!(abi::enter_initialization_mode::<Other>(c), ERROR);
        assert_eq!(abi::enter_initialization_mode::<Toy>(c), OK);
        abi::free_instance::<Toy>(c);
    }
}

#[test]
fn instantiate_checks_its_arguments() {
    let msgs = Messages::new();
    let cb = callbacks(&msgs);
    let name = cstr("toy");
    let empty = cstr("");
    let g = guid::<Toy>();
    let bad_guid = cstr("{00000000-0000-0000-0000-000000000000}");
    let res = cstr("file:///tmp/r");
    let no_logger = fmi2CallbackFunctions {
        logger: None,
        ..callbacks(&msgs)
    };
    let cs = fmi2Type_fmi2CoSimulation;
    let me = fmi2Type_fmi2ModelExchange;
    unsafe {
        let inst =
            |n: *const i8, t, g: *const i8, r: *const i8, f: *const fmi2CallbackFunctions| {
                abi::instantiate::<Toy>(n, t, g, r, f, 0, 0)
            };
        // (arguments, expected message)
        let cases: Vec<(fmi2Component, &str)> = vec![
            (
                inst(name.as_ptr(), cs, g.as_ptr(), res.as_ptr(), null()),
                "",
            ),
            (
                inst(name.as_ptr(), cs, g.as_ptr(), res.as_ptr(), &no_logger),
                "",
            ),
            (
                inst(null(), cs, g.as_ptr(), res.as_ptr(), &cb),
                "instanceName is NULL",
            ),
            (
                inst(empty.as_ptr(), cs, g.as_ptr(), res.as_ptr(), &cb),
                "instanceName is empty",
            ),
            // FMI 2.0 (2.1.5): "must have at least one character that is no white space"
            (
                inst(cstr("   ").as_ptr(), cs, g.as_ptr(), res.as_ptr(), &cb),
                "fmi2Instantiate: instanceName holds only white space",
            ),
            (
                inst(cstr(" \t\n\r ").as_ptr(), cs, g.as_ptr(), res.as_ptr(), &cb),
                "instanceName holds only white space",
            ),
            (
                inst(name.as_ptr(), me, g.as_ptr(), res.as_ptr(), &cb),
                "co-simulation",
            ),
            (
                inst(name.as_ptr(), 7, g.as_ptr(), res.as_ptr(), &cb),
                "co-simulation",
            ),
            (
                inst(name.as_ptr(), cs, bad_guid.as_ptr(), res.as_ptr(), &cb),
                "does not match",
            ),
            (
                inst(name.as_ptr(), cs, null(), res.as_ptr(), &cb),
                "fmuGUID is NULL",
            ),
            (
                inst(name.as_ptr(), cs, g.as_ptr(), cstr("/tmp/r").as_ptr(), &cb),
                "not a file URI",
            ),
            (
                inst(
                    name.as_ptr(),
                    cs,
                    g.as_ptr(),
                    cstr("http://x/r").as_ptr(),
                    &cb,
                ),
                "not a file URI",
            ),
            (
                inst(name.as_ptr(), cs, g.as_ptr(), cstr("").as_ptr(), &cb),
                "not a file URI",
            ),
        ];
        for (i, (c, msg)) in cases.iter().enumerate() {
            assert!(c.is_null(), "case {i} should have returned NULL");
            if !msg.is_empty() {
                assert!(
                    msgs.contains(msg),
                    "case {i}: no log line with {msg:?}: {:?}",
                    msgs.all()
                );
            }
        }
        // accepted: a name with white space around a character
        let c = inst(cstr(" toy 1 ").as_ptr(), cs, g.as_ptr(), res.as_ptr(), &cb);
        assert!(!c.is_null());
        abi::free_instance::<Toy>(c);
        // accepted: a NULL resource location (we need no resources) and file: URIs
        for r in [
            null(),
            res.as_ptr(),
            cstr("file:/tmp/r").as_ptr(),
            cstr("FILE:///C:/r").as_ptr(),
        ] {
            let c = inst(name.as_ptr(), cs, g.as_ptr(), r, &cb);
            assert!(!c.is_null());
            abi::free_instance::<Toy>(c);
        }
    }
}

unsafe fn get(c: fmi2Component, v: u32) -> f64 {
    let mut x = f64::NAN;
    assert_eq!(unsafe { abi::get_real::<Toy>(c, &v, 1, &mut x) }, OK);
    x
}

/// A misuse of one call: what it does to an instance in the given state, and what its
/// message says.
type Misuse = (S, fn(fmi2Component) -> fmi2Status, &'static str);

#[test]
fn get_set_checks_references_types_and_values() {
    // each misuse on an instance of its own: fmi2Error, the reason, and state Error (FMI 2.0,
    // 2.1.3: "The simulation cannot be continued with this FMU instance"), where the getters
    // still answer (4.2.4, column "error": "retrieved values are usable for debugging only")
    let misuses: &[Misuse] = &[
        (
            StepComplete,
            |c| unsafe { abi::get_real::<Toy>(c, &999, 1, &mut 0.0) },
            "unknown value reference 999",
        ),
        (
            StepComplete,
            |c| unsafe { abi::get_real::<Toy>(c, &vr::N, 1, &mut 0.0) },
            "is of type Integer, not Real",
        ),
        (
            StepComplete,
            |c| unsafe { abi::get_integer::<Toy>(c, &vr::Y, 1, &mut 0) },
            "is of type Real, not Integer",
        ),
        (
            StepComplete,
            |c| unsafe { abi::get_real::<Toy>(c, null(), 1, &mut 0.0) },
            "vr is NULL but nvr = 1",
        ),
        (
            StepComplete,
            |c| unsafe { abi::get_real::<Toy>(c, &vr::Y, 1, null_mut()) },
            "value is NULL but nvr = 1",
        ),
        (
            StepComplete,
            |c| unsafe { abi::set_real::<Toy>(c, &vr::U, 1, null()) },
            "value is NULL but nvr = 1",
        ),
        // outputs never settable
        (
            StepComplete,
            |c| unsafe { abi::set_real::<Toy>(c, &vr::Y, 1, &1.0) },
            "y is an output",
        ),
        (
            StepComplete,
            |c| unsafe { abi::set_real::<Toy>(c, &vr::U, 1, &f64::NAN) },
            "u = NaN is not finite",
        ),
        (
            StepComplete,
            |c| unsafe { abi::set_real::<Toy>(c, &vr::U, 1, &f64::INFINITY) },
            "is not finite",
        ),
        (
            StepComplete,
            |c| unsafe { abi::set_real::<Toy>(c, &vr::U, 1, &f64::NEG_INFINITY) },
            "is not finite",
        ),
        // a rejected element rejects the whole call
        (
            StepComplete,
            |c| unsafe {
                let vrs = [vr::U, vr::GAIN];
                abi::set_real::<Toy>(c, vrs.as_ptr(), 2, [7.0, f64::NAN].as_ptr())
            },
            "gain = NaN is not finite",
        ),
        (
            Instantiated,
            |c| unsafe { abi::set_real::<Toy>(c, &vr::K, 1, &-1.0) },
            "k = -1 is below its minimum 0",
        ),
        (
            Instantiated,
            |c| unsafe { abi::set_integer::<Toy>(c, &vr::N, 1, &11) },
            "n = 11",
        ),
        (
            Instantiated,
            |c| unsafe { abi::set_integer::<Toy>(c, &vr::MODE, 1, &3) },
            "mode = 3 is not one of a=1, b=2",
        ),
        (
            Instantiated,
            |c| unsafe { abi::set_string::<Toy>(c, &vr::K, 1, [cstr("x").as_ptr()].as_ptr()) },
            "unknown value reference 0",
        ),
    ];
    for &(state, call, needle) in misuses {
        let msgs = Messages::new();
        let c = in_state(state, &msgs);
        unsafe {
            let u = if state == StepComplete {
                get(c, vr::U)
            } else {
                0.5
            };
            assert_eq!(call(c), ERROR, "{needle}");
            assert!(msgs.contains(needle), "{needle}: {:?}", msgs.all());
            assert_in_error(c, &msgs, needle);
            if state == StepComplete {
                // nothing of the call was applied, and the value can still be read
                assert_eq!(get(c, vr::U), u, "{needle}");
            }
            // no set is allowed any more; a reset makes the instance usable again
            assert_eq!(abi::set_real::<Toy>(c, &vr::U, 1, &2.0), ERROR, "{needle}");
            assert!(msgs.contains("fmi2SetReal: not allowed in state Error"));
            assert_eq!(abi::reset::<Toy>(c), OK);
            assert_eq!(abi::set_real::<Toy>(c, &vr::U, 1, &2.0), OK);
            abi::free_instance::<Toy>(c);
        }
    }
    // valid calls
    let msgs = Messages::new();
    let c = in_state(StepComplete, &msgs);
    unsafe {
        assert_eq!(abi::get_real::<Toy>(c, null(), 0, null_mut()), OK);
        assert_eq!(abi::set_real::<Toy>(c, &vr::U, 1, &2.0), OK);
        assert_eq!(get(c, vr::Z), 2.0); // feedthrough output recomputed at once
        assert_eq!(abi::do_step::<Toy>(c, 0.0, 0.5, 0), OK);
        abi::free_instance::<Toy>(c);
        let c = in_state(Instantiated, &msgs);
        assert_eq!(abi::set_integer::<Toy>(c, &vr::MODE, 1, &2), OK);
        abi::free_instance::<Toy>(c);
    }
}

#[test]
fn invalid_parameter_fails_initialization_with_its_name() {
    let msgs = Messages::new();
    let c = instantiate(&msgs);
    unsafe {
        assert_eq!(abi::set_real::<Toy>(c, &vr::K, 1, &0.0), OK);
        assert_eq!(abi::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(abi::enter_initialization_mode::<Toy>(c), OK);
        let mut x = 0.0;
        // reading in initialization mode runs the model's checks: an error like any other,
        // so the instance is in state Error and the parameter can no longer be corrected
        assert_eq!(abi::get_real::<Toy>(c, &vr::Y, 1, &mut x), ERROR);
        assert!(msgs.contains("k = 0 must be > 0"));
        assert_eq!(abi::set_real::<Toy>(c, &vr::K, 1, &1.0), ERROR);
        assert_in_error(c, &msgs, "fmi2GetReal: k = 0 must be > 0");
        // after a reset, a valid value initializes
        assert_eq!(abi::reset::<Toy>(c), OK);
        assert_eq!(abi::set_real::<Toy>(c, &vr::K, 1, &1.0), OK);
        assert_eq!(abi::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(abi::enter_initialization_mode::<Toy>(c), OK);
        assert_eq!(abi::get_real::<Toy>(c, &vr::Y, 1, &mut x), OK);
        assert_eq!(abi::set_real::<Toy>(c, &vr::K, 1, &0.0), OK);
        assert_eq!(abi::exit_initialization_mode::<Toy>(c), ERROR);
        assert!(msgs.contains("fmi2ExitInitializationMode: k = 0 must be > 0"));
        assert_in_error(c, &msgs, "fmi2ExitInitializationMode: k = 0 must be > 0");
        assert_eq!(abi::reset::<Toy>(c), OK);
        abi::free_instance::<Toy>(c);
    }
}

#[test]
fn do_step_checks_time_step_and_stop_time() {
    let msgs = Messages::new();
    // each refused step on an instance of its own (stop time 10): fmi2Error, nothing
    // computed, state Error (only a reset or a saved FMU state continues)
    for (t, h, needle) in [
        (0.5, 0.1, "does not match the end of the last step"),
        (0.0, 0.0, "communicationStepSize = 0 must be > 0"),
        (0.0, -1.0, "communicationStepSize = -1 must be > 0"),
        (0.0, f64::NAN, "must be finite"),
        (f64::INFINITY, 0.1, "must be finite"),
        (0.0, 1e6, "beyond the stop time"),
    ] {
        let c = in_state(StepComplete, &msgs);
        unsafe {
            let mut s: fmi2FMUstate = null_mut();
            assert_eq!(abi::get_fmu_state::<Toy>(c, &mut s), OK);
            assert_eq!(abi::do_step::<Toy>(c, t, h, 0), ERROR, "{needle}");
            assert!(msgs.contains(needle), "{needle}: {:?}", msgs.all());
            assert_eq!(get(c, vr::Y), 0.0);
            assert_in_error(c, &msgs, needle);
            // the state saved before the error continues
            assert_eq!(abi::set_fmu_state::<Toy>(c, s), OK);
            assert_eq!(abi::do_step::<Toy>(c, 0.0, 0.1, 0), OK);
            assert_eq!(abi::free_fmu_state::<Toy>(c, &mut s), OK);
            abi::free_instance::<Toy>(c);
        }
    }
    let c = in_state(StepComplete, &msgs);
    unsafe {
        // variable steps
        let mut t = 0.0;
        for h in [0.1, 0.25, 1e-12, 0.65] {
            assert_eq!(abi::do_step::<Toy>(c, t, h, 0), OK);
            t += h;
        }
        // y = k u t with k = 2, u = 0.5
        assert!((get(c, vr::Y) - t).abs() < 1e-15);
        // a communication point within rounding of the end of the last step is accepted
        assert_eq!(abi::do_step::<Toy>(c, t * (1.0 + 1e-12), 0.1, 0), OK);
        abi::free_instance::<Toy>(c);
    }
}

#[test]
fn discard_keeps_last_good_values_and_reports_time() {
    let msgs = Messages::new();
    let c = instantiate(&msgs);
    unsafe {
        assert_eq!(abi::set_real::<Toy>(c, &vr::DISCARD_AT, 1, &0.25), OK);
        abi::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 0, 0.0);
        abi::enter_initialization_mode::<Toy>(c);
        abi::exit_initialization_mode::<Toy>(c);
        assert_eq!(abi::do_step::<Toy>(c, 0.0, 0.2, 0), OK);
        let y = get(c, vr::Y);
        assert_eq!(abi::do_step::<Toy>(c, 0.2, 0.2, 0), DISCARD);
        assert!(msgs.contains("toy discards the step to 0.4"));
        assert_eq!(get(c, vr::Y), y);
        let mut t = 0.0;
        let mut term = 0;
        assert_eq!(
            abi::get_real_status::<Toy>(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t),
            OK
        );
        assert_eq!(t, 0.2);
        assert_eq!(
            abi::get_boolean_status::<Toy>(c, fmi2StatusKind_fmi2Terminated, &mut term),
            OK
        );
        assert_eq!(term, 1);
        // a step is not allowed in StepFailed: refused, and that error ends in state Error,
        // where fmi2Terminate is not allowed either
        let mut failed: fmi2FMUstate = null_mut();
        assert_eq!(abi::get_fmu_state::<Toy>(c, &mut failed), OK);
        assert_eq!(abi::do_step::<Toy>(c, 0.2, 0.01, 0), ERROR);
        assert!(msgs.contains("fmi2DoStep: not allowed in state StepFailed"));
        assert_eq!(abi::terminate::<Toy>(c), ERROR);
        assert!(msgs.contains("fmi2Terminate: not allowed in state Error"));
        assert_eq!(get(c, vr::Y), y, "getters still answer in state Error");
        // back to StepFailed through the state saved there, then terminate
        assert_eq!(abi::set_fmu_state::<Toy>(c, failed), OK);
        assert_eq!(abi::terminate::<Toy>(c), OK);
        assert_eq!(abi::free_fmu_state::<Toy>(c, &mut failed), OK);
        abi::free_instance::<Toy>(c);
    }
}

#[test]
fn errors_panics_and_nan_outputs_leave_the_last_good_values() {
    // a model error and a panic end in Error; a non-finite value computed by the model is a
    // numerical failure: fmi2Discard, StepFailed, and the status functions answer
    for (param, needle, expected) in [
        (vr::ERROR_AT, "toy fails the step to 0.4", ERROR),
        (vr::PANIC_AT, "toy panics at t = 0.4", ERROR),
        (vr::NAN_AT, "computed y = NaN", DISCARD),
    ] {
        let msgs = Messages::new();
        let c = instantiate(&msgs);
        unsafe {
            assert_eq!(abi::set_real::<Toy>(c, &param, 1, &0.25), OK);
            abi::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 0, 0.0);
            abi::enter_initialization_mode::<Toy>(c);
            abi::exit_initialization_mode::<Toy>(c);
            let mut s: fmi2FMUstate = null_mut();
            assert_eq!(abi::do_step::<Toy>(c, 0.0, 0.2, 0), OK);
            assert_eq!(abi::get_fmu_state::<Toy>(c, &mut s), OK);
            let y = get(c, vr::Y);
            assert_eq!(abi::do_step::<Toy>(c, 0.2, 0.2, 0), expected);
            assert!(msgs.contains(needle), "{needle}: {:?}", msgs.all());
            assert_eq!(get(c, vr::Y), y, "outputs keep the last good values");
            if expected == DISCARD {
                let (mut t, mut term) = (f64::NAN, 0);
                let kind = fmi2StatusKind_fmi2LastSuccessfulTime;
                assert_eq!(abi::get_real_status::<Toy>(c, kind, &mut t), OK);
                assert_eq!(
                    t, 0.2,
                    "the last successful time is the failed step's start"
                );
                let kind = fmi2StatusKind_fmi2Terminated;
                assert_eq!(abi::get_boolean_status::<Toy>(c, kind, &mut term), OK);
                assert_eq!(term, 1);
            }
            assert_eq!(
                abi::do_step::<Toy>(c, 0.2, 0.01, 0),
                ERROR,
                "no step after a failure"
            );
            // the standard's way out: restore a state saved before the error
            assert_eq!(abi::set_fmu_state::<Toy>(c, s), OK);
            assert_eq!(abi::do_step::<Toy>(c, 0.2, 0.01, 0), OK);
            assert_eq!(abi::free_fmu_state::<Toy>(c, &mut s), OK);
            assert!(s.is_null());
            abi::free_instance::<Toy>(c);
        }
    }
}

#[test]
fn reset_restores_every_start_value() {
    let msgs = Messages::new();
    let c = instantiate(&msgs);
    unsafe {
        let vrs = [vr::K, vr::GAIN, vr::U, vr::X0];
        assert_eq!(
            abi::set_real::<Toy>(c, vrs.as_ptr(), 4, [5.0, 6.0, 7.0, 8.0].as_ptr()),
            OK
        );
        assert_eq!(abi::set_integer::<Toy>(c, &vr::N, 1, &9), OK);
        assert_eq!(abi::set_boolean::<Toy>(c, &vr::FLAG, 1, &1), OK);
        abi::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 0, 0.0);
        abi::enter_initialization_mode::<Toy>(c);
        abi::exit_initialization_mode::<Toy>(c);
        assert_eq!(abi::do_step::<Toy>(c, 0.0, 1.0, 0), OK);
        assert_eq!(abi::reset::<Toy>(c), OK);
        abi::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 0, 0.0);
        abi::enter_initialization_mode::<Toy>(c);
        for v in VARS {
            if let Some(start) = v.start {
                let mut x = f64::NAN;
                let st = match v.ty {
                    fmi_cs::VarType::Real => abi::get_real::<Toy>(c, &v.vr, 1, &mut x),
                    fmi_cs::VarType::Boolean => {
                        let mut b = 0;
                        let s = abi::get_boolean::<Toy>(c, &v.vr, 1, &mut b);
                        x = b as f64;
                        s
                    }
                    _ => {
                        let mut i = 0;
                        let s = abi::get_integer::<Toy>(c, &v.vr, 1, &mut i);
                        x = i as f64;
                        s
                    }
                };
                assert_eq!(st, OK);
                assert_eq!(x, start, "{} after reset", v.name);
            }
        }
        assert_eq!(get(c, vr::Y), 0.0);
        abi::free_instance::<Toy>(c);
    }
}

fn run(c: fmi2Component, t0: f64, n: usize) -> Vec<u64> {
    let mut out = Vec::new();
    let mut t = t0;
    for i in 0..n {
        unsafe {
            let u = (i as f64 * 0.37).sin();
            assert_eq!(abi::set_real::<Toy>(c, &vr::U, 1, &u), OK);
            assert_eq!(abi::do_step::<Toy>(c, t, 0.01, 0), OK);
            t += 0.01;
            out.push(get(c, vr::Y).to_bits());
        }
    }
    out
}

#[test]
fn fmu_state_get_set_and_serialization_round_trip() {
    let msgs = Messages::new();
    let c = in_state(StepComplete, &msgs);
    unsafe {
        run(c, 0.0, 10);
        let mut s: fmi2FMUstate = null_mut();
        assert_eq!(abi::get_fmu_state::<Toy>(c, &mut s), OK);
        let first = run(c, 0.1, 20);
        assert_eq!(abi::set_fmu_state::<Toy>(c, s), OK);
        assert_eq!(run(c, 0.1, 20), first, "rollback gives identical bits");
        // update an existing state in place
        assert_eq!(abi::get_fmu_state::<Toy>(c, &mut s), OK);
        let later = run(c, 0.3, 5);
        // serialize, deserialize into a new state, restore it in another instance
        let mut size = 0usize;
        assert_eq!(abi::serialized_fmu_state_size::<Toy>(c, s, &mut size), OK);
        let mut buf = vec![0i8; size];
        assert_eq!(
            abi::serialize_fmu_state::<Toy>(c, s, buf.as_mut_ptr(), size),
            OK
        );
        assert_eq!(
            abi::serialize_fmu_state::<Toy>(c, s, buf.as_mut_ptr(), size - 1),
            ERROR
        );
        let msgs2 = Messages::new();
        let c2 = instantiate(&msgs2);
        let mut s2: fmi2FMUstate = null_mut();
        assert_eq!(de_serialize(c2, &buf, &mut s2), OK);
        assert_eq!(abi::set_fmu_state::<Toy>(c2, s2), OK);
        assert_eq!(
            run(c2, 0.3, 5),
            later,
            "a deserialized state continues bit for bit"
        );
        // a state of one instance is not accepted by another
        assert_eq!(abi::set_fmu_state::<Toy>(c2, s), ERROR);
        assert!(msgs2.contains("not an FMU state of this instance"));
        // a freed state is not accepted any more
        let stale = s;
        assert_eq!(abi::free_fmu_state::<Toy>(c, &mut s), OK);
        assert_eq!(abi::set_fmu_state::<Toy>(c, stale), ERROR);
        let mut null_state: fmi2FMUstate = null_mut();
        assert_eq!(abi::free_fmu_state::<Toy>(c, &mut null_state), OK);
        assert_eq!(abi::get_fmu_state::<Toy>(c, null_mut()), ERROR);
        // states left over are freed with the instance (checked by the leak tests)
        let mut left: fmi2FMUstate = null_mut();
        assert_eq!(abi::get_fmu_state::<Toy>(c, &mut left), OK);
        abi::free_instance::<Toy>(c);
        abi::free_instance::<Toy>(c2);
    }
}

unsafe fn de_serialize(c: fmi2Component, b: &[i8], s: &mut fmi2FMUstate) -> fmi2Status {
    unsafe { abi::deserialize_fmu_state::<Toy>(c, b.as_ptr(), b.len(), s) }
}

#[test]
fn corrupted_serialized_states_are_refused() {
    let msgs = Messages::new();
    let c = in_state(StepComplete, &msgs);
    unsafe {
        run(c, 0.0, 3);
        let mut s: fmi2FMUstate = null_mut();
        assert_eq!(abi::get_fmu_state::<Toy>(c, &mut s), OK);
        let mut size = 0usize;
        abi::serialized_fmu_state_size::<Toy>(c, s, &mut size);
        let mut good = vec![0i8; size];
        abi::serialize_fmu_state::<Toy>(c, s, good.as_mut_ptr(), size);

        // the same state serialized by another model (same table, other identifier)
        let other = {
            let m = Messages::new();
            let cb = callbacks(&m);
            let (n, g) = (cstr("o"), guid::<Other>());
            let o = abi::instantiate::<Other>(
                n.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                g.as_ptr(),
                null(),
                &cb,
                0,
                0,
            );
            let mut os: fmi2FMUstate = null_mut();
            assert_eq!(abi::get_fmu_state::<Other>(o, &mut os), OK);
            let mut n = 0usize;
            abi::serialized_fmu_state_size::<Other>(o, os, &mut n);
            let mut b = vec![0i8; n];
            abi::serialize_fmu_state::<Other>(o, os, b.as_mut_ptr(), n);
            abi::free_instance::<Other>(o);
            b
        };
        let mut flipped = good.clone();
        let mid = flipped.len() / 2;
        flipped[mid] ^= 0x55;
        let mut padded = good.clone();
        padded.push(0);
        let mut version = good.clone();
        version[8] = 9;
        let mut rng = 12345u64;
        let random: Vec<i8> = (0..size)
            .map(|_| {
                rng = rng
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (rng >> 56) as i8
            })
            .collect();
        let cases: Vec<(&str, Vec<i8>, &str)> = vec![
            ("empty", vec![], "truncated"),
            ("truncated", good[..size - 10].to_vec(), "wrong size"),
            ("header only", good[..10].to_vec(), "truncated"),
            ("padded", padded, "wrong size"),
            ("flipped byte", flipped, "checksum"),
            ("version", version, "format version 9"),
            ("random", random, "bad magic"),
            ("other model", other, "belongs to another model"),
        ];
        for (what, bytes, needle) in cases {
            let mut st: fmi2FMUstate = null_mut();
            msgs.clear();
            assert_eq!(
                abi::deserialize_fmu_state::<Toy>(c, bytes.as_ptr(), bytes.len(), &mut st),
                ERROR,
                "{what}"
            );
            assert!(st.is_null(), "{what}: no state created");
            assert!(
                msgs.contains(needle),
                "{what}: want {needle:?}, log {:?}",
                msgs.all()
            );
        }
        let mut st: fmi2FMUstate = null_mut();
        assert_eq!(
            abi::deserialize_fmu_state::<Toy>(c, null(), 4, &mut st),
            ERROR
        );
        assert_eq!(
            abi::deserialize_fmu_state::<Toy>(c, good.as_ptr(), good.len(), &mut st),
            OK
        );
        abi::free_instance::<Toy>(c);
    }
}

#[test]
fn debug_logging_categories() {
    let msgs = Messages::new();
    let c = in_state(StepComplete, &msgs);
    unsafe {
        let ev = cstr("logEvents");
        assert_eq!(abi::do_step::<Toy>(c, 0.0, 0.1, 0), OK);
        assert!(!msgs.contains("stepped to"), "events are off by default");
        assert_eq!(
            abi::set_debug_logging::<Toy>(c, 1, 1, [ev.as_ptr()].as_ptr()),
            OK
        );
        assert_eq!(abi::do_step::<Toy>(c, 0.1, 0.1, 0), OK);
        assert!(msgs
            .all()
            .iter()
            .any(|(st, cat, m)| *st == OK && cat == "logEvents" && m.contains("stepped to 0.2")));
        // logFmiCalls traces calls
        let calls = cstr("logFmiCalls");
        assert_eq!(
            abi::set_debug_logging::<Toy>(c, 1, 1, [calls.as_ptr()].as_ptr()),
            OK
        );
        assert_eq!(abi::do_step::<Toy>(c, 0.2, 0.1, 0), OK);
        assert!(msgs.contains("fmi2DoStep(currentCommunicationPoint=0.2"));
        abi::free_instance::<Toy>(c);
    }
    // bad category arguments: fmi2Error naming them (each ends in state Error)
    let bad = cstr("logNothing");
    // the arrays live as long as the pointers into them are used
    let (bad_cats, null_cats): ([fmi2String; 1], [fmi2String; 1]) = ([bad.as_ptr()], [null()]);
    let bad_args: [(*const fmi2String, &str); 3] = [
        (bad_cats.as_ptr(), "unknown log category \"logNothing\""),
        (null(), "categories is NULL but nCategories = 1"),
        (null_cats.as_ptr(), "categories[0] is NULL"),
    ];
    for (cats, needle) in bad_args {
        let msgs = Messages::new();
        let c = in_state(StepComplete, &msgs);
        unsafe {
            assert_eq!(abi::set_debug_logging::<Toy>(c, 1, 1, cats), ERROR);
            assert!(msgs.contains(needle), "{needle}: {:?}", msgs.all());
            abi::free_instance::<Toy>(c);
        }
    }
}

/// An error on an instance in step mode after `switch_off` changed its log categories
/// (`loggingOn` of fmi2Instantiate is fmi2False): the messages the logger received.
fn error_messages_after(switch_off: impl Fn(fmi2Component)) -> Vec<(u32, String, String)> {
    let msgs = Messages::new();
    let c = in_state(StepComplete, &msgs);
    switch_off(c);
    msgs.clear();
    unsafe {
        assert_eq!(abi::do_step::<Toy>(c, 0.0, 0.1, 0), OK);
        assert_eq!(abi::set_real::<Toy>(c, &vr::Y, 1, &1.0), ERROR);
        assert_eq!(abi::do_step::<Toy>(c, 0.1, 0.1, 0), ERROR);
        abi::free_instance::<Toy>(c);
    }
    msgs.all()
}

#[test]
fn set_debug_logging_off_silences_every_category_errors_too() {
    // FMI 2.0 (2.1.5): "If nCategories == 0, loggingOn applies to all log categories", and
    // the logger "should only be called for log categories that were enabled"
    let all = error_messages_after(|c| unsafe {
        assert_eq!(abi::set_debug_logging::<Toy>(c, 0, 0, null()), OK);
    });
    assert!(all.is_empty(), "{all:?}");
    // the same for logStatusError alone
    let err = cstr("logStatusError");
    let all = error_messages_after(|c| unsafe {
        assert_eq!(
            abi::set_debug_logging::<Toy>(c, 0, 1, [err.as_ptr()].as_ptr()),
            OK
        );
    });
    assert!(all.is_empty(), "{all:?}");
    // loggingOn = fmi2False alone leaves the status categories on (which ones is the
    // FMU's choice, and fmi2Error expects the logger called): both errors reported
    let all = error_messages_after(|_| {});
    assert_eq!(all.len(), 2, "{all:?}");
    assert!(all
        .iter()
        .all(|(st, cat, _)| *st == ERROR && cat == "logStatusError"));
    assert!(all[0].2.contains("fmi2SetReal: y is an output"), "{all:?}");
    assert!(
        all[1].2.contains("fmi2DoStep: not allowed in state Error"),
        "{all:?}"
    );
    // switched on again: delivered again
    let all = error_messages_after(|c| unsafe {
        assert_eq!(abi::set_debug_logging::<Toy>(c, 0, 0, null()), OK);
        assert_eq!(
            abi::set_debug_logging::<Toy>(c, 1, 1, [err.as_ptr()].as_ptr()),
            OK
        );
    });
    assert_eq!(all.len(), 2, "{all:?}");
}

#[test]
fn after_an_error_only_getters_fmu_state_logging_and_reset_remain() {
    // FMI 2.0.4, 2.1.3: after fmi2Error "the simulation cannot be continued with this FMU
    // instance"; fmi2SetFMUstate with a state saved before, fmi2Reset or fmi2FreeInstance;
    // 4.2.4, column "error": getters (values for debugging), fmi2SetDebugLogging and the
    // FMU-state functions are allowed, fmi2DoStep, fmi2Set*, fmi2Terminate and the status
    // queries not
    let msgs = Messages::new();
    let c = in_state(StepComplete, &msgs);
    unsafe {
        assert_eq!(abi::do_step::<Toy>(c, 0.0, 0.5, 0), OK);
        let mut saved: fmi2FMUstate = null_mut();
        assert_eq!(abi::get_fmu_state::<Toy>(c, &mut saved), OK);
        let y = get(c, vr::Y);
        // an unknown value reference: an illegal argument, not a model error
        assert_eq!(abi::set_real::<Toy>(c, &999, 1, &1.0), ERROR);
        assert_in_error(c, &msgs, "fmi2SetReal: unknown value reference 999");
        assert_eq!(get(c, vr::Y), y);
        let mut b = 0;
        assert_eq!(abi::get_boolean::<Toy>(c, &vr::FLAG, 1, &mut b), OK);
        assert_eq!(abi::set_debug_logging::<Toy>(c, 1, 0, null()), OK);
        assert_eq!(abi::set_real::<Toy>(c, &vr::U, 1, &1.0), ERROR);
        assert_eq!(abi::terminate::<Toy>(c), ERROR);
        let mut t = 0.0;
        let kind = fmi2StatusKind_fmi2LastSuccessfulTime;
        assert_eq!(abi::get_real_status::<Toy>(c, kind, &mut t), ERROR);
        // the refusals name the first error, not themselves
        assert!(msgs.contains(
            "fmi2Terminate: not allowed in state Error, entered when a call returned fmi2Error \
             (\"fmi2SetReal: unknown value reference 999\")"
        ));
        // a state saved now holds the error; one saved before continues
        let mut in_error: fmi2FMUstate = null_mut();
        assert_eq!(abi::get_fmu_state::<Toy>(c, &mut in_error), OK);
        assert_eq!(abi::set_fmu_state::<Toy>(c, saved), OK);
        assert_eq!(get(c, vr::Y), y);
        assert_eq!(abi::do_step::<Toy>(c, 0.5, 0.5, 0), OK);
        assert_eq!(abi::set_fmu_state::<Toy>(c, in_error), OK);
        assert_in_error(c, &msgs, "was saved in state Error");
        // a reset starts over
        assert_eq!(abi::reset::<Toy>(c), OK);
        assert_eq!(abi::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(abi::enter_initialization_mode::<Toy>(c), OK);
        assert_eq!(abi::exit_initialization_mode::<Toy>(c), OK);
        assert_eq!(abi::do_step::<Toy>(c, 0.0, 0.5, 0), OK);
        assert_eq!(get(c, vr::Y), y);
        assert_eq!(abi::free_fmu_state::<Toy>(c, &mut saved), OK);
        assert_eq!(abi::free_fmu_state::<Toy>(c, &mut in_error), OK);
        abi::free_instance::<Toy>(c);
    }
}

#[test]
fn percent_signs_reach_the_logger_escaped() {
    let msgs = Messages::new();
    let c = in_state(Instantiated, &msgs);
    unsafe {
        let cat = cstr("log%s%n");
        assert_eq!(
            abi::set_debug_logging::<Toy>(c, 1, 1, [cat.as_ptr()].as_ptr()),
            ERROR
        );
        assert!(msgs.contains("\"log%%s%%n\""), "{:?}", msgs.all());
        abi::free_instance::<Toy>(c);
    }
}

#[test]
fn instances_in_threads_match_sequential_runs() {
    let sequential: Vec<Vec<u64>> = (0..4)
        .map(|k| {
            let msgs = Messages::new();
            let c = in_state(StepComplete, &msgs);
            unsafe { abi::set_real::<Toy>(c, &vr::GAIN, 1, &(k as f64)) };
            let r = run(c, 0.0, 500);
            unsafe { abi::free_instance::<Toy>(c) };
            r
        })
        .collect();
    let threaded: Vec<Vec<u64>> = std::thread::scope(|s| {
        let hs: Vec<_> = (0..4)
            .map(|k| {
                s.spawn(move || {
                    let msgs = Messages::new();
                    let c = in_state(StepComplete, &msgs);
                    unsafe { abi::set_real::<Toy>(c, &vr::GAIN, 1, &(k as f64)) };
                    let r = run(c, 0.0, 500);
                    unsafe { abi::free_instance::<Toy>(c) };
                    r
                })
            })
            .collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(sequential, threaded);
}

#[test]
fn types_platform_and_version() {
    let tp = unsafe { std::ffi::CStr::from_ptr(abi::get_types_platform()) };
    let v = unsafe { std::ffi::CStr::from_ptr(abi::get_version()) };
    assert_eq!(tp.to_str().unwrap(), "default");
    assert_eq!(v.to_str().unwrap(), "2.0");
}

/// Every entry point that takes a component, with otherwise valid arguments: [`calls`] and
/// the FMU-state and status functions it leaves out.
fn every_component_call() -> Vec<(&'static str, Call)> {
    let mut all: Vec<(&'static str, Call)> = calls().into_iter().map(|(n, c, _)| (n, c)).collect();
    let more: [(&'static str, Call); 8] = unsafe {
        [
            ("fmi2SetFMUstate", |c| {
                abi::set_fmu_state::<Toy>(c, null_mut())
            }),
            ("fmi2FreeFMUstate", |c| {
                let mut s: fmi2FMUstate = null_mut();
                abi::free_fmu_state::<Toy>(c, &mut s)
            }),
            ("fmi2SerializedFMUstateSize", |c| {
                let mut n = 0;
                abi::serialized_fmu_state_size::<Toy>(c, null_mut(), &mut n)
            }),
            ("fmi2SerializeFMUstate", |c| {
                let mut b = [0 as fmi2Byte; 8];
                abi::serialize_fmu_state::<Toy>(c, null_mut(), b.as_mut_ptr(), 8)
            }),
            ("fmi2DeSerializeFMUstate", |c| {
                let b = [0 as fmi2Byte; 8];
                let mut s: fmi2FMUstate = null_mut();
                abi::deserialize_fmu_state::<Toy>(c, b.as_ptr(), 8, &mut s)
            }),
            ("fmi2GetStatus", |c| {
                let mut st = 0;
                abi::get_status::<Toy>(c, fmi2StatusKind_fmi2DoStepStatus, &mut st)
            }),
            ("fmi2GetIntegerStatus", |c| {
                let mut i = 0;
                abi::get_integer_status::<Toy>(c, fmi2StatusKind_fmi2PendingStatus, &mut i)
            }),
            ("fmi2GetStringStatus", |c| {
                let mut s: fmi2String = null();
                abi::get_string_status::<Toy>(c, fmi2StatusKind_fmi2PendingStatus, &mut s)
            }),
        ]
    };
    all.extend(more);
    all
}

/// Every entry point on component `c` returns fmi2Error (and fmi2FreeInstance does nothing).
fn refused_everywhere(c: fmi2Component, what: &str) {
    for (name, call) in every_component_call() {
        assert_eq!(call(c), ERROR, "{name} with {what}");
    }
    unsafe { abi::free_instance::<Toy>(c) }; // must not crash, nor free anything
}

#[test]
fn freed_component_is_an_error_everywhere() {
    let msgs = Messages::new();
    let c = in_state(StepComplete, &msgs);
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(unsafe { abi::get_fmu_state::<Toy>(c, &mut s) }, OK);
    unsafe { abi::free_instance::<Toy>(c) };
    refused_everywhere(c, "a freed component");
    // freed twice above: the next instance is a normal one
    let d = in_state(StepComplete, &msgs);
    assert_eq!(unsafe { abi::do_step::<Toy>(d, 0.0, 0.1, 0) }, OK);
    unsafe { abi::free_instance::<Toy>(d) };
}

#[test]
fn component_of_another_model_is_an_error_everywhere() {
    let msgs = Messages::new();
    let o = instantiate_model::<Other>(&msgs);
    assert!(!o.is_null());
    for (name, call) in every_component_call() {
        assert_eq!(call(o), ERROR, "{name} with an instance of another model");
    }
    unsafe { abi::free_instance::<Toy>(o) }; // refused: not a Toy
                                             // the Other instance is untouched and still alive
    assert_eq!(unsafe { abi::enter_initialization_mode::<Other>(o) }, OK);
    unsafe { abi::free_instance::<Other>(o) };
    assert_eq!(unsafe { abi::enter_initialization_mode::<Other>(o) }, ERROR);
}

#[test]
fn pointer_into_the_middle_of_a_slot_is_an_error_everywhere() {
    let msgs = Messages::new();
    let c = in_state(StepComplete, &msgs);
    for off in [1usize, 4, 7] {
        refused_everywhere(
            c.wrapping_byte_add(off),
            "a pointer into the middle of a slot",
        );
    }
    // the instance behind the slot is untouched
    assert_eq!(unsafe { abi::do_step::<Toy>(c, 0.0, 0.1, 0) }, OK);
    unsafe { abi::free_instance::<Toy>(c) };
}

#[test]
fn garbage_pointers_are_an_error_everywhere() {
    // zeroed and patterned heap memory the layer never handed out, an unmapped address, the
    // end of the address space, a misaligned stack address
    let zeros = vec![0u64; 1 << 13];
    let pattern = vec![0xa5a5_a5a5_a5a5_a5a5u64; 1 << 13];
    let local = 0u64;
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut random = Vec::new();
    for _ in 0..20 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        random.push(x as usize as fmi2Component);
    }
    let fixed = [
        zeros.as_ptr() as fmi2Component,
        pattern.as_ptr() as fmi2Component,
        0x10 as fmi2Component,
        0xdead_beef as fmi2Component,
        usize::MAX as fmi2Component,
        (&local as *const u64 as usize + 3) as fmi2Component,
    ];
    for c in fixed.into_iter().chain(random) {
        refused_everywhere(c, &format!("the garbage pointer {c:p}"));
    }
}

#[test]
fn free_then_instantiate_again() {
    let msgs = Messages::new();
    for _ in 0..100 {
        let c = in_state(StepComplete, &msgs);
        assert_eq!(unsafe { abi::do_step::<Toy>(c, 0.0, 0.1, 0) }, OK);
        unsafe { abi::free_instance::<Toy>(c) };
        assert_eq!(unsafe { abi::do_step::<Toy>(c, 0.1, 0.1, 0) }, ERROR);
    }
}

#[test]
fn step_mode_sets_only_inputs_and_tunable_parameters() {
    let msgs = Messages::new();
    let c = in_state(StepComplete, &msgs);
    unsafe {
        // a tunable parameter and an input together: both applied, the feedthrough updated
        let vrs = [vr::GAIN, vr::U];
        assert_eq!(
            abi::set_real::<Toy>(c, vrs.as_ptr(), 2, [3.0, 2.0].as_ptr()),
            OK
        );
        assert_eq!(get(c, vr::Z), 6.0);
        // a fixed parameter is refused after initialization, and nothing of the call applied
        let vrs = [vr::U, vr::K];
        assert_eq!(
            abi::set_real::<Toy>(c, vrs.as_ptr(), 2, [5.0, 1.0].as_ptr()),
            ERROR
        );
        assert!(msgs.contains("k is a fixed parameter"));
        assert_eq!(get(c, vr::U), 2.0);
        assert_in_error(c, &msgs, "k is a fixed parameter");
        abi::free_instance::<Toy>(c);
        // a value reference past the table is refused by name
        let c = in_state(StepComplete, &msgs);
        assert_eq!(abi::set_real::<Toy>(c, &999, 1, &1.0), ERROR);
        assert!(msgs.contains("unknown value reference 999"));
        abi::free_instance::<Toy>(c);
    }
}
