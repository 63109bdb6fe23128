//! Native Rust FMI 2.0 / 3.0 co-simulation master of the quadrotor closed loop, or of any
//! system description (docs/system-format.md).
//!
//! Loads the FMUs of the scenario's system (`systems/quadrotor.json` by default:
//! `QuadrotorPlant.fmu` and `QuadrotorController.fmu`) through the `fmi` crate and runs the
//! loop of `docs/scenario-format.md` (the contract shared with the fmpy master in
//! `python/quadsim/`) with the `cosim` crate's stepping function: initialization,
//! Gauss-Seidel (in the system's order) or Jacobi stepping with `t_k = start_time + k *
//! step`, rows recorded into a preallocated buffer, and `out/<name>/trajectory.csv` +
//! `summary.json` written at the end.
//!
//! By concern: [`scenario`] (the file, its system), `plan` (scenario -> start values,
//! presets, the reference selector), `fmu` (loading, variables by name), `stepping` ([`run`]:
//! instances and the shared loop), `output` (rows, CSV, summary.json), [`metrics`] (the
//! figures of merit: summary.json's, the campaign's row), [`verdict`] (the verdict), [`columns`]
//! (every column they read). Python's `quadsim.metrics` is this code (`quadsim_native.metrics`).
//!
//! ```no_run
//! let scenario = master::Scenario::from_path("scenarios/paper_mission.json")?;
//! let run = master::run(&scenario, &master::Options::default())?;
//! master::write_outputs(&run, std::path::Path::new("out"))?;
//! # Ok::<(), master::Error>(())
//! ```

pub mod columns;
mod error;
mod fmu;
pub mod fmulog;
pub mod g17;
pub mod metrics;
mod output;
mod plan;
pub mod scenario;
mod stepping;
pub mod verdict;

pub use columns::TRACKING_COLUMNS;
pub use cosim::Typed;
pub use error::Error;
pub use fmu::{Fmu, Import, Kind, MeInfo, Var};
pub use fmulog::Message;
pub use metrics::{tracking_from, Tracking};
pub use output::{
    summary_json, verdict_json, verdict_line, write_csv, write_outputs, write_table_csv,
};
pub use plan::{repo_root, Options};
pub use scenario::{Algorithm, Clock, Interface, Limits, Reference, Scenario, Section, System};
pub use stepping::{initialization_failure, run, Failure, Run, Session};
pub use verdict::{Check, EarlyReason, Verdict};
