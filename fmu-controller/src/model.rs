//! The controller as an FMI model: [`Controller`] implements [`fmi_cs::Model`] (its
//! description, the enumeration types, and initialization and step delegated to
//! [`crate::params`] and [`crate::sampled`]).

use fmi_cs::{EnumType, Log, Model, ModelError, ModelInfo, Parameters, Values, Var};

use crate::params::Params;
use crate::sampled::Controller;
use crate::variables::VARIABLES;

impl Model for Controller {
    const INFO: ModelInfo = ModelInfo {
        model_name: "QuadrotorController",
        model_identifier: "QuadrotorController",
        description:
            "Command-filtered backstepping quadrotor controller with a disturbance observer and a \
                      high-gain observer (Mustafa 2025), sampled-data, with a cascaded PID baseline",
        author: "fmu-controller",
        version: env!("CARGO_PKG_VERSION"),
        enum_types: ENUM_TYPES,
        log_categories: &[],
        default_start_time: 0.0,
        default_stop_time: 120.0,
        default_step_size: 1e-3,
        documentation_html: DOCUMENTATION_HTML,
    };
    const VARIABLES: &'static [Var] = VARIABLES;

    fn guid_cell() -> &'static fmi_cs::xml::GuidCells {
        fmi_cs::guid_cell!()
    }

    fn new() -> Self {
        Controller::uninitialized()
    }

    fn initialize(&mut self, v: &mut Values, t0: f64, log: &mut Log) -> Result<(), ModelError> {
        *self = Self::new();
        let p = Params::read(v)?;
        p.check_limits()?;
        self.start(p, v, t0, log)
    }

    fn do_step(&mut self, v: &mut Values, t: f64, h: f64, log: &mut Log) -> Result<(), ModelError> {
        self.step(v, t, h, log)
    }
}

/// The enumeration types: `ControlLaw` (index 0) and `Reference` (index 1).
pub const ENUM_TYPES: &[EnumType] = &[
    EnumType {
        name: "ControlLaw",
        description: "Which control law runs",
        items: &[
            (
                "backstepping",
                1,
                "Command-filtered backstepping with DO and HGO (the paper)",
            ),
            ("pid", 2, "Cascaded PID baseline"),
        ],
    },
    EnumType {
        name: "Reference",
        description: "Which reference the controller follows",
        items: &[
            (
                "paper_helix",
                1,
                "x = 3 - 3 cos(t/15), y = 2 + 3 sin(t/15), z = 1 + t/10, psi = psi_helix",
            ),
            ("external", 2, "The inputs x_ref, y_ref, z_ref, psi_ref"),
            ("hover", 3, "Hold (hover_x, hover_y, hover_z, psi_helix)"),
        ],
    },
];

/// `documentation/index.html` fragment: the equations as implemented.
pub const DOCUMENTATION_HTML: &str = include_str!("documentation.html");
