//! A toy model for the layer's tests: `x' = k u` (exact for a held input), with a parameter
//! of every kind and switches that make a step discard, fail or panic at a given time.

#![allow(dead_code)]

use std::ffi::{c_char, c_void, CStr, CString};
use std::sync::Mutex;

use fmi_cs::sys::*;
use fmi_cs::{EnumType, LogCategory, Model, ModelError, ModelInfo, Values, Var};
use serde::{Deserialize, Serialize};

pub mod vr {
    pub const K: u32 = 0;
    pub const GAIN: u32 = 1;
    pub const MODE: u32 = 2;
    pub const FLAG: u32 = 3;
    pub const N: u32 = 4;
    pub const U: u32 = 5;
    pub const Y: u32 = 6;
    pub const Z: u32 = 7;
    pub const DISCARD_AT: u32 = 8;
    pub const ERROR_AT: u32 = 9;
    pub const PANIC_AT: u32 = 10;
    pub const X0: u32 = 11;
    pub const NAN_AT: u32 = 12;
}

pub const VARS: &[Var] = &[
    Var::param(vr::K, "k", 2.0, "1/s", "rate constant").min(0.0),
    Var::param(vr::GAIN, "gain", 1.0, "1", "feedthrough gain").tunable(),
    Var::enum_param(vr::MODE, "mode", 0, 1, "a mode"),
    Var::bool_param(vr::FLAG, "flag", false, "a flag"),
    Var::int_param(vr::N, "n", 3, "a count").range(0.0, 10.0),
    Var::input(vr::U, "u", 0.5, "m/s", "input"),
    Var::output(vr::Y, "y", "m", "state x"),
    Var::output(vr::Z, "z", "m/s", "gain * u").depends(&[vr::U]),
    Var::param(
        vr::DISCARD_AT,
        "discard_at",
        -1.0,
        "s",
        "discard a step ending after this time",
    ),
    Var::param(
        vr::ERROR_AT,
        "error_at",
        -1.0,
        "s",
        "fail a step ending after this time",
    ),
    Var::param(
        vr::PANIC_AT,
        "panic_at",
        -1.0,
        "s",
        "panic in a step ending after this time",
    ),
    Var::param(vr::X0, "x0", 0.0, "m", "initial x"),
    Var::param(
        vr::NAN_AT,
        "nan_at",
        -1.0,
        "s",
        "output NaN after this time",
    ),
];

#[derive(Clone, Serialize, Deserialize, PartialEq, Debug)]
pub struct Toy {
    pub x: f64,
}

fn outputs(v: &mut Values, x: f64) {
    v.set_real(vr::Y, x);
    v.set_real(vr::Z, v.real(vr::GAIN) * v.real(vr::U));
}

pub const INFO: ModelInfo = ModelInfo {
    model_name: "Toy",
    model_identifier: "Toy",
    description: "test model",
    author: "tests",
    version: "1",
    enum_types: &[EnumType {
        name: "Mode",
        description: "",
        items: &[("a", 1, "first"), ("b", 2, "second")],
    }],
    log_categories: &[LogCategory {
        name: "logEvents",
        description: "events",
    }],
    default_start_time: 0.0,
    default_stop_time: 1.0,
    default_step_size: 0.01,
    documentation_html: "<p>toy</p>",
};

impl Model for Toy {
    const INFO: ModelInfo = INFO;
    const VARIABLES: &'static [Var] = VARS;

    fn guid_cell() -> &'static fmi_cs::xml::GuidCells {
        fmi_cs::guid_cell!()
    }

    fn new() -> Self {
        Toy { x: 0.0 }
    }

    fn initialize(
        &mut self,
        v: &mut Values,
        _t0: f64,
        _log: &mut fmi_cs::Log,
    ) -> Result<(), ModelError> {
        if v.real(vr::K) <= 0.0 {
            return Err(ModelError::error(format!(
                "k = {} must be > 0",
                v.real(vr::K)
            )));
        }
        self.x = v.real(vr::X0);
        outputs(v, self.x);
        Ok(())
    }

    fn update_outputs(
        &mut self,
        v: &mut Values,
        _t: f64,
        _log: &mut fmi_cs::Log,
    ) -> Result<(), ModelError> {
        outputs(v, self.x);
        Ok(())
    }

    fn do_step(
        &mut self,
        v: &mut Values,
        t: f64,
        h: f64,
        log: &mut fmi_cs::Log,
    ) -> Result<(), ModelError> {
        let end = t + h;
        self.x += v.real(vr::K) * v.real(vr::U) * h;
        outputs(v, self.x);
        log.event("logEvents", format_args!("stepped to {end}"));
        let at = |v: &Values, vr: u32| v.real(vr) >= 0.0 && end > v.real(vr);
        if at(v, vr::PANIC_AT) {
            panic!("toy panics at t = {end}");
        }
        if at(v, vr::NAN_AT) {
            v.set_real(vr::Y, f64::NAN);
        }
        if at(v, vr::DISCARD_AT) {
            return Err(ModelError::discard(format!(
                "toy discards the step to {end}"
            )));
        }
        if at(v, vr::ERROR_AT) {
            return Err(ModelError::error(format!("toy fails the step to {end}")));
        }
        Ok(())
    }
}

/// A second model with another identifier (for foreign-state tests).
#[derive(Clone, Serialize, Deserialize, PartialEq, Debug)]
pub struct Other(pub Toy);

impl Model for Other {
    const INFO: ModelInfo = ModelInfo {
        model_name: "Other",
        model_identifier: "Other",
        ..INFO
    };
    const VARIABLES: &'static [Var] = VARS;
    fn guid_cell() -> &'static fmi_cs::xml::GuidCells {
        fmi_cs::guid_cell!()
    }

    fn new() -> Self {
        Other(Toy::new())
    }
    fn initialize(
        &mut self,
        v: &mut Values,
        t0: f64,
        log: &mut fmi_cs::Log,
    ) -> Result<(), ModelError> {
        self.0.initialize(v, t0, log)
    }
    fn do_step(
        &mut self,
        v: &mut Values,
        t: f64,
        h: f64,
        log: &mut fmi_cs::Log,
    ) -> Result<(), ModelError> {
        self.0.do_step(v, t, h, log)
    }
}

// ------------------------------------------------------------------ C-side helpers

/// Messages received by [`logger`], one buffer per test instance (passed as environment).
pub struct Messages(pub Mutex<Vec<(u32, String, String)>>);

impl Messages {
    pub fn new() -> Box<Self> {
        Box::new(Messages(Mutex::new(Vec::new())))
    }
    pub fn all(&self) -> Vec<(u32, String, String)> {
        self.0.lock().unwrap().clone()
    }
    pub fn clear(&self) {
        self.0.lock().unwrap().clear()
    }
    pub fn contains(&self, needle: &str) -> bool {
        self.all().iter().any(|(_, _, m)| m.contains(needle))
    }
}

extern "C" fn logger_impl(
    env: *mut c_void,
    _name: *const c_char,
    status: u32,
    cat: *const c_char,
    msg: *const c_char,
) {
    // SAFETY: env is the Messages box of the test; strings come from the layer, NUL-terminated.
    unsafe {
        let m = &*(env as *const Messages);
        let cat = CStr::from_ptr(cat).to_string_lossy().into_owned();
        let msg = CStr::from_ptr(msg).to_string_lossy().into_owned();
        m.0.lock().unwrap().push((status, cat, msg));
    }
}

/// The test logger, as the variadic type of the standard (it reads the five fixed arguments;
/// the layer passes no variadic ones).
pub fn logger() -> fmi2CallbackLogger {
    type Plain = extern "C" fn(*mut c_void, *const c_char, u32, *const c_char, *const c_char);
    let f: Plain = logger_impl;
    // SAFETY: same fixed arguments; the callee is non-variadic and the layer passes none.
    Some(unsafe {
        std::mem::transmute::<
            Plain,
            unsafe extern "C" fn(
                fmi2ComponentEnvironment,
                fmi2String,
                fmi2Status,
                fmi2String,
                fmi2String,
                ...
            ),
        >(f)
    })
}

pub fn callbacks(env: &Messages) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: logger(),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: env as *const Messages as *mut c_void,
    }
}

pub fn cstr(s: &str) -> CString {
    CString::new(s).unwrap()
}

pub fn guid<M: Model>() -> CString {
    cstr(fmi_cs::xml::guid::<M>())
}

/// Instantiate a Toy through the C ABI.
pub fn instantiate(msgs: &Messages) -> fmi2Component {
    instantiate_model::<Toy>(msgs)
}

/// Instantiate model `M` through the C ABI.
pub fn instantiate_model<M: Model>(msgs: &Messages) -> fmi2Component {
    let cb = callbacks(msgs);
    let name = cstr("toy");
    let g = guid::<M>();
    let res = cstr("file:///tmp/resources");
    // SAFETY: valid arguments.
    unsafe {
        fmi_cs::abi::instantiate::<M>(
            name.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            g.as_ptr(),
            res.as_ptr(),
            &cb,
            0,
            0,
        )
    }
}

pub const OK: fmi2Status = fmi2Status_fmi2OK;
pub const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;
