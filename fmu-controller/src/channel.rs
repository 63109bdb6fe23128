//! The channels: their indices and the state of one channel.
//!
//! Channels are indexed `PHI THETA PSI X Y Z` (the paper's pairs `x1..x12`).

use serde::{Deserialize, Serialize};

use crate::adaptive_eps::NoiseEps;
use crate::disturbance_observer::Do;
use crate::dsc::Dsc;
use crate::hgo::Hgo;
use crate::levant::Levant;
use crate::pid::Pid;

/// Roll channel index.
pub const PHI: usize = 0;
/// Pitch channel index.
pub const THETA: usize = 1;
/// Yaw channel index.
pub const PSI: usize = 2;
/// x channel index.
pub const X: usize = 3;
/// y channel index.
pub const Y: usize = 4;
/// z channel index.
pub const Z: usize = 5;

/// Channel suffixes, in channel order.
pub const CHANNELS: [&str; 6] = ["phi", "theta", "psi", "x", "y", "z"];

/// The state of one channel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Channel {
    /// Command filter of the channel's reference.
    pub cf: Levant,
    /// Dynamic-surface filter `s` of the virtual control.
    pub dsc: Dsc,
    /// High-gain observer.
    pub hgo: Hgo,
    /// Its noise estimate and eps (adaptive_eps.rs).
    pub noise: NoiseEps,
    /// Disturbance observer.
    pub dob: Do,
    /// PID baseline state.
    pub pid: Pid,
    /// State used by the law: position-like `a` (estimate or measurement).
    pub a: f64,
    /// State used by the law: rate-like `r` (estimate or rate input).
    pub r: f64,
}
