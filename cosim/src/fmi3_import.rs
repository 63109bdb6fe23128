//! [`Slave`] for the `fmi` crate's FMI 3.0 co-simulation instance (the native master's import
//! of an FMI 3.0 FMU): the same loop, the FMI 3.0 calls.
//!
//! FMI 3.0 has no `fmi3SetupExperiment`: [`Fmi3Slave`] keeps start and stop time from
//! [`Slave::setup_experiment`] and hands them to `fmi3EnterInitializationMode`. Enumeration
//! start values go through `fmi3SetInt64` (FMI 3.0's access to enumerations), integers through
//! `fmi3SetInt32`. The `fmi` crate's FMI 3.0 logger does not say which instance a message
//! comes from (it passes no instance environment), so every call first notes the calling
//! instance's [`Fmi3Slave::id`] in a thread-local ([`fmi3_caller`]): a master's logger reads
//! it to file the message under that instance.

use std::cell::Cell;

use fmi::fmi3::instance::{InstanceCS, InstanceME};
use fmi::fmi3::{CoSimulation, Common, Fmi3Error, Fmi3Res, GetSet};
use fmi::traits::FmiModelExchange;
use fmi::EventFlags;

use crate::{Slave, Status, Typed};

thread_local! {
    static CALLER: Cell<u64> = const { Cell::new(0) };
}

/// The [`Fmi3Slave::id`] of the instance this thread called last (0: none yet).
pub fn fmi3_caller() -> u64 {
    CALLER.with(Cell::get)
}

/// The status of an `fmi` crate FMI 3.0 call.
#[inline]
pub fn fmi3_status(r: Result<Fmi3Res, Fmi3Error>) -> Status {
    match r {
        Ok(Fmi3Res::OK) => Status::Ok,
        Ok(Fmi3Res::Warning) => Status::Warning,
        Err(Fmi3Error::Discard) => Status::Discard,
        Err(Fmi3Error::Error) => Status::Error,
        Err(Fmi3Error::Fatal) => Status::Fatal,
    }
}

/// An FMI 3.0 co-simulation instance as the loop drives it.
pub struct Fmi3Slave {
    pub inst: InstanceCS,
    /// Noted in [`fmi3_caller`] before every call (non-zero, chosen by the master).
    pub id: u64,
    /// Value references of the Enumeration variables (set with `fmi3SetInt64`).
    pub enum_vrs: Vec<u32>,
    start: f64,
    stop: Option<f64>,
}

impl Fmi3Slave {
    pub fn new(inst: InstanceCS, id: u64, enum_vrs: Vec<u32>) -> Fmi3Slave {
        Fmi3Slave {
            inst,
            id,
            enum_vrs,
            start: 0.0,
            stop: None,
        }
    }

    /// Note this instance as the caller (for the log) and give its instance.
    #[inline]
    pub fn calling(&mut self) -> &mut InstanceCS {
        let id = self.id;
        CALLER.with(|c| c.set(id));
        &mut self.inst
    }
}

/// The calls [`Fmi3Slave`] and [`Fmi3Me`] share (both hold an instance with `calling()`,
/// `start`, `stop` and `enum_vrs`), written once for both impls below.
macro_rules! common_calls3 {
    () => {
        fn setup_experiment(&mut self, start: f64, stop: f64) -> Status {
            // given to fmi3EnterInitializationMode
            self.start = start;
            self.stop = Some(stop);
            Status::Ok
        }

        fn set_start(&mut self, vr: u32, value: Typed) -> Status {
            let is_enum = self.enum_vrs.contains(&vr);
            let inst = self.calling();
            fmi3_status(match value {
                Typed::Real(x) => inst.set_float64(&[vr], &[x]),
                Typed::Integer(i) if is_enum => inst.set_int64(&[vr], &[i64::from(i)]),
                Typed::Integer(i) => inst.set_int32(&[vr], &[i]),
                Typed::Boolean(b) => inst.set_boolean(&[vr], &[b]),
            })
        }

        fn enter_initialization_mode(&mut self) -> Status {
            let (start, stop) = (self.start, self.stop);
            fmi3_status(Common::enter_initialization_mode(
                self.calling(),
                None,
                start,
                stop,
            ))
        }

        fn exit_initialization_mode(&mut self) -> Status {
            fmi3_status(Common::exit_initialization_mode(self.calling()))
        }

        #[inline]
        fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
            fmi3_status(self.calling().get_float64(vrs, out))
        }

        #[inline]
        fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
            fmi3_status(self.calling().set_float64(vrs, values))
        }

        fn terminate(&mut self) -> Status {
            fmi3_status(Common::terminate(self.calling()))
        }
    };
}

impl Slave for Fmi3Slave {
    fn fmi3(&self) -> bool {
        true
    }

    common_calls3!();

    #[inline]
    fn do_step(&mut self, t: f64, h: f64) -> Status {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, t);
        // eventHandlingNeeded is ignored: these FMUs have no event mode (never asked for)
        let s = fmi3_status(CoSimulation::do_step(
            self.calling(),
            t,
            h,
            true,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        ));
        match s {
            // the FMU asks to end the simulation (or stopped short): the flight ends here
            Status::Ok if terminate || early => Status::Discard,
            s => s,
        }
    }
}

/// An FMI 3.0 Model Exchange instance as [`crate::MeSlave`] drives it (the caller noted for
/// the log as [`Fmi3Slave`] does; start and stop time kept for
/// `fmi3EnterInitializationMode`).
pub struct Fmi3Me {
    pub inst: InstanceME,
    pub id: u64,
    pub enum_vrs: Vec<u32>,
    start: f64,
    stop: Option<f64>,
}

impl Fmi3Me {
    pub fn new(inst: InstanceME, id: u64, enum_vrs: Vec<u32>) -> Fmi3Me {
        Fmi3Me {
            inst,
            id,
            enum_vrs,
            start: 0.0,
            stop: None,
        }
    }

    /// Note this instance as the caller (for the log) and give its instance.
    #[inline]
    pub fn calling(&mut self) -> &mut InstanceME {
        let id = self.id;
        CALLER.with(|c| c.set(id));
        &mut self.inst
    }
}

impl crate::MeInstance for Fmi3Me {
    fn fmi3(&self) -> bool {
        true
    }

    common_calls3!();

    fn enter_event_mode(&mut self) -> Status {
        fmi3_status(FmiModelExchange::enter_event_mode(self.calling()))
    }

    fn enter_continuous_time_mode(&mut self) -> Status {
        fmi3_status(FmiModelExchange::enter_continuous_time_mode(self.calling()))
    }

    fn update_discrete_states(&mut self, flags: &mut EventFlags) -> Status {
        fmi3_status(FmiModelExchange::update_discrete_states(
            self.calling(),
            flags,
        ))
    }

    fn completed_integrator_step(
        &mut self,
        enter_event: &mut bool,
        terminate: &mut bool,
    ) -> Status {
        fmi3_status(FmiModelExchange::completed_integrator_step(
            self.calling(),
            true,
            enter_event,
            terminate,
        ))
    }

    #[inline]
    fn set_time(&mut self, t: f64) -> Status {
        fmi3_status(FmiModelExchange::set_time(self.calling(), t))
    }

    fn get_states(&mut self, x: &mut [f64]) -> Status {
        fmi3_status(FmiModelExchange::get_continuous_states(self.calling(), x))
    }

    #[inline]
    fn set_states(&mut self, x: &[f64]) -> Status {
        fmi3_status(FmiModelExchange::set_continuous_states(self.calling(), x))
    }

    #[inline]
    fn get_derivatives(&mut self, dx: &mut [f64]) -> Status {
        fmi3_status(FmiModelExchange::get_continuous_state_derivatives(
            self.calling(),
            dx,
        ))
    }

    fn get_nominals(&mut self, nominals: &mut [f64]) -> Status {
        fmi3_status(FmiModelExchange::get_nominals_of_continuous_states(
            self.calling(),
            nominals,
        ))
    }

    #[inline]
    fn get_event_indicators(&mut self, z: &mut [f64]) -> Status {
        match FmiModelExchange::get_event_indicators(self.calling(), z) {
            Ok(true) => Status::Ok,
            Ok(false) => Status::Discard,
            Err(e) => fmi3_status(Err(e)),
        }
    }
}
