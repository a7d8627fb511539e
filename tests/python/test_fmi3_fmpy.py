"""FMPy 0.3.32 imports the vehicle's FMI 3.0 FMU (issue #15):

(a) the study's three roads in Co-Simulation give every output of the FMI 2.0 FMU within 1e-12 of
    that output's peak (and the exact zero-order-hold reference, as test_roads checks FMI 2.0);
(b) Model Exchange through FMPy's CVode on the obstacle road gives the FMI 2.0 FMU's result to the
    solver's tolerance;
(c) fmpy.validation.validate_fmu (FMI 3.0 schema) finds no problem;
(d) FMU states: get/set, serialize/deserialize, and a state serialized in another process, all
    continue bit for bit;
(e) bad input is refused with fmi3Error (or a NULL instance) and a message, never a crash;
(f) the linear mode's arrays A, B, C, D, y0, omega_n, zeta are the independent reference's, at the
    default and at changed tunable parameters;
(g) fmi3GetOutputDerivatives (order 1) is the derivative outputs and the directional derivatives
    times the state derivative; fmi3GetAdjointDerivative is v^T J of the directional derivatives.
"""

import math
import subprocess
import sys
from ctypes import c_bool, c_double, c_uint32, c_void_p

import fmpy
import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Model, FMU3ScheduledExecution, FMU3Slave, fmi3Error, fmi3IntermediateUpdateCallback
from fmpy.validation import validate_fmu

import reference as ref
import tyre_reference as tr
from fmu_driver import held_inputs, input_signals, instances, reference_outputs
from test_bad_input import expect_error
from test_model_exchange import CVODE_RTOL, cvode_sets_the_inputs, simulate_me

H = 1e-3
PEAK_TOL = 1e-12  # FMI 3.0 against FMI 2.0: the same model behind both
ZOH_TOL = 1e-6    # as test_roads
OUTPUTS = tr.REAL_OUTPUT_NAMES + tr.BOOLEAN_OUTPUT_NAMES  # every output of the FMI 2.0 FMU
DERIVATIVE_OF = dict(zip(ref.STATE_NAMES, ("zv_dot", "theta_v_dot", "za_dot", "theta_a_dot",
                                           "zv_ddot", "theta_v_ddot", "za_ddot", "theta_a_ddot")))
# The arrays of the linear mode (the brief of issue #15): name -> shape.
ARRAYS = {"A": (8, 8), "B": (8, 6), "C": (25, 8), "D": (25, 6), "y0": (25,), "omega_n": (4,), "zeta": (4,)}
REAL_OUTPUTS = tr.REAL_OUTPUT_NAMES


class Fmi3:
    """One FMPy instance of the FMI 3.0 FMU (FMU3Slave, or FMU3Model with model_exchange=True),
    variables by name, its log collected as (status, category, message) like fmu_driver.Slave's, so
    test_bad_input.expect_error judges it too."""

    def __init__(self, unzipdir, model_description, *, model_exchange=False, token=None, messages=None,
                 **instantiate):
        """messages: a list to collect the log in (pass one to keep it when instantiation fails)."""
        self.vr = {v.name: v.valueReference for v in model_description.modelVariables}
        self.messages = [] if messages is None else messages
        kind, interface = (FMU3Model, model_description.modelExchange) if model_exchange else (
            FMU3Slave, model_description.coSimulation)
        self.fmu = kind(guid=model_description.guid if token is None else token, unzipDirectory=unzipdir,
                        modelIdentifier=interface.modelIdentifier,
                        instanceName="fmi3-model-exchange" if model_exchange else "fmi3-co-simulation")
        self.live = False
        try:
            self.fmu.instantiate(loggingOn=True, logMessage=self.log, **instantiate)
        except Exception:
            self.fmu.freeLibrary()
            raise
        self.live = True

    def log(self, environment, status, category, message):
        self.messages.append((int(status), (category or b"").decode(), (message or b"").decode()))

    def log_text(self):
        return "\n".join(f"  [{s}] {c}: {m}" for s, c, m in self.messages) or "  (nothing logged)"

    def errors(self):
        return [m for s, _, m in self.messages if s == fmi3Error]

    def initialize(self, start_values=None, inputs=None):
        """Parameters in Instantiated, inputs in Initialization Mode, then Step Mode (CS) or
        Continuous-Time Mode after the event iteration (ME)."""
        self.set(**(start_values or {}))
        self.fmu.enterInitializationMode(startTime=0.0)
        if inputs is not None:
            self.set(**dict(zip(ref.INPUT_NAMES, inputs)))
        self.fmu.exitInitializationMode()
        if isinstance(self.fmu, FMU3Model):
            while self.fmu.updateDiscreteStates()[0]:
                pass
            self.fmu.enterContinuousTimeMode()

    def set(self, **values):
        floats = {n: v for n, v in values.items() if not isinstance(v, bool)}
        if floats:
            self.fmu.setFloat64([self.vr[n] for n in floats], [float(v) for v in floats.values()])
        booleans = {n: v for n, v in values.items() if isinstance(v, bool)}
        if booleans:
            self.fmu.setBoolean([self.vr[n] for n in booleans], list(booleans.values()))

    def get(self, *names):
        return self.fmu.getFloat64([self.vr[n] for n in names])

    def array(self, name):
        return np.array(self.fmu.getFloat64([self.vr[name]], nValues=math.prod(ARRAYS[name]))).reshape(ARRAYS[name])

    def step(self, t, h):
        return self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def free(self):
        if self.live:
            self.live = False
            self.fmu.freeInstance()


def steps(instance, u_steps, first=0, names=REAL_OUTPUTS):
    """Steps first, first + 1, ... of H with u_steps[k] held over step first + k: the outputs after
    each step, (N, len(names)). Inputs are set only right before a step, as in Step Mode FMI 3.0
    forbids a get right after a set (4.2.1; fmu_driver.run_steps reads there)."""
    fmu = instance.fmu
    inputs, outputs = [instance.vr[n] for n in ref.INPUT_NAMES], [instance.vr[n] for n in names]
    rows = []
    for k, u in enumerate(np.asarray(u_steps, dtype=float)):
        fmu.setFloat64(inputs, list(u))
        fmu.doStep(currentCommunicationPoint=(first + k) * H, communicationStepSize=H)
        rows.append(fmu.getFloat64(outputs))
    return np.array(rows)


@pytest.fixture
def make_fmi3(fmi3_unzipdir, fmi3_model_description):
    yield from instances(Fmi3, fmi3_unzipdir, fmi3_model_description)


def simulate_cs(path, road, outputs):
    """fmpy.simulate_fmu in Co-Simulation on the road sampled every H, as test_roads runs it."""
    t = np.arange(int(round(road.stop_time / H)) + 1) * H
    result = fmpy.simulate_fmu(path, start_time=0.0, stop_time=road.stop_time, output_interval=H,
                               input=input_signals(t, road.inputs(t).T), output=list(outputs))
    assert len(result) == len(t)
    return t, {name: result[name].astype(float) for name in outputs}


# -------------------------------------------------------------------------------------------------
# (a), (b), (c)
# -------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("road_name", list(ref.STUDY_ROADS))
def test_the_study_roads_in_co_simulation_are_the_fmi2_fmus(fmi3_fmu_path, fmu_path, road_name):
    road = ref.STUDY_ROADS[road_name]
    t, fmi3 = simulate_cs(fmi3_fmu_path, road, OUTPUTS)
    _, fmi2 = simulate_cs(fmu_path, road, OUTPUTS)
    ref.assert_signals_close(fmi3, fmi2, OUTPUTS, PEAK_TOL, f"{road_name}: FMI 3.0 vs FMI 2.0 Co-Simulation")
    u_steps = road.inputs(t[:-1]).T
    zoh = reference_outputs(ref.zoh_simulate(np.zeros(8), u_steps, H, ref.params()), held_inputs(u_steps),
                            ref.params())
    ref.assert_signals_close(fmi3, zoh, ref.OUTPUT_NAMES, ZOH_TOL, f"{road_name}: FMI 3.0 vs exact ZOH solution")


def test_model_exchange_through_cvode_is_the_fmi2_fmus(fmi3_fmu_path, fmu_path):
    """The obstacle road's table, CVode at rtol CVODE_RTOL with its right-hand side setting the
    table's inputs (test_model_exchange explains why): FMI 3.0 against FMI 2.0 to that rtol of each
    output's peak, and against the continuous road's solution to test_model_exchange's 1e-6."""
    road = ref.STUDY_ROADS["obstacle"]
    with cvode_sets_the_inputs():
        t, fmi3 = simulate_me(fmi3_fmu_path, road, road.stop_time)
        _, fmi2 = simulate_me(fmu_path, road, road.stop_time)
    ref.assert_signals_close(fmi3, fmi2, ref.OUTPUT_NAMES, CVODE_RTOL, "ME CVode: FMI 3.0 vs FMI 2.0")
    expected = ref.outputs(ref.study_road_continuous("obstacle", H).T, road.inputs(t), ref.params())
    ref.assert_signals_close(fmi3, expected, ref.OUTPUT_NAMES, 1e-6, "ME CVode: FMI 3.0 vs continuous_simulate")


def test_fmpy_validates_the_fmi3_package(fmi3_fmu_path):
    assert read_model_description(fmi3_fmu_path, validate=False).fmiVersion.startswith("3.0")
    assert validate_fmu(fmi3_fmu_path) == []


# -------------------------------------------------------------------------------------------------
# (d) FMU states
# -------------------------------------------------------------------------------------------------

BUMP = ref.STUDY_ROADS["double_bump"]
SAVE_AT = 1100           # steps: t = 1.1 s, on the first bump
CONTINUE = 300           # steps after it


def bump_inputs(first, count):
    return BUMP.inputs((first + np.arange(count)) * H).T


def continuation(instance, first=SAVE_AT, count=CONTINUE):
    """The outputs' bits over `count` steps of the double bump from step `first`."""
    return steps(instance, bump_inputs(first, count), first).view(np.uint64)


def run_to_save_point(instance):
    instance.initialize()
    steps(instance, bump_inputs(0, SAVE_AT))


def test_fmu_state_get_set_and_serialize_round_trip(make_fmi3):
    a = make_fmi3()
    run_to_save_point(a)
    state = a.fmu.getFMUState()
    first = continuation(a)
    a.fmu.setFMUState(state)
    assert np.array_equal(continuation(a), first), "fmi3SetFMUState did not restore the run"
    data = a.fmu.serializeFMUState(state)
    a.fmu.freeFMUState(state)
    # A new instance, in Instantiated with another stiffness: the state brings the whole instance.
    b = make_fmi3()
    b.set(k=80000.0)
    copy = b.fmu.deserializeFMUState(data)
    b.fmu.setFMUState(copy)
    b.fmu.freeFMUState(copy)
    assert np.array_equal(continuation(b), first), "the deserialized state continues differently"
    assert b.get("k") == [ref.DEFAULT_PARAMS["k"]]
    assert not a.errors() and not b.errors(), a.log_text() + b.log_text()


def serialize_in_this_process(state_file, continuation_file):
    """The other process's half of the test below: run, serialize, write, continue."""
    unzipdir = str(fmpy.extract(sys.argv[2]))
    instance = Fmi3(unzipdir, read_model_description(unzipdir))
    run_to_save_point(instance)
    state = instance.fmu.getFMUState()
    with open(state_file, "wb") as f:
        f.write(instance.fmu.serializeFMUState(state))
    np.save(continuation_file, continuation(instance))
    instance.free()


def test_a_state_serialized_in_another_process_continues_bit_for_bit(make_fmi3, fmi3_fmu_path, tmp_path):
    state_file, continuation_file = tmp_path / "state.bin", tmp_path / "continuation.npy"
    subprocess.run([sys.executable, __file__, "serialize", fmi3_fmu_path, state_file, continuation_file],
                   check=True, timeout=120)
    there = np.load(continuation_file)
    here = make_fmi3()
    state = here.fmu.deserializeFMUState(state_file.read_bytes())
    here.fmu.setFMUState(state)
    here.fmu.freeFMUState(state)
    assert np.array_equal(continuation(here), there)


# -------------------------------------------------------------------------------------------------
# (e) bad input
# -------------------------------------------------------------------------------------------------

def running(make_fmi3):
    instance = make_fmi3()
    instance.initialize()
    steps(instance, np.tile([0.02, -0.01, 0.1, 0.0, 300.0, -200.0], (50, 1)))
    return instance


@pytest.mark.parametrize("name", ["k", "z0l", "m_v"])
def test_a_nan_is_refused(make_fmi3, name):
    instance = running(make_fmi3)
    expect_error(instance, lambda: instance.set(**{name: math.nan}), name)


@pytest.mark.parametrize("call", ["get", "set"])
def test_an_unknown_value_reference_is_refused(make_fmi3, call):
    instance = running(make_fmi3)
    fmu = instance.fmu
    expect_error(instance, (lambda: fmu.getFloat64([999])) if call == "get" else (lambda: fmu.setFloat64([999], [1.0])),
                 "999")


def test_setting_an_output_is_refused(make_fmi3):
    instance = running(make_fmi3)
    expect_error(instance, lambda: instance.set(zv=0.1), "zv")


def test_a_negative_step_is_refused(make_fmi3):
    instance = running(make_fmi3)
    expect_error(instance, lambda: instance.step(50 * H, -H), ("fmi3DoStep", "communicationStepSize", "step"))


def test_n_values_must_match_the_arrays_sizes(make_fmi3):
    """nValues is the sum of the variables' sizes (2.2.6: serialized, concatenated): for the scalar
    zv with the 64 of A, one value short or one too many is an error, 65 is right; for the input
    z0l alone, 0 or 2. A fresh instance each time: after an error the FMU is Terminated."""
    values = (c_double * 66)()
    for function, names, n in [("fmi3GetFloat64", ("zv", "A"), 64), ("fmi3GetFloat64", ("zv", "A"), 66),
                               ("fmi3SetFloat64", ("z0l",), 0), ("fmi3SetFloat64", ("z0l",), 2)]:
        instance = running(make_fmi3)
        fmu = instance.fmu
        vrs = (c_uint32 * len(names))(*(instance.vr[name] for name in names))
        with pytest.raises(FMICallException) as info:
            getattr(fmu, function)(fmu.component, vrs, len(names), values, n)
        assert info.value.status == fmi3Error and instance.errors(), f"{function} {names} nValues={n}\n" + \
            instance.log_text()
    instance = running(make_fmi3)
    vrs = (c_uint32 * 2)(instance.vr["zv"], instance.vr["A"])
    instance.fmu.fmi3GetFloat64(instance.fmu.component, vrs, 2, values, 65)
    assert values[0] == instance.get("zv")[0]
    assert np.array(values[1:65]).reshape(8, 8).tolist() == instance.array("A").tolist()


def test_a_wrong_or_null_instantiation_token_gives_no_instance(make_fmi3, fmi3_unzipdir, fmi3_model_description):
    log = []
    with pytest.raises(Exception, match="Failed to instantiate"):
        Fmi3(fmi3_unzipdir, fmi3_model_description, token="{00000000-0000-0000-0000-000000000000}", messages=log)
    assert [m for s, _, m in log if s == fmi3Error], f"NULL without a message: {log}"
    # NULL, through the C function itself (FMPy always passes its string).
    other = make_fmi3()
    other.messages.clear()
    lib = other.fmu
    handle = lib.fmi3InstantiateCoSimulation(b"null-token", None, None, False, True, False, False, None, 0,
                                             c_void_p(), lib.logMessage, fmi3IntermediateUpdateCallback())
    assert not handle and other.errors(), other.log_text()


def test_scheduled_execution_and_event_mode_give_no_instance(fmi3_unzipdir, fmi3_model_description):
    """The FMU offers neither (brief of issue #15): NULL, and a message saying so."""
    messages = []

    def log(environment, status, category, message):
        messages.append((status, message.decode()))

    md = fmi3_model_description
    se = FMU3ScheduledExecution(guid=md.guid, unzipDirectory=fmi3_unzipdir,
                                modelIdentifier=md.coSimulation.modelIdentifier, instanceName="se")
    with pytest.raises(Exception, match="Failed to instantiate"):
        se.instantiate(loggingOn=True, logMessage=log)
    assert [m for s, m in messages if s == fmi3Error], f"Scheduled Execution: NULL without a message {messages}"
    se.freeLibrary()
    messages.clear()
    cs = FMU3Slave(guid=md.guid, unzipDirectory=fmi3_unzipdir, modelIdentifier=md.coSimulation.modelIdentifier,
                   instanceName="event-mode")
    with pytest.raises(Exception, match="Failed to instantiate"):
        cs.instantiate(loggingOn=True, eventModeUsed=True, logMessage=log)
    assert [m for s, m in messages if s == fmi3Error], f"eventModeUsed: NULL without a message {messages}"
    cs.freeLibrary()


# -------------------------------------------------------------------------------------------------
# (f) the linear mode's arrays
# -------------------------------------------------------------------------------------------------

def signals(x, u, p):
    """The 25 signals of the brief's y, in its order, for a state and input (reference.py's
    outputs and tyre_reference's loads; no bump stop in the linear mode, so F_stop = 0)."""
    o = ref.outputs(x, u, p)
    fz_l, fz_r = tr.linear_loads(x, u, p)
    return np.array([*(o[n] for n in ref.STATE_NAMES), o["zv_ddot"], o["theta_v_ddot"], o["za_ddot"],
                     o["theta_a_ddot"], x[2] - u[0], x[2] - u[1], x[0] - x[2], o["spring_defl_l"],
                     o["spring_defl_r"], o["Fs_l"], o["Fs_r"], o["Ft_l"], o["Ft_r"], fz_l, fz_r, 0.0, 0.0])


def modes(a):
    """(omega_n, zeta) of the four modes, omega_n ascending, from numpy's eigenvalues of A: each a
    complex pair (the pairing the brief gives for real ones is not needed at these parameters,
    which the assertion makes sure of)."""
    lam = np.linalg.eigvals(a)
    upper = lam[lam.imag > 0]
    assert len(upper) == 4, f"not four oscillating modes: {lam}"
    omega = np.abs(upper)
    order = np.argsort(omega)
    return omega[order], (-upper.real / omega)[order]


def reference_arrays(p):
    a, b = ref.linearise(p)
    y0 = signals(np.zeros(8), np.zeros(6), p)
    c = np.column_stack([signals(e, np.zeros(6), p) - y0 for e in np.eye(8)])
    d = np.column_stack([signals(np.zeros(8), e, p) - y0 for e in np.eye(6)])
    omega_n, zeta = modes(a)
    return {"A": a, "B": b, "C": c, "D": d, "y0": y0, "omega_n": omega_n, "zeta": zeta}


def assert_arrays_are_the_references(instance, p, label):
    """Each entry within 1e-12 of its row's peak (the rows' units differ: m/s2 per m, N per m, ...;
    a vector's entry of its own size); an entry the reference has zero in a zero row, within 1e-12
    of the array's peak (the FMU's products may leave rounding where terms cancel)."""
    expected = reference_arrays(p)
    bad = []
    for name in ARRAYS:
        got, want = instance.array(name), expected[name]
        scale = np.abs(want).max(axis=-1, keepdims=True) if want.ndim == 2 else np.abs(want)
        scale = np.where(scale > 0, scale, np.abs(want).max())
        if not np.all(np.abs(got - want) <= 1e-12 * scale):
            bad.append(f"{name}: worst {np.max(np.abs(got - want) / scale):.2e} of scale\n"
                       f"got {got}\nexpected {want}")
    assert not bad, f"{label}:\n" + "\n".join(bad)


def test_the_arrays_are_declared_with_their_dimensions(fmi3_model_description):
    variables = {v.name: v for v in fmi3_model_description.modelVariables}
    for name, shape in ARRAYS.items():
        v = variables[name]
        assert (v.type, v.causality, v.variability, v.initial, v.shape) == (
            "Float64", "calculatedParameter", "tunable", "calculated", shape), name
    vrs = [v.valueReference for v in fmi3_model_description.modelVariables]
    assert len(vrs) == len(set(vrs)), "value references must be unique"


def test_the_arrays_follow_the_tunable_parameters(make_fmi3):
    p = tr.tyre_params()
    instance = make_fmi3()
    instance.initialize()
    assert_arrays_are_the_references(instance, p, "default parameters")
    # Changed before initialization, and while running (Step Mode: read after the next step, as
    # 4.2.1 forbids a get right after a set).
    changed = {"k": 80000.0, "c": 3000.0}
    before = make_fmi3()
    before.initialize(start_values=changed)
    assert_arrays_are_the_references(before, tr.tyre_params(**changed), "k, c set before initialization")
    instance.set(**changed)
    instance.step(0.0, H)
    assert_arrays_are_the_references(instance, tr.tyre_params(**changed), "k, c set in Step Mode")
    assert not np.allclose(reference_arrays(p)["omega_n"], reference_arrays(tr.tyre_params(**changed))["omega_n"])


# -------------------------------------------------------------------------------------------------
# (g) output derivatives and partial derivatives
# -------------------------------------------------------------------------------------------------

def continuous_outputs(model_description):
    return [v.name for v in model_description.modelVariables
            if v.causality == "output" and v.variability == "continuous" and v.type == "Float64"]


def jacobian(fmu, unknowns, knowns):
    """J (len(unknowns) x len(knowns)) column by column from unit seeds."""
    return np.column_stack([fmu.getDirectionalDerivative(unknowns, knowns, list(e)) for e in np.eye(len(knowns))])


def assert_adjoint_is_the_transposed_product(fmu, unknowns, knowns, j, label):
    v = np.random.default_rng(15).standard_normal(len(unknowns))
    got = np.array(fmu.getAdjointDerivative(unknowns, knowns, list(v), nSensitivity=len(knowns)))
    want = v @ j
    scale = np.abs(v) @ np.abs(j)
    assert np.all(np.abs(got - want) <= 1e-12 * np.maximum(scale, 1e-300)), f"{label}: {got} vs v^T J {want}"


def test_output_and_partial_derivatives(make_fmi3, fmi3_model_description):
    """On the double bump's first bump: Co-Simulation's fmi3GetOutputDerivatives against Model
    Exchange at the same state and input (the held input of the step just done, so du/dt = 0):
    the state derivatives for the state outputs, dy/dx . dx/dt from fmi3GetDirectionalDerivative
    with dx/dt as the seed for all. Then fmi3GetAdjointDerivative against v^T J in both. Not
    ISO 2631-1's outputs: they depend on the comfort states, not on the vehicle's set here
    (test_model_exchange_comfort.py and tests/model_exchange/comfort.rs check them)."""
    names = [n for n in continuous_outputs(fmi3_model_description) if n not in ref.COMFORT_OUTPUT_NAMES]
    n = SAVE_AT
    assert fmi3_model_description.coSimulation.maxOutputDerivativeOrder >= 1
    cs = make_fmi3()
    cs.initialize()
    steps(cs, bump_inputs(0, n))
    vr = cs.vr
    output_vrs = [vr[name] for name in names]
    derivatives = np.array(cs.fmu.getOutputDerivatives(output_vrs, [1] * len(names)))
    x = np.array(cs.get(*ref.STATE_NAMES))
    u = bump_inputs(n - 1, 1)[0]

    me = make_fmi3(model_exchange=True)
    me.initialize()
    me.fmu.setTime(n * H)
    nx = fmi3_model_description.numberOfContinuousStates  # the vehicle's eight, then comfort's at rest
    me.fmu.setContinuousStates((c_double * nx)(*x), nx)
    me.set(**dict(zip(ref.INPUT_NAMES, u)))
    xdot = (c_double * nx)()
    me.fmu.getContinuousStateDerivatives(xdot, nx)
    xdot = np.array(xdot)[:8]
    same = np.abs(np.array(me.get(*names)) - cs.get(*names)) <= 1e-12 * np.abs(cs.get(*names))
    assert same.all(), f"ME at CS's state and input has other outputs: {np.array(names)[~same]}"
    state_vrs = [vr[s] for s in ref.STATE_NAMES]
    dydx = jacobian(me.fmu, output_vrs, state_vrs)
    chain = dydx @ xdot
    scale = np.abs(dydx) @ np.abs(xdot)
    bad = [f"{name}: {got!r} vs dy/dx . dx/dt {want!r}" for name, got, want, s in zip(names, derivatives, chain, scale)
           if not abs(got - want) <= 1e-12 * s]
    for i, state in enumerate(ref.STATE_NAMES):
        got = derivatives[names.index(state)]
        if not abs(got - cs.get(DERIVATIVE_OF[state])[0]) <= 1e-12 * abs(got):
            bad.append(f"d{state}/dt = {got!r}, output {DERIVATIVE_OF[state]} = {cs.get(DERIVATIVE_OF[state])[0]!r}")
        if not abs(xdot[i] - cs.get(DERIVATIVE_OF[state])[0]) <= 1e-12 * abs(xdot[i]):
            bad.append(f"ME's d{state}/dt = {xdot[i]!r}, CS's {DERIVATIVE_OF[state]} output differs")
    assert not bad, "\n".join(bad)

    derivative_vrs = [vr[DERIVATIVE_OF[s]] for s in ref.STATE_NAMES]
    input_vrs = [vr[name] for name in ref.INPUT_NAMES]
    me_unknowns, me_knowns = output_vrs + derivative_vrs, state_vrs + input_vrs
    assert_adjoint_is_the_transposed_product(me.fmu, me_unknowns, me_knowns, jacobian(me.fmu, me_unknowns, me_knowns),
                                             "Model Exchange")
    assert_adjoint_is_the_transposed_product(cs.fmu, output_vrs, input_vrs, jacobian(cs.fmu, output_vrs, input_vrs),
                                             "Co-Simulation")


if __name__ == "__main__" and sys.argv[1] == "serialize":
    serialize_in_this_process(sys.argv[3], sys.argv[4])


def fmi2_state_at_the_save_point(make_slave, input_slopes=None, fail_first=False):
    """The FMI 2.0 interface's serialized state on the double bump at SAVE_AT, and its own
    continuation's bits; with `input_slopes`, set by fmi2SetRealInputDerivatives at the save point;
    with `fail_first`, taken in FMI 2.0's error state (after a refused NaN)."""
    slave = make_slave()
    slave.initialize()
    for n, u in enumerate(bump_inputs(0, SAVE_AT)):
        slave.set_inputs(u)
        slave.step(n * H, H)
    if input_slopes is not None:
        vrs = [slave.vr[n] for n in ref.INPUT_NAMES]
        slave.fmu.setRealInputDerivatives(vrs, [1] * len(vrs), list(input_slopes))
    if fail_first:
        with pytest.raises(FMICallException):
            slave.set(k=float("nan"))
    state = slave.fmu.getFMUstate()
    data = slave.fmu.serializeFMUstate(state)
    rows = []
    if not fail_first:
        outputs = [slave.vr[n] for n in REAL_OUTPUTS]
        for k, u in enumerate(bump_inputs(SAVE_AT, CONTINUE)):
            slave.set_inputs(u)
            slave.step((SAVE_AT + k) * H, H)
            rows.append(slave.fmu.getReal(outputs))
    return data, np.array(rows).view(np.uint64)


def restored(make_fmi3, data):
    b = make_fmi3()
    copy = b.fmu.deserializeFMUState(data)
    b.fmu.setFMUState(copy)
    b.fmu.freeFMUState(copy)
    return b


def test_a_state_of_the_fmi2_interface_continues_bit_for_bit_in_fmi3(make_slave, make_fmi3):
    data, fmi2_continuation = fmi2_state_at_the_save_point(make_slave)
    b = restored(make_fmi3, data)
    assert np.array_equal(continuation(b), fmi2_continuation), "FMI 3.0 continues FMI 2.0's state differently"
    assert not b.errors(), b.log_text()


def test_fmi2_input_slopes_do_not_come_across_to_fmi3(make_slave, make_fmi3):
    """FMI 3.0 has no call that sets or clears input slopes: a restored state holds its inputs."""
    plain, _ = fmi2_state_at_the_save_point(make_slave)
    sloped, _ = fmi2_state_at_the_save_point(make_slave, input_slopes=[0.5, -0.5, 1.0, -1.0, 100.0, -100.0])
    assert np.array_equal(continuation(restored(make_fmi3, sloped)), continuation(restored(make_fmi3, plain)))


def test_a_state_in_fmi2s_error_state_is_refused_by_fmi3(make_slave, make_fmi3):
    data, _ = fmi2_state_at_the_save_point(make_slave, fail_first=True)
    b = make_fmi3()
    copy = b.fmu.deserializeFMUState(data)
    with pytest.raises(FMICallException):
        b.fmu.setFMUState(copy)
    assert any("error state" in m and "FMI 3.0" in m for m in b.errors()), b.log_text()
