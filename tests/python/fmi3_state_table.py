"""Which FMI 3.0 function the standard allows in which state, for Model Exchange and Co-Simulation.

Written from the text of the FMI 3.0.2 standard (modelica/fmi-standard, tag v3.0.2), not from the
FMU's sources: section 2.3 "State Machine and Semantics" (docs/2_3_common_states.adoc), 3.2.1
"State: Continuous-Time Mode" (docs/3_2_model_exchange_api.adoc) and 4.2.1 "State: Step Mode" /
4.2.2 "State: Intermediate Update Mode" (docs/4_2_co-simulation_api.adoc). Each state's "Allowed
Function Calls" list is typed in below as the standard gives it; the functions of a super state
(FMU State Settable, Initialized) are allowed in each of its states. Anything not listed for a
state is not allowed there, and 2.2.3 says: "When detecting illegal arguments or a function call not
allowed in the current state according to the respective state machine, the FMU must return
fmi3Error." After an fmi3Error the FMU is in Terminated (2.3.1: "If any function called in super
state FMU State Settable returns fmi3Error, the FMU enters state Terminated").

Where the text is not plain, the choice is written next to it:
- fmi3Get{VariableType} in Instantiated: 3.0.2's table of that state gives it ("Get variable start
  values as defined in modelDescription.xml") though its list of allowed calls omits it; the
  standard's next revision adds it to the list. Allowed.
- fmi3GetNumberOfVariableDependencies, fmi3GetVariableDependencies: 3.0.2 puts them in no state's
  list; the next revision lists them in every state of FMU State Settable. Allowed there.
- fmi3SetIntervalDecimal/Fraction in Event Mode: section 2.2.8 (Clocks) allows it for tunable
  Clocks ("fmi3SetInterval in InitializationMode, EventMode and in ClockActivationMode").
- The functions of the Model Exchange chapter (fmi3GetContinuousStates, ...) in a Co-Simulation
  instance: Event Mode and Terminated say "Not allowed in Co-Simulation"; Initialization Mode
  says so for fmi3GetContinuousStateDerivatives and fmi3GetContinuousStates but not for
  fmi3GetEventIndicators, which is therefore AMBIGUOUS there (either outcome is accepted).
- Setters of non-floating-point types in Continuous-Time Mode: AMBIGUOUS (see below).
"""

ME, CS = "ModelExchange", "CoSimulation"

INSTANTIATED = "Instantiated"
CONFIGURATION_MODE = "ConfigurationMode"
INITIALIZATION_MODE = "InitializationMode"
EVENT_MODE = "EventMode"
CONTINUOUS_TIME_MODE = "ContinuousTimeMode"  # Model Exchange only
STEP_MODE = "StepMode"  # Co-Simulation only
INTERMEDIATE_UPDATE_MODE = "IntermediateUpdateMode"  # Co-Simulation only
RECONFIGURATION_MODE = "ReconfigurationMode"
TERMINATED = "Terminated"

STATES = {
    ME: (INSTANTIATED, CONFIGURATION_MODE, INITIALIZATION_MODE, EVENT_MODE, CONTINUOUS_TIME_MODE,
         RECONFIGURATION_MODE, TERMINATED),
    CS: (INSTANTIATED, CONFIGURATION_MODE, INITIALIZATION_MODE, EVENT_MODE, STEP_MODE,
         INTERMEDIATE_UPDATE_MODE, RECONFIGURATION_MODE, TERMINATED),
}

_TYPES = ("Float32", "Float64", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64",
          "Boolean", "String", "Binary")
GETTERS = tuple(f"fmi3Get{t}" for t in _TYPES)  # fmi3Get{VariableType}
SETTERS = tuple(f"fmi3Set{t}" for t in _TYPES)  # fmi3Set{VariableType}
FMU_STATE_FUNCTIONS = ("fmi3GetFMUState", "fmi3SetFMUState", "fmi3FreeFMUState", "fmi3SerializedFMUStateSize",
                       "fmi3SerializeFMUState", "fmi3DeserializeFMUState")
GET_INTERVAL = ("fmi3GetIntervalDecimal", "fmi3GetIntervalFraction")
GET_SHIFT = ("fmi3GetShiftDecimal", "fmi3GetShiftFraction")
SET_INTERVAL = ("fmi3SetIntervalDecimal", "fmi3SetIntervalFraction")
SET_SHIFT = ("fmi3SetShiftDecimal", "fmi3SetShiftFraction")
DEPENDENCIES = ("fmi3GetNumberOfVariableDependencies", "fmi3GetVariableDependencies")
DERIVATIVES = ("fmi3GetDirectionalDerivative", "fmi3GetAdjointDerivative")

# Every function of fmi3FunctionTypes.h that takes an instance, in the header's order (fmi3GetVersion
# takes none and is "allowed always", 2.2.4; the three fmi3Instantiate* create the instance).
INSTANCE_FUNCTIONS = (
    "fmi3SetDebugLogging", "fmi3FreeInstance", "fmi3EnterInitializationMode", "fmi3ExitInitializationMode",
    "fmi3EnterEventMode", "fmi3Terminate", "fmi3Reset", *GETTERS, "fmi3GetClock", *SETTERS, "fmi3SetClock",
    *DEPENDENCIES, *FMU_STATE_FUNCTIONS, *DERIVATIVES, "fmi3EnterConfigurationMode", "fmi3ExitConfigurationMode",
    *GET_INTERVAL, *GET_SHIFT, *SET_INTERVAL, *SET_SHIFT, "fmi3EvaluateDiscreteStates", "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode", "fmi3CompletedIntegratorStep", "fmi3SetTime", "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives", "fmi3GetEventIndicators", "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates", "fmi3GetNumberOfEventIndicators", "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode", "fmi3GetOutputDerivatives", "fmi3DoStep", "fmi3ActivateModelPartition",
)


def _only(interface, *functions):
    """Functions the standard allows in a state for one interface type only ("Model Exchange only",
    "Not allowed in Co-Simulation and Scheduled Execution", ...)."""
    return {interface: set(functions)}


# 2.3.1 Super State FMU State Settable: Instantiated, Initialization Mode, the states of
# Initialized, and Terminated (the figures put Configuration, Reconfiguration and Intermediate
# Update Mode outside it).
_SETTABLE = {"fmi3SetDebugLogging", "fmi3Reset", "fmi3FreeInstance", *FMU_STATE_FUNCTIONS, *DEPENDENCIES}
# 2.3.5 Super State Initialized (Event Mode, Continuous-Time Mode, Step Mode):
# fmi3GetNominalsOfContinuousStates is a Model Exchange function ("This function can only be called
# in Model Exchange", 2.3.3).
_INITIALIZED = {"fmi3Terminate"}
_INITIALIZED_ME = {"fmi3GetNominalsOfContinuousStates"}

# Each state's own list, per interface: {state: (calls of both, calls of ME only, calls of CS only)}.
_LISTS = {
    # 2.3.2
    INSTANTIATED: (
        {*SETTERS, *GETTERS, "fmi3EnterConfigurationMode", "fmi3EnterInitializationMode"},
        {"fmi3GetNumberOfContinuousStates", "fmi3GetNumberOfEventIndicators"},
        set(),
    ),
    # 2.3.7
    CONFIGURATION_MODE: ({*SETTERS, "fmi3ExitConfigurationMode"}, set(), set()),
    # 2.3.3
    INITIALIZATION_MODE: (
        {*SETTERS, *GETTERS, *DERIVATIVES, *GET_SHIFT, *GET_INTERVAL, *SET_SHIFT, *SET_INTERVAL,
         "fmi3ExitInitializationMode"},
        {"fmi3GetContinuousStateDerivatives", "fmi3GetContinuousStates", "fmi3GetNominalsOfContinuousStates",
         "fmi3GetEventIndicators"},
        set(),
    ),
    # 2.3.6 (and 2.2.8 for fmi3SetInterval*)
    EVENT_MODE: (
        {*SETTERS, *GETTERS, "fmi3SetClock", "fmi3GetClock", *GET_INTERVAL, *SET_INTERVAL, *DERIVATIVES,
         "fmi3EvaluateDiscreteStates", "fmi3UpdateDiscreteStates", "fmi3EnterConfigurationMode"},
        {"fmi3GetContinuousStates", "fmi3GetContinuousStateDerivatives", "fmi3GetEventIndicators",
         "fmi3GetNumberOfContinuousStates", "fmi3GetNumberOfEventIndicators", "fmi3EnterContinuousTimeMode"},
        {"fmi3EnterStepMode"},
    ),
    # 3.2.1
    CONTINUOUS_TIME_MODE: (
        set(),
        {"fmi3SetTime", *SETTERS, *GETTERS, "fmi3SetContinuousStates", "fmi3GetContinuousStates",
         "fmi3GetContinuousStateDerivatives", "fmi3GetEventIndicators", "fmi3CompletedIntegratorStep",
         "fmi3EnterEventMode", *DERIVATIVES},
        set(),
    ),
    # 4.2.1
    STEP_MODE: (
        set(),
        set(),
        {*SETTERS, *GETTERS, "fmi3GetOutputDerivatives", *DERIVATIVES, "fmi3DoStep", "fmi3EnterEventMode",
         "fmi3EnterConfigurationMode"},
    ),
    # 4.2.2
    INTERMEDIATE_UPDATE_MODE: (set(), set(), {*GETTERS, "fmi3GetOutputDerivatives", *SETTERS}),
    # 2.3.8
    RECONFIGURATION_MODE: ({"fmi3ExitConfigurationMode", *SETTERS}, set(), set()),
    # 2.3.9
    TERMINATED: (
        {*GETTERS, *DERIVATIVES},
        {"fmi3GetContinuousStateDerivatives", "fmi3GetContinuousStates", "fmi3GetNominalsOfContinuousStates",
         "fmi3GetEventIndicators"},
        {"fmi3GetOutputDerivatives"},
    ),
}

_SETTABLE_STATES = {INSTANTIATED, INITIALIZATION_MODE, EVENT_MODE, CONTINUOUS_TIME_MODE, STEP_MODE, TERMINATED}
_INITIALIZED_STATES = {EVENT_MODE, CONTINUOUS_TIME_MODE, STEP_MODE}


def allowed_calls(interface, state):
    """The set of functions the standard allows in `state` of an `interface` instance."""
    if state not in STATES[interface]:
        raise ValueError(f"{interface} has no state {state}")
    both, me_only, cs_only = _LISTS[state]
    calls = set(both) | (me_only if interface == ME else cs_only)
    if state in _SETTABLE_STATES:
        calls |= _SETTABLE
    if state in _INITIALIZED_STATES:
        calls |= _INITIALIZED | (_INITIALIZED_ME if interface == ME else set())
    return calls


# (interface, state, function): the text can be read either way (see the module docstring).
AMBIGUOUS = {
    (CS, INITIALIZATION_MODE, "fmi3GetEventIndicators"),
    # 3.2.1 allows fmi3Set{VariableType} in Continuous-Time Mode "only for variables with causality
    # = input and variability = continuous, and continuous-time states", which only floating point
    # variables can be: a setter of another type can set nothing there, so refusing it as out of
    # sequence (as the Reference FMUs do) is as right as accepting an empty call.
    *((ME, CONTINUOUS_TIME_MODE, f) for f in SETTERS if f not in ("fmi3SetFloat32", "fmi3SetFloat64")),
}

# Allowed by the state machine, but the standard also says the call must not be made (or must fail)
# for a reason this FMU has: (function, interface or None for both, reason).
MUST_REFUSE = {
    # 2.3.2, 2.3.6, 4.2.1: "must not be called if the FMU contains no structural parameters" (the
    # tests check that the FMU declares none).
    ("fmi3EnterConfigurationMode", None): "the FMU has no structural parameters",
    # 4.2.1: "This function must not be called, if fmi3InstantiateCoSimulation signaled
    # eventModeUsed = fmi3False" (the only way this FMU can be instantiated for Co-Simulation).
    ("fmi3EnterEventMode", CS): "the instance was made with eventModeUsed = fmi3False",
}


def must_refuse(function, interface):
    """Why an allowed call of `function` must still fail for this FMU, or None."""
    return MUST_REFUSE.get((function, interface)) or MUST_REFUSE.get((function, None))


def verdict(function, interface, state):
    """'forbidden', 'allowed', 'must refuse' or 'ambiguous' for a call in a state."""
    if (interface, state, function) in AMBIGUOUS:
        return "ambiguous"
    if function not in allowed_calls(interface, state):
        return "forbidden"
    return "must refuse" if must_refuse(function, interface) else "allowed"
