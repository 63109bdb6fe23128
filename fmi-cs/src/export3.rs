//! [`export_fmi3!`](crate::export_fmi3): the `#[no_mangle]` FMI 3.0 symbols of a model crate
//! (all 76 functions of `fmi3Functions.h`), each a one-line call of the generic function of
//! [`crate::abi3`] for the model type. Booleans are taken as bytes (`u8`, the C ABI of
//! `fmi3Boolean`), never as Rust `bool`.

/// Emit every FMI 3.0 entry point for model type `$model` (co-simulation; the model-exchange
/// and scheduled-execution functions exist and refuse with a message).
///
/// Use once per cdylib, behind the crate's `export` feature, next to [`crate::export_fmi2!`]:
/// one binary serves both the FMI 2.0 and the FMI 3.0 FMU.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        mod __fmi3_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
            use super::*;
            use ::std::ffi::c_char;
            use $crate::abi3;
            use $crate::sys3::*;
            type M = $model;

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetVersion() -> *const c_char {
                abi3::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(c: fmi3Instance, on: u8, n: usize, cats: *const fmi3String) -> fmi3Status {
                unsafe { abi3::set_debug_logging::<M>(c, on, n, cats) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(name: fmi3String, token: fmi3String, res: fmi3String, vis: u8, log: u8, env: fmi3InstanceEnvironment, lm: fmi3LogMessageCallback) -> fmi3Instance {
                unsafe { abi3::instantiate_model_exchange::<M>(name, token, res, vis, log, env, lm) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(name: fmi3String, token: fmi3String, res: fmi3String, vis: u8, log: u8, event_mode: u8, early: u8, req: *const fmi3ValueReference, n_req: usize, env: fmi3InstanceEnvironment, lm: fmi3LogMessageCallback, iu: fmi3IntermediateUpdateCallback) -> fmi3Instance {
                unsafe { abi3::instantiate_co_simulation::<M>(name, token, res, vis, log, event_mode, early, req, n_req, env, lm, iu) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(_name: fmi3String, _token: fmi3String, _res: fmi3String, _vis: u8, _log: u8, env: fmi3InstanceEnvironment, lm: fmi3LogMessageCallback, _cu: fmi3ClockUpdateCallback, _lp: fmi3LockPreemptionCallback, _up: fmi3UnlockPreemptionCallback) -> fmi3Instance {
                unsafe { abi3::unsupported::instantiate_other::<M>("fmi3InstantiateScheduledExecution", env, lm) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeInstance(c: fmi3Instance) {
                unsafe { abi3::free_instance::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(c: fmi3Instance, tol_def: u8, tol: f64, start: f64, stop_def: u8, stop: f64) -> fmi3Status {
                unsafe { abi3::enter_initialization_mode::<M>(c, tol_def, tol, start, stop_def, stop) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(c: fmi3Instance) -> fmi3Status {
                unsafe { abi3::exit_initialization_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Terminate(c: fmi3Instance) -> fmi3Status {
                unsafe { abi3::terminate::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Reset(c: fmi3Instance) -> fmi3Status {
                unsafe { abi3::reset::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterEventMode(c: fmi3Instance) -> fmi3Status {
                unsafe { abi3::exchange::enter_event_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat64(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, v: *mut f64, nv: usize) -> fmi3Status {
                unsafe { abi3::values::get_float64::<M>(c, vr, nvr, v, nv) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat64(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, v: *const f64, nv: usize) -> fmi3Status {
                unsafe { abi3::values::set_float64::<M>(c, vr, nvr, v, nv) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt32(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, v: *mut i32, nv: usize) -> fmi3Status {
                unsafe { abi3::values::get_int32::<M>(c, vr, nvr, v, nv) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt32(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, v: *const i32, nv: usize) -> fmi3Status {
                unsafe { abi3::values::set_int32::<M>(c, vr, nvr, v, nv) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt64(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, v: *mut i64, nv: usize) -> fmi3Status {
                unsafe { abi3::values::get_int64::<M>(c, vr, nvr, v, nv) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt64(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, v: *const i64, nv: usize) -> fmi3Status {
                unsafe { abi3::values::set_int64::<M>(c, vr, nvr, v, nv) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBoolean(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, v: *mut u8, nv: usize) -> fmi3Status {
                unsafe { abi3::values::get_boolean::<M>(c, vr, nvr, v, nv) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBoolean(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, v: *const u8, nv: usize) -> fmi3Status {
                unsafe { abi3::values::set_boolean::<M>(c, vr, nvr, v, nv) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat32(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _v: *mut f32, nv: usize) -> fmi3Status {
                unsafe { abi3::values::no_variables::<M>(c, "fmi3GetFloat32", true, vr, nvr, Some(nv), "Float32") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat32(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _v: *const f32, nv: usize) -> fmi3Status {
                unsafe { abi3::values::no_variables::<M>(c, "fmi3SetFloat32", false, vr, nvr, Some(nv), "Float32") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt8(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _v: *mut i8, nv: usize) -> fmi3Status {
                unsafe { abi3::values::no_variables::<M>(c, "fmi3GetInt8", true, vr, nvr, Some(nv), "Int8") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt8(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _v: *const i8, nv: usize) -> fmi3Status {
                unsafe { abi3::values::no_variables::<M>(c, "fmi3SetInt8", false, vr, nvr, Some(nv), "Int8") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt8(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _v: *mut u8, nv: usize) -> fmi3Status {
                unsafe { abi3::values::no_variables::<M>(c, "fmi3GetUInt8", true, vr, nvr, Some(nv), "UInt8") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt8(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _v: *const u8, nv: usize) -> fmi3Status {
                unsafe { abi3::values::no_variables::<M>(c, "fmi3SetUInt8", false, vr, nvr, Some(nv), "UInt8") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt16(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _v: *mut i16, nv: usize) -> fmi3Status {
                unsafe { abi3::values::no_variables::<M>(c, "fmi3GetInt16", true, vr, nvr, Some(nv), "Int16") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt16(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _v: *const i16, nv: usize) -> fmi3Status {
                unsafe { abi3::values::no_variables::<M>(c, "fmi3SetInt16", false, vr, nvr, Some(nv), "Int16") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt16(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _v: *mut u16, nv: usize) -> fmi3Status {
                unsafe { abi3::values::no_variables::<M>(c, "fmi3GetUInt16", true, vr, nvr, Some(nv), "UInt16") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt16(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _v: *const u16, nv: usize) -> fmi3Status {
                unsafe { abi3::values::no_variables::<M>(c, "fmi3SetUInt16", false, vr, nvr, Some(nv), "UInt16") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt32(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _v: *mut u32, nv: usize) -> fmi3Status {
                unsafe { abi3::values::no_variables::<M>(c, "fmi3GetUInt32", true, vr, nvr, Some(nv), "UInt32") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt32(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _v: *const u32, nv: usize) -> fmi3Status {
                unsafe { abi3::values::no_variables::<M>(c, "fmi3SetUInt32", false, vr, nvr, Some(nv), "UInt32") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt64(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _v: *mut u64, nv: usize) -> fmi3Status {
                unsafe { abi3::values::no_variables::<M>(c, "fmi3GetUInt64", true, vr, nvr, Some(nv), "UInt64") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt64(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _v: *const u64, nv: usize) -> fmi3Status {
                unsafe { abi3::values::no_variables::<M>(c, "fmi3SetUInt64", false, vr, nvr, Some(nv), "UInt64") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetString(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _v: *mut fmi3String, nv: usize) -> fmi3Status {
                unsafe { abi3::values::no_variables::<M>(c, "fmi3GetString", true, vr, nvr, Some(nv), "String") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetString(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _v: *const fmi3String, nv: usize) -> fmi3Status {
                unsafe { abi3::values::no_variables::<M>(c, "fmi3SetString", false, vr, nvr, Some(nv), "String") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBinary(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _sizes: *mut usize, _v: *mut fmi3Binary, nv: usize) -> fmi3Status {
                unsafe { abi3::values::no_variables::<M>(c, "fmi3GetBinary", true, vr, nvr, Some(nv), "Binary") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBinary(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _sizes: *const usize, _v: *const fmi3Binary, nv: usize) -> fmi3Status {
                unsafe { abi3::values::no_variables::<M>(c, "fmi3SetBinary", false, vr, nvr, Some(nv), "Binary") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetClock(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _v: *mut u8) -> fmi3Status {
                unsafe { abi3::values::no_variables::<M>(c, "fmi3GetClock", true, vr, nvr, None, "Clock") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetClock(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _v: *const u8) -> fmi3Status {
                unsafe { abi3::values::no_variables::<M>(c, "fmi3SetClock", false, vr, nvr, None, "Clock") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(c: fmi3Instance, _vr: fmi3ValueReference, _n: *mut usize) -> fmi3Status {
                unsafe { abi3::unsupported::unsupported::<M>(c, "fmi3GetNumberOfVariableDependencies", "providesPerElementDependencies = false (the dependencies are in ModelStructure)") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(c: fmi3Instance, _dep: fmi3ValueReference, _ei: *mut usize, _ind: *mut fmi3ValueReference, _eii: *mut usize, _kinds: *mut fmi3DependencyKind, _n: usize) -> fmi3Status {
                unsafe { abi3::unsupported::unsupported::<M>(c, "fmi3GetVariableDependencies", "providesPerElementDependencies = false (the dependencies are in ModelStructure)") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFMUState(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
                unsafe { abi3::get_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFMUState(c: fmi3Instance, s: fmi3FMUState) -> fmi3Status {
                unsafe { abi3::set_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeFMUState(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
                unsafe { abi3::free_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(c: fmi3Instance, s: fmi3FMUState, size: *mut usize) -> fmi3Status {
                unsafe { abi3::serialized_fmu_state_size::<M>(c, s, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializeFMUState(c: fmi3Instance, s: fmi3FMUState, b: *mut fmi3Byte, size: usize) -> fmi3Status {
                unsafe { abi3::serialize_fmu_state::<M>(c, s, b, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(c: fmi3Instance, b: *const fmi3Byte, size: usize, s: *mut fmi3FMUState) -> fmi3Status {
                unsafe { abi3::deserialize_fmu_state::<M>(c, b, size, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(c: fmi3Instance, u: *const fmi3ValueReference, nu: usize, k: *const fmi3ValueReference, nk: usize, seed: *const f64, ns: usize, sens: *mut f64, nsens: usize) -> fmi3Status {
                unsafe { abi3::values::get_directional_derivative::<M>(c, u, nu, k, nk, seed, ns, sens, nsens, false) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(c: fmi3Instance, u: *const fmi3ValueReference, nu: usize, k: *const fmi3ValueReference, nk: usize, seed: *const f64, ns: usize, sens: *mut f64, nsens: usize) -> fmi3Status {
                unsafe { abi3::values::get_directional_derivative::<M>(c, u, nu, k, nk, seed, ns, sens, nsens, true) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(c: fmi3Instance) -> fmi3Status {
                unsafe { abi3::unsupported::unsupported::<M>(c, "fmi3EnterConfigurationMode", "the model has no structural parameters") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(c: fmi3Instance) -> fmi3Status {
                unsafe { abi3::unsupported::unsupported::<M>(c, "fmi3ExitConfigurationMode", "the model has no structural parameters") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalDecimal(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _iv: *mut f64, _q: *mut fmi3IntervalQualifier) -> fmi3Status {
                unsafe { abi3::unsupported::unsupported::<M>(c, "fmi3GetIntervalDecimal", "the model has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalFraction(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _counters: *mut u64, _r: *mut u64, _q: *mut fmi3IntervalQualifier) -> fmi3Status {
                unsafe { abi3::unsupported::unsupported::<M>(c, "fmi3GetIntervalFraction", "the model has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftDecimal(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _s: *mut f64) -> fmi3Status {
                unsafe { abi3::unsupported::unsupported::<M>(c, "fmi3GetShiftDecimal", "the model has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftFraction(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _counters: *mut u64, _r: *mut u64) -> fmi3Status {
                unsafe { abi3::unsupported::unsupported::<M>(c, "fmi3GetShiftFraction", "the model has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalDecimal(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _iv: *const f64) -> fmi3Status {
                unsafe { abi3::unsupported::unsupported::<M>(c, "fmi3SetIntervalDecimal", "the model has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalFraction(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _counters: *const u64, _r: *const u64) -> fmi3Status {
                unsafe { abi3::unsupported::unsupported::<M>(c, "fmi3SetIntervalFraction", "the model has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftDecimal(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _s: *const f64) -> fmi3Status {
                unsafe { abi3::unsupported::unsupported::<M>(c, "fmi3SetShiftDecimal", "the model has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftFraction(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _counters: *const u64, _r: *const u64) -> fmi3Status {
                unsafe { abi3::unsupported::unsupported::<M>(c, "fmi3SetShiftFraction", "the model has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(c: fmi3Instance) -> fmi3Status {
                unsafe { abi3::unsupported::unsupported::<M>(c, "fmi3EvaluateDiscreteStates", "providesEvaluateDiscreteStates = false") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(c: fmi3Instance, need_update: *mut u8, terminate: *mut u8, nominals_changed: *mut u8, values_changed: *mut u8, next_defined: *mut u8, next_time: *mut f64) -> fmi3Status {
                unsafe { abi3::exchange::update_discrete_states::<M>(c, need_update, terminate, nominals_changed, values_changed, next_defined, next_time) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(c: fmi3Instance) -> fmi3Status {
                unsafe { abi3::exchange::enter_continuous_time_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(c: fmi3Instance, np: u8, e: *mut u8, t: *mut u8) -> fmi3Status {
                unsafe { abi3::exchange::completed_integrator_step::<M>(c, np, e, t) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetTime(c: fmi3Instance, t: f64) -> fmi3Status {
                unsafe { abi3::exchange::set_time::<M>(c, t) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetContinuousStates(c: fmi3Instance, x: *const f64, n: usize) -> fmi3Status {
                unsafe { abi3::exchange::set_continuous_states::<M>(c, x, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(c: fmi3Instance, x: *mut f64, n: usize) -> fmi3Status {
                unsafe { abi3::exchange::get_continuous_state_derivatives::<M>(c, x, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetEventIndicators(c: fmi3Instance, x: *mut f64, n: usize) -> fmi3Status {
                unsafe { abi3::exchange::get_event_indicators::<M>(c, x, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStates(c: fmi3Instance, x: *mut f64, n: usize) -> fmi3Status {
                unsafe { abi3::exchange::get_continuous_states::<M>(c, x, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(c: fmi3Instance, x: *mut f64, n: usize) -> fmi3Status {
                unsafe { abi3::exchange::get_nominals_of_continuous_states::<M>(c, x, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(c: fmi3Instance, n: *mut usize) -> fmi3Status {
                unsafe { abi3::exchange::get_number_of::<M>(c, true, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(c: fmi3Instance, n: *mut usize) -> fmi3Status {
                unsafe { abi3::exchange::get_number_of::<M>(c, false, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterStepMode(c: fmi3Instance) -> fmi3Status {
                unsafe { abi3::unsupported::unsupported::<M>(c, "fmi3EnterStepMode", "hasEventMode = false (step mode begins at fmi3ExitInitializationMode)") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, o: *const i32, v: *mut f64, nv: usize) -> fmi3Status {
                unsafe { abi3::values::get_output_derivatives::<M>(c, vr, n, o, v, nv) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(c: fmi3Instance, t: f64, h: f64, np: u8, ehn: *mut u8, term: *mut u8, early: *mut u8, last: *mut f64) -> fmi3Status {
                unsafe { abi3::do_step::<M>(c, t, h, np, ehn, term, early, last) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(c: fmi3Instance, _clock: fmi3ValueReference, _t: f64) -> fmi3Status {
                unsafe { abi3::unsupported::unsupported::<M>(c, "fmi3ActivateModelPartition", "co-simulation only (no scheduled execution)") }
            }
        }
    };
}
