//! Shared code of the benchmarks: in-process drivers of the FMI 2.0 and FMI 3.0 C entry
//! points ([`abi::Fmu`], [`abi3::Fmu3`], calling the generic `fmi_cs::abi` / `fmi_cs::abi3`
//! functions exactly as the exported `fmi2*` / `fmi3*` symbols do, without `dlopen`), and the paper mission's closed loop at three levels:
//!
//! - [`mission::run_models`]: the two model crates' `Model` methods on their `Values`, no
//!   FMI layer at all (the floor of the floor);
//! - [`mission::run_instance`]: through `fmi_cs::Instance` (state machine, checks,
//!   rollback), no FFI: the shared loop `cosim::run`, as the controller's closed-loop tests
//!   fly it, without their figures;
//! - [`mission::run_abi`]: the same loop through the C entry points (pointer checks,
//!   `catch_unwind`), as a native master calls the FMUs.
//!
//! Every loop is the Gauss-Seidel loop of `docs/scenario-format.md` ("The loop") with the
//! paper mission's defaults (plant at rest on the ground at (0, 2, 0), default disturbances,
//! controller defaults, paper helix); the wiring is `cosim::wiring` (the repository's
//! `wiring.json`).

pub mod abi;
pub mod abi3;
pub mod mission;

/// The plant parameters of the paper mission (start at rest on the ground at (0, 2, 0)).
pub const PLANT_MISSION: [(&str, f64); 3] = [("x0", 0.0), ("y0", 2.0), ("z0", 0.0)];

/// Value references of `names` in model `M`'s table (panics on an unknown name).
pub fn vrs<M: fmi_cs::Model, const N: usize>(names: &[&str; N]) -> [u32; N] {
    std::array::from_fn(|i| {
        fmi_cs::find_var(M::VARIABLES, names[i])
            .unwrap_or_else(|| panic!("no variable {}", names[i]))
            .vr
    })
}

/// The wiring's value references in the two model crates' tables.
pub fn ports() -> cosim::Ports {
    cosim::ports_of::<fmu_plant::Plant, fmu_controller::Controller>()
        .unwrap_or_else(|e| panic!("wiring.json: {e}"))
}
