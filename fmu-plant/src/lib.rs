//! QuadrotorPlant: the 6-DOF quadrotor of the paper (eq. 1, Table 1) as an FMI 2.0
//! co-simulation model, with rotor mixing, linear drag, built-in and external disturbances,
//! a seeded sensor and ground contact.
//!
//! The equations are those of `docs/model.md` (section "Plant"); the variable names are the
//! contract of `docs/interface.md`.
//!
//! - [`variables`]: every variable declared once: the table, the value-reference constants
//!   [`vr`] and the parameter reader [`PlantParameters`].
//! - [`plant`]: [`Plant`], its state and step (RK4 between disturbance jumps, validity checks,
//!   ground contact).
//! - [`model`]: [`Plant`] implements [`fmi_cs::Model`].
//! - [`continuous`]: Model Exchange: states, derivatives, event indicators, events.
//! - [`dynamics`]: mixing, the derivative function, RK4.
//! - [`disturbance`]: built-in profiles, random held samples, jump instants.
//! - [`rotor`]: the rotor lag and the clamp warning.
//! - [`sensor`]: seeded measurement noise and the delay line.

// No unsafe code in the model, in any module. The FMI entry points that `export_fmi2!` and `export_fmi3!` emit
// (`#[no_mangle]`, raw pointers) are the layer's code: rustc does not report lints inside the
// expansion of another crate's macro, so they compile under this `forbid` (docs/fmi-layer.md).
#![forbid(unsafe_code)]

pub mod continuous;
pub mod disturbance;
pub mod dynamics;
pub mod model;
pub mod plant;
pub mod rotor;
pub mod sensor;
pub mod variables;

pub use continuous::{GROUND_TOL, N_EVENT_INDICATORS, N_STATES, PITCH_TOL};
pub use model::LOG_CATEGORIES;
pub use plant::{Plant, MAX_INTERNAL_STEPS, POSITION_BOUND, RATE_BOUND, VELOCITY_BOUND};
pub use variables::{vr, PlantParameters, HOVER_OMEGA, MAX_SENSOR_DELAY_SAMPLES, VARIABLES};

// The FMI 2.0 and FMI 3.0 C entry points (only in the packaged shared library, see
// Cargo.toml): one binary serves both FMUs.
#[cfg(feature = "export")]
fmi_cs::export_fmi2!(Plant);
#[cfg(feature = "export")]
fmi_cs::export_fmi3!(Plant);
