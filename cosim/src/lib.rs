//! The closed loop's co-simulation stepping, written once for every Rust master, over the N
//! components of a system description (docs/system-format.md).
//!
//! - [`System`]: a system file (`systems/quadrotor.json`, ...) read and checked for its form;
//!   [`Links`]: the system resolved against each component's variables (a lookup per
//!   component: name -> value reference, causality, type), the loop's index tables built
//!   once;
//! - [`Slave`]: the few FMI calls the loop makes (object safe), implemented for
//!   `fmi_cs::Instance<M>` (feature `fmi-cs`), the `fmi` crate's FMI 2.0 `InstanceCS` and its
//!   FMI 3.0 instance ([`Fmi3Slave`], feature `fmi`); the benches implement it for their
//!   C-ABI driver; [`Call`] and [`Status`] name the calls in either FMI version;
//! - [`MeSlave`] (feature `fmi`): a Model Exchange instance of either version
//!   ([`MeInstance`]) behind the same [`Slave`]: its `do_step` integrates the FMU's states
//!   with a variable-step solver, events handled (the loop does not know);
//! - [`run`]: initialization and the Gauss-Seidel or Jacobi loop of docs/system-format.md
//!   ("The loop over N components"), the communication-point [`Clock`], external references,
//!   the finiteness checks of the values read and the [`Failure`] that ends a run; an
//!   [`Observer`] sees the slaves and the exchange buffer after initialization and after
//!   every step (rows, figures).
//!
//! The loop steps `&mut [&mut S]` for any `S: Slave + ?Sized` (`dyn Slave`, `dyn AnySlave`
//! or a master's own enum): the values move through one flat buffer allocated before
//! initialization, one `get_real` per component and one `set_real` per driven component (per
//! source and driven component in Gauss-Seidel) per point, no allocation per step.

mod clock;
mod links;
mod slave;
mod stepping;
mod system;

#[cfg(feature = "fmi")]
mod fmi3_import;
#[cfg(feature = "fmi")]
mod fmi_import;
#[cfg(feature = "fmi-cs")]
mod instance;
#[cfg(feature = "fmi")]
mod me;

pub use clock::{Algorithm, Clock};
pub use links::{Causality, Links, Port, VarType, Write};
pub use slave::{AnySlave, Call, Slave, Status, Typed};
pub use stepping::{all_finite, run, Failure, Flow, Observer, Outcome, Setup};
pub use system::{Component, Connection, ReferenceInputs, System, VarRef, NREF, SCENARIO_KEYS};

#[cfg(feature = "fmi")]
pub use fmi3_import::{fmi3_caller, fmi3_status, Fmi3Me, Fmi3Slave};
#[cfg(feature = "fmi")]
pub use fmi_import::fmi_status;
#[cfg(feature = "fmi-cs")]
pub use instance::{links_of, port_of, typed_by_name};
#[cfg(feature = "fmi")]
pub use me::{MeInstance, MeSlave, MeStats, EVENT_RESOLUTION};
