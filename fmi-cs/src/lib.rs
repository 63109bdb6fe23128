//! The FMI 2.0 co-simulation layer, written once for every FMU of this workspace.
//!
//! A model implements [`Model`] (its variable table, equations and step) and calls
//! [`export_fmi2!`] once; this crate supplies every FMI 2.0 entry point, the state machine,
//! argument checks, causality rules, logging, FMU state and its serialization, and the
//! generation of `modelDescription.xml` and `documentation/index.html` from the table.
//!
//! Data flows one way: master -> C entry point ([`abi`]) -> [`Instance`] (every FMI rule)
//! -> the model's trait methods. Models never call back except to log.
//!
//! Models declare each variable once, with [`variables!`] and [`parameters!`]: how to add one
//! is in [`declare`].

pub mod abi;
pub mod declare;
mod export;
pub mod html;
pub mod instance;
pub mod log;
pub mod model;
pub mod state;
#[cfg(feature = "testing")]
pub mod testing;
pub mod values;
pub mod xml;

pub use declare::{FromSlot, Parameters, Wording};
pub use instance::{Instance, Phase, Snapshot, Status};
pub use log::{Log, LogStatus};
pub use model::{
    find_var, Causality, EnumType, Initial, LogCategory, Model, ModelError, ModelInfo, Var,
    VarType, Variability,
};
pub use values::Values;

/// The FMI 2.0 C types (from `fmi-sys`), for [`export_fmi2!`].
pub use fmi_sys::fmi2 as sys;
