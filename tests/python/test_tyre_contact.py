"""Tyre lift-off and bump stops (issue #14): the packaged FMU against the independent reference in
tyre_reference.py (written from docs/model.md, "Tyre contact and bump stops"), and that reference
against what else is known.

The reference by itself (no FMU needed):
- with tyre_lift_off = false and k_stop = 0 it is the study's linear model: reference.py's
  equations, integrated exactly (first-order hold, expm) over each ramped step;
- with c = c_t = 0 its total energy (docs/model.md, "Energy") is conserved through lift-offs,
  touch-downs and stop contacts;
- each event it reports is where the switching function that fired is zero on the exact (expm)
  solution of the mode from the communication point before it, the element's states chain, and
  the roads designed below do what they are meant to (long flight, stops both ways, separating).

The FMU (issue #14's tolerances): every output within 1e-7 of that output's peak |value| in the
reference, contact_l/contact_r equal to the reference's contact state at each communication point,
and the logged mode switches (category logEvents) the reference's, in order, with times within
1e-9 s. Communication points within 1e-9 s of an event are left out of the point comparisons: at a
switch that falls on a point, which side of it a get returns is a convention, not physics.

The FMU is driven as the FMU sees a road: at each communication point the inputs are set, the
outputs read, then each input's slope over the coming step is set with
fmi2SetRealInputDerivatives (order 1) and the step taken, so the FMU ramps the inputs linearly
across the step; the reference integrates exactly that ramp. The outputs at t_n are x(t_n) with the
inputs set at t_n.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass

import numpy as np
import pytest
import scipy.linalg
import scipy.optimize
from fmpy.fmi2 import fmi2Warning

import reference as ref
import tyre_reference as tr
from fmu_driver import Slave, instances

H = 1e-3
OUTPUT_TOL = 1e-7       # of each output's peak
EVENT_TOL = 1e-9        # s
STEP_SIZE_TOL = 1e-9    # of each output's peak: 1 ms against 20 ms steps
LINEAR_TOL = 1e-9       # of each output's peak: the linear tyre against the study's exact solution
ZERO_ATOL = 1e-12       # SI: signals that are identically zero (e.g. Fstop without stops)

EVENT_RE = re.compile(
    r"t = (\S+) s: (left|right) (tyre|stop) (contact|air|separating|free|jounce|rebound)"
    r" -> (contact|air|separating|free|jounce|rebound)"
)
NUMBER_RE = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")


# --------------------------------------------------------------------------------------------------
# Scenarios
# --------------------------------------------------------------------------------------------------

def ledge(height, start=0.5, duration=0.005):
    """The left road drops by `height` within `duration` (a ledge or kerb down) and stays down."""
    return tr.PiecewiseLinearRoad(
        ((-1.0, 0.0), (start, 0.0), (start + duration, -height), (1e6, -height)),
        ((-1.0, 0.0), (1e6, 0.0)),
    )


# Triangular bumps of 0.1 m over 40 ms, peak in the middle, corners on a 20 ms grid: left at 0.30
# and 1.00 s, right at 0.34 (right after the left one, as on the double bump) and 0.96 s (before
# the left one). Each pair throws a wheel into the air (the reference's events are checked below).
TRIANGLES = tr.PiecewiseLinearRoad(
    tr.triangular_bumps([(0.30, 0.04, 0.1), (1.00, 0.04, 0.1)]),
    tr.triangular_bumps([(0.34, 0.04, 0.1), (0.96, 0.04, 0.1)]),
)
STOPS = {"k_stop": 5e5, "clearance_jounce": 0.03, "clearance_rebound": 0.03}
KICK = {"zv_dot_start": -0.5, "theta_v_dot_start": 0.3, "za_dot_start": 1.5, "theta_a_dot_start": 6.0}


@dataclass(frozen=True)
class Scenario:
    road: object                 # reference.Road or tyre_reference.PiecewiseLinearRoad
    stop_time: float
    params: tuple = ()           # overrides of tyre_reference.tyre_params, as items
    step: float = H
    start: tuple = ()            # *_start parameters, as items
    set_lift_off: bool = True    # False: leave the FMU's tyre_lift_off at its default

    @property
    def p(self):
        return tr.tyre_params(**dict(self.params))

    def points(self):
        return np.arange(int(round(self.stop_time / self.step)) + 1) * self.step

    def inputs(self):
        t = self.points()
        if isinstance(self.road, tr.PiecewiseLinearRoad):
            return self.road.sampled(t)
        return tr.sampled(self.road, t)

    def x0(self):
        start = dict(self.start)
        return np.array([start.get(name, 0.0) for name in ref.START_NAMES])


def lift(**extra):
    return tuple(sorted({"tyre_lift_off": True, **extra}.items()))


SCENARIOS = {
    # 1. The study's double bump (docs: the linear right tyre would pull with -3.5 kN): both wheels
    #    leave the road, each for 12-19 ms.
    "double_bump": Scenario(ref.double_bump_road(), 5.0, lift()),
    # 2. A wheel in the air for long. With the study's vehicle a wheel does not stay off the road
    #    for long at g = 9.81: its axle side falls back within 50-110 ms off a 0.15-0.3 m ledge
    #    (axle tramp at 11.7 Hz; it takes a 0.6 m drop to reach 220 ms). Off a 0.15 m ledge in lunar
    #    gravity (g = 1.62 m/s2, also the g parameter's test) the left wheel flies for ~310 ms.
    "ledge_low_g": Scenario(ledge(0.15), 2.5, lift(g=1.62)),
    # Bump stops with lift-off: off a 0.3 m ledge the left wheel hangs in rebound, lands in jounce,
    #    flies again for ~210 ms.
    "ledge_stops": Scenario(ledge(0.3), 2.5, lift(**STOPS)),
    # Tyre damping: on the double bump every lift-off goes through 'separating' (the damper pulls
    #    the load to zero while the tyre is still compressed), and back to contact from there.
    "double_bump_ct": Scenario(ref.double_bump_road(), 3.0, lift(c_t=2000.0)),
    # Off the 0.3 m ledge with c_t: the road rate jumps to -60 m/s at t = 0.5 s, so the load is
    #    negative at once: separating at the communication point itself, then air, then contact.
    "ledge_ct": Scenario(ledge(0.3), 2.0, lift(c_t=2000.0)),
    # Free vibration from a kick, no damping, stops on: both wheels and both stops switch often.
    "kick_stops": Scenario(tr.PiecewiseLinearRoad(((-1.0, 0.0), (1e6, 0.0)), ((-1.0, 0.0), (1e6, 0.0))),
                           1.0, lift(c=0.0, k_stop=5e5, clearance_jounce=0.02, clearance_rebound=0.02),
                           start=tuple(sorted(KICK.items()))),
    # 3. Triangular bumps on a 20 ms grid, stepped at 1 ms and at 20 ms.
    "triangles_1ms": Scenario(TRIANGLES, 1.6, lift()),
    "triangles_20ms": Scenario(TRIANGLES, 1.6, lift(), step=0.02),
    # 4. The linear tyre (the default): parameters all left at their defaults.
    "linear_double_bump": Scenario(ref.double_bump_road(), 5.0, (), set_lift_off=False),
}
FMU_COMPARED = ["double_bump", "ledge_low_g", "ledge_stops", "double_bump_ct", "ledge_ct", "kick_stops",
                "triangles_1ms", "triangles_20ms"]


@functools.lru_cache(maxsize=None)
def reference_run(name) -> tr.Run:
    sc = SCENARIOS[name]
    u, slopes = sc.inputs()
    return tr.simulate(sc.points(), u, slopes, sc.p, x0=sc.x0())


@functools.lru_cache(maxsize=None)
def reference_outputs(name) -> dict:
    return reference_run(name).outputs()


# --------------------------------------------------------------------------------------------------
# The reference by itself
# --------------------------------------------------------------------------------------------------

def foh_states(p, t, u, slopes, x0=None):
    """reference.py's linear model integrated exactly over each ramped step (reference.foh_matrices)."""
    x = np.zeros((len(t), 8))
    if x0 is not None:
        x[0] = x0
    cache = {}
    for n in range(len(t) - 1):
        h = t[n + 1] - t[n]
        if h not in cache:
            cache[h] = ref.foh_matrices(p, h)
        phi, g0, g1 = cache[h]
        x[n + 1] = phi @ x[n] + g0 @ u[n] + g1 @ slopes[n]
    return x


@pytest.mark.parametrize("extra", [{}, {"c_t": 800.0, "g": 3.0}], ids=["defaults", "tyre_damping"])
def test_reference_with_the_linear_tyre_and_no_stops_is_the_studys_linear_model(extra):
    road = ref.double_bump_road()
    t = np.arange(3001) * H
    u, slopes = tr.sampled(road, t)
    # An actuator force ramping up and down on the left as well, so every input takes part.
    u[:, 4] = np.interp(t, [0.0, 0.9, 1.1, 1.6], [0.0, 0.0, 800.0, 0.0])
    slopes = tr.chord_slopes(t, u)
    p = tr.tyre_params(**extra)
    run = tr.simulate(t, u, slopes, p)
    assert run.events == []
    x = foh_states(p, t, u, slopes)
    expected = ref.outputs(x.T, u.T, p)
    got = run.outputs()
    ref.assert_signals_close(got, expected, ref.OUTPUT_NAMES, LINEAR_TOL, "tyre reference vs linear expm")
    fs = tr.static_load(p)
    for side in "lr":
        np.testing.assert_allclose(got[f"Fz_{side}"], fs + expected[f"Ft_{side}"], rtol=0, atol=1e-7)
        assert np.array_equal(got[f"contact_{side}"], got[f"Fz_{side}"] >= 0)
        assert np.all(got[f"Fstop_{side}"] == 0)
    # On this road both linear loads go negative (the right one to about -3.5 kN, docs/model.md).
    assert got["Fz_r"].min() < -3000 and got["Fz_l"].min() < 0
    assert {side for _, side, _ in run.sign_changes} == {"left", "right"}


@pytest.mark.parametrize("stops", [{}, {"k_stop": 5e5, "clearance_jounce": 0.02, "clearance_rebound": 0.02}],
                         ids=["lift_off", "lift_off_and_stops"])
def test_reference_conserves_energy_without_damping(stops):
    t = np.arange(2001) * H
    u, slopes = np.zeros((len(t), 6)), np.zeros((len(t) - 1, 6))
    x0 = np.array([0.02, -0.01, 0.0, 0.0, -0.5, 0.3, 1.5, 6.0])
    p = tr.tyre_params(tyre_lift_off=True, c=0.0, c_t=0.0, **stops)
    run = tr.simulate(t, u, slopes, p, x0=x0)
    kinds = {(e.side, e.element, e.before, e.after) for e in run.events}
    for side in tr.SIDES:
        assert (side, "tyre", "contact", "air") in kinds and (side, "tyre", "air", "contact") in kinds
        if stops:
            assert {(side, "stop", "free", "jounce"), (side, "stop", "free", "rebound")} <= kinds
    energy = tr.energy(run.x.T, run.u.T, p)
    drift = np.max(np.abs(energy - energy[0]))
    assert drift <= 1e-9 * energy[0], f"energy drifts by {drift:.3e} J of {energy[0]:.6g} J"


def exact_switching_function(p, mode, key, x0, u0, slope):
    """tau -> the switching function `key` on the exact solution of the mode's affine system
    dx/dt = A x + B u + e from x0 with u = u0 + slope tau (expm of the augmented matrix)."""
    a, b, e = tr.affine(p, mode)
    m = np.zeros((21, 21))
    m[:8, :8] = a
    m[:8, 8:14] = b
    m[:8, 20] = e
    m[8:14, 14:20] = np.eye(6)
    z0 = np.concatenate([x0, u0, slope, [1.0]])
    gx, gu, g0 = tr.switch_rows(p)[key]

    def g(tau):
        z = scipy.linalg.expm(m * tau) @ z0
        return gx @ z[:8] + gu @ z[8:14] + g0

    return g


KIND_OF_ELEMENT = {"tyre": ("F", "delta"), "stop": ("sigma_j", "sigma_r")}


@pytest.mark.parametrize("name", ["double_bump", "ledge_low_g", "ledge_stops", "double_bump_ct", "kick_stops",
                                  "triangles_1ms"])
def test_reference_events_are_roots_of_the_exact_solution(name):
    run = reference_run(name)
    t = run.t
    assert run.events
    # Each element's states chain: every switch starts from the state the last one ended in.
    last = {}
    for event in run.events:
        key = (event.side, event.element)
        start = tr.CONTACT if event.element == "tyre" else tr.FREE
        assert event.before == last.get(key, start), event
        assert event.after != event.before
        last[key] = event.after
    times = run.event_times()
    assert np.all(np.diff(times) >= 0)

    checked = 0
    for te, xe, ue, key in run.event_states:
        n = int(np.searchsorted(t, te, side="right")) - 1
        if np.any((times >= t[n]) & (times < te)):
            continue  # another switch since the communication point: start state unknown here
        g = exact_switching_function(run.p, run.modes[n], key, run.x[n], run.u[n], run.slopes[n])
        lo, hi = max(te - t[n] - 1e-7, 0.0), min(te - t[n] + 1e-7, t[n + 1] - t[n])
        assert g(lo) * g(hi) < 0, (te, key, g(lo), g(hi))
        root = t[n] + scipy.optimize.brentq(g, lo, hi, xtol=1e-15, rtol=4 * np.finfo(float).eps)
        assert abs(root - te) <= 1e-10, f"{key} at {te!r}: exact root at {root!r}"
        checked += 1
    assert checked >= len(run.event_states) // 2


def air_times(run, side):
    """Durations off the road (contact -> ... -> contact) of one wheel."""
    out, left_at = [], None
    for event in run.events:
        if event.side != side or event.element != "tyre":
            continue
        if event.before == tr.CONTACT:
            left_at = event.t
        if event.after == tr.CONTACT and left_at is not None:
            out.append(event.t - left_at)
            left_at = None
    return out


def test_the_designed_roads_do_what_they_are_meant_to():
    kinds = {name: {(e.side, e.element, e.before, e.after) for e in reference_run(name).events}
             for name in SCENARIOS}
    # The study's road with lift-off: both wheels leave the road.
    assert air_times(reference_run("double_bump"), "left") and air_times(reference_run("double_bump"), "right")
    # A wheel off the road for hundreds of ms.
    assert max(air_times(reference_run("ledge_low_g"), "left")) > 0.3
    # Stops both ways, with the wheel in the air too.
    assert {("left", "stop", "free", "jounce"), ("left", "stop", "free", "rebound"),
            ("left", "tyre", "contact", "air")} <= kinds["ledge_stops"]
    assert max(air_times(reference_run("ledge_stops"), "left")) > 0.2
    # Separating, and both ways out of it.
    assert {("left", "tyre", "contact", "separating"), ("right", "tyre", "contact", "separating"),
            ("left", "tyre", "separating", "contact")} <= kinds["double_bump_ct"]
    first, second = reference_run("ledge_ct").events[:2]
    assert (first.t, first.side, first.before, first.after) == (0.5, "left", "contact", "separating")
    assert (second.side, second.before, second.after) == ("left", "separating", "air")
    # Both stops and both wheels.
    for side in tr.SIDES:
        assert {(side, "stop", "free", "jounce"), (side, "stop", "free", "rebound"),
                (side, "tyre", "contact", "air")} <= kinds["kick_stops"]
    # The triangles: lift-offs on both sides, and the two grids give the same events.
    for side in tr.SIDES:
        assert air_times(reference_run("triangles_1ms"), side)
    fine, coarse = reference_run("triangles_1ms").events, reference_run("triangles_20ms").events
    assert [(e.side, e.element, e.before, e.after) for e in fine] == \
        [(e.side, e.element, e.before, e.after) for e in coarse]
    assert np.max(np.abs(np.array([e.t for e in fine]) - [e.t for e in coarse])) <= 1e-10


# --------------------------------------------------------------------------------------------------
# The FMU
# --------------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def tyre_fmu(model_description, unzipdir):
    """A factory of instances of the packaged FMU (freed at the end of the module), once it has the
    issue's variables; an FMU packaged before them fails every comparison here."""
    names = {v.name for v in model_description.modelVariables}
    missing = [n for n in (*tr.TYRE_OUTPUT_NAMES, *tr.BOOLEAN_OUTPUT_NAMES, *tr.EXTRA_DEFAULTS, "tyre_lift_off")
               if n not in names]
    if missing:
        pytest.fail(f"the packaged FMU has no {', '.join(missing)}: it predates tyre lift-off and bump stops "
                    f"(issue #14); rebuild it (`cargo xtask test`)", pytrace=False)
    yield from instances(Slave, unzipdir, model_description)


@dataclass
class FmuRun:
    outputs: dict      # name -> (N+1,) at the communication points
    events: list       # [tr.Event] parsed from logEvents
    messages: list     # (status, category, message)


def run_fmu(make, scenario: Scenario, names=tr.REAL_OUTPUT_NAMES) -> FmuRun:
    t = scenario.points()
    u, slopes = scenario.inputs()
    p = scenario.p
    slave = make()
    fmu = slave.fmu
    fmu.setDebugLogging(True, ["logEvents"])
    fmu.setupExperiment(startTime=float(t[0]))
    if scenario.params:
        slave.set(**tr.fmu_real_parameters(p))
    if scenario.start:
        slave.set(**dict(scenario.start))
    if scenario.set_lift_off:
        fmu.setBoolean([slave.vr["tyre_lift_off"]], [bool(p["tyre_lift_off"])])
    fmu.enterInitializationMode()
    slave.set_inputs(u[0])
    fmu.exitInitializationMode()

    vin = [slave.vr[n] for n in ref.INPUT_NAMES]
    vout = [slave.vr[n] for n in names]
    vbool = [slave.vr[n] for n in tr.BOOLEAN_OUTPUT_NAMES]
    orders = [1] * len(vin)
    reals, bools = [], []
    last = len(t) - 1
    for n in range(len(t)):
        fmu.setReal(vin, list(u[n]))
        reals.append(fmu.getReal(vout))
        bools.append(fmu.getBoolean(vbool))
        if n == last:
            break
        fmu.setRealInputDerivatives(vin, orders, list(slopes[n]))
        fmu.doStep(currentCommunicationPoint=float(t[n]), communicationStepSize=float(t[n + 1] - t[n]))
    reals, bools = np.array(reals), np.array(bools, dtype=bool)
    outputs = {name: reals[:, i] for i, name in enumerate(names)}
    outputs.update({name: bools[:, i] for i, name in enumerate(tr.BOOLEAN_OUTPUT_NAMES)})
    events = []
    for _, category, message in slave.messages:
        if category == "logEvents":
            m = EVENT_RE.fullmatch(message.strip())
            assert m, f"logEvents message not in the issue's format: {message!r}"
            events.append(tr.Event(float(m[1]), m[2], m[3], m[4], m[5]))
    return FmuRun(outputs, events, list(slave.messages))


@pytest.fixture(scope="module")
def fmu_runs(tyre_fmu):
    """Scenario name -> FmuRun, each run once per module."""
    cache = {}

    def get(name):
        if name not in cache:
            cache[name] = run_fmu(tyre_fmu, SCENARIOS[name])
        return cache[name]

    return get


def assert_events_equal(got, expected, label, tol=EVENT_TOL):
    def describe(events):
        return "\n    ".join(e.message() for e in events) or "(none)"

    same = len(got) == len(expected) and all(
        (g.side, g.element, g.before, g.after) == (e.side, e.element, e.before, e.after) and abs(g.t - e.t) <= tol
        for g, e in zip(got, expected))
    if not same:
        worst = ""
        if len(got) == len(expected):
            worst = f"\n  largest time difference {max(abs(g.t - e.t) for g, e in zip(got, expected)):.3e} s"
        pytest.fail(f"{label}: events differ (tolerance {tol:.0e} s){worst}\n  got:\n    {describe(got)}\n"
                    f"  expected:\n    {describe(expected)}", pytrace=False)


def compare_outputs(got, expected, keep, names, tol, label):
    ref.assert_signals_close({n: np.asarray(got[n])[keep] for n in names},
                             {n: np.asarray(expected[n])[keep] for n in names},
                             names, tol, label, atol=ZERO_ATOL)


def assert_booleans_equal(got, expected, keep, t, label):
    bad = []
    for name in tr.BOOLEAN_OUTPUT_NAMES:
        differ = np.flatnonzero((np.asarray(got[name]) != np.asarray(expected[name])) & keep)
        if len(differ):
            bad.append(f"{name} differs at {len(differ)} points, first at t = {t[differ[0]]!r} "
                       f"(FMU {bool(got[name][differ[0]])}, reference {bool(expected[name][differ[0]])})")
    assert not bad, f"{label}\n  " + "\n  ".join(bad)


@pytest.mark.parametrize("name", FMU_COMPARED)
def test_fmu_matches_the_reference(fmu_runs, name):
    run = reference_run(name)
    expected = reference_outputs(name)
    got = fmu_runs(name)
    keep = ~run.near_event(EVENT_TOL)
    assert_events_equal(got.events, run.events, name)
    compare_outputs(got.outputs, expected, keep, tr.REAL_OUTPUT_NAMES, OUTPUT_TOL, name)
    assert_booleans_equal(got.outputs, expected, keep, run.t, name)


@pytest.mark.parametrize("name", [n for n in FMU_COMPARED if SCENARIOS[n].p["c_t"] == 0])
def test_fmu_never_separates_without_tyre_damping(fmu_runs, name):
    """docs/model.md: "With c_t = 0 (the study's) F_lin = k_t delta_t and the wheel is simply in
    contact or in the air": at a lift-off delta_t is zero with F_lin, and goes negative with it, so
    the table's "to separating if delta_t > 0" must not be taken on a rounding-level delta_t."""
    separating = [e.message() for e in fmu_runs(name).events if tr.SEPARATING in (e.before, e.after)]
    assert separating == [], f"{name} (c_t = 0):\n  " + "\n  ".join(separating)


def test_fmu_at_20_ms_steps_is_the_fmu_at_1_ms(fmu_runs):
    """Triangles with corners on the 20 ms grid: the input is the same ramp whether the FMU steps
    every 1 ms or every 20 ms, and each step is exact, so the two agree at the common points."""
    fine, coarse = fmu_runs("triangles_1ms"), fmu_runs("triangles_20ms")
    every = int(round(0.02 / H))
    t = SCENARIOS["triangles_20ms"].points()
    keep = ~reference_run("triangles_20ms").near_event(EVENT_TOL)
    fine_at = {n: np.asarray(v)[::every] for n, v in fine.outputs.items()}
    assert len(fine_at["zv"]) == len(t)
    compare_outputs(coarse.outputs, fine_at, keep, tr.REAL_OUTPUT_NAMES, STEP_SIZE_TOL, "20 ms vs 1 ms steps")
    assert_booleans_equal(coarse.outputs, fine_at, keep, t, "20 ms vs 1 ms steps")
    assert_events_equal(coarse.events, fine.events, "20 ms vs 1 ms steps")


def test_fmu_energy_is_conserved_without_damping(fmu_runs):
    """The kicked free vibration without damping, through lift-offs and stops: the FMU's own states
    keep the total energy of docs/model.md."""
    sc = SCENARIOS["kick_stops"]
    got = fmu_runs("kick_stops").outputs
    x = np.array([got[n] for n in ref.STATE_NAMES])
    energy = tr.energy(x, np.zeros((6, x.shape[1])), sc.p)
    drift = np.max(np.abs(energy - energy[0]))
    assert drift <= 1e-9 * energy[0], f"energy drifts by {drift:.3e} J of {energy[0]:.6g} J"


# --------------------------------------------------------------------------------------------------
# The linear tyre (tyre_lift_off = false, the default)
# --------------------------------------------------------------------------------------------------

def test_fmu_with_the_linear_tyre_is_the_studys_model(fmu_runs):
    name = "linear_double_bump"
    sc = SCENARIOS[name]
    p = sc.p
    t = sc.points()
    u, slopes = sc.inputs()
    got = fmu_runs(name)
    run = reference_run(name)
    keep = ~run.near_event(EVENT_TOL)
    # The study's linear model, integrated exactly (as today).
    linear = ref.outputs(foh_states(p, t, u, slopes).T, u.T, p)
    compare_outputs(got.outputs, linear, np.ones(len(t), dtype=bool), ref.OUTPUT_NAMES, LINEAR_TOL,
                    "linear tyre vs the study's model")
    compare_outputs(got.outputs, reference_outputs(name), keep, tr.REAL_OUTPUT_NAMES, OUTPUT_TOL,
                    "linear tyre vs the tyre reference")
    assert_booleans_equal(got.outputs, reference_outputs(name), keep, t, "linear tyre")
    assert got.events == [], "no mode switches with the linear tyre and no stops"

    fs = tr.static_load(p)
    out = got.outputs
    for side in "lr":
        # F_z = F_s + F_t, and contact iff F_z >= 0, at every point.
        np.testing.assert_allclose(out[f"Fz_{side}"], fs + out[f"Ft_{side}"], rtol=0, atol=1e-8)
        assert np.array_equal(out[f"contact_{side}"], out[f"Fz_{side}"] >= 0), side
        assert np.all(out[f"Fstop_{side}"] == 0)
    total = out["Fz_l"] + out["Fz_r"]
    np.testing.assert_allclose(out["LTR"], (out["Fz_l"] - out["Fz_r"]) / total, rtol=0, atol=1e-12)
    assert not out["contact_r"].all(), "the right wheel's load goes negative on the double bump"

    # One warning per side whose load goes negative, naming the side, with the time it crossed zero
    # (and the load at the end of that step).
    warnings = [msg for status, category, msg in got.messages
                if status == fmi2Warning and category == "logStatusWarning"]
    for side in tr.SIDES:
        crossings = [tc for tc, s, direction in run.sign_changes if s == side and direction < 0]
        mine = [msg for msg in warnings if re.search(rf"\b{side}\b", msg)]
        if not crossings:
            assert mine == [], (side, mine)
            continue
        assert len(mine) == 1, f"{side}: expected one warning, got {mine}"
        numbers = [float(v) for v in NUMBER_RE.findall(mine[0])]
        closest = min(numbers, key=lambda v: abs(v - crossings[0]), default=float("nan"))
        assert abs(closest - crossings[0]) <= EVENT_TOL, \
            f"{side}: crossing at {crossings[0]!r} s (reference), warning says {mine[0]!r}"
        n = int(np.searchsorted(t, crossings[0]))  # the end of the step in which it crossed
        load = out[f"Fz_{side[0]}"][n]
        assert any(abs(v - load) <= 1e-3 * abs(load) for v in numbers), \
            f"{side}: load at the end of the step {load!r} N not in {mine[0]!r}"
    negative = {s for _, s, direction in run.sign_changes if direction < 0}
    assert len(warnings) == len(negative), warnings
