"""ISO 2631-1 comfort in Model Exchange: FMPy's CVode integrates the FMU's 27 comfort states (the
Wk and We filters' states, the integrals of aw^2 and aw_z^4, Eq. 3's running mean square) beside the
vehicle's eight, and its comfort outputs are Co-Simulation's, which integrates the same filters and
statistics exactly inside each step (docs/model.md, "Comfort in Model Exchange"): the exact reference.

Both runs hold the road's value at each grid point over the step that starts there: Co-Simulation
as FMPy's input on the communication grid does, Model Exchange through a step table with an input
event at every point, where FMPy stops and restarts CVode (test_model_exchange.py's
test_fmpy_cvode_with_an_input_event_at_every_step_as_fmpy_is), so both solve the same problem.

FMI 3.0's Jacobian of the comfort derivatives and outputs, directional and adjoint, is that of
central differences of its own derivatives and outputs (tests/model_exchange/comfort.rs checks FMI
2.0's and the ModelStructure).

The r.m.s., the running r.m.s. and VDV agree to 1e-6 of their values along the whole run. MTVV in
Model Exchange is the largest running r.m.s. at the points the FMU is told of (FMPy completes a step
at each output point and event, the grid here), Co-Simulation's the largest anywhere: the running
mean square m is smooth, so at its maximum it falls short by at most max|m''| (h/2)^2 / 2 with h the
grid step (of sqrt(m): half that over MTVV), bounded from the run itself: at h = 2 ms 5e-6 of MTVV on
the sinusoidal road (3e-9 seen) and 2.3e-4 on the obstacle's shock (4.5e-5 seen). The statistics
came within 3.4e-7 (rtol 1e-10).
"""

from ctypes import c_double

import numpy as np
import pytest
import fmpy

import reference as ref
from fmu_driver import input_signals
from test_fmi3_fmpy import assert_adjoint_is_the_transposed_product, jacobian, make_fmi3  # noqa: F401 (a fixture)

H = 2e-3          # the grid: communication step, output interval, input events
STOP = 2.0        # both roads' response is under way: the sine's resonance, the obstacle at 1 s
RTOL = 1e-10
STATISTICS = ("aw_z_rms", "aw_seat_rms", "aw_roll_rms", "aw_z_running_rms", "vdv_z")
WEIGHTED = ("aw_z", "aw_seat", "aw_roll")


def runs(path, road_name):
    """Co-Simulation and Model Exchange on the road held over each step of the grid."""
    road = ref.STUDY_ROADS[road_name]
    t = np.arange(int(round(STOP / H)) + 1) * H
    u = road.inputs(t).T  # (N+1, 6): held from each point over the next step
    names = list(WEIGHTED + STATISTICS + ("aw_z_mtvv",))
    cs = fmpy.simulate_fmu(path, fmi_type="CoSimulation", stop_time=STOP, step_size=H, output_interval=H,
                           input=input_signals(t, u), output=names, record_events=False)
    # The step table: [t0, t1) holds u0, [t1, t2) u1, ...: two rows at each inner point.
    times = np.concatenate([[t[0]], np.repeat(t[1:-1], 2), [t[-1]]])
    values = np.repeat(u[:-1], 2, axis=0)
    me = fmpy.simulate_fmu(path, fmi_type="ModelExchange", solver="CVode", relative_tolerance=RTOL,
                           stop_time=STOP, output_interval=H, input=input_signals(times, values), output=names,
                           record_events=False)
    # Both on the grid (the ME result may repeat a point at an event: keep the last row of each time).
    last = np.concatenate([me["time"][1:] != me["time"][:-1], [True]])
    me = me[last]
    assert len(cs) == len(me) == len(t) and np.allclose(me["time"], t, atol=1e-9) and np.allclose(cs["time"], t, atol=1e-9)
    return cs, me


@pytest.fixture(scope="module", params=["fmi2", "fmi3"])
def version_path(request, fmu_path, fmi3_fmu_path):
    return request.param, fmu_path if request.param == "fmi2" else fmi3_fmu_path


@pytest.mark.parametrize("road_name", ["sinusoidal", "obstacle"])
def test_model_exchange_comfort_is_co_simulations(version_path, road_name):
    version, path = version_path
    cs, me = runs(path, road_name)
    for name in STATISTICS:
        expected, got = cs[name], me[name]
        assert expected[-1] > 1e-3, f"{road_name}: {name} = {expected[-1]}, the road excites it"
        # Relative to the value, once it is under way (the statistics start at 0).
        under_way = expected > 1e-3 * expected[-1]
        worst = np.max(np.abs(got - expected)[under_way] / expected[under_way])
        print(f"\n{version} {road_name} {name}: worst {worst:.2e} relative")
        assert worst < 1e-6, f"{version} {road_name}: {name} off Co-Simulation's by {worst:.2e}"
    for name in WEIGHTED:
        peak = np.max(np.abs(cs[name]))
        worst = np.max(np.abs(me[name] - cs[name])) / peak
        assert worst < 1e-6, f"{version} {road_name}: {name} off Co-Simulation's by {worst:.2e} of its peak"
    # MTVV: Model Exchange's is the largest running r.m.s. at the grid points, to the solver's error,
    # and below Co-Simulation's by no more than the bound m's curvature gives between them.
    m = cs["aw_z_running_rms"] ** 2
    sampled = np.sqrt(np.maximum.accumulate(me["aw_z_running_rms"] ** 2))
    assert np.all(np.abs(me["aw_z_mtvv"] - sampled) <= 1e-6 * sampled + 1e-12), f"{version} {road_name}"
    curvature = np.max(np.abs(np.diff(m, 2))) / H**2
    bound = curvature * (H / 2) ** 2 / 2 / (2 * cs["aw_z_mtvv"][-1])  # of sqrt(m): δ/(2 sqrt m)
    shortfall = cs["aw_z_mtvv"][-1] - me["aw_z_mtvv"][-1]
    print(f"{version} {road_name} MTVV: {shortfall / cs['aw_z_mtvv'][-1]:.2e} below, bound {bound / cs['aw_z_mtvv'][-1]:.2e}")
    assert -1e-6 * cs["aw_z_mtvv"][-1] <= shortfall <= bound + 1e-6 * cs["aw_z_mtvv"][-1]
    assert bound < 5e-4 * cs["aw_z_mtvv"][-1]


def test_fmi3_comfort_jacobian_is_central_differences_and_the_adjoint_its_transpose(make_fmi3,
                                                                                 fmi3_model_description):
    md = fmi3_model_description
    me = make_fmi3(model_exchange=True)
    me.initialize()
    nx = md.numberOfContinuousStates
    knowns = [d.variable.derivative.valueReference for d in md.derivatives]
    outputs = STATISTICS + WEIGHTED
    unknowns = [d.variable.valueReference for d in md.derivatives[8:]] + [me.vr[n] for n in outputs]
    # The vehicle's states of the study roads' order, filter states ±1, the integrals positive.
    rng = np.random.default_rng(2631)
    x = np.concatenate([rng.normal(size=8) * 0.02, rng.uniform(-1, 1, 22), rng.uniform(0.1, 10, 5)])
    me.fmu.setTime(2.0)

    def at(state):
        me.fmu.setContinuousStates((c_double * nx)(*state), nx)
        rates = (c_double * nx)()
        me.fmu.getContinuousStateDerivatives(rates, nx)
        return np.concatenate([np.array(rates)[8:], me.get(*outputs)])

    at(x)
    j = jacobian(me.fmu, unknowns, knowns)
    for k in range(nx):
        h = 1e-5 * max(abs(x[k]), 1e-2)
        step = np.eye(nx)[k] * h
        plus, minus = at(x + step), at(x - step)
        difference = (plus - minus) / (2 * h)
        size = np.maximum(np.abs(plus), np.abs(minus)) / h
        bad = np.abs(j[:, k] - difference) > 1e-6 * np.abs(difference) + 1e-9 * size
        assert not bad.any(), f"column {k}: {j[bad, k]} vs central differences {difference[bad]}"
    assert np.count_nonzero(j[:, 8:]) > 50, "the comfort states move the comfort unknowns"
    at(x)
    assert_adjoint_is_the_transposed_product(me.fmu, unknowns, knowns, j, "comfort")
