//! [`Slave`] for the `fmi` crate's co-simulation instance (the native master's import), and
//! [`crate::MeInstance`] for its FMI 2.0 Model Exchange instance.

use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS, InstanceME};
use fmi::fmi2::{Fmi2Error, Fmi2Res};
use fmi::traits::FmiModelExchange;
use fmi::EventFlags;

use crate::{Slave, Status, Typed};

/// The status of an `fmi` crate call (`TypesPlatformMismatch` is an fmi2Error).
#[inline]
pub fn fmi_status(r: Result<Fmi2Res, Fmi2Error>) -> Status {
    match r {
        Ok(Fmi2Res::OK) => Status::Ok,
        Ok(Fmi2Res::Warning) => Status::Warning,
        Ok(Fmi2Res::Pending) => Status::Pending,
        Err(Fmi2Error::Discard) => Status::Discard,
        Err(Fmi2Error::Error) | Err(Fmi2Error::TypesPlatformMismatch(_)) => Status::Error,
        Err(Fmi2Error::Fatal) => Status::Fatal,
    }
}

/// The calls a co-simulation and a model-exchange instance share (both `Common`), written
/// once for both impls below.
macro_rules! common_calls {
    () => {
        fn setup_experiment(&mut self, start: f64, stop: f64) -> Status {
            fmi_status(Common::setup_experiment(self, None, start, Some(stop)))
        }

        fn set_start(&mut self, vr: u32, value: Typed) -> Status {
            fmi_status(match value {
                Typed::Real(x) => Common::set_real(self, &[vr], &[x]),
                Typed::Integer(i) => Common::set_integer(self, &[vr], &[i]),
                Typed::Boolean(b) => Common::set_boolean(self, &[vr], &[b as i32]),
            })
        }

        fn enter_initialization_mode(&mut self) -> Status {
            fmi_status(Common::enter_initialization_mode(self))
        }

        fn exit_initialization_mode(&mut self) -> Status {
            fmi_status(Common::exit_initialization_mode(self))
        }

        #[inline]
        fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
            fmi_status(Common::get_real(self, vrs, out))
        }

        #[inline]
        fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
            fmi_status(Common::set_real(self, vrs, values))
        }

        fn terminate(&mut self) -> Status {
            fmi_status(Common::terminate(self))
        }
    };
}

impl Slave for InstanceCS {
    common_calls!();

    #[inline]
    fn do_step(&mut self, t: f64, h: f64) -> Status {
        fmi_status(CoSimulation::do_step(self, t, h, true))
    }
}

/// The status of a `get_event_indicators` (`Ok(false)`: the FMU could not compute them).
#[inline]
fn indicators_status(r: Result<bool, Fmi2Error>) -> Status {
    match r {
        Ok(true) => Status::Ok,
        Ok(false) => Status::Discard,
        Err(e) => fmi_status(Err(e)),
    }
}

impl crate::MeInstance for InstanceME {
    fn fmi3(&self) -> bool {
        false
    }

    common_calls!();

    fn enter_event_mode(&mut self) -> Status {
        fmi_status(FmiModelExchange::enter_event_mode(self))
    }

    fn enter_continuous_time_mode(&mut self) -> Status {
        fmi_status(FmiModelExchange::enter_continuous_time_mode(self))
    }

    fn update_discrete_states(&mut self, flags: &mut EventFlags) -> Status {
        fmi_status(FmiModelExchange::update_discrete_states(self, flags))
    }

    fn completed_integrator_step(
        &mut self,
        enter_event: &mut bool,
        terminate: &mut bool,
    ) -> Status {
        fmi_status(FmiModelExchange::completed_integrator_step(
            self,
            true,
            enter_event,
            terminate,
        ))
    }

    #[inline]
    fn set_time(&mut self, t: f64) -> Status {
        fmi_status(FmiModelExchange::set_time(self, t))
    }

    fn get_states(&mut self, x: &mut [f64]) -> Status {
        fmi_status(FmiModelExchange::get_continuous_states(self, x))
    }

    #[inline]
    fn set_states(&mut self, x: &[f64]) -> Status {
        fmi_status(FmiModelExchange::set_continuous_states(self, x))
    }

    #[inline]
    fn get_derivatives(&mut self, dx: &mut [f64]) -> Status {
        fmi_status(FmiModelExchange::get_continuous_state_derivatives(self, dx))
    }

    fn get_nominals(&mut self, nominals: &mut [f64]) -> Status {
        fmi_status(FmiModelExchange::get_nominals_of_continuous_states(
            self, nominals,
        ))
    }

    #[inline]
    fn get_event_indicators(&mut self, z: &mut [f64]) -> Status {
        indicators_status(FmiModelExchange::get_event_indicators(self, z))
    }
}
