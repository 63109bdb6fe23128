//! The closed loop's connections, from the repository's `wiring.json` (its only source: the
//! constants below are generated from it by `build.rs`).

include!(concat!(env!("OUT_DIR"), "/wiring.rs"));

/// The wiring's value references in one plant and one controller.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ports {
    /// Plant outputs of [`PLANT_OUTPUTS`].
    pub plant_out: [u32; P2C],
    /// Controller inputs of [`CONTROLLER_INPUTS`].
    pub controller_in: [u32; P2C],
    /// Controller outputs of [`CONTROLLER_OUTPUTS`].
    pub controller_out: [u32; C2P],
    /// Plant inputs of [`PLANT_INPUTS`].
    pub plant_in: [u32; C2P],
    /// Controller inputs of [`REFERENCE_INPUTS`] (zeros when not resolved).
    pub reference_in: [u32; NREF],
}

impl Ports {
    /// Look every wired name up: `plant(name, is_output)` and `controller(name, is_output)`
    /// give the value reference of a Real variable of that causality or an error. The
    /// reference inputs are looked up only when `external`.
    pub fn resolve<E>(
        mut plant: impl FnMut(&str, bool) -> Result<u32, E>,
        mut controller: impl FnMut(&str, bool) -> Result<u32, E>,
        external: bool,
    ) -> Result<Ports, E> {
        let mut p = Ports {
            plant_out: [0; P2C],
            controller_in: [0; P2C],
            controller_out: [0; C2P],
            plant_in: [0; C2P],
            reference_in: [0; NREF],
        };
        for i in 0..P2C {
            p.plant_out[i] = plant(PLANT_OUTPUTS[i], true)?;
            p.controller_in[i] = controller(CONTROLLER_INPUTS[i], false)?;
        }
        for i in 0..C2P {
            p.controller_out[i] = controller(CONTROLLER_OUTPUTS[i], true)?;
            p.plant_in[i] = plant(PLANT_INPUTS[i], false)?;
        }
        if external {
            for (vr, name) in p.reference_in.iter_mut().zip(REFERENCE_INPUTS) {
                *vr = controller(name, false)?;
            }
        }
        Ok(p)
    }

    /// Whether `name` is an input of the plant that the loop drives every step.
    pub fn plant_drives(name: &str) -> bool {
        PLANT_INPUTS.contains(&name)
    }

    /// Whether `name` is an input of the controller that the loop drives (the wired inputs
    /// and the reference inputs).
    pub fn controller_drives(name: &str) -> bool {
        CONTROLLER_INPUTS.contains(&name) || REFERENCE_INPUTS.contains(&name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The constants are what wiring.json says (read here independently, as text).
    #[test]
    fn constants_match_the_file() {
        let text = include_str!("../../wiring.json");
        for (a, b) in PLANT_OUTPUTS.iter().zip(CONTROLLER_INPUTS) {
            assert!(text.contains(&format!("[\"{a}\", \"{b}\"]")), "{a} -> {b}");
        }
        for (a, b) in CONTROLLER_OUTPUTS.iter().zip(PLANT_INPUTS) {
            assert!(text.contains(&format!("[\"{a}\", \"{b}\"]")), "{a} -> {b}");
        }
        assert!(text.contains(&format!("\"plant\": \"{PLANT}\"")));
        assert!(text.contains(&format!("\"controller\": \"{CONTROLLER}\"")));
        // every name once on its side
        for list in [
            &PLANT_OUTPUTS[..],
            &CONTROLLER_INPUTS,
            &CONTROLLER_OUTPUTS,
            &PLANT_INPUTS,
        ] {
            for (i, n) in list.iter().enumerate() {
                assert!(!list[..i].contains(n), "{n} twice");
            }
        }
    }
}
