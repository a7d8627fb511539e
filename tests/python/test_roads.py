"""The three study roads at the study's 1 ms step, against two independent references.

(a) The exact zero-order-hold solution (expm of the augmented matrix), which is what the FMU claims
    to compute: it must agree to 1e-6 of each signal's peak.
(b) The continuous-time solution with the continuous road (solve_ivp, tight tolerances): it differs
    from any sampled-input simulation by the hold itself (about half a step of delay), which for the
    60 ms bumps at 1 ms is up to ~3 % of peak for the ideal ZOH, so 4 % is the bound.

Time semantics (both paths): sample n is t_n = n h. Sample 0 is read right after initialization
with u(t_0) set; sample n >= 1 is read right after doStep(t_{n-1}, h), so it holds x(t_n) while the
input u(t_{n-1}) of that step is still applied (that matters for the outputs with feed-through).
"""

from types import SimpleNamespace

import fmpy
import numpy as np
import pytest

import reference as ref
from fmu_driver import held_inputs, input_signals, reference_outputs, run_steps

H = 1e-3  # the study's step and the FMU's DefaultExperiment step
ZOH_TOL = 1e-6
CONTINUOUS_TOL = 0.04


@pytest.fixture(scope="module", params=list(ref.STUDY_ROADS))
def road_case(request):
    """A road sampled on the 1 ms grid with both references, computed once per road."""
    road = ref.STUDY_ROADS[request.param]
    p = ref.params()
    n = int(round(road.stop_time / H))
    t = np.arange(n + 1) * H  # the same floats FMPy computes as start_time + n * output_interval
    u = road.inputs(t).T  # (n + 1, 6): road heights and analytic rates at each communication point
    u_steps = u[:-1]  # the input held over [t_n, t_n+1)
    x_zoh = ref.zoh_simulate(np.zeros(8), u_steps, H, p)
    x_cont = ref.study_road_continuous(road.name, H)
    return SimpleNamespace(
        road=road, p=p, t=t, u=u, u_steps=u_steps, x_zoh=x_zoh,
        zoh=reference_outputs(x_zoh, held_inputs(u_steps), p),
        # The continuous solution's outputs with the road at that very instant.
        continuous=ref.outputs(x_cont.T, u.T, p),
    )


def test_simulate_fmu_matches_both_references(fmu_path, road_case):
    c = road_case
    result = fmpy.simulate_fmu(
        fmu_path,
        start_time=0.0,
        stop_time=c.road.stop_time,
        # Without this FMPy coarsens the output grid to at most 1000 intervals (8 ms here) and,
        # because the FMU can handle variable steps, would step at that coarser interval.
        output_interval=H,
        input=input_signals(c.t, c.u),
        output=list(ref.OUTPUT_NAMES),
    )
    assert len(result) == len(c.t)
    np.testing.assert_allclose(result["time"], c.t, rtol=0, atol=1e-12)
    got = {name: result[name] for name in ref.OUTPUT_NAMES}
    # All outputs, not only the study's five: the ones with feed-through from the road (za_ddot,
    # f2l, Ft_l, ...) also check that FMPy records each sample with the step's input still held.
    ref.assert_signals_close(got, c.zoh, ref.OUTPUT_NAMES, ZOH_TOL,
                             f"{c.road.name}: simulate_fmu vs exact ZOH solution")
    ref.assert_signals_close(got, c.continuous, ref.ROAD_SIGNALS, CONTINUOUS_TOL,
                             f"{c.road.name}: simulate_fmu vs continuous solution")


def test_step_by_step_matches_zoh_reference(make_slave, road_case):
    """FMU2Slave path, every output (the study's five and all forces, deflections, f1..f4)."""
    c = road_case
    slave = make_slave()
    slave.initialize(inputs=c.u[0])
    got = run_steps(slave, c.u_steps, H)
    ref.assert_signals_close(got, c.zoh, ref.OUTPUT_NAMES, ZOH_TOL,
                             f"{c.road.name}: step by step vs exact ZOH solution")


def test_outputs_follow_inputs_set_at_a_communication_point(make_slave, road_case):
    """Setting the next step's inputs changes the outputs with feed-through right away (before
    the next doStep): they are the state's outputs with the inputs currently set."""
    c = road_case
    slave = make_slave()
    slave.initialize(inputs=c.u[0])
    checked = range(0, len(c.u_steps), 7)  # a spread of points is enough; all of them is slow
    rows = []
    for n, u in enumerate(c.u_steps):
        slave.set_inputs(u)
        if n in checked:
            rows.append(slave.get(*ref.OUTPUT_NAMES))
        slave.step(n * H, H)
    got = dict(zip(ref.OUTPUT_NAMES, np.array(rows).T))
    idx = np.array(list(checked))
    expected = ref.outputs(c.x_zoh[idx].T, c.u_steps[idx].T, c.p)
    ref.assert_signals_close(got, expected, ref.OUTPUT_NAMES, ZOH_TOL,
                             f"{c.road.name}: outputs read after setting the inputs")
