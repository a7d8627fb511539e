"""Model Exchange with tyre lift-off (issues #14 and #18), end to end through an importer's solver:
the study's double bump road with tyre_lift_off = true, where each wheel leaves the road twice,
against the independent reference tyre_reference.py.

In Model Exchange the FMU's eight event indicators are the switching functions of docs/model.md
("Where the mode changes"), signed >= 0 while the mode holds (the inactive ones 1), and
fmi2NewDiscreteStates applies the mode rules; each switch is logged under logEvents as in
Co-Simulation (`t = 1.0528... s: left tyre contact -> air`). The solver only sees the indicators:
it locates their sign changes, stops there, and the FMU switches the mode in event mode. Two
masters do that here:

- FMPy 0.3.32's CVode (BDF, root finding on the indicators, CVodeReInit after each event), its
  right-hand side setting the input table's values at the solver's time
  (test_model_exchange.cvode_sets_the_inputs: FMPy as it is sets them only at communication
  points), at rtol 1e-8 and 1e-10;
- a fixed-step master written here: classical RK4, the indicators checked after every step, a
  sign change bisected on the RK4 solution of the step's start to 1e-13 s, then fmi2EnterEventMode
  / fmi2NewDiscreteStates / fmi2EnterContinuousTimeMode and on from the located instant.

The road. A Model Exchange FMU gets the road as a continuous input: FMPy's table, linearly
interpolated (test_model_exchange.road_table: a point every 0.02 ms on the bumps, every output
point elsewhere). The reference (tr.simulate) is driven with exactly that input: the table's points
as its communication points, each input ramped along the table's chord, so every difference is the
masters' and the FMU's, none the road's. The chord differs from the 1 - cos bumps by at most
2.7e-8 m in height (curvature 548 m/s^2 x step^2 / 8; checked below), which moves the events by
up to ~5e-9 s from those on the exact road (the reference's events on a 0.01 ms table differ from
these by up to 3.5e-9 s, three quarters of it: step^2), the same for both sides of the comparison;
the rates dz0l, dz0r (within 2.9e-6 m/s) do not act with c_t = 0.

Assertions, each against the reference: the same mode switches in the same order (side, element,
from, to: eight, contact -> air -> contact for each wheel after each of its bumps), their logged
times within the event tolerance, every Real output of the FMU (tyre_reference.REAL_OUTPUT_NAMES)
within the output tolerance of its peak at every 1 ms output point, and contact_l/contact_r equal
(points within the event tolerance of a switch left out: which side of it a sample lands on is the
solver's rounding).

The tolerances, from the solvers' errors:
- CVode controls each step's local error to rtol |x_i| + rtol nominal_i (FMPy's atol is rtol times
  the states' nominals). An event is where delta_t (touch-down) or F_lin = k_t delta_t (lift-off)
  crosses zero; delta_t = F_s/k_t + z_0 - z_a -+ b theta_a carries the error of z_a and theta_a,
  whose scale is ~0.2 m (|z_a| ~ 0.03 m, nominal 0.05 m, b (|theta_a| + its nominal) ~ 0.1 m), and
  crosses at |d delta_t/dt| >= 1.97 m/s on this road. So a global error of K rtol x 0.2 m moves an
  event by K rtol x 0.1 s; with K up to 100 (global over local error over the run) that is
  10 s x rtol, the event tolerance. Measured: 4.5e-8 s at rtol 1e-7, 7.6e-9 at 1e-8, 7.0e-10 at
  1e-9, 1.2e-10 at 1e-10 (0.5 to 1.2 s x rtol). The outputs: 1000 rtol of each peak (measured
  34 rtol at 1e-7 to 280 rtol at 1e-10, the worst zv_dot, LTR or Fs_r); za_ddot, theta_a_ddot and
  the tyre loads magnify the axle's error by k_t (test_model_exchange.test_fmpy_cvode_on_the_study_roads).
  rtol 1e-11 also agrees (6.9e-9 of peak, events 8e-11 s) but takes three times as long; at 1e-12
  CVode runs out of steps (mxstep, 500 per 1 ms output interval) at t = 1.0009 s, on the first
  bump before any event, and so it does with tyre_lift_off = false: it is the table's kinks (the
  input's slope jumps at every table point), not the events.
- RK4 with a step of 0.02 ms on the bumps (the table's) and 0.1 ms elsewhere, |lambda| h <= 0.0073
  for the fastest mode (|lambda| = 73 rad/s): outputs within 2.0e-11 of peak, 1.3e-12 with the
  longest step halved (fourth order: x15.5), events within 7e-14 s (the bracket is 1e-13 s). So
  1e-9 of peak (test_tyre_contact's tolerance for exact stepping) and 1e-10 s, the reference's own
  accuracy.
- The reference: DOP853 at rtol 1e-11, its events within 1e-10 s of the exact solution's roots
  (test_tyre_contact.test_reference_events_are_roots_of_the_exact_solution).
"""

from __future__ import annotations

import contextlib
import functools
import time
from ctypes import POINTER, byref, c_double

import fmpy
import numpy as np
import pytest
from fmpy.fmi2 import FMU2Model, fmi2Real, fmi2ValueReference
from fmpy.logging import addLoggerProxy

import fmu_driver
import reference as ref
import tyre_reference as tr
from test_model_exchange import H, assert_on_grid, cvode_sets_the_inputs, output_grid, road_table
from test_tyre_contact import EVENT_RE, assert_booleans_equal, assert_events_equal, compare_outputs

ROAD = ref.double_bump_road()
STOP = ROAD.stop_time
P = tr.tyre_params(tyre_lift_off=True)
TABLE_STEP = 2e-5            # s: the road table's spacing on the bumps (see the module docstring)
CHORD_ERROR = 2.8e-8         # m: the table's largest height error against the 1 - cos bumps
CVODE_RTOLS = (1e-8, 1e-10)
EVENT_TOL_PER_RTOL = 10.0    # s: event tolerance = 10 s x rtol
OUTPUT_TOL_PER_RTOL = 1e3    # of each output's peak: output tolerance = 1000 rtol
RK4_STEP_FLAT = 1e-4         # s: the fixed-step master's longest step (on the bumps the table's)
RK4_EVENT_TOL = 1e-10        # s
RK4_OUTPUT_TOL = 1e-9        # of each output's peak
LOCATE = 1e-13               # s: the fixed-step master's bisection bracket, as the FMU's own root finder
NAMES = tr.REAL_OUTPUT_NAMES + tr.BOOLEAN_OUTPUT_NAMES
# One switching function active per wheel (F_lin in contact, delta_t in the air; k_stop = 0: no
# stops), the other six report 1.
INACTIVE = 6


# -------------------------------------------------------------------------------------------------
# The road and the reference
# -------------------------------------------------------------------------------------------------

@functools.lru_cache(maxsize=None)
def road_input():
    """The road as FMPy's table and as the reference's ramps: (table, t (K,), u (K, 6))."""
    table = road_table(ROAD, 0.0, STOP, TABLE_STEP)
    t = np.asarray(table["time"])
    u = np.column_stack([table[name] for name in ref.INPUT_NAMES])
    return table, t, u


@functools.lru_cache(maxsize=None)
def reference():
    """The reference run on the table's points (its input is the table's linear interpolation) and
    its outputs at the 1 ms output points: (run, grid, outputs)."""
    _, t, u = road_input()
    run = tr.simulate(t, u, tr.chord_slopes(t, u), P)
    grid = output_grid(0.0, STOP)
    at = np.searchsorted(t, grid)
    assert np.array_equal(t[at], grid), "the table holds every output point"
    return run, grid, {name: values[at] for name, values in run.outputs().items()}


def test_the_table_is_the_road_and_the_reference_sees_the_lift_offs():
    """The table's chord between its points is the 1 - cos road to CHORD_ERROR, and on it the
    reference has each wheel leave the road after each of its two bumps and land again."""
    _, t, u = road_input()
    middle = (t[:-1] + t[1:]) / 2
    chord = (u[:-1] + u[1:]) / 2
    exact = ROAD.inputs(middle).T
    assert np.max(np.abs(chord[:, :2] - exact[:, :2])) <= CHORD_ERROR
    assert np.array_equal(u, ROAD.inputs(t).T), "the table's points are the road's own values"
    run, _, _ = reference()
    assert [(e.side, e.element, e.before, e.after) for e in run.events] == [
        (side, "tyre", before, after)
        for side in ("left", "right", "left", "right")
        for before, after in ((tr.CONTACT, tr.AIR), (tr.AIR, tr.CONTACT))
    ]


# -------------------------------------------------------------------------------------------------
# An ME instance whose log is kept
# -------------------------------------------------------------------------------------------------

@contextlib.contextmanager
def logged_model(unzipdir, model_description):
    """An instantiated FMU2Model with logEvents on, and the list its log goes to. FMPy's native
    logger proxy has one global target (see fmu_driver), so the instance is given fmu_driver's
    dispatcher, which files its messages under this instance's componentEnvironment."""
    messages = []
    env = id(messages)
    fmu_driver._by_env[env] = messages
    functions = fmu_driver.callbacks(fmu_driver._DISPATCH, env)
    addLoggerProxy(byref(functions))
    fmu = FMU2Model(guid=model_description.guid, unzipDirectory=unzipdir,
                    modelIdentifier=model_description.modelExchange.modelIdentifier,
                    instanceName="model_exchange_events")
    try:
        fmu.instantiate(callbacks=functions, loggingOn=False)
        try:
            fmu.setDebugLogging(True, ["logEvents"])
            yield fmu, messages
        finally:
            fmu.freeInstance()
    finally:
        del fmu_driver._by_env[env]


def logged_events(messages):
    events = []
    for _, category, message in messages:
        if category == "logEvents":
            m = EVENT_RE.fullmatch(message.strip())
            assert m, f"logEvents message not in the issue's format: {message!r}"
            events.append(tr.Event(float(m[1]), m[2], m[3], m[4], m[5]))
    return events


def assert_matches_reference(outputs, events, event_tol, output_tol, label):
    run, grid, expected = reference()
    assert_events_equal(events, run.events, label, tol=event_tol)
    keep = ~run.near_event(event_tol)[np.searchsorted(run.t, grid)]
    assert keep.sum() >= len(grid) - 2 * len(run.events)
    compare_outputs(outputs, expected, keep, tr.REAL_OUTPUT_NAMES, output_tol, label)
    assert_booleans_equal(outputs, expected, keep, grid, label)
    errs = {n: ref.peak_relative_error(np.asarray(outputs[n])[keep], expected[n][keep]) for n in tr.REAL_OUTPUT_NAMES}
    worst = max(errs, key=errs.get)
    dt = max(abs(g.t - e.t) for g, e in zip(events, run.events))
    return f"events within {dt:.2e} s, outputs within {errs[worst]:.2e} of peak ({worst})"


# -------------------------------------------------------------------------------------------------
# FMPy's CVode
# -------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("rtol", CVODE_RTOLS)
def test_fmpy_cvode_finds_the_lift_offs_of_the_reference(unzipdir, model_description, rtol):
    table, _, _ = road_input()
    reference()  # computed before the clock starts
    with logged_model(unzipdir, model_description) as (fmu, messages):
        started = time.perf_counter()
        with cvode_sets_the_inputs():
            result = fmpy.simulate_fmu(
                unzipdir, fmi_type="ModelExchange", solver="CVode", relative_tolerance=rtol, stop_time=STOP,
                output_interval=H, input=table, start_values={"tyre_lift_off": True}, output=list(NAMES),
                record_events=False, model_description=model_description, fmu_instance=fmu,
            )
        elapsed = time.perf_counter() - started
    assert_on_grid(result, output_grid(0.0, STOP))
    events = logged_events(messages)
    summary = assert_matches_reference(result, events, EVENT_TOL_PER_RTOL * rtol, OUTPUT_TOL_PER_RTOL * rtol,
                                       f"FMPy CVode at rtol {rtol:g}")
    print(f"\nME CVode rtol {rtol:g}, double bump with lift-off ({len(events)} events, FMPy {elapsed:.2f} s): {summary}")


# -------------------------------------------------------------------------------------------------
# A fixed-step master with event handling
# -------------------------------------------------------------------------------------------------

class Model:
    """The FMI 2.0 ME calls the master makes, on preallocated buffers."""

    def __init__(self, fmu, model_description):
        vr = {v.name: v.valueReference for v in model_description.modelVariables}
        self.fmu = fmu
        self.nz = model_description.numberOfEventIndicators
        # The vehicle's eight states, then the comfort states: the master integrates them all.
        self.nx = model_description.numberOfContinuousStates
        self.x = np.zeros(self.nx)
        self.dx = np.zeros(self.nx)
        self.z = np.zeros(self.nz)
        self.px = self.x.ctypes.data_as(POINTER(c_double))
        self.pdx = self.dx.ctypes.data_as(POINTER(c_double))
        self.pz = self.z.ctypes.data_as(POINTER(c_double))
        self.input_vrs = (fmi2ValueReference * 6)(*[vr[n] for n in ref.INPUT_NAMES])
        self.inputs = (fmi2Real * 6)()
        self.real_vrs = [vr[n] for n in tr.REAL_OUTPUT_NAMES]
        self.bool_vrs = [vr[n] for n in tr.BOOLEAN_OUTPUT_NAMES]

    def set(self, t, x, u):
        self.fmu.setTime(float(t))
        self.x[:] = x
        self.fmu.setContinuousStates(self.px, self.nx)
        self.inputs[:] = [float(v) for v in u]
        self.fmu.fmi2SetReal(self.fmu.component, self.input_vrs, 6, self.inputs)

    def derivatives(self, t, x, u):
        self.set(t, x, u)
        self.fmu.getDerivatives(self.pdx, self.nx)
        return self.dx.copy()

    def indicators(self, t, x, u):
        self.set(t, x, u)
        self.fmu.getEventIndicators(self.pz, self.nz)
        return self.z.copy()

    def outputs(self, t, x, u):
        self.set(t, x, u)
        return self.fmu.getReal(self.real_vrs), self.fmu.getBoolean(self.bool_vrs)

    def event_iteration(self):
        while True:
            needed, terminate, *_ = self.fmu.newDiscreteStates()
            assert not terminate
            if not needed:
                break


def rk4(model, t, x, h, u, slope):
    """One classical Runge-Kutta step of size h from (t, x), the inputs u + slope (s - t)."""
    k1 = model.derivatives(t, x, u)
    k2 = model.derivatives(t + h / 2, x + h / 2 * k1, u + slope * (h / 2))
    k3 = model.derivatives(t + h / 2, x + h / 2 * k2, u + slope * (h / 2))
    k4 = model.derivatives(t + h, x + h * k3, u + slope * h)
    return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def fixed_step_master(unzipdir, model_description, step_flat=RK4_STEP_FLAT):
    """RK4 over the table's points and a step of at most step_flat between them (so the input is
    linear within every step), with state events located by bisection. Returns (outputs at the
    1 ms points, logged events, located event times, number of steps)."""
    _, table_t, table_u = road_input()
    grid = output_grid(0.0, STOP)
    fine = np.arange(int(round(STOP / step_flat)) + 1) * step_flat
    points = np.unique(np.concatenate([table_t, fine]))
    points = points[np.concatenate([[True], np.diff(points) > 1e-12])]
    u = np.column_stack([np.interp(points, table_t, table_u[:, i]) for i in range(6)])
    slopes = tr.chord_slopes(points, u)
    is_output = np.isin(np.round(points / H, 9), np.round(grid / H, 9))
    assert is_output.sum() == len(grid)

    with logged_model(unzipdir, model_description) as (fmu, messages):
        model = Model(fmu, model_description)
        fmu.setupExperiment(startTime=0.0)
        lift_off = next(v for v in model_description.modelVariables if v.name == "tyre_lift_off")
        fmu.setBoolean([lift_off.valueReference], [True])  # a fixed parameter: before initialization
        fmu.enterInitializationMode()
        fmu.fmi2SetReal(fmu.component, model.input_vrs, 6, (fmi2Real * 6)(*u[0]))
        fmu.exitInitializationMode()
        model.event_iteration()
        fmu.enterContinuousTimeMode()
        x = np.zeros(model.nx)
        fmu.getContinuousStates(x.ctypes.data_as(POINTER(c_double)), model.nx)
        z = model.indicators(0.0, x, u[0])
        assert np.all(z >= 0) and np.sum(z == 1.0) == INACTIVE, z
        reals, bools, located = [], [], []

        def record(t, x, u_t):
            r, b = model.outputs(t, x, u_t)
            reals.append(r)
            bools.append(b)

        record(0.0, x, u[0])
        for n in range(len(points) - 1):
            ta, tb, ua, s = points[n], points[n + 1], u[n], slopes[n]
            tc, xc, zc = ta, x, z
            while True:
                uc = ua + s * (tc - ta)
                h = tb - tc
                x_new = rk4(model, tc, xc, h, uc, s)
                z_new = model.indicators(tb, x_new, u[n + 1])
                if not np.any((zc >= 0) & (z_new < 0)):
                    break
                # A sign change in (tc, tb]: bisect on the RK4 solution from (tc, xc).
                lo, hi, x_hi = 0.0, h, x_new
                while hi - lo > LOCATE:
                    mid = (lo + hi) / 2
                    xm = rk4(model, tc, xc, mid, uc, s)
                    if np.any((zc >= 0) & (model.indicators(tc + mid, xm, uc + s * mid) < 0)):
                        hi, x_hi = mid, xm
                    else:
                        lo = mid
                te, ue = tc + hi, uc + s * hi
                located.append(te)
                model.set(te, x_hi, ue)
                fmu.enterEventMode()
                model.event_iteration()
                fmu.enterContinuousTimeMode()
                zc = model.indicators(te, x_hi, ue)
                assert np.all(zc >= 0), f"after the event at t = {te!r} s the indicators are {zc}: the mode does not hold"
                assert np.sum(zc == 1.0) == INACTIVE, f"after the event at t = {te!r} s: {zc}"
                tc, xc = te, x_hi
                if tb - tc <= 0:
                    x_new, z_new = xc, zc
                    break
            x, z = x_new, z_new
            if is_output[n + 1]:
                record(tb, x, u[n + 1])
        events = logged_events(messages)
        fmu.terminate()
    reals, bools = np.array(reals), np.array(bools, dtype=bool)
    outputs = {name: reals[:, i] for i, name in enumerate(tr.REAL_OUTPUT_NAMES)}
    outputs.update({name: bools[:, i] for i, name in enumerate(tr.BOOLEAN_OUTPUT_NAMES)})
    return outputs, events, located, len(points) - 1


def test_a_fixed_step_master_finds_the_lift_offs_of_the_reference(unzipdir, model_description):
    """The master knows nothing of modes: after each RK4 step it reads the eight indicators, and a
    sign change (>= 0 to < 0) is bisected to 1e-13 s and handed to the FMU in event mode, whose
    indicators must all be >= 0 again after fmi2NewDiscreteStates (the new mode holds), six of them
    exactly 1 (inactive) at the start and after every event."""
    reference()  # computed before the clock starts
    started = time.perf_counter()
    outputs, events, located, steps = fixed_step_master(unzipdir, model_description)
    elapsed = time.perf_counter() - started
    # One switch per located event on this road, logged at the time the master set for it (the
    # bracket's far side, where the indicator is negative).
    assert [e.t for e in events] == located
    summary = assert_matches_reference(outputs, events, RK4_EVENT_TOL, RK4_OUTPUT_TOL, "fixed-step RK4 master")
    print(f"\nME RK4 master, {steps} steps, double bump with lift-off ({len(events)} events, {elapsed:.2f} s): {summary}")
