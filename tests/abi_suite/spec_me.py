"""The Model Exchange state machines of FMI 2.0 and FMI 3.0, written from the standards, not
from the code (fmi-cs/src/instance/exchange.rs is what is tested against them).

FMI 2.0 (FMI 2.0.x, section 3.2.3, the table "calling sequence of the C functions" for Model
Exchange; columns instantiated, initializationMode, eventMode, continuousTimeMode, terminated,
error):
- fmi2SetupExperiment, fmi2EnterInitializationMode: instantiated; fmi2ExitInitializationMode:
  initializationMode, to eventMode (3.2.3: "fmi2ExitInitializationMode ... the FMU
  enters Event Mode");
- fmi2EnterEventMode: eventMode and continuousTimeMode (the table has an x in both columns;
  FMI 3.0 removed the one in Event Mode); fmi2NewDiscreteStates, fmi2EnterContinuousTimeMode:
  eventMode; fmi2CompletedIntegratorStep, fmi2SetContinuousStates: continuousTimeMode;
  fmi2SetTime: eventMode and continuousTimeMode;
- fmi2GetEventIndicators, fmi2GetContinuousStates: initializationMode, eventMode,
  continuousTimeMode, terminated, error; fmi2GetDerivatives: eventMode, continuousTimeMode,
  terminated, error (not initializationMode); fmi2GetNominalsOfContinuousStates: instantiated,
  eventMode, continuousTimeMode, terminated, error (not initializationMode);
- fmi2Terminate: eventMode, continuousTimeMode; fmi2Reset, fmi2SetDebugLogging, fmi2FreeInstance
  and the FMU-state functions: every state; fmi2Get<Type>: initializationMode, eventMode,
  continuousTimeMode, terminated, error;
- fmi2Set<Type>, footnotes of the table: instantiated: variables with initial = exact or
  approx (the inputs and the parameters here); initializationMode: those with initial = exact
  and the inputs; eventMode: causality = input, or causality = parameter and variability =
  tunable; continuousTimeMode: causality = input and variability = continuous (a Real);
- the Co-Simulation functions (fmi2DoStep, fmi2CancelStep, fmi2Get*Status,
  fmi2SetRealInputDerivatives, fmi2GetRealOutputDerivatives) are not in the Model Exchange
  table: never allowed for a Model Exchange instance; fmi2GetDirectionalDerivative is declared
  unsupported for Model Exchange (<ModelExchange providesDirectionalDerivative="false">):
  never allowed either.
Errors (2.1.3): after fmi2Error "the simulation cannot be continued with this FMU instance"
(state error); this suite, as spec.py, takes every refused call (illegal state, illegal
argument) to answer fmi2Error and lead there.

The second reading, Modelica Reference-FMUs src/fmi2Functions.c (MASK_* tables), agrees for
every Model Exchange function and state above but one: its masks leave out state error (it has
none: its CALL macro puts an instance whose call returned fmi2Error into Terminated, FMI 3.0's
rule carried back to FMI 2.0), where the standard's table marks the getters, fmi2GetDerivatives, fmi2GetEventIndicators, fmi2GetContinuousStates,
fmi2GetNominalsOfContinuousStates, fmi2SetDebugLogging, the FMU-state functions, fmi2Reset and
fmi2FreeInstance as allowed in error. The standard's table is the one this file follows.

FMI 3.0 (section 3.2, state machine of Model Exchange; 2.3 common states; 2.2.4 status):
- fmi3EnterInitializationMode: Instantiated; fmi3ExitInitializationMode: to Event Mode
  (Model Exchange); fmi3EnterEventMode: only from Continuous-Time Mode (ME; Step Mode is
  Co-Simulation's); fmi3UpdateDiscreteStates and fmi3EnterContinuousTimeMode: Event Mode;
  fmi3CompletedIntegratorStep, fmi3SetContinuousStates: Continuous-Time Mode; fmi3SetTime:
  Event Mode and Continuous-Time Mode;
- fmi3GetContinuousStateDerivatives, fmi3GetEventIndicators, fmi3GetContinuousStates,
  fmi3GetNominalsOfContinuousStates: Initialization Mode, Event Mode, Continuous-Time Mode,
  Terminated; fmi3GetNumberOfContinuousStates / fmi3GetNumberOfEventIndicators: every state;
- fmi3Terminate: Event Mode, Continuous-Time Mode; getters and setters as FMI 2.0's (Event Mode:
  inputs and tunable parameters; Continuous-Time Mode: continuous inputs), never `time`;
- after fmi3Error the FMU is in Terminated (2.3.1: "If any function called in super state FMU
  State Settable returns fmi3Error, the FMU enters state Terminated"): called Error here, the
  name the FMUs use, with what Terminated allows;
- the Co-Simulation-only functions (fmi3EnterStepMode, fmi3DoStep, fmi3GetOutputDerivatives)
  and the unsupported optional ones (directional/adjoint derivatives: providesDirectional
  Derivatives = false for ME, clocks, configuration mode, dependencies): never allowed.
Reference-FMUs src/fmi3Functions.c agrees for every Model Exchange function (MASK_fmi3EnterEvent
Mode = ContinuousTimeMode | StepMode; the four getters InitializationMode | EventMode |
ContinuousTimeMode | Terminated; the numbers MASK_AnyState).
"""

from __future__ import annotations

INST, INIT, EVENT, CT, TERM, ERR = ("Instantiated", "InitializationMode", "EventMode",
                                    "ContinuousTimeMode", "Terminated", "Error")
STATES = [INST, INIT, EVENT, CT, TERM, ERR]
ALL = set(STATES)
OK, WARNING, DISCARD, ERROR = 0, 1, 2, 3

GETTERS = {INIT, EVENT, CT, TERM, ERR}

# fmi2Set*/fmi3Set* by variable kind ("input": a continuous Real input, the plant's only kind
# of input; "time": FMI 3.0's independent variable)
SET_KIND = {
    "input": {INST, INIT, EVENT, CT},
    "tunable": {INST, INIT, EVENT},
    "fixed": {INST, INIT},
    "fixed_int": {INST, INIT},
    "output": set(),
    "time": set(),
    "empty": {INST, INIT, EVENT, CT},   # nvr = 0: only the state rule applies
}

ME2 = {
    "fmi2EnterEventMode": {EVENT, CT},
    "fmi2NewDiscreteStates": {EVENT},
    "fmi2EnterContinuousTimeMode": {EVENT},
    "fmi2CompletedIntegratorStep": {CT},
    "fmi2SetTime": {EVENT, CT},
    "fmi2SetContinuousStates": {CT},
    "fmi2GetDerivatives": {EVENT, CT, TERM, ERR},
    "fmi2GetEventIndicators": {INIT, EVENT, CT, TERM, ERR},
    "fmi2GetContinuousStates": {INIT, EVENT, CT, TERM, ERR},
    "fmi2GetNominalsOfContinuousStates": {INST, EVENT, CT, TERM, ERR},
}
ME_FUNCTIONS2 = list(ME2)

ALLOWED2 = {
    **ME2,
    "fmi2SetDebugLogging": ALL,
    "fmi2FreeInstance": ALL,
    "fmi2SetupExperiment": {INST},
    "fmi2EnterInitializationMode": {INST},
    "fmi2ExitInitializationMode": {INIT},
    "fmi2Terminate": {EVENT, CT},
    "fmi2Reset": ALL,
    **{f"fmi2Get{t}": GETTERS for t in ("Real", "Integer", "Boolean", "String")},
    **{f: ALL for f in ("fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
                        "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate",
                        "fmi2DeSerializeFMUstate")},
    # not Model Exchange functions, or declared unsupported for it
    **{f: set() for f in ("fmi2GetDirectionalDerivative", "fmi2SetRealInputDerivatives",
                          "fmi2GetRealOutputDerivatives", "fmi2DoStep", "fmi2CancelStep",
                          "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus",
                          "fmi2GetBooleanStatus", "fmi2GetStringStatus")},
}

NEXT2 = {
    "fmi2EnterInitializationMode": INIT,
    "fmi2ExitInitializationMode": EVENT,
    "fmi2EnterEventMode": EVENT,
    "fmi2EnterContinuousTimeMode": CT,
    "fmi2Terminate": TERM,
    "fmi2Reset": INST,
}

ME3 = {
    "fmi3EnterEventMode": {CT},
    "fmi3UpdateDiscreteStates": {EVENT},
    "fmi3EnterContinuousTimeMode": {EVENT},
    "fmi3CompletedIntegratorStep": {CT},
    "fmi3SetTime": {EVENT, CT},
    "fmi3SetContinuousStates": {CT},
    "fmi3GetContinuousStateDerivatives": {INIT, EVENT, CT, TERM, ERR},
    "fmi3GetEventIndicators": {INIT, EVENT, CT, TERM, ERR},
    "fmi3GetContinuousStates": {INIT, EVENT, CT, TERM, ERR},
    "fmi3GetNominalsOfContinuousStates": {INIT, EVENT, CT, TERM, ERR},
    "fmi3GetNumberOfContinuousStates": ALL,
    "fmi3GetNumberOfEventIndicators": ALL,
}
ME_FUNCTIONS3 = list(ME3)

FMU_STATE3 = ["fmi3GetFMUState", "fmi3SetFMUState", "fmi3FreeFMUState",
              "fmi3SerializedFMUStateSize", "fmi3SerializeFMUState", "fmi3DeserializeFMUState"]
NEVER3 = ["fmi3EnterStepMode", "fmi3DoStep", "fmi3GetOutputDerivatives",
          "fmi3EvaluateDiscreteStates", "fmi3EnterConfigurationMode",
          "fmi3ExitConfigurationMode", "fmi3GetIntervalDecimal", "fmi3GetIntervalFraction",
          "fmi3GetShiftDecimal", "fmi3GetShiftFraction", "fmi3SetIntervalDecimal",
          "fmi3SetIntervalFraction", "fmi3SetShiftDecimal", "fmi3SetShiftFraction",
          "fmi3GetDirectionalDerivative", "fmi3GetAdjointDerivative",
          "fmi3GetNumberOfVariableDependencies", "fmi3GetVariableDependencies",
          "fmi3ActivateModelPartition"]
TYPED3 = ("Float64", "Int32", "Int64", "Boolean")
NO_VARIABLE_TYPES3 = ("Float32", "Int8", "UInt8", "Int16", "UInt16", "UInt32", "UInt64",
                      "String", "Binary", "Clock")

ALLOWED3 = {
    **ME3,
    "fmi3SetDebugLogging": ALL,
    "fmi3FreeInstance": ALL,
    "fmi3EnterInitializationMode": {INST},
    "fmi3ExitInitializationMode": {INIT},
    "fmi3Terminate": {EVENT, CT},
    "fmi3Reset": ALL,
    **{f: ALL for f in FMU_STATE3},
    **{f: set() for f in NEVER3},
    **{f"fmi3Get{t}": GETTERS for t in TYPED3 + NO_VARIABLE_TYPES3},
}

NEXT3 = {
    "fmi3EnterInitializationMode": INIT,
    "fmi3ExitInitializationMode": EVENT,
    "fmi3EnterEventMode": EVENT,
    "fmi3EnterContinuousTimeMode": CT,
    "fmi3Terminate": TERM,
    "fmi3Reset": INST,
}


def _is_setter(fn: str) -> bool:
    return fn[4:7] == "Set" and fn[7:] in ("Real", "Integer", "Boolean", "String") + TYPED3 \
        + NO_VARIABLE_TYPES3


# fmi2GetDirectionalDerivative of an FMU whose <ModelExchange> declares
# providesDirectionalDerivative = true: the table's row (initializationMode, eventMode,
# continuousTimeMode, terminated, error; as fmi2GetReal); FMI 3.0 fmi3GetDirectionalDerivative /
# fmi3GetAdjointDerivative with providesDirectionalDerivatives / providesAdjointDerivatives:
# Initialization Mode, Event Mode, Continuous-Time Mode, Terminated (2.3; Error is Terminated)
DIFFERENTIABLE = {INIT, EVENT, CT, TERM, ERR}
DIRECTIONAL = ("fmi2GetDirectionalDerivative", "fmi3GetDirectionalDerivative",
               "fmi3GetAdjointDerivative")


def allowed(version: str, fn: str, state: str, set_kind: str | None = None) -> bool:
    if fn in DIRECTIONAL and set_kind == "differentiable":
        return state in DIFFERENTIABLE
    if _is_setter(fn):
        kind = set_kind or "input"
        if fn[7:] in ("Integer", "Boolean", "String", "Int32", "Int64") and kind == "input":
            kind = "fixed_int"   # no discrete input in the plant: never reached
        if fn[7:] in NO_VARIABLE_TYPES3:
            kind = "empty"
        return state in SET_KIND[kind]
    table = ALLOWED2 if version == "2" else ALLOWED3
    return state in table[fn]


def expect(version: str, fn: str, state: str, set_kind: str | None = None) -> tuple[int, str]:
    """(status, next state) of a call with valid arguments; a refused call is Error and leads
    to state Error (FMI 2.0 2.1.3; FMI 3.0 2.3.1: Terminated)."""
    if not allowed(version, fn, state, set_kind):
        return ERROR, ERR
    nxt = (NEXT2 if version == "2" else NEXT3).get(fn, state)
    return OK, nxt
