//! The parameters: read and checked at initialization, from the declarations in
//! [`crate::variables`] (bounds, strict ones included, and defaults are declared there; the
//! checks between parameters are here).

use fmi_cs::declare::not_an_item;
use fmi_cs::{FromSlot, ModelError, Var};
use serde::{Deserialize, Serialize};

use crate::channel::X;
use crate::coupling::CouplingLimits;
use crate::model::ENUM_TYPES;
use crate::reference::ReferenceKind;
use crate::variables::{vr, VARIABLES};

/// Which control law runs (`control_law` parameter).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum ControlLaw {
    #[default]
    Backstepping = 1,
    Pid = 2,
}

impl FromSlot for ControlLaw {
    fn from_slot(var: &Var, x: f64) -> Result<Self, ModelError> {
        match x as i32 {
            1 => Ok(ControlLaw::Backstepping),
            2 => Ok(ControlLaw::Pid),
            x => Err(not_an_item(var, x, ENUM_TYPES[0].items)),
        }
    }
}

impl FromSlot for ReferenceKind {
    fn from_slot(var: &Var, x: f64) -> Result<Self, ModelError> {
        ReferenceKind::from_i32(x as i32)
            .ok_or_else(|| not_an_item(var, x as i32, ENUM_TYPES[1].items))
    }
}

fmi_cs::parameters! {
    table: VARIABLES, vr: vr, wording: Words;

    /// The parameters, read and validated at initialization (all are `fixed`), each field
    /// from the variables it names (arrays in channel order).
    #[derive(Clone, Copy, Debug, Serialize, Deserialize)]
    pub struct Params {
        pub use_disturbance_observer: bool = use_disturbance_observer,
        pub use_state_observer: bool = use_state_observer,
        pub control_law: ControlLaw = control_law,
        pub reference: ReferenceKind = reference,
        pub model_drag: bool = model_drag,
        pub hgo_uses_d_hat: bool = hgo_uses_d_hat,
        pub psi_helix: f64 = psi_helix,
        pub hover: [f64; 3] = [hover_x, hover_y, hover_z],
        pub p: [f64; 6] = [p_phi, p_theta, p_psi, p_x, p_y, p_z],
        pub k: [f64; 6] = [k_phi, k_theta, k_psi, k_x, k_y, k_z],
        pub beta1: [f64; 6] = [beta1_phi, beta1_theta, beta1_psi, beta1_x, beta1_y, beta1_z],
        pub beta2: [f64; 6] = [beta2_phi, beta2_theta, beta2_psi, beta2_x, beta2_y, beta2_z],
        pub eps: [f64; 6] = [eps_phi, eps_theta, eps_psi, eps_x, eps_y, eps_z],
        pub m1: [f64; 6] = [m1_phi, m1_theta, m1_psi, m1_x, m1_y, m1_z],
        pub m2: [f64; 6] = [m2_phi, m2_theta, m2_psi, m2_x, m2_y, m2_z],
        pub lambda: [f64; 6] = [lambda_phi, lambda_theta, lambda_psi, lambda_x, lambda_y, lambda_z],
        pub tau: f64 = tau,
        pub mass: f64 = mass,
        pub arm_length: f64 = arm_length,
        pub thrust_coeff: f64 = thrust_coeff,
        pub torque_coeff: f64 = torque_coeff,
        pub rotor_inertia: f64 = rotor_inertia,
        pub ix: f64 = Ix,
        pub iy: f64 = Iy,
        pub iz: f64 = Iz,
        /// Drag coefficients `Ax, Ay, Az`.
        pub drag: [f64; 3] = [Ax, Ay, Az],
        pub g: f64 = g,
        pub omega_min: f64 = omega_min,
        pub omega_max: f64 = omega_max,
        pub tilt_max: f64 = tilt_max,
        pub accel_z_min: f64 = accel_z_min,
        pub accel_z_max: f64 = accel_z_max,
        pub max_internal_step: f64 = max_internal_step,
        pub kp: [f64; 6] = [pid_kp_phi, pid_kp_theta, pid_kp_psi, pid_kp_x, pid_kp_y, pid_kp_z],
        pub ki: [f64; 6] = [pid_ki_phi, pid_ki_theta, pid_ki_psi, pid_ki_x, pid_ki_y, pid_ki_z],
        pub kd: [f64; 6] = [pid_kd_phi, pid_kd_theta, pid_kd_psi, pid_kd_x, pid_kd_y, pid_kd_z],
        /// Adaptive HGO (adaptive_eps.rs): gains of the position and attitude channels, and the
        /// noise filter's time constant.
        pub hgo_c_pos: f64 = hgo_c_pos,
        pub hgo_c_att: f64 = hgo_c_att,
        pub hgo_noise_tau: f64 = hgo_noise_tau,
    }
}

impl Params {
    /// The checks between parameters, after [`fmi_cs::Parameters::read`] checked each one
    /// against its declaration; the error names the parameters.
    pub fn check_limits(&self) -> Result<(), ModelError> {
        if self.omega_max <= self.omega_min {
            return Err(ModelError::error(format!(
                "omega_max = {} must exceed omega_min = {}",
                self.omega_max, self.omega_min
            )));
        }
        // strict: the declared max pi/2 is inclusive (the XML's)
        if self.tilt_max >= std::f64::consts::FRAC_PI_2 {
            return Err(ModelError::error(format!(
                "tilt_max = {} must be below pi/2",
                self.tilt_max
            )));
        }
        if self.accel_z_max <= self.accel_z_min {
            return Err(ModelError::error(format!(
                "accel_z_max = {} must exceed accel_z_min = {}",
                self.accel_z_max, self.accel_z_min
            )));
        }
        Ok(())
    }

    /// Input gains `g` of the attitude channels (docs/model.md "Controller"): `l/Ix, l/Iy, 1/Iz`.
    pub(crate) fn g_att(&self) -> [f64; 3] {
        [
            self.arm_length / self.ix,
            self.arm_length / self.iy,
            1.0 / self.iz,
        ]
    }

    /// The adaptive HGO's gain `c` of channel `i` (adaptive_eps.rs): `hgo_c_pos` for x, y, z,
    /// `hgo_c_att` for the angles.
    pub(crate) fn hgo_c(&self, i: usize) -> f64 {
        if i >= X {
            self.hgo_c_pos
        } else {
            self.hgo_c_att
        }
    }

    pub(crate) fn coupling_limits(&self) -> CouplingLimits {
        CouplingLimits {
            accel_z_min: self.accel_z_min,
            accel_z_max: self.accel_z_max,
            tilt_max: self.tilt_max,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_cs::{Parameters, Values};

    fn error(set: &[(u32, f64)]) -> String {
        let mut v = Values::from_start(VARIABLES);
        for &(r, x) in set {
            v.set_raw(r, x);
        }
        match Params::read(&v).and_then(|p| p.check_limits()) {
            Ok(()) => String::new(),
            Err(e) => e.message,
        }
    }

    #[test]
    fn defaults_read_back() {
        let p = Params::read(&Values::from_start(VARIABLES)).unwrap();
        p.check_limits().unwrap();
        let s = Params::start();
        assert_eq!(format!("{p:?}"), format!("{s:?}"));
        assert_eq!(p.control_law, ControlLaw::Backstepping);
        assert_eq!(p.reference, ReferenceKind::PaperHelix);
        assert_eq!(p.hover, [0.0, 2.0, 1.0]);
        assert_eq!(p.m2, [10.0, 10.0, 10.0, 1.0, 1.0, 1.0]);
        assert_eq!(p.ki[5], 2.0);
    }

    #[test]
    fn messages_as_published() {
        assert_eq!(error(&[(vr::mass, 0.0)]), "mass = 0 must be positive");
        assert_eq!(error(&[(vr::eps_phi, 0.0)]), "eps_phi = 0 must be positive");
        assert_eq!(
            error(&[(vr::tilt_max, 0.0)]),
            "tilt_max = 0 must be positive"
        );
        assert_eq!(error(&[(vr::g, f64::NAN)]), "g = NaN must be positive");
        assert_eq!(error(&[(vr::Ax, -1.0)]), "Ax = -1 must be non-negative");
        assert_eq!(
            error(&[(vr::pid_kd_y, f64::INFINITY)]),
            "pid_kd_y = inf must be non-negative"
        );
        assert_eq!(
            error(&[(vr::omega_max, 0.0)]),
            "omega_max = 0 must exceed omega_min = 0"
        );
        assert_eq!(
            error(&[(vr::tilt_max, std::f64::consts::FRAC_PI_2)]),
            "tilt_max = 1.5707963267948966 must be below pi/2"
        );
        assert_eq!(
            error(&[(vr::accel_z_max, 1.0)]),
            "accel_z_max = 1 must exceed accel_z_min = 2"
        );
        assert_eq!(
            error(&[(vr::control_law, 3.0)]),
            "control_law = 3 is not 1 (backstepping) or 2 (pid)"
        );
        assert_eq!(
            error(&[(vr::reference, 0.0)]),
            "reference = 0 is not 1 (paper_helix), 2 (external) or 3 (hover)"
        );
        // the adaptive HGO's parameters (declared >= 0, >= 0, > 0)
        assert_eq!(
            error(&[(vr::hgo_c_pos, -1.0)]),
            "hgo_c_pos = -1 must be non-negative"
        );
        assert_eq!(
            error(&[(vr::hgo_c_att, f64::NAN)]),
            "hgo_c_att = NaN must be non-negative"
        );
        assert_eq!(
            error(&[(vr::hgo_noise_tau, 0.0)]),
            "hgo_noise_tau = 0 must be positive"
        );
        // zero where >= 0 is declared
        for r in [
            vr::rotor_inertia,
            vr::Ax,
            vr::omega_min,
            vr::pid_ki_x,
            vr::hgo_c_pos,
            vr::hgo_c_att,
        ] {
            assert_eq!(error(&[(r, 0.0)]), "", "{}", VARIABLES[r as usize].name);
        }
    }
}
