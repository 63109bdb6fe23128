//! The list of the workspace's FMUs and their generated files (used by the `fmu-tool`
//! binary and by the drift test).

use std::path::{Path, PathBuf};

use fmi2_cs::Model;

/// One FMU of the workspace: identifier, XML and documentation generators.
pub struct Fmu {
    pub id: &'static str,
    pub xml: fn() -> String,
    pub html: fn() -> String,
}

fn fmu<M: Model>() -> Fmu {
    Fmu {
        id: M::INFO.model_identifier,
        xml: fmi2_cs::xml::model_description::<M>,
        html: fmi2_cs::html::documentation::<M>,
    }
}

/// Every FMU of the workspace.
pub fn fmus() -> Vec<Fmu> {
    vec![
        fmu::<fmu_plant::Plant>(),
        fmu::<fmu_controller::Controller>(),
    ]
}

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("workspace root")
        .to_path_buf()
}

/// Where the checked-in modelDescription of `id` lives.
pub fn xml_path(id: &str) -> PathBuf {
    root().join("modelDescription").join(format!("{id}.xml"))
}
