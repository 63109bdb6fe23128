//! One FMU instance driven through the FMI 2.0 C entry points of `fmi_cs::abi`, in process.
//!
//! The exported `fmi2*` symbols of a packed FMU are one-line calls of these generic functions
//! (`fmi_cs::export_fmi2!`), so this measures the same code path as a master that `dlopen`s
//! the `.so`, minus the indirect call through the symbol table.

use std::ffi::{c_char, c_void, CString};
use std::marker::PhantomData;

use fmi_cs::sys::*;
use fmi_cs::{abi, Model, VarType};

extern "C" fn quiet_logger_impl(
    _env: *mut c_void,
    _name: *const c_char,
    _status: u32,
    _cat: *const c_char,
    _msg: *const c_char,
) {
}

/// A logger that drops every message, as the variadic type of the standard (it reads no
/// argument; the layer passes no variadic ones).
pub fn quiet_logger() -> fmi2CallbackLogger {
    type Plain = extern "C" fn(*mut c_void, *const c_char, u32, *const c_char, *const c_char);
    let f: Plain = quiet_logger_impl;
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

/// The GUID of model `M` as a C string (`fmi_cs::xml::guid` computes it once per process).
pub fn guid<M: Model>() -> CString {
    CString::new(fmi_cs::xml::guid::<M>()).expect("a GUID has no NUL byte")
}

/// An instance of model `M` behind its C entry points. Freed on drop.
pub struct Fmu<M: Model> {
    c: fmi2Component,
    _m: PhantomData<M>,
}

fn check(s: fmi2Status, what: &str) {
    assert!(
        s == fmi2Status_fmi2OK || s == fmi2Status_fmi2Warning,
        "{what}: status {s}"
    );
}

impl<M: Model> Fmu<M> {
    /// `fmi2Instantiate` (co-simulation, the model's GUID, logging off, a quiet logger).
    pub fn instantiate(name: &str) -> Self {
        let name = CString::new(name).unwrap();
        let guid = guid::<M>();
        let cb = fmi2CallbackFunctions {
            logger: quiet_logger(),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        // SAFETY: valid NUL-terminated strings and callback struct (copied by the layer).
        let c = unsafe {
            abi::instantiate::<M>(
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                std::ptr::null(),
                &cb,
                0,
                0,
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate failed");
        Fmu { c, _m: PhantomData }
    }

    /// The raw component (for benchmarks that call `fmi_cs::abi` themselves).
    pub fn component(&self) -> fmi2Component {
        self.c
    }

    /// `fmi2SetupExperiment(tolerance undefined, t0, stop)`.
    pub fn setup(&mut self, t0: f64, stop: Option<f64>) {
        // SAFETY: live component.
        let s = unsafe {
            abi::setup_experiment::<M>(
                self.c,
                0,
                0.0,
                t0,
                stop.is_some() as fmi2Boolean,
                stop.unwrap_or(0.0),
            )
        };
        check(s, "fmi2SetupExperiment");
    }

    pub fn enter_init(&mut self) {
        // SAFETY: live component.
        check(
            unsafe { abi::enter_initialization_mode::<M>(self.c) },
            "fmi2EnterInitializationMode",
        );
    }

    pub fn exit_init(&mut self) {
        // SAFETY: live component.
        check(
            unsafe { abi::exit_initialization_mode::<M>(self.c) },
            "fmi2ExitInitializationMode",
        );
    }

    /// Set a variable by name with the setter of its type.
    pub fn set_by_name(&mut self, name: &str, x: f64) {
        let v = fmi_cs::find_var(M::VARIABLES, name).unwrap_or_else(|| panic!("no {name}"));
        let vr = [v.vr];
        // SAFETY: live component, one-element arrays.
        let s = unsafe {
            match v.ty {
                VarType::Real => abi::set_real::<M>(self.c, vr.as_ptr(), 1, &x),
                VarType::Integer | VarType::Enumeration(_) => {
                    abi::set_integer::<M>(self.c, vr.as_ptr(), 1, &(x as fmi2Integer))
                }
                VarType::Boolean => {
                    abi::set_boolean::<M>(self.c, vr.as_ptr(), 1, &((x != 0.0) as fmi2Boolean))
                }
            }
        };
        check(s, name);
    }

    /// `fmi2GetReal`; returns the status.
    #[inline]
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> fmi2Status {
        debug_assert_eq!(vrs.len(), out.len());
        // SAFETY: live component; arrays of vrs.len() elements.
        unsafe { abi::get_real::<M>(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }
    }

    /// `fmi2SetReal`; returns the status.
    #[inline]
    pub fn set_real(&mut self, vrs: &[u32], vals: &[f64]) -> fmi2Status {
        debug_assert_eq!(vrs.len(), vals.len());
        // SAFETY: live component; arrays of vrs.len() elements.
        unsafe { abi::set_real::<M>(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) }
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`; returns the status.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: live component.
        unsafe { abi::do_step::<M>(self.c, t, h, 1) }
    }

    /// Instantiate, set up `[0, stop]`, set `params`, enter and exit initialization mode.
    pub fn initialized(name: &str, stop: f64, params: &[(&str, f64)]) -> Self {
        let mut f = Self::instantiate(name);
        f.setup(0.0, Some(stop));
        f.enter_init();
        for (k, x) in params {
            f.set_by_name(k, *x);
        }
        f.exit_init();
        f
    }
}

impl<M: Model> Drop for Fmu<M> {
    fn drop(&mut self) {
        // SAFETY: the component came from fmi2Instantiate and is freed once.
        unsafe { abi::free_instance::<M>(self.c) }
    }
}

/// `fmi_cs::sys::fmi2Status_fmi2OK`, re-exported for the benches.
pub const OK: fmi2Status = fmi2Status_fmi2OK;

/// The loop's calls through the C entry points (`cosim::run` drives this as any slave).
impl<M: Model> cosim::Slave for Fmu<M> {
    fn setup_experiment(&mut self, start: f64, stop: f64) -> cosim::Status {
        // SAFETY: live component.
        status(unsafe { abi::setup_experiment::<M>(self.c, 0, 0.0, start, 1, stop) })
    }

    fn set_start(&mut self, vr: u32, value: cosim::Typed) -> cosim::Status {
        let vr = [vr];
        // SAFETY: live component, one-element arrays.
        status(unsafe {
            match value {
                cosim::Typed::Real(x) => abi::set_real::<M>(self.c, vr.as_ptr(), 1, &x),
                cosim::Typed::Integer(i) => abi::set_integer::<M>(self.c, vr.as_ptr(), 1, &i),
                cosim::Typed::Boolean(b) => {
                    abi::set_boolean::<M>(self.c, vr.as_ptr(), 1, &(b as fmi2Boolean))
                }
            }
        })
    }

    fn enter_initialization_mode(&mut self) -> cosim::Status {
        // SAFETY: live component.
        status(unsafe { abi::enter_initialization_mode::<M>(self.c) })
    }

    fn exit_initialization_mode(&mut self) -> cosim::Status {
        // SAFETY: live component.
        status(unsafe { abi::exit_initialization_mode::<M>(self.c) })
    }

    #[inline]
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> cosim::Status {
        status(Fmu::get_real(self, vrs, out))
    }

    #[inline]
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> cosim::Status {
        status(Fmu::set_real(self, vrs, values))
    }

    #[inline]
    fn do_step(&mut self, t: f64, h: f64) -> cosim::Status {
        status(Fmu::do_step(self, t, h))
    }

    fn terminate(&mut self) -> cosim::Status {
        // SAFETY: live component.
        status(unsafe { abi::terminate::<M>(self.c) })
    }
}

/// An `fmi2Status` as the loop's status.
#[inline]
pub fn status(s: fmi2Status) -> cosim::Status {
    if s == fmi2Status_fmi2OK {
        cosim::Status::Ok
    } else if s == fmi2Status_fmi2Warning {
        cosim::Status::Warning
    } else if s == fmi2Status_fmi2Discard {
        cosim::Status::Discard
    } else if s == fmi2Status_fmi2Fatal {
        cosim::Status::Fatal
    } else if s == fmi2Status_fmi2Pending {
        cosim::Status::Pending
    } else {
        cosim::Status::Error
    }
}
