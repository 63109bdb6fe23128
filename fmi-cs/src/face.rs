//! The FMI versions this layer speaks. One [`crate::Instance`] holds every rule; its face says
//! which standard's names its messages use and which entry points may address it (an FMI 2.0
//! component handed to `fmi3DoStep` is refused, and the other way round).

use serde::{Deserialize, Serialize};

/// An FMI version (a face of the layer).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Face {
    /// FMI 2.0 co-simulation (`fmi2*`, [`crate::abi`], [`crate::export_fmi2!`]).
    Fmi2,
    /// FMI 3.0 co-simulation (`fmi3*`, [`crate::abi3`], [`crate::export_fmi3!`]).
    Fmi3,
}

/// The standard's name of each function that [`crate::Instance`] reports on.
pub(crate) struct Names {
    pub instantiate: &'static str,
    pub free_instance: &'static str,
    pub set_debug_logging: &'static str,
    /// Where start time, stop time and tolerance are given.
    pub setup_experiment: &'static str,
    pub enter_initialization_mode: &'static str,
    pub exit_initialization_mode: &'static str,
    pub terminate: &'static str,
    pub reset: &'static str,
    pub get_real: &'static str,
    pub set_real: &'static str,
    pub get_integer: &'static str,
    pub set_integer: &'static str,
    pub get_enumeration: &'static str,
    pub set_enumeration: &'static str,
    pub get_boolean: &'static str,
    pub set_boolean: &'static str,
    pub get_string: &'static str,
    pub set_string: &'static str,
    pub do_step: &'static str,
    pub get_fmu_state: &'static str,
    pub get_output_derivatives: &'static str,
    pub get_directional_derivative: &'static str,
    pub set_fmu_state: &'static str,
    pub free_fmu_state: &'static str,
    pub serialized_fmu_state_size: &'static str,
    pub serialize_fmu_state: &'static str,
    pub deserialize_fmu_state: &'static str,
}

const FMI2: Names = Names {
    instantiate: "fmi2Instantiate",
    free_instance: "fmi2FreeInstance",
    set_debug_logging: "fmi2SetDebugLogging",
    setup_experiment: "fmi2SetupExperiment",
    enter_initialization_mode: "fmi2EnterInitializationMode",
    exit_initialization_mode: "fmi2ExitInitializationMode",
    terminate: "fmi2Terminate",
    reset: "fmi2Reset",
    get_real: "fmi2GetReal",
    set_real: "fmi2SetReal",
    get_integer: "fmi2GetInteger",
    set_integer: "fmi2SetInteger",
    get_enumeration: "fmi2GetInteger",
    set_enumeration: "fmi2SetInteger",
    get_boolean: "fmi2GetBoolean",
    set_boolean: "fmi2SetBoolean",
    get_string: "fmi2GetString",
    set_string: "fmi2SetString",
    do_step: "fmi2DoStep",
    get_fmu_state: "fmi2GetFMUstate",
    get_output_derivatives: "fmi2GetRealOutputDerivatives",
    get_directional_derivative: "fmi2GetDirectionalDerivative",
    set_fmu_state: "fmi2SetFMUstate",
    free_fmu_state: "fmi2FreeFMUstate",
    serialized_fmu_state_size: "fmi2SerializedFMUstateSize",
    serialize_fmu_state: "fmi2SerializeFMUstate",
    deserialize_fmu_state: "fmi2DeSerializeFMUstate",
};

const FMI3: Names = Names {
    instantiate: "fmi3InstantiateCoSimulation",
    free_instance: "fmi3FreeInstance",
    set_debug_logging: "fmi3SetDebugLogging",
    setup_experiment: "fmi3EnterInitializationMode",
    enter_initialization_mode: "fmi3EnterInitializationMode",
    exit_initialization_mode: "fmi3ExitInitializationMode",
    terminate: "fmi3Terminate",
    reset: "fmi3Reset",
    get_real: "fmi3GetFloat64",
    set_real: "fmi3SetFloat64",
    get_integer: "fmi3GetInt32",
    set_integer: "fmi3SetInt32",
    get_enumeration: "fmi3GetInt64",
    set_enumeration: "fmi3SetInt64",
    get_boolean: "fmi3GetBoolean",
    set_boolean: "fmi3SetBoolean",
    get_string: "fmi3GetString",
    set_string: "fmi3SetString",
    do_step: "fmi3DoStep",
    get_fmu_state: "fmi3GetFMUState",
    get_output_derivatives: "fmi3GetOutputDerivatives",
    get_directional_derivative: "fmi3GetDirectionalDerivative",
    set_fmu_state: "fmi3SetFMUState",
    free_fmu_state: "fmi3FreeFMUState",
    serialized_fmu_state_size: "fmi3SerializedFMUStateSize",
    serialize_fmu_state: "fmi3SerializeFMUState",
    deserialize_fmu_state: "fmi3DeserializeFMUState",
};

/// The standard's names of the Model Exchange functions (and of their array lengths).
pub(crate) struct MeNames {
    pub enter_event_mode: &'static str,
    pub new_discrete_states: &'static str,
    pub enter_continuous_time_mode: &'static str,
    pub completed_integrator_step: &'static str,
    pub set_time: &'static str,
    pub set_continuous_states: &'static str,
    pub get_derivatives: &'static str,
    pub get_event_indicators: &'static str,
    pub get_continuous_states: &'static str,
    pub get_nominals: &'static str,
    /// The name of the state-count argument.
    pub nx: &'static str,
    /// The name of the event-indicator-count argument.
    pub ni: &'static str,
}

const ME2: MeNames = MeNames {
    enter_event_mode: "fmi2EnterEventMode",
    new_discrete_states: "fmi2NewDiscreteStates",
    enter_continuous_time_mode: "fmi2EnterContinuousTimeMode",
    completed_integrator_step: "fmi2CompletedIntegratorStep",
    set_time: "fmi2SetTime",
    set_continuous_states: "fmi2SetContinuousStates",
    get_derivatives: "fmi2GetDerivatives",
    get_event_indicators: "fmi2GetEventIndicators",
    get_continuous_states: "fmi2GetContinuousStates",
    get_nominals: "fmi2GetNominalsOfContinuousStates",
    nx: "nx",
    ni: "ni",
};

const ME3: MeNames = MeNames {
    enter_event_mode: "fmi3EnterEventMode",
    new_discrete_states: "fmi3UpdateDiscreteStates",
    enter_continuous_time_mode: "fmi3EnterContinuousTimeMode",
    completed_integrator_step: "fmi3CompletedIntegratorStep",
    set_time: "fmi3SetTime",
    set_continuous_states: "fmi3SetContinuousStates",
    get_derivatives: "fmi3GetContinuousStateDerivatives",
    get_event_indicators: "fmi3GetEventIndicators",
    get_continuous_states: "fmi3GetContinuousStates",
    get_nominals: "fmi3GetNominalsOfContinuousStates",
    nx: "nContinuousStates",
    ni: "nEventIndicators",
};

impl Face {
    pub(crate) fn me_names(self) -> &'static MeNames {
        match self {
            Face::Fmi2 => &ME2,
            Face::Fmi3 => &ME3,
        }
    }

    pub(crate) fn names(self) -> &'static Names {
        match self {
            Face::Fmi2 => &FMI2,
            Face::Fmi3 => &FMI3,
        }
    }

    /// `"2.0"` or `"3.0"`.
    pub fn version(self) -> &'static str {
        match self {
            Face::Fmi2 => "2.0",
            Face::Fmi3 => "3.0",
        }
    }
}
