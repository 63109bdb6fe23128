//! QuadrotorController: the paper's command-filtered backstepping controller with a
//! disturbance observer and a high-gain observer, for all six channels, plus the ablations
//! (DO off, state feedback) and a cascaded PID baseline.
//!
//! The spec is `docs/model.md` ("Controller", "Coupling", "Gains", "Numerics"); each block of
//! the paper is one module, and each equation carries a comment naming its docs/model.md step or
//! paper equation.
//!
//! - [`variables`]: every variable declared once (the table and the value references [`vr`]);
//! - [`params`]: the parameters as read and checked at initialization ([`Params`]);
//! - [`sampled`]: the sampled-data loop, what `do_step` does ([`Controller`]; its timing);
//! - [`model`]: the [`fmi_cs::Model`] implementation;
//! - [`channel`]: the channel indices `PHI THETA PSI X Y Z` (the paper's pairs `x1..x12`)
//!   and the state of one channel;
//! - the blocks: [`reference`], [`levant`] (command filter), [`backstepping`], [`dsc`],
//!   [`coupling`], [`mixing`], [`disturbance_observer`], [`hgo`] with its noise-adaptive
//!   gain [`adaptive_eps`], [`pid`]; [`presets`];
//! - [`startup`]: the start on the first measurement received (initialization or the first
//!   `do_step`).

// No unsafe code in the model, in any module. The FMI entry points that `export_fmi2!` and `export_fmi3!` emit
// (`#[no_mangle]`, raw pointers) are the layer's code: rustc does not report lints inside the
// expansion of another crate's macro, so they compile under this `forbid` (docs/fmi-layer.md).
#![forbid(unsafe_code)]

pub mod adaptive_eps;
pub mod backstepping;
pub mod channel;
pub mod coupling;
pub mod disturbance_observer;
pub mod dsc;
pub mod hgo;
pub mod levant;
pub mod mixing;
pub mod model;
pub mod params;
pub mod pid;
pub mod presets;
pub mod reference;
pub mod sampled;
pub mod startup;
pub mod variables;

pub use channel::{Channel, CHANNELS, PHI, PSI, THETA, X, Y, Z};
pub use model::{DOCUMENTATION_HTML, ENUM_TYPES};
pub use params::{ControlLaw, Params};
pub use presets::preset;
pub use sampled::{Controller, MAX_INTERNAL_STEPS};
pub use variables::{vr, VARIABLES};

// The FMI 2.0 and FMI 3.0 C entry points (only in the packaged shared library, see
// Cargo.toml): one binary serves both FMUs.
#[cfg(feature = "export")]
fmi_cs::export_fmi2!(Controller);
#[cfg(feature = "export")]
fmi_cs::export_fmi3!(Controller);
