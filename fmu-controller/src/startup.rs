//! A start that does not depend on the master (docs/controller.md "Start-up").
//!
//! The observers and filters start on the first measurement the controller receives. A master
//! that copies the plant's outputs into the controller in initialization mode (libcosim, the
//! fmpy and native masters of this repository) hands it the first sample there; one that sets
//! the inputs only before the first `fmi2DoStep` leaves them at their start values during
//! initialization. The controller cannot see which: the FMI layer keeps values, not who set
//! them. It therefore counts a measurement whose six position and angle inputs all equal their
//! start values as **not received**. Then
//!
//! * the outputs of initialization command hover (every rotor at `sqrt(m g / (4 b))`), the
//!   command a vehicle at rest can take without knowing where it is (on the ground it stays
//!   there);
//! * at the first `do_step(t, h)` the observers, the noise estimate, the command filters and
//!   the dynamic-surface filters start on the sample set then, exactly as initialization
//!   starts them on a received sample, with the hover command as what was applied;
//! * the command that start computes, which the plant did not get over the first step, is
//!   added to the command of the second step (its difference to hover, in thrust and the three
//!   torques): the impulse of the first step arrives one step late, so the flight differs from
//!   one started in initialization mode by about `h^2` times that acceleration difference, not
//!   by `h` times it (measured: 1.0 mm without this, in the take-off of the paper mission).
//!
//! A vehicle really at the origin with zero attitude is started one sample later, on the same
//! kind of sample: nothing is lost but the first step's command.

use crate::mixing::Inputs;

/// Whether the measurement `meas` (channel order) was received, given the inputs' start
/// values `start`: some channel differs from its start value.
pub fn received(meas: &[f64; 6], start: &[f64; 6]) -> bool {
    meas.iter().zip(start).any(|(m, s)| m != s)
}

/// `a - b`, input by input.
pub fn difference(a: &Inputs, b: &Inputs) -> Inputs {
    Inputs {
        u_p: a.u_p - b.u_p,
        u_phi: a.u_phi - b.u_phi,
        u_theta: a.u_theta - b.u_theta,
        u_psi: a.u_psi - b.u_psi,
    }
}

/// `a + b`, input by input.
pub fn sum(a: &Inputs, b: &Inputs) -> Inputs {
    Inputs {
        u_p: a.u_p + b.u_p,
        u_phi: a.u_phi + b.u_phi,
        u_theta: a.u_theta + b.u_theta,
        u_psi: a.u_psi + b.u_psi,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn start_values_are_not_a_sample() {
        let s = [0.0; 6];
        assert!(!received(&[0.0; 6], &s));
        assert!(received(&[0.0, 0.0, 0.0, 0.0, 0.0, 1e-300], &s));
        assert!(received(&[0.0, 2.0, 0.0, 0.0, 0.0, 0.0], &s));
    }
}
