//! The FMI co-simulation layer, written once for every FMU of this workspace, with a face
//! per FMI version: FMI 2.0 ([`abi`], [`export_fmi2!`], [`xml`]) and FMI 3.0 ([`abi3`],
//! [`export_fmi3!`], [`xml3`]).
//!
//! A model implements [`Model`] (its variable table, equations and step) and calls
//! [`export_fmi2!`] and [`export_fmi3!`] once each; this crate supplies every entry point of
//! both standards, the state machine ([`Instance`], one for both: the face only names the
//! functions), argument checks, causality rules, logging, FMU state and its serialization, and
//! the generation of each version's `modelDescription.xml` and `documentation/index.html`
//! from the one table.
//!
//! Data flows one way: master -> C entry point ([`abi`] or [`abi3`], siblings over the shared
//! C-ABI core [`ffi`]) -> [`Instance`] (every
//! FMI rule) -> the model's trait methods. Models never call back except to log.
//!
//! Models declare each variable once, with [`variables!`] and [`parameters!`]: how to add one
//! is in [`declare`].

pub mod abi;
pub mod abi3;
pub mod clock;
pub mod continuous;
pub mod declare;
mod export;
mod export3;
pub mod face;
pub mod ffi;
pub mod html;
pub mod instance;
pub mod log;
pub mod model;
pub mod state;
#[cfg(feature = "testing")]
pub mod testing;
pub mod values;
pub mod xml;
pub mod xml3;

pub use declare::{FromSlot, Parameters, Wording};
pub use face::Face;
pub use instance::{Instance, Interface, Phase, Snapshot, Status};
pub use log::{Log, LogStatus};
pub use model::{
    event_indicators_of, find_var, states_of, Capabilities, Causality, EnumType, EventUpdate,
    Initial, LogCategory, Model, ModelError, ModelInfo, Role, StepEnd, Var, VarType, Variability,
};
pub use values::{Span, Values, Window};

/// The FMI 2.0 C types (from `fmi-sys`), for [`export_fmi2!`].
pub use fmi_sys::fmi2 as sys;
/// The FMI 3.0 C types (from `fmi-sys`), for [`export_fmi3!`].
pub use fmi_sys::fmi3 as sys3;
