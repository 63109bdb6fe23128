//! The plant as an FMI model: [`Plant`] implements [`fmi_cs::Model`] (its description and
//! log categories; initialization and step are in [`crate::plant`]).

use fmi_cs::{
    Capabilities, EventUpdate, Log, LogCategory, Model, ModelError, ModelInfo, StepEnd, Values, Var,
};

use crate::plant::Plant;
use crate::variables::VARIABLES;

/// The model's own log categories.
pub const LOG_CATEGORIES: &[LogCategory] = &[LogCategory {
    name: "logEvents",
    description: "Ground-contact events: touchdown (inelastic landing) and lift-off",
}];

impl Model for Plant {
    const INFO: ModelInfo = ModelInfo {
        model_name: "QuadrotorPlant",
        model_identifier: "QuadrotorPlant",
        description: "6-DOF quadrotor (paper eq. 1, Table 1): plus-configuration rotor mixing, \
                      gyroscopic term, linear drag, built-in and external disturbances, seeded \
                      sensor noise, ground contact; Co-Simulation by fixed-step RK4, Model Exchange with \
                      ground contact and the pitch limit as state events, profile jumps and \
                      sensor samples as time events",
        author: "",
        version: env!("CARGO_PKG_VERSION"),
        enum_types: &[],
        log_categories: LOG_CATEGORIES,
        default_start_time: 0.0,
        default_stop_time: 120.0,
        default_step_size: 0.001,
        documentation_html: include_str!("doc.html"),
    };
    const VARIABLES: &'static [Var] = VARIABLES;
    /// The first and second time derivatives of position and attitude (docs/interface.md);
    /// Model Exchange (its methods are in [`crate::continuous`]).
    const CAPABILITIES: Capabilities = Capabilities {
        max_output_derivative_order: 2,
        provides_directional_derivatives: true,
        model_exchange: true,
    };

    fn guid_cell() -> &'static fmi_cs::xml::GuidCells {
        fmi_cs::guid_cell!()
    }

    fn new() -> Self {
        Plant::uninitialized()
    }

    fn initialize(&mut self, v: &mut Values, t0: f64, log: &mut Log) -> Result<(), ModelError> {
        self.start(v, t0, log)
    }

    fn update_outputs(&mut self, v: &mut Values, t: f64, _log: &mut Log) -> Result<(), ModelError> {
        self.write_input_outputs(v, t)
    }

    fn do_step(&mut self, v: &mut Values, t: f64, h: f64, log: &mut Log) -> Result<(), ModelError> {
        self.step(v, t, h, log)
    }

    fn output_derivative(
        &self,
        v: &Values,
        t: f64,
        vr: u32,
        order: u32,
    ) -> Result<f64, ModelError> {
        self.output_derivative(v, t, vr, order)
    }

    fn partial_derivative(
        &mut self,
        v: &Values,
        t: f64,
        unknown: u32,
        known: u32,
    ) -> Result<f64, ModelError> {
        use crate::variables::vr;
        if vr::DERS.contains(&unknown) || vr::STATE.contains(&known) || vr::ROTORS.contains(&known)
        {
            // Model Exchange's Jacobian (derivatives, or with respect to a state)
            self.me_partial(v, t, unknown, known)
        } else {
            // outputs with respect to inputs (both interfaces)
            Plant::partial_derivative(self, v, unknown, known)
        }
    }

    // ---- Model Exchange: crate::continuous -------------------------------------------------

    fn continuous_states(&self, x: &mut [f64]) {
        self.me_states(x)
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        self.me_set_states(x)
    }

    fn nominals(&self, nominal: &mut [f64]) {
        self.me_nominals(nominal)
    }

    fn derivatives(&mut self, v: &Values, t: f64, dx: &mut [f64]) -> Result<(), ModelError> {
        self.me_derivatives(v, t, dx)
    }

    fn event_indicators(&mut self, v: &Values, t: f64, z: &mut [f64]) -> Result<(), ModelError> {
        self.me_event_indicators(v, t, z)
    }

    fn continuous_outputs(&mut self, v: &mut Values, t: f64) -> Result<(), ModelError> {
        self.me_continuous_outputs(v, t)
    }

    fn event_update(
        &mut self,
        v: &mut Values,
        t: f64,
        log: &mut Log,
    ) -> Result<EventUpdate, ModelError> {
        self.me_event_update(v, t, log)
    }

    fn completed_integrator_step(
        &mut self,
        _v: &mut Values,
        t: f64,
        log: &mut Log,
    ) -> Result<StepEnd, ModelError> {
        Ok(self.me_completed_integrator_step(t, log))
    }
}
