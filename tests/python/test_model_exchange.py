"""Model Exchange (issue #18): the vehicle FMU gives a third-party solver its eight states, their
derivatives and exact Jacobians, and that solver reproduces the independent reference. (The 27
comfort states after them are test_model_exchange_comfort.py's.)

- The interface: both <ModelExchange> and <CoSimulation> declared, FMPy's validator and `fmutool
  -check` content with them (and both catching a broken <Derivatives> list, so they did look), eight
  states in the order zv, theta_v, za, theta_a, then their rates, the ten ME functions exported, and
  the ModelStructure dependencies those of the equations, united over their modes (tyre lift-off,
  bump stops: tyre_reference.py), eight event indicators.
- The right-hand side: fmi2GetDerivatives and fmi2GetDirectionalDerivative against reference.rhs and
  the (A, B) read off the scalar equations, at non-default parameters.
- FMPy's CVode on the study's three roads (and the double bump with tyre damping, where the road's
  rates dz0l, dz0r count) within 1e-6 of each output's peak, all 23 outputs, of
  reference.continuous_simulate: the continuous road, no hold.
- FMPy's Euler converges at first order: halving the step halves the error, and the run is exactly
  explicit Euler on the reference's equations.
- The closed loop where Model Exchange matters: the skyhook law as algebraic feedback from the state
  outputs, evaluated at every derivative call of one scipy integration, is the reference's loop
  closed inside its ODE, while the 1 ms co-simulation loop of examples/skyhook.py differs by its
  sample-and-hold.

How FMPy 0.3.32 feeds inputs to a Model Exchange FMU matters for all of this: its ME loop sets the
inputs from the table only at communication points (output points and input events); the right-hand
side it gives CVode (fmpy.sundials.CVodeSolver.f) sets the time and the states, never the inputs. So
between two points the FMU keeps the inputs last set while CVode's own steps run on (up to
stop_time / 50): on a road table it misses the response by tens of percent, or, at a tighter
tolerance, gives up (test_pinned_fmpy_cvode_holds_the_inputs_between_communication_points). FMPy's
Euler is not affected: it takes one step per communication point, with the inputs set there. Two
ways around it are
tested here: `cvode_sets_the_inputs()` makes the right-hand side set the table's inputs at the
solver's time (the linear interpolation the table implies, what an ME master is meant to do), and,
with FMPy as it is, a step table with an input event at every step, where FMPy stops and starts
CVode afresh.
"""

from __future__ import annotations

import contextlib
import ctypes
import itertools
import os
import shutil
import subprocess
import sys
import time
import zipfile
from ctypes import POINTER, c_double

import fmpy
import fmpy.sundials
import numpy as np
import pytest
import scipy.integrate
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Model
from fmpy.validation import validate_fmu

import reference as ref
import tyre_reference as tr
from fmu_driver import input_signals

P = ref.params()
H = 1e-3            # the output grid every comparison is made on
TOL = 1e-6          # of each output's peak
TABLE_STEP = 1e-5   # the road table's spacing where the road moves (see road_table)
CVODE_RTOL = 1e-11  # see test_fmpy_cvode_on_the_study_roads
DERIVATIVE_NAMES = ("zv_dot", "theta_v_dot", "za_dot", "theta_a_dot",
                    "zv_ddot", "theta_v_ddot", "za_ddot", "theta_a_ddot")
ME_FUNCTIONS = """
fmi2EnterEventMode fmi2NewDiscreteStates fmi2EnterContinuousTimeMode fmi2CompletedIntegratorStep
fmi2SetTime fmi2SetContinuousStates fmi2GetDerivatives fmi2GetEventIndicators
fmi2GetContinuousStates fmi2GetNominalsOfContinuousStates
""".split()
# Every parameter away from its default, so no term can hide behind a default value (c_t = 0 would
# hide the tyre damping and with it dz0l, dz0r).
OTHER_PARAMS = {"m_v": 2400.0, "I_vx": 800.0, "m_a": 250.0, "I_ax": 50.0, "k": 80000.0, "c": 3000.0,
                "k_t": 180000.0, "c_t": 400.0, "d": 0.5, "b": 0.8}


# -------------------------------------------------------------------------------------------------
# Helpers
# -------------------------------------------------------------------------------------------------

@contextlib.contextmanager
def cvode_sets_the_inputs():
    """Within this context FMPy's CVode right-hand side sets the input table's values at the
    solver's time before it asks for the derivatives (FMPy 0.3.32 sets them only at communication
    points, see the module docstring). What FMPy calls on the FMU is otherwise unchanged."""
    original = fmpy.sundials.CVodeSolver.f

    def f(self, t, y, ydot, user_data):
        self.input.apply(t)
        return original(self, t, y, ydot, user_data)

    fmpy.sundials.CVodeSolver.f = f
    try:
        yield
    finally:
        fmpy.sundials.CVodeSolver.f = original


def moving_windows(road, start, stop):
    """The intervals where the road's heights change: each bump, or all of it for the sine."""
    if road.sine:
        return [(start, stop)]
    windows = sorted((ts, ts + dur) for ts, dur, _ in road.left + road.right)
    merged = []
    for a, b in windows:
        if merged and a <= merged[-1][1]:
            merged[-1] = (merged[-1][0], max(b, merged[-1][1]))
        else:
            merged.append((a, b))
    return [(max(a, start), min(b, stop)) for a, b in merged if b > start and a < stop]


def refined_times(road, start, stop, step, base):
    """The times `base`, the road's breakpoints within (start, stop) and points every `step` where
    the road moves (moving_windows), sorted, with no two closer than 1e-12 s (no accidental input
    events)."""
    points = [base, [b for b in road.breakpoints if start < b < stop]]
    for a, b in moving_windows(road, start, stop):
        n = int(np.ceil((b - a) / step - 1e-9))
        points.append(np.linspace(a, b, n + 1))
    t = np.unique(np.concatenate(points))
    return t[np.concatenate([[True], np.diff(t) > 1e-12])]


def road_table(road, start, stop, step=TABLE_STEP):
    """The road as FMPy's input table for a linear interpolation: points every `step` where the road
    moves (a bump's ends exactly among them, where its curvature jumps), every output point H (so the
    inputs at the samples are the road's own values) and nothing more where it is flat (linear
    interpolation of a constant is exact). The chord's error is step^2/8 of the road's curvature."""
    t = refined_times(road, start, stop, step, output_grid(start, stop))
    return input_signals(t, road.inputs(t).T)


def output_grid(start, stop):
    return start + np.arange(int(round((stop - start) / H)) + 1) * H


def assert_on_grid(result, t):
    assert len(result) == len(t) and np.allclose(result["time"], t, rtol=0, atol=1e-9), result["time"]


def errors(actual, expected, names):
    return {name: ref.peak_relative_error(actual[name], expected[name]) for name in names}


def worst(errs):
    name = max(errs, key=errs.get)
    return f"{errs[name]:.3e} ({name})"


class ModelExchange:
    """One FMU2Model instance in continuous-time mode, addressed by variable name."""

    def __init__(self, unzipdir, model_description, start_values=None):
        self.vr = {v.name: v.valueReference for v in model_description.modelVariables}
        self.fmu = FMU2Model(guid=model_description.guid, unzipDirectory=unzipdir,
                             modelIdentifier=model_description.modelExchange.modelIdentifier,
                             instanceName="model_exchange")
        self.fmu.instantiate()
        self.live = True
        try:
            self.fmu.setupExperiment(startTime=0.0)
            for name, value in (start_values or {}).items():
                self.fmu.setReal([self.vr[name]], [float(value)])
            self.fmu.enterInitializationMode()
            self.fmu.exitInitializationMode()
            while True:  # the event iteration FMI 2.0 asks for after initialization (this FMU has none)
                new_discrete_states_needed, terminate, *_ = self.fmu.newDiscreteStates()
                assert not terminate
                if not new_discrete_states_needed:
                    break
            self.fmu.enterContinuousTimeMode()
        except BaseException:
            self.fmu.freeInstance()
            self.live = False
            raise
        # The vehicle's eight states, then the comfort states (at rest unless set).
        self.nx = model_description.numberOfContinuousStates
        self.x = np.zeros(self.nx)
        self.dx = np.zeros(self.nx)
        self._px = self.x.ctypes.data_as(POINTER(c_double))
        self._pdx = self.dx.ctypes.data_as(POINTER(c_double))
        self.input_vrs = [self.vr[n] for n in ref.INPUT_NAMES]

    def set(self, t, x, u=None):
        """The vehicle's eight states `x` (or all nx)."""
        self.fmu.setTime(float(t))
        self.x[:len(x)] = x
        self.fmu.setContinuousStates(self._px, self.nx)
        if u is not None:
            self.fmu.setReal(self.input_vrs, [float(v) for v in u])

    def get(self, names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def states(self):
        """The vehicle's eight."""
        x = np.zeros(self.nx)
        self.fmu.getContinuousStates(x.ctypes.data_as(POINTER(c_double)), self.nx)
        return x[:8]

    def derivatives(self):
        """The vehicle's eight."""
        self.fmu.getDerivatives(self._pdx, self.nx)
        return self.dx[:8].copy()

    def nominals(self):
        nominal = np.zeros(self.nx)
        self.fmu.getNominalsOfContinuousStates(nominal.ctypes.data_as(POINTER(c_double)), self.nx)
        return nominal

    def free(self):
        if self.live:
            self.live = False
            try:
                self.fmu.terminate()
            finally:
                self.fmu.freeInstance()


@pytest.fixture
def make_model(unzipdir, model_description):
    made = []

    def make(**kwargs):
        made.append(ModelExchange(unzipdir, model_description, **kwargs))
        return made[-1]

    yield make
    for model in made:
        model.free()


# -------------------------------------------------------------------------------------------------
# The interface
# -------------------------------------------------------------------------------------------------

def test_both_interfaces_and_the_eight_states_in_order(model_description):
    md = model_description
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier == "HalfVehicleRoll"
    # The vehicle's eight, then ISO 2631-1's filters (8 + 8 + 6) and five integrals, locals.
    assert md.numberOfContinuousStates == 8 + 27
    # The switching functions of the tyres and the bump stops, four a side (docs/model.md, "Where the
    # mode changes"): F_lin, delta_t, delta + s_j, s_r - delta.
    assert md.numberOfEventIndicators == 8 == len(tr.SWITCH_KEYS)
    assert [d.variable.name for d in md.derivatives[:8]] == list(DERIVATIVE_NAMES)
    assert [d.variable.derivative.name for d in md.derivatives[:8]] == list(ref.STATE_NAMES)
    # The vehicle's states are outputs a master can read; the comfort states locals.
    assert all(d.variable.derivative.causality == "output" for d in md.derivatives[:8])
    assert all(d.variable.derivative.causality == "local" for d in md.derivatives[8:])


def test_the_library_exports_the_model_exchange_functions(unzipdir):
    """tests/python/test_exports.py checks the 34 Co-Simulation and common functions; an ME importer
    looks up these ten as well (44 in all)."""
    library = ctypes.CDLL(os.path.join(unzipdir, "binaries", "linux64", "HalfVehicleRoll.so"))
    assert len(ME_FUNCTIONS) == 10
    assert [name for name in ME_FUNCTIONS if not hasattr(library, name)] == []


def broken_copy(fmu_path, tmp_path):
    """The FMU with its first <Derivatives> entry pointing at zv (a state, no derivative attribute)
    instead of zv_dot: a mistake both validators must name."""
    with zipfile.ZipFile(fmu_path) as z:
        members = {name: z.read(name) for name in z.namelist()}
    xml = members["modelDescription.xml"].decode()
    good = '<Derivatives>\n      <Unknown index="8" dependencies="8"/>'
    assert xml.count(good) == 1, "the <Derivatives> list moved: update broken_copy"
    members["modelDescription.xml"] = xml.replace(good, '<Derivatives>\n      <Unknown index="7" dependencies="8"/>').encode()
    broken = tmp_path / "broken.fmu"
    with zipfile.ZipFile(broken, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in members.items():
            z.writestr(name, data)
    return str(broken)


def fmutool_check(path):
    fmutool = shutil.which("fmutool", path=os.path.dirname(sys.executable))
    assert fmutool, f"fmutool is not installed next to {sys.executable}: pip install -r tests/requirements.txt"
    done = subprocess.run([fmutool, "-input", path, "-check"], capture_output=True, text=True, timeout=300)
    return done.returncode, done.stdout + done.stderr


def test_validators_pass_with_both_interfaces_and_catch_a_broken_derivative_list(fmu_path, model_description, tmp_path):
    assert model_description.modelExchange is not None and model_description.coSimulation is not None
    assert validate_fmu(fmu_path) == []
    code, report = fmutool_check(fmu_path)
    assert code == 0, report
    assert "This FMU seems to be compliant with FMI-2.0." in report, report
    assert "No semantic error against the FMI-2 standard." in report, report
    assert "ERROR" not in report and "WARNING" not in report, report

    broken = broken_copy(fmu_path, tmp_path)
    problems = validate_fmu(broken)
    assert any('"zv"' in p and "derivative" in p for p in problems), problems
    code, report = fmutool_check(broken)
    assert code != 0 and "lists 'zv', which has no derivative attribute" in report, report


# Every mode the equations can be in (docs/model.md, "The equations in a mode"): the linear tyre on
# both sides, or each wheel in contact, in the air or separating (tyre_lift_off), and each
# suspension free or on its jounce or rebound stop (k_stop > 0).
ALL_MODES = [(*tyres, *stops)
             for tyres in [(tr.LINEAR, tr.LINEAR), *itertools.product(tr.TYRE_STATES, repeat=2)]
             for stops in itertools.product(tr.STOP_STATES, repeat=2)]


def structural_dependencies(p, modes=ALL_MODES):
    """For each output and each state derivative, the inputs and states it depends on in some mode,
    found by perturbing each of them alone in tyre_reference.mode_outputs / mode_rhs at a generic
    point (every parameter non-zero, no magnitude at its kink), united over `modes`: name -> set
    of names. ModelStructure declares one set for the whole run, so it is the union: a stop engaged
    on one side, or one wheel in the air, couples heave and roll. A Boolean contact flag depends on
    what its switching functions read (the load F_lin and the compression delta_t of its side). A
    change below 1e-9 of the value is rounding (zv moves both springs alike, so their difference,
    the body's moment, only by ~1e-13), a real dependency changes it by ~1e-2 and more."""
    rng = np.random.default_rng(18)
    x0, u0 = rng.normal(size=8) * 0.05, rng.normal(size=6) * 0.05
    knowns = [("u", i, n) for i, n in enumerate(ref.INPUT_NAMES)] + [("x", i, n) for i, n in enumerate(ref.STATE_NAMES)]
    derivatives = tuple(f"der({s})" for s in ref.STATE_NAMES)
    deps = {name: set() for name in tr.REAL_OUTPUT_NAMES + tr.BOOLEAN_OUTPUT_NAMES + derivatives}

    def values(x, u, mode):
        y = tr.mode_outputs(x[:, None], u[:, None], p, [mode])
        dx = tr.mode_rhs(x, u, p, mode)
        switching = tr.switching_values(x, u, p)
        out = {name: float(y[name][0]) for name in tr.REAL_OUTPUT_NAMES}
        out.update({s: float(dx[j]) for j, s in enumerate(derivatives)})
        for side, name in zip(tr.SIDES, tr.BOOLEAN_OUTPUT_NAMES):
            out[name] = (float(switching[(side, "F")]), float(switching[(side, "delta")]))
        return out

    def changed(new, old):
        if isinstance(new, tuple):
            return any(changed(a, b) for a, b in zip(new, old))
        return abs(new - old) > 1e-9 * (1 + abs(old))

    for mode in modes:
        base = values(x0, u0, mode)
        for kind, i, name in knowns:
            x, u = x0.copy(), u0.copy()
            (x if kind == "x" else u)[i] += 0.01
            perturbed = values(x, u, mode)
            for out in deps:
                if changed(perturbed[out], base[out]):
                    deps[out].add(name)
    return deps


def test_model_structure_dependencies_are_those_of_the_equations(model_description):
    """Outputs and derivatives list exactly the inputs and states the reference's equations read in
    some mode: tyre_reference's modes with tyre damping, lift-off and bump stops (k_stop > 0), so no
    term can hide behind a default."""
    p = tr.tyre_params(**OTHER_PARAMS, k_stop=150000.0, clearance_jounce=0.05, clearance_rebound=0.07,
                       g=9.7, tyre_lift_off=True)
    expected = structural_dependencies(p)
    # ISO 2631-1's outputs and states depend on the comfort states (test_model_exchange_comfort.py
    # and tests/model_exchange/comfort.rs check those).
    declared = {u.variable.name: {d.name for d in u.dependencies} for u in model_description.outputs
                if u.variable.name not in ref.COMFORT_OUTPUT_NAMES}
    declared.update({f"der({u.variable.derivative.name})": {d.name for d in u.dependencies}
                     for u in model_description.derivatives[:8]})
    assert set(declared) == set(expected), sorted(set(declared) ^ set(expected))
    wrong = {name: (sorted(declared[name]), sorted(deps)) for name, deps in expected.items() if declared[name] != deps}
    assert not wrong, "declared vs the equations':\n" + "\n".join(f"  {k}: {v[0]} vs {v[1]}" for k, v in wrong.items())


def test_the_modes_add_the_heave_roll_coupling_to_the_accelerations():
    """In the linear mode with the stops free (the study's equations) the body's heave and roll
    accelerations do not read each other's states (a symmetric vehicle); the union the FMU declares
    adds them only because other modes couple them, so the declared superset is explained."""
    p = tr.tyre_params(**OTHER_PARAMS, k_stop=150000.0, tyre_lift_off=True)
    linear = structural_dependencies(p, [(tr.LINEAR, tr.LINEAR, tr.FREE, tr.FREE)])
    union = structural_dependencies(p)
    assert linear["der(zv_dot)"] == {"Fa_l", "Fa_r", "za", "za_dot", "zv", "zv_dot"}
    assert linear["der(theta_v_dot)"] == {"Fa_l", "Fa_r", "theta_a", "theta_a_dot", "theta_v", "theta_v_dot"}
    assert {"theta_v", "theta_a"} <= union["der(zv_dot)"] and {"zv", "za"} <= union["der(theta_v_dot)"]


def test_start_values_and_nominals_come_in_the_state_order(make_model, model_description):
    """fmi2GetContinuousStates after initialization is the *_start parameters in the order of
    <Derivatives>, and the nominals CVode scales its tolerances with are the states' declared ones."""
    start = dict(zip(ref.START_NAMES, [0.05, -0.02, 0.01, 0.004, -0.3, 0.1, 0.5, -0.8]))
    model = make_model(start_values=start)
    assert list(model.states()) == list(start.values())
    declared = [float(d.variable.derivative.nominal or 1.0) for d in model_description.derivatives]
    assert list(model.nominals()) == declared


# -------------------------------------------------------------------------------------------------
# The right-hand side and its Jacobians
# -------------------------------------------------------------------------------------------------

def test_derivatives_and_outputs_are_the_reference_equations(make_model):
    """At random states and inputs, other parameters: fmi2GetDerivatives is reference.rhs and every
    output reference.outputs, to rounding; the states read back are the states set."""
    p = ref.params(**OTHER_PARAMS)
    model = make_model(start_values=OTHER_PARAMS)
    rng = np.random.default_rng(2018)
    for trial in range(20):
        x = rng.normal(size=8) * [0.05, 0.05, 0.02, 0.02, 0.5, 0.5, 1.0, 1.0]
        u = rng.normal(size=6) * [0.05, 0.05, 1.0, 1.0, 3000.0, 3000.0]
        t = trial * 0.1
        model.set(t, x, u)
        assert np.array_equal(model.states(), x)
        expected = ref.rhs(x, u, p)
        np.testing.assert_allclose(model.derivatives(), expected, rtol=1e-12, atol=1e-12 * np.max(np.abs(expected)))
        outputs = ref.outputs(x, u, p)
        got = dict(zip(ref.OUTPUT_NAMES, model.get(ref.OUTPUT_NAMES)))
        for name in ref.OUTPUT_NAMES:
            assert got[name] == pytest.approx(float(outputs[name]), rel=1e-12, abs=1e-12 * (1 + abs(float(outputs[name])))), name


def test_directional_derivatives_are_the_reference_jacobian(make_model, model_description):
    """The Jacobian of the derivatives with respect to the states and the inputs, column by column
    from fmi2GetDirectionalDerivative in continuous-time mode, is (A, B) of the scalar equations."""
    p = ref.params(**OTHER_PARAMS)
    a, b = ref.linearise(p)
    model = make_model(start_values=OTHER_PARAMS)
    model.set(0.3, np.full(8, 0.01), np.full(6, 0.01))
    unknowns = [model.vr[d.variable.name] for d in model_description.derivatives[:8]]
    knowns = [model.vr[n] for n in ref.STATE_NAMES] + model.input_vrs
    jacobian = np.column_stack([
        model.fmu.getDirectionalDerivative(unknowns, [vr], [1.0]) for vr in knowns
    ])
    expected = np.hstack([a, b])
    scale = np.abs(expected).max(axis=1, keepdims=True)  # per row: the rows' units differ
    assert np.all(np.abs(jacobian - expected) <= 1e-12 * scale), jacobian - expected


# -------------------------------------------------------------------------------------------------
# FMPy's CVode on the study's roads
# -------------------------------------------------------------------------------------------------

def simulate_me(fmu_path, road, stop, start_values=None, table=None, rtol=CVODE_RTOL):
    """fmpy.simulate_fmu with CVode on the road (its road_table unless `table` is given), every
    output at every output point H."""
    t = output_grid(0.0, stop)
    result = fmpy.simulate_fmu(
        fmu_path, fmi_type="ModelExchange", solver="CVode", relative_tolerance=rtol, stop_time=stop,
        output_interval=H, input=road_table(road, 0.0, stop) if table is None else table,
        start_values=start_values or {}, output=list(ref.OUTPUT_NAMES), record_events=False,
    )
    assert_on_grid(result, t)
    return t, result


def test_pinned_fmpy_cvode_holds_the_inputs_between_communication_points(fmu_path):
    """FMPy 0.3.32 as it is, on the obstacle road's table: CVode never sees the table between
    communication points (see the module docstring). At rtol 1e-9 it steps over most of the bump
    with the inputs of its start and misses the response by tens of percent; at 1e-10 the inputs'
    jumps at the points make it give up (see below). When a new FMPy sets the inputs in
    its right-hand side, this fails: then drop cvode_sets_the_inputs."""
    road = ref.STUDY_ROADS["obstacle"]
    t, result = simulate_me(fmu_path, road, road.stop_time, rtol=1e-9)
    x = ref.study_road_continuous("obstacle", H)
    assert ref.peak_relative_error(result["zv"], x[:, 0]) > 0.1
    # How CVode gives up depends on its root finding: with the FMU's eight event indicators FMPy
    # has it watch them, and it runs out of steps (mxstep) at t = 1.078 s (the same FMU declaring
    # no indicators: "the error test failed repeatedly" at t = 1.080 s). Either way it is the
    # inputs' jumps at the points on the obstacle (t = 1.0 s to 1.12 s), where no event occurs.
    with pytest.raises(RuntimeError, match=r"At t = 1\.0\d+(,| and h = [^,]+,) (the error test failed repeatedly"
                                           r"|mxstep steps taken before reaching tout)"):
        simulate_me(fmu_path, road, road.stop_time, rtol=1e-10)


ROAD_CASES = [("sinusoidal", {}), ("obstacle", {}), ("double_bump", {}), ("double_bump", {"c_t": 400.0})]


@pytest.mark.parametrize("road_name, overrides", ROAD_CASES,
                         ids=[name + ("-" + "-".join(f"{k}={v:g}" for k, v in o.items()) if o else "") for name, o in ROAD_CASES])
def test_fmpy_cvode_on_the_study_roads(fmu_path, road_name, overrides):
    """FMPy's CVode, its right-hand side setting the table's inputs at its time, against the
    continuous road's solution: every output within 1e-6 of its peak. c_t = 400 makes the tyre
    damping, and with it the rates dz0l, dz0r, count.

    Why a table point every 0.01 ms and rtol 1e-11: za_ddot and theta_a_ddot are the tyre forces
    over the axle's mass, k_t times a tyre deflection that is a small difference of road and axle,
    so they magnify every error of the axle's state. With a point every 0.05 ms the chord's error
    alone takes theta_a_ddot to 1.2e-6 to 1.4e-6 of its peak on the three roads; CVode's own error
    takes it to 1.3e-6 at rtol 1e-9 on the sinusoidal road, 2.2e-7 at 1e-10, ~6e-8 at 1e-11 (and
    the run costs no more: ~0.2 to 0.4 s a road)."""
    road = ref.STUDY_ROADS[road_name]
    p = ref.params(**overrides)
    started = time.perf_counter()
    with cvode_sets_the_inputs():
        t, result = simulate_me(fmu_path, road, road.stop_time, start_values=overrides)
    elapsed = time.perf_counter() - started
    x = ref.study_road_continuous(road_name, H) if not overrides else ref.continuous_simulate(road, t, p, road.breakpoints)
    expected = ref.outputs(x.T, road.inputs(t), p)
    errs = errors(result, expected, ref.OUTPUT_NAMES)
    print(f"\nME CVode rtol {CVODE_RTOL:g}, {road_name} {overrides or ''}: worst {worst(errs)} of peak, FMPy {elapsed:.2f} s")
    ref.assert_signals_close(result, expected, ref.OUTPUT_NAMES, TOL, f"ME on the {road_name} road vs continuous_simulate")


def step_table(road, start, stop, step):
    """The road as a step function FMPy can give a Model Exchange FMU as it is: an input event
    (two rows at one time) every `step` where the road moves, the value over each step the road's
    at its middle (second order in the step). Returns the table, the step edges and the values."""
    edges = refined_times(road, start, stop, step, np.array([start, stop]))
    held = road.inputs((edges[:-1] + edges[1:]) / 2)  # (6, K): the value over [edge k, edge k+1)
    times = np.concatenate([[edges[0]], np.repeat(edges[1:-1], 2), [edges[-1]]])
    values = np.repeat(held, 2, axis=1)
    return input_signals(times, values.T), edges, held


def test_fmpy_cvode_with_an_input_event_at_every_step_as_fmpy_is(fmu_path):
    """Without touching FMPy: the obstacle road as a step table with an event every 0.02 ms over the
    bump. FMPy stops at each event and restarts CVode, so the FMU holds each value exactly over its
    step. The states are compared with the continuous road's solution; the outputs are the
    reference's outputs of that state at the input the FMU holds at the sample (the step's value:
    that differs from the road's own by a first-order amount, which no Model Exchange solver can
    be blamed for). rtol 1e-11: CVode's restarts at each event add up (~1.4e-5 of peak at 1e-9)."""
    road = ref.STUDY_ROADS["obstacle"]
    table, edges, held = step_table(road, 0.0, road.stop_time, 2e-5)
    started = time.perf_counter()
    t, result = simulate_me(fmu_path, road, road.stop_time, table=table, rtol=1e-11)
    elapsed = time.perf_counter() - started
    x = ref.study_road_continuous("obstacle", H)
    k = np.minimum(np.searchsorted(edges, t + 1e-12, side="right") - 1, held.shape[1] - 1)
    expected = ref.outputs(x.T, held[:, k], P)
    errs = errors(result, expected, ref.OUTPUT_NAMES)
    print(f"\nME CVode, step table with {len(edges) - 2} events: worst {worst(errs)} of peak, FMPy {elapsed:.2f} s")
    ref.assert_signals_close(result, expected, ref.OUTPUT_NAMES, TOL, "ME with a step table vs continuous_simulate")


# -------------------------------------------------------------------------------------------------
# FMPy's Euler
# -------------------------------------------------------------------------------------------------

EULER_STEPS = (1e-5, 2e-5)
EULER_START, EULER_STOP = 0.95, 1.45  # the obstacle road: at rest until its bump at 1 s, then 0.33 s after it


def explicit_euler(a, b, u, h):
    """x_{n+1} = x_n + h (A x_n + B u_n) from rest: states (N+1, 8) for inputs u (6, N+1)."""
    x = np.zeros((u.shape[1], 8))
    for n in range(u.shape[1] - 1):
        x[n + 1] = x[n] + h * (a @ x[n] + b @ u[:, n])
    return x


def test_fmpy_euler_converges_at_first_order(fmu_path):
    """FMPy's fixed-step Euler (one step per output interval) on the obstacle road from 0.95 s,
    where the vehicle is still at rest, with the road given at every step point: the error against
    the continuous solution halves with the step, output by output (ratio 1.7 to 2.3), and the run is
    explicit Euler on the reference's equations to rounding."""
    road = ref.STUDY_ROADS["obstacle"]
    t = output_grid(EULER_START, EULER_STOP)
    x = ref.continuous_simulate(road, t, P, road.breakpoints)
    expected = ref.outputs(x.T, road.inputs(t), P)
    table_t = EULER_START + np.arange(int(round((EULER_STOP - EULER_START) / min(EULER_STEPS))) + 1) * min(EULER_STEPS)
    table = input_signals(table_t, road.inputs(table_t).T)
    a, b = ref.linearise(P)
    worst_errors = []
    per_output = []
    for h in EULER_STEPS:
        started = time.perf_counter()
        result = fmpy.simulate_fmu(fmu_path, fmi_type="ModelExchange", solver="Euler", step_size=h, output_interval=h,
                                   start_time=EULER_START, stop_time=EULER_STOP, input=table,
                                   output=list(ref.OUTPUT_NAMES), record_events=False)
        elapsed = time.perf_counter() - started
        steps = EULER_START + np.arange(int(round((EULER_STOP - EULER_START) / h)) + 1) * h
        assert_on_grid(result, steps)
        # Explicit Euler on the reference's (A, B) with the same inputs: the same numbers.
        u = road.inputs(steps)
        euler = ref.outputs(explicit_euler(a, b, u, h).T, u, P)
        ref.assert_signals_close(result, euler, ref.OUTPUT_NAMES, 1e-9, f"FMPy Euler at h = {h:g} vs explicit Euler")
        on_grid = result[np.round((t - EULER_START) / h).astype(int)]
        errs = errors(on_grid, expected, ref.OUTPUT_NAMES)
        per_output.append(errs)
        worst_errors.append(max(errs.values()))
        print(f"\nME Euler h = {h:g} s: worst {worst(errs)} of peak against the continuous solution, FMPy {elapsed:.1f} s")
    ratios = {name: per_output[1][name] / per_output[0][name] for name in ref.OUTPUT_NAMES}
    print(f"error ratio 2h/h: worst outputs {worst_errors[1] / worst_errors[0]:.4f}, "
          f"per output {min(ratios.values()):.4f} to {max(ratios.values()):.4f}")
    assert all(1.7 < r < 2.3 for r in ratios.values()), ratios
    assert worst_errors[0] < 1e-2, "first order, but of a sensible size"


# -------------------------------------------------------------------------------------------------
# The closed loop: skyhook feedback from the states, in one integration
# -------------------------------------------------------------------------------------------------

LOOP_NAMES = ref.OUTPUT_NAMES + ("Fa_l", "Fa_r")


def reference_loop(road, t, law, p=P):
    x = ref.continuous_simulate(road, t, p, road.breakpoints, actuators=law, rtol=1e-11, atol=1e-14)
    u = ref.closed_loop_inputs(road, t, x.T, law)
    expected = ref.outputs(x.T, u, p)
    expected["Fa_l"], expected["Fa_r"] = u[4], u[5]
    return expected


def test_skyhook_in_one_model_exchange_integration_is_the_loop_without_delay(make_model, fmu_path, skyhook_example):
    """The skyhook law of examples/skyhook.py (reference.skyhook_forces) as algebraic feedback: at
    every derivative call scipy's solve_ivp sets the FMU's time and states, reads the body's heave
    velocity and roll rate from its outputs, sets the road and the forces, and takes the
    derivatives. That is the reference's loop closed inside its ODE, to 1e-6 of each peak (all 23
    outputs and both forces). The co-simulation loop of the example, forces read at t_n and held to
    t_n+1 with the road, misses it by its sample-and-hold, which the exact sampled-data solution
    (expm, the law applied at each t_n) accounts for to rounding: ~2.7e-3 of peak, of which holding
    the forces alone (on the continuous road) would cost ~2.3e-3 and holding the road alone (the
    passive loop) ~3.1e-3."""
    road = ref.STUDY_ROADS["sinusoidal"]
    c_sky = skyhook_example.C_SKY
    model = make_model()
    (d,) = model.get(["d"])
    assert d == P["d"]
    law = ref.skyhook_forces(c_sky, d)
    t = output_grid(0.0, skyhook_example.STOP_TIME)
    assert skyhook_example.H == H

    def load(time_, x):
        model.set(time_, x)
        zv_dot, theta_v_dot = model.get(["zv_dot", "theta_v_dot"])  # state outputs: no feedthrough
        fa_l, fa_r = law(np.array([np.nan] * 4 + [zv_dot, theta_v_dot] + [np.nan] * 2))  # the law reads x[4], x[5]
        z0l, z0r, dz0l, dz0r = road.heights_and_rates(time_)
        u = [z0l, z0r, dz0l, dz0r, fa_l, fa_r]
        model.fmu.setReal(model.input_vrs, [float(v) for v in u])
        return u

    def derivatives(time_, x):
        load(time_, x)
        return model.derivatives()

    started = time.perf_counter()
    # No max_step: the reference is integrated with one (and rtol 1e-11), so the two runs do not
    # share their steps, and with them their truncation errors.
    sol = scipy.integrate.solve_ivp(derivatives, (t[0], t[-1]), np.zeros(8), method="DOP853",
                                    rtol=1e-10, atol=1e-13, t_eval=t)
    assert sol.success, sol.message
    rows, forces = [], []
    for n, time_ in enumerate(t):
        forces.append(load(time_, sol.y[:, n])[4:])
        rows.append(model.get(ref.OUTPUT_NAMES))
    elapsed = time.perf_counter() - started
    me = {name: np.array(rows)[:, i] for i, name in enumerate(ref.OUTPUT_NAMES)}
    me["Fa_l"], me["Fa_r"] = np.array(forces).T

    expected = reference_loop(road, t, law)
    me_errs = errors(me, expected, LOOP_NAMES)

    cs = skyhook_example.simulate(fmu_path, c_sky=c_sky)
    np.testing.assert_array_equal(cs["time"], t)
    cs_names = skyhook_example.RECORDED
    cs_errs = errors(cs, expected, cs_names)

    # The co-simulation loop is exactly the sampled-data loop: x_n+1 = Phi x_n + Gamma u_n, with
    # u_n the road at t_n and the law's forces of x_n.
    phi, gamma = ref.zoh_matrices(P, H)
    x = np.zeros((len(t), 8))
    for n in range(len(t) - 1):
        u_n = ref.closed_loop_inputs(road, t[n], x[n], law)
        x[n + 1] = phi @ x[n] + gamma @ u_n
    u_held = ref.closed_loop_inputs(road, t, x.T, law)
    sampled = ref.outputs(x.T, u_held, P)
    sampled["Fa_l"], sampled["Fa_r"] = u_held[4], u_held[5]

    print(f"\nskyhook c_sky = {c_sky:g} N s/m, sinusoidal road: ME (solve_ivp, {elapsed:.1f} s) vs the loop closed in "
          f"the reference's ODE: worst {worst(me_errs)} of peak; CS at 1 ms (examples/skyhook.py): worst {worst(cs_errs)}")
    ref.assert_signals_close(me, expected, LOOP_NAMES, TOL, "the ME loop vs the reference's loop")
    ref.assert_signals_close(cs, sampled, cs_names, 1e-9, "the CS loop vs the exact sampled-data loop")
    # The hold costs ~2.7e-3 of peak (f3) on this road; the ME loop is ~1e-9 from the reference.
    assert max(cs_errs.values()) > 1e-3, cs_errs
    assert max(cs_errs.values()) > 1e4 * max(me_errs.values())
