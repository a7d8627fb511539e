"""The FMI 3.0 FMU follows the standard's state machine (fmi3_state_table.py, written from the
standard's text): every function of the C API, called with valid, harmless arguments on a fresh
instance brought into each state the FMU can be in, is refused with fmi3Error and a log message
containing "illegal call sequence" where the table forbids it, and never gets that message where
the table allows it (an allowed call may still fail for a documented reason: no clocks, no
structural parameters, no event mode in Co-Simulation).

Intermediate Update Mode is entered by the FMU itself, calling the intermediate-update callback
during fmi3DoStep of an instance that registered intermediate variables (its six inputs): there the
calls are made from inside the callback.

States out of reach: the FMU has no structural parameters, so Configuration Mode and
Reconfiguration Mode are never entered (fmi3EnterConfigurationMode fails); it refuses
eventModeUsed = fmi3True, so a Co-Simulation instance has no Event Mode (the brief of issue #15).
test_states_out_of_reach checks both, and the table's rows for them are not exercised.

The binding is plain ctypes on the shared library (no FMPy in between): FMI 3.0's logMessage has
fixed arguments, so a ctypes callback receives them as they are.
"""

import itertools
import os
from ctypes import (
    CDLL, CFUNCTYPE, POINTER, byref, c_bool, c_char_p, c_double, c_float, c_int, c_int8, c_int16, c_int32,
    c_int64, c_size_t, c_uint8, c_uint16, c_uint32, c_uint64, c_void_p,
)

import pytest

import fmi3_state_table as table
from fmi3_state_table import CS, ME

ILLEGAL = "illegal call sequence"
fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal = range(5)
STATUS_NAMES = ("fmi3OK", "fmi3Warning", "fmi3Discard", "fmi3Error", "fmi3Fatal")

Status = c_int
VR = c_uint32
PVR = POINTER(VR)
Size = c_size_t
PSize = POINTER(Size)
PBool = POINTER(c_bool)
PF64 = POINTER(c_double)
PU64 = POINTER(c_uint64)
LogMessage = CFUNCTYPE(None, c_void_p, Status, c_char_p, c_char_p)
IntermediateUpdate = CFUNCTYPE(None, c_void_p, c_double, c_bool, c_bool, c_bool, c_bool, PBool, PF64)
ClockUpdate = CFUNCTYPE(None, c_void_p)
Lock = CFUNCTYPE(None)

_VALUE_TYPES = {"Float32": c_float, "Float64": c_double, "Int8": c_int8, "UInt8": c_uint8, "Int16": c_int16,
                "UInt16": c_uint16, "Int32": c_int32, "UInt32": c_uint32, "Int64": c_int64, "UInt64": c_uint64,
                "Boolean": c_bool, "String": c_char_p}

# fmi3FunctionTypes.h (v3.0.2): (result type, argument types) of every function.
SIGNATURES = {
    "fmi3GetVersion": (c_char_p, []),
    "fmi3SetDebugLogging": (Status, [c_void_p, c_bool, Size, POINTER(c_char_p)]),
    "fmi3InstantiateModelExchange": (c_void_p, [c_char_p, c_char_p, c_char_p, c_bool, c_bool, c_void_p, LogMessage]),
    "fmi3InstantiateCoSimulation": (c_void_p, [c_char_p, c_char_p, c_char_p, c_bool, c_bool, c_bool, c_bool, PVR,
                                               Size, c_void_p, LogMessage, IntermediateUpdate]),
    "fmi3InstantiateScheduledExecution": (c_void_p, [c_char_p, c_char_p, c_char_p, c_bool, c_bool, c_void_p,
                                                     LogMessage, ClockUpdate, Lock, Lock]),
    "fmi3FreeInstance": (None, [c_void_p]),
    "fmi3EnterInitializationMode": (Status, [c_void_p, c_bool, c_double, c_double, c_bool, c_double]),
    **{name: (Status, [c_void_p]) for name in (
        "fmi3ExitInitializationMode", "fmi3EnterEventMode", "fmi3Terminate", "fmi3Reset",
        "fmi3EnterConfigurationMode", "fmi3ExitConfigurationMode", "fmi3EvaluateDiscreteStates",
        "fmi3EnterContinuousTimeMode", "fmi3EnterStepMode")},
    **{f"fmi3Get{t}": (Status, [c_void_p, PVR, Size, POINTER(c), Size]) for t, c in _VALUE_TYPES.items()},
    **{f"fmi3Set{t}": (Status, [c_void_p, PVR, Size, POINTER(c), Size]) for t, c in _VALUE_TYPES.items()},
    "fmi3GetBinary": (Status, [c_void_p, PVR, Size, PSize, POINTER(c_void_p), Size]),
    "fmi3SetBinary": (Status, [c_void_p, PVR, Size, PSize, POINTER(c_void_p), Size]),
    "fmi3GetClock": (Status, [c_void_p, PVR, Size, PBool]),
    "fmi3SetClock": (Status, [c_void_p, PVR, Size, PBool]),
    "fmi3GetNumberOfVariableDependencies": (Status, [c_void_p, VR, PSize]),
    "fmi3GetVariableDependencies": (Status, [c_void_p, VR, PSize, PVR, PSize, POINTER(c_int), Size]),
    "fmi3GetFMUState": (Status, [c_void_p, POINTER(c_void_p)]),
    "fmi3SetFMUState": (Status, [c_void_p, c_void_p]),
    "fmi3FreeFMUState": (Status, [c_void_p, POINTER(c_void_p)]),
    "fmi3SerializedFMUStateSize": (Status, [c_void_p, c_void_p, PSize]),
    "fmi3SerializeFMUState": (Status, [c_void_p, c_void_p, POINTER(c_uint8), Size]),
    "fmi3DeserializeFMUState": (Status, [c_void_p, POINTER(c_uint8), Size, POINTER(c_void_p)]),
    "fmi3GetDirectionalDerivative": (Status, [c_void_p, PVR, Size, PVR, Size, PF64, Size, PF64, Size]),
    "fmi3GetAdjointDerivative": (Status, [c_void_p, PVR, Size, PVR, Size, PF64, Size, PF64, Size]),
    "fmi3GetIntervalDecimal": (Status, [c_void_p, PVR, Size, PF64, POINTER(c_int)]),
    "fmi3GetIntervalFraction": (Status, [c_void_p, PVR, Size, PU64, PU64, POINTER(c_int)]),
    "fmi3GetShiftDecimal": (Status, [c_void_p, PVR, Size, PF64]),
    "fmi3GetShiftFraction": (Status, [c_void_p, PVR, Size, PU64, PU64]),
    "fmi3SetIntervalDecimal": (Status, [c_void_p, PVR, Size, PF64]),
    "fmi3SetIntervalFraction": (Status, [c_void_p, PVR, Size, PU64, PU64]),
    "fmi3SetShiftDecimal": (Status, [c_void_p, PVR, Size, PF64]),
    "fmi3SetShiftFraction": (Status, [c_void_p, PVR, Size, PU64, PU64]),
    "fmi3UpdateDiscreteStates": (Status, [c_void_p, PBool, PBool, PBool, PBool, PBool, PF64]),
    "fmi3CompletedIntegratorStep": (Status, [c_void_p, c_bool, PBool, PBool]),
    "fmi3SetTime": (Status, [c_void_p, c_double]),
    **{name: (Status, [c_void_p, PF64, Size]) for name in (
        "fmi3SetContinuousStates", "fmi3GetContinuousStateDerivatives", "fmi3GetEventIndicators",
        "fmi3GetContinuousStates", "fmi3GetNominalsOfContinuousStates")},
    "fmi3GetNumberOfEventIndicators": (Status, [c_void_p, PSize]),
    "fmi3GetNumberOfContinuousStates": (Status, [c_void_p, PSize]),
    "fmi3GetOutputDerivatives": (Status, [c_void_p, PVR, Size, POINTER(c_int32), PF64, Size]),
    "fmi3DoStep": (Status, [c_void_p, c_double, c_double, c_bool, PBool, PBool, PBool, PF64]),
    "fmi3ActivateModelPartition": (Status, [c_void_p, VR, c_double]),
}

_messages: dict[int, list] = {}
_environments = itertools.count(1)


def _log(environment, status, category, message):
    _messages.setdefault(environment or 0, []).append(
        (status, (category or b"").decode("utf-8", "replace"), (message or b"").decode("utf-8", "replace")))


LOG = LogMessage(_log)  # module global: it must outlive every instance


class Library:
    """The FMU's shared library with the signatures above, and what the calls need from its
    model description: the instantiation token, the resource path, value references by name."""

    def __init__(self, unzipdir, model_description):
        self.dll = CDLL(os.path.join(unzipdir, "binaries", "x86_64-linux", "HalfVehicleRoll.so"))
        for name, (result, arguments) in SIGNATURES.items():
            function = getattr(self.dll, name)
            function.restype, function.argtypes = result, arguments
        self.token = model_description.guid.encode()  # FMPy keeps instantiationToken as .guid
        resources = os.path.join(unzipdir, "resources")
        self.resources = (resources + os.sep).encode() if os.path.isdir(resources) else None
        self.vr = {v.name: v.valueReference for v in model_description.modelVariables}
        self.nx = model_description.numberOfContinuousStates
        self.nz = model_description.numberOfEventIndicators

    def __getattr__(self, name):
        return getattr(self.dll, name)

    def instantiate(self, interface, *, event_mode_used=False, token=None, intermediate_update=None,
                    intermediate_variables=()):
        """(instance handle or None, the list its messages go to)."""
        environment = next(_environments)
        log = _messages.setdefault(environment, [])
        name = f"{interface}-{environment}".encode()
        token = self.token if token is None else token
        if interface == ME:
            handle = self.dll.fmi3InstantiateModelExchange(name, token, self.resources, False, True, environment, LOG)
        else:
            handle = self.dll.fmi3InstantiateCoSimulation(
                name, token, self.resources, False, True, event_mode_used, False,
                (VR * len(intermediate_variables))(*intermediate_variables), len(intermediate_variables),
                environment, LOG, intermediate_update or IntermediateUpdate())
        return handle, log


def ok(status):
    return status in (fmi3OK, fmi3Warning)


class Instance:
    """A fresh instance driven into one state; `call(function)` makes a harmless call of it."""

    def __init__(self, library, interface, state, **instantiate):
        self.lib, self.interface = library, interface
        self.handle, self.messages = library.instantiate(interface, **instantiate)
        assert self.handle, f"fmi3Instantiate{interface} failed: {self.messages}"
        self.live = True
        for function in PATHS[interface][state]:
            status = self.call(function)
            assert ok(status), f"{function} on the way to {state} gave {STATUS_NAMES[status]}: {self.messages}"

    def free(self):
        if self.live:
            self.lib.fmi3FreeInstance(self.handle)
            self.live = False

    def logged_call(self, function):
        """call(function)'s status and the messages logged meanwhile."""
        logged_before = len(self.messages)
        status = self.call(function)
        return status, self.messages[logged_before:]

    def call(self, function):
        """The status of one call of `function` with valid arguments (an FMU state made first
        where one is needed), or fmi3OK for fmi3FreeInstance, which returns nothing."""
        lib, h = self.lib, self.handle
        vr = lib.vr
        if function in table.GETTERS or function in table.SETTERS:
            kind = function[len("fmi3Get"):]
            if function == "fmi3GetFloat64":  # an output, read for real
                return lib.fmi3GetFloat64(h, (VR * 1)(vr["zv"]), 1, (c_double * 1)(), 1)
            if function == "fmi3SetFloat64":  # a continuous input, settable wherever setting is allowed
                return lib.fmi3SetFloat64(h, (VR * 1)(vr["z0l"]), 1, (c_double * 1)(0.0), 1)
            if function == "fmi3GetBoolean":
                return lib.fmi3GetBoolean(h, (VR * 1)(vr["contact_l"]), 1, (c_bool * 1)(), 1)
            # The FMU has no variable of the other types: an empty call is the valid one.
            if kind == "Binary":
                return getattr(lib, function)(h, (VR * 1)(), 0, (Size * 1)(), (c_void_p * 1)(), 0)
            return getattr(lib, function)(h, (VR * 1)(), 0, (_VALUE_TYPES[kind] * 1)(), 0)
        if function in ("fmi3GetClock", "fmi3SetClock"):
            return getattr(lib, function)(h, (VR * 1)(), 0, (c_bool * 1)())
        if function in ("fmi3GetIntervalDecimal",):
            return lib.fmi3GetIntervalDecimal(h, (VR * 1)(), 0, (c_double * 1)(), (c_int * 1)())
        if function == "fmi3GetIntervalFraction":
            return lib.fmi3GetIntervalFraction(h, (VR * 1)(), 0, (c_uint64 * 1)(), (c_uint64 * 1)(), (c_int * 1)())
        if function in ("fmi3GetShiftDecimal", "fmi3SetIntervalDecimal", "fmi3SetShiftDecimal"):
            return getattr(lib, function)(h, (VR * 1)(), 0, (c_double * 1)())
        if function in ("fmi3GetShiftFraction", "fmi3SetIntervalFraction", "fmi3SetShiftFraction"):
            return getattr(lib, function)(h, (VR * 1)(), 0, (c_uint64 * 1)(), (c_uint64 * 1)())
        if function in table.FMU_STATE_FUNCTIONS:
            return self._fmu_state_call(function)
        if function in table.DERIVATIVES:  # a tyre force's share in the axle's acceleration
            return getattr(lib, function)(h, (VR * 1)(vr["za_ddot"]), 1, (VR * 1)(vr["z0l"]), 1,
                                          (c_double * 1)(1.0), 1, (c_double * 1)(), 1)
        flags = [c_bool() for _ in range(5)]
        number = Size()
        simple = {
            "fmi3SetDebugLogging": lambda: lib.fmi3SetDebugLogging(h, True, 0, None),
            "fmi3EnterInitializationMode": lambda: lib.fmi3EnterInitializationMode(h, False, 0.0, 0.0, False, 0.0),
            "fmi3GetNumberOfVariableDependencies": lambda: lib.fmi3GetNumberOfVariableDependencies(
                h, vr["zv_ddot"], byref(number)),
            "fmi3GetVariableDependencies": lambda: lib.fmi3GetVariableDependencies(
                h, vr["zv_ddot"], (Size * 1)(), (VR * 1)(), (Size * 1)(), (c_int * 1)(), 0),
            "fmi3UpdateDiscreteStates": lambda: lib.fmi3UpdateDiscreteStates(
                h, *map(byref, flags), byref(c_double())),
            "fmi3CompletedIntegratorStep": lambda: lib.fmi3CompletedIntegratorStep(
                h, True, byref(flags[0]), byref(flags[1])),
            "fmi3SetTime": lambda: lib.fmi3SetTime(h, 0.0),
            "fmi3GetNumberOfEventIndicators": lambda: lib.fmi3GetNumberOfEventIndicators(h, byref(number)),
            "fmi3GetNumberOfContinuousStates": lambda: lib.fmi3GetNumberOfContinuousStates(h, byref(number)),
            "fmi3GetOutputDerivatives": lambda: lib.fmi3GetOutputDerivatives(
                h, (VR * 1)(vr["zv"]), 1, (c_int32 * 1)(1), (c_double * 1)(), 1),
            "fmi3DoStep": lambda: lib.fmi3DoStep(h, 0.0, 1e-3, True, *map(byref, flags[:3]), byref(c_double())),
            "fmi3ActivateModelPartition": lambda: lib.fmi3ActivateModelPartition(h, 0, 0.0),
        }
        if function in simple:
            return simple[function]()
        if function in ("fmi3SetContinuousStates", "fmi3GetContinuousStates", "fmi3GetContinuousStateDerivatives",
                        "fmi3GetNominalsOfContinuousStates"):
            return getattr(lib, function)(h, (c_double * lib.nx)(), lib.nx)  # zeros: rest, where setting
        if function == "fmi3GetEventIndicators":
            return lib.fmi3GetEventIndicators(h, (c_double * lib.nz)(), lib.nz)
        if function == "fmi3FreeInstance":
            self.free()
            return fmi3OK
        return getattr(lib, function)(h)  # the functions of the instance alone

    def _fmu_state_call(self, function):
        """fmi3GetFMUState first where the function needs a state (and the bytes of one), and
        fmi3FreeFMUState after, unless that is the function called."""
        lib, h = self.lib, self.handle
        state = c_void_p()
        status = lib.fmi3GetFMUState(h, byref(state))
        if function == "fmi3GetFMUState" or not ok(status):
            if ok(status):
                lib.fmi3FreeFMUState(h, byref(state))
            return status
        try:
            if function == "fmi3SetFMUState":
                return lib.fmi3SetFMUState(h, state)
            if function == "fmi3FreeFMUState":
                return lib.fmi3FreeFMUState(h, byref(state))
            size = Size()
            status = lib.fmi3SerializedFMUStateSize(h, state, byref(size))
            if function == "fmi3SerializedFMUStateSize" or not ok(status):
                return status
            data = (c_uint8 * size.value)()
            status = lib.fmi3SerializeFMUState(h, state, data, size.value)
            if function == "fmi3SerializeFMUState" or not ok(status):
                return status
            copy = c_void_p()
            status = lib.fmi3DeserializeFMUState(h, data, size.value, byref(copy))
            if ok(status):
                lib.fmi3FreeFMUState(h, byref(copy))
            return status
        finally:
            if state:
                lib.fmi3FreeFMUState(h, byref(state))


class InIntermediateUpdate(Instance):
    """A Co-Simulation instance in Step Mode with its six intermediate inputs registered, whose
    logged_call makes the call from inside the intermediate-update callback of one fmi3DoStep, in
    Intermediate Update Mode (4.2.2). `flags`: the callback's intermediateVariableSetRequested and
    intermediateVariableGetAllowed."""

    def __init__(self, library):
        self.pending, self.result, self.flags = None, None, None
        self.callback = IntermediateUpdate(self._update)
        inputs = [library.vr[name] for name in INTERMEDIATE_INPUTS]
        super().__init__(library, CS, table.STEP_MODE, intermediate_update=self.callback,
                         intermediate_variables=inputs)

    def _update(self, environment, time, set_requested, get_allowed, finished, can_return_early, *early):
        if self.pending is not None:
            function, self.pending = self.pending, None
            self.flags = (set_requested, get_allowed)
            self.result = Instance.logged_call(self, function)

    def logged_call(self, function):
        self.pending, self.result = function, None
        status, messages = Instance.logged_call(self, "fmi3DoStep")
        assert self.result is not None, f"no intermediate update in fmi3DoStep ({STATUS_NAMES[status]}, {messages})"
        return self.result


INTERMEDIATE_INPUTS = ("z0l", "z0r", "dz0l", "dz0r", "Fa_l", "Fa_r")  # intermediateUpdate = "true"


def intermediate_verdict(function, verdict, set_requested, get_allowed):
    """4.2.2 lets Intermediate Update Mode get only intermediate variables (intermediateUpdate =
    "true" and registered: here the six inputs) when the callback says intermediateVariableGetAllowed,
    and set them when it says intermediateVariableSetRequested. The calls of `Instance.call` get zv
    and contact_l (not intermediate) and set z0l (intermediate); the empty calls of the other types
    can get or set nothing, so they may be taken either way."""
    if verdict != "allowed":
        return verdict
    if function in ("fmi3GetFloat64", "fmi3GetBoolean", "fmi3GetOutputDerivatives"):
        return "must refuse"
    if function in table.GETTERS:
        return "allowed" if get_allowed else "ambiguous"
    if function == "fmi3SetFloat64":
        return "allowed" if set_requested else "must refuse"
    return "ambiguous"  # the other setters


TERMINATED_BY_ERROR = "TerminatedByAnError"
# How a fresh instance gets into each state the FMU can be in: the calls after instantiation.
PATHS = {
    ME: {
        table.INSTANTIATED: [],
        table.INITIALIZATION_MODE: ["fmi3EnterInitializationMode"],
        table.EVENT_MODE: ["fmi3EnterInitializationMode", "fmi3ExitInitializationMode"],
        # At least one fmi3UpdateDiscreteStates per super-dense time instant (2.3.6).
        table.CONTINUOUS_TIME_MODE: ["fmi3EnterInitializationMode", "fmi3ExitInitializationMode",
                                     "fmi3UpdateDiscreteStates", "fmi3EnterContinuousTimeMode"],
        table.TERMINATED: ["fmi3EnterInitializationMode", "fmi3ExitInitializationMode", "fmi3Terminate"],
    },
    CS: {
        table.INSTANTIATED: [],
        table.INITIALIZATION_MODE: ["fmi3EnterInitializationMode"],
        table.STEP_MODE: ["fmi3EnterInitializationMode", "fmi3ExitInitializationMode"],
        table.TERMINATED: ["fmi3EnterInitializationMode", "fmi3ExitInitializationMode", "fmi3DoStep",
                           "fmi3Terminate"],
    },
}
# The call that fails on the way to TERMINATED_BY_ERROR: entering Initialization Mode again, from
# Event Mode (ME) or Step Mode (CS), where the table forbids it.
ERROR_FROM = {ME: table.EVENT_MODE, CS: table.STEP_MODE}


@pytest.fixture(scope="module")
def lib(fmi3_unzipdir, fmi3_model_description):
    return Library(fmi3_unzipdir, fmi3_model_description)


def fresh(lib, interface, state):
    """A new instance in `state` (TERMINATED_BY_ERROR: after a refused call)."""
    if state == table.INTERMEDIATE_UPDATE_MODE:
        return InIntermediateUpdate(lib)
    if state != TERMINATED_BY_ERROR:
        return Instance(lib, interface, state)
    instance = Instance(lib, interface, ERROR_FROM[interface])
    assert table.verdict("fmi3EnterInitializationMode", interface, ERROR_FROM[interface]) == "forbidden"
    status = instance.call("fmi3EnterInitializationMode")
    assert status == fmi3Error, f"fmi3EnterInitializationMode in {ERROR_FROM[interface]}: {STATUS_NAMES[status]}"
    return instance


def judge(function, interface, verdict, status, messages):
    """What is wrong with one call's outcome, or None."""
    texts = [m for _, _, m in messages]
    illegal = [m for m in texts if ILLEGAL in m.lower()]
    if status not in range(5):
        return f"returned {status}, no fmi3Status"
    if status == fmi3Fatal:
        return f"fmi3Fatal: {texts}"
    if verdict == "forbidden":
        if status != fmi3Error or not illegal:
            return f"forbidden, expected fmi3Error and '{ILLEGAL}'; got {STATUS_NAMES[status]}, log {texts}"
    elif verdict == "allowed":
        if illegal:
            return f"allowed here, yet logged {illegal} ({STATUS_NAMES[status]})"
        if not ok(status) and not [m for s, _, m in messages if s == status]:
            return f"{STATUS_NAMES[status]} without a log message of that status: {texts}"
    elif verdict == "must refuse":  # whatever the message says
        if status != fmi3Error or not [m for s, _, m in messages if s == fmi3Error]:
            why = table.must_refuse(function, interface) or "see intermediate_verdict"
            return f"must fail with a message ({why}), got {STATUS_NAMES[status]}, log {texts}"
    return None


CASES = [(interface, state) for interface in (ME, CS) for state in [*PATHS[interface], TERMINATED_BY_ERROR]]
CASES.insert(CASES.index((CS, table.TERMINATED)), (CS, table.INTERMEDIATE_UPDATE_MODE))


@pytest.mark.parametrize("interface, state", CASES, ids=[f"{i}-{s}" for i, s in CASES])
def test_every_function_in_every_reachable_state(lib, interface, state):
    """One fresh instance per function: a refused call moves the FMU to Terminated (2.3.1).
    fmi3FreeInstance is not called from inside the intermediate-update callback: it returns
    nothing to judge, and freeing the instance under its own fmi3DoStep would end the test."""
    rule_state = table.TERMINATED if state == TERMINATED_BY_ERROR else state
    wrong = []
    for function in table.INSTANCE_FUNCTIONS:
        if state == table.INTERMEDIATE_UPDATE_MODE and function == "fmi3FreeInstance":
            continue
        verdict = table.verdict(function, interface, rule_state)
        instance = fresh(lib, interface, state)
        try:
            status, messages = instance.logged_call(function)
        finally:
            instance.free()
        if state == table.INTERMEDIATE_UPDATE_MODE:
            verdict = intermediate_verdict(function, verdict, *instance.flags)
        problem = judge(function, interface, verdict, status, messages)
        if problem:
            wrong.append(f"{function}: {problem}")
    assert not wrong, f"{interface} in {state}, against the FMI 3.0 state table:\n  " + "\n  ".join(wrong)


def test_no_get_right_after_a_set_in_step_mode(lib):
    """4.2.1: "Calling fmi3Get{VariableType} is not allowed after fmi3Set{VariableType} without
    calling fmi3DoStep in between." After the step, the get is allowed again."""
    instance = Instance(lib, CS, table.STEP_MODE)
    try:
        assert instance.call("fmi3GetFloat64") == fmi3OK
        assert instance.call("fmi3SetFloat64") == fmi3OK
        assert instance.call("fmi3DoStep") == fmi3OK
        assert instance.call("fmi3GetFloat64") == fmi3OK, instance.messages
        assert instance.call("fmi3SetFloat64") == fmi3OK
        logged_before = len(instance.messages)
        status = instance.call("fmi3GetFloat64")
        problem = judge("fmi3GetFloat64", CS, "forbidden", status, instance.messages[logged_before:])
        assert not problem, f"a get right after a set in Step Mode: {problem}"
    finally:
        instance.free()


def test_the_table_covers_each_function_it_names():
    """The table only names functions of the C API, and each state allows at least the ways out
    the standard's figures draw from it."""
    for interface in (ME, CS):
        for state in table.STATES[interface]:
            assert table.allowed_calls(interface, state) <= set(table.INSTANCE_FUNCTIONS), (interface, state)
    exits = {(ME, table.INSTANTIATED): "fmi3EnterInitializationMode",
             (ME, table.INITIALIZATION_MODE): "fmi3ExitInitializationMode",
             (ME, table.EVENT_MODE): "fmi3EnterContinuousTimeMode",
             (ME, table.CONTINUOUS_TIME_MODE): "fmi3EnterEventMode",
             (CS, table.STEP_MODE): "fmi3DoStep",
             (CS, table.EVENT_MODE): "fmi3EnterStepMode",
             (ME, table.TERMINATED): "fmi3Reset", (CS, table.TERMINATED): "fmi3FreeInstance",
             (CS, table.CONFIGURATION_MODE): "fmi3ExitConfigurationMode"}
    for (interface, state), function in exits.items():
        assert function in table.allowed_calls(interface, state), (interface, state, function)
    assert "fmi3SetFloat64" not in table.allowed_calls(ME, table.TERMINATED)
    assert "fmi3DoStep" not in table.allowed_calls(ME, table.CONTINUOUS_TIME_MODE)


def test_the_library_exports_every_function_of_the_api(lib):
    """2.5: "The FMU must implement all API functions declared in fmi3Functions.h, even if they are
    only needed for interface types or optional capabilities that the FMU does not support." (The
    Library above already looked each one up; this says so.)"""
    assert set(table.INSTANCE_FUNCTIONS) < set(SIGNATURES)
    assert all(hasattr(lib.dll, name) for name in SIGNATURES)


def test_get_version_is_allowed_always(lib):
    """2.2.4: allowed always, before any instance too, and "3.0" for this header version."""
    assert lib.fmi3GetVersion() == b"3.0"


def test_states_out_of_reach(lib, fmi3_model_description):
    """The states the FMU never enters, and why, as the standard lets an FMU keep them closed."""
    structural = [v.name for v in fmi3_model_description.modelVariables if v.causality == "structuralParameter"]
    assert not structural, "with structural parameters Configuration Mode would be reachable"
    # Configuration Mode and Reconfiguration Mode: entering them fails, and the instance is no
    # longer in Instantiated (2.3.1: it is Terminated), so fmi3EnterInitializationMode is refused.
    instance = Instance(lib, CS, table.INSTANTIATED)
    try:
        assert instance.call("fmi3EnterConfigurationMode") == fmi3Error
        assert [m for s, _, m in instance.messages if s == fmi3Error], "the refusal says why"
        assert instance.call("fmi3ExitConfigurationMode") == fmi3Error
    finally:
        instance.free()
    # Event Mode of Co-Simulation: the FMU refuses eventModeUsed = fmi3True (2.3.1 allows it only
    # with hasEventMode = true) and says so.
    assert fmi3_model_description.coSimulation.hasEventMode in (False, None)
    handle, log = lib.instantiate(CS, event_mode_used=True)
    assert not handle, "fmi3InstantiateCoSimulation with eventModeUsed = fmi3True must return NULL"
    assert [m for s, _, m in log if s == fmi3Error], f"NULL without a message: {log}"
    # Intermediate Update Mode only for an importer that registered intermediate variables: given
    # the callback alone, the FMU never calls it, over a second of steps.
    calls = []
    callback = IntermediateUpdate(lambda *args: calls.append(args[1]))
    handle, log = lib.instantiate(CS, intermediate_update=callback)
    assert handle, log
    try:
        assert ok(lib.fmi3EnterInitializationMode(handle, False, 0.0, 0.0, False, 0.0))
        assert ok(lib.fmi3ExitInitializationMode(handle))
        flags = [c_bool() for _ in range(3)]
        for n in range(1000):
            assert ok(lib.fmi3DoStep(handle, n * 1e-3, 1e-3, True, *map(byref, flags), byref(c_double()))), log
        assert not calls, f"the FMU entered Intermediate Update Mode at t = {calls[:3]}"
    finally:
        lib.fmi3FreeInstance(handle)
