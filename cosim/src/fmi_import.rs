//! [`Slave`] for the `fmi` crate's co-simulation instance (the native master's import).

use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::{Fmi2Error, Fmi2Res};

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

impl Slave for InstanceCS {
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

    #[inline]
    fn do_step(&mut self, t: f64, h: f64) -> Status {
        fmi_status(CoSimulation::do_step(self, t, h, true))
    }

    fn terminate(&mut self) -> Status {
        fmi_status(Common::terminate(self))
    }
}
