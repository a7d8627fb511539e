"""Input interpolation (canInterpolateInputs): FMPy's `set_input_derivatives=True` gives each input's
slope over the next step with fmi2SetRealInputDerivatives, and the FMU integrates that ramp exactly
(first-order hold).

- On a piecewise-linear road with its corners on the communication grid, the input *is* a ramp on
  every step, so the result must equal the exact first-order-hold solution (scipy expm of the
  augmented matrix) to rounding.
- On the three study roads, the ramps follow the curved road to second order, so the result must
  come within 0.1 % of each signal's peak of the continuous-time solution, where holding the inputs
  costs up to ~3 %.

Outputs recorded after the step from t_n belong to t_n+1, and the FMU's inputs have followed their
ramp there, so they are compared with the reference outputs at (x(t_n+1), u(t_n+1)).

FMPy takes the value and the slope at time t from the table segment that *contains* t, and at a
table point that is the segment ending there: given the road on the communication grid, it would
set the slope of the step before (a backward difference, one step late). The tables here are
therefore sampled LEAD seconds before each communication point, so that the segment FMPy uses is
the step's own chord; what that shift changes is ~LEAD x slope, far below the tolerances.
"""

import fmpy
import numpy as np
import pytest

import reference as ref
from fmu_driver import input_signals

H = 1e-3
CONTINUOUS_TOL = 1e-3
LEAD = 1e-10


def simulate_interpolated(fmu_path, t, inputs_at, stop_time, start_values=None):
    """FMPy with set_input_derivatives=True on the input function `inputs_at(times) -> (6, n)`,
    tabulated LEAD before each communication point t."""
    table_times = t - LEAD
    result = fmpy.simulate_fmu(
        fmu_path, stop_time=stop_time, output_interval=H, input=input_signals(table_times, inputs_at(table_times).T),
        set_input_derivatives=True, start_values=start_values or {}, output=list(ref.OUTPUT_NAMES),
    )
    assert np.allclose(result["time"], t, rtol=0, atol=1e-12)
    return result


def test_pinned_fmpy_still_needs_the_derivative_buffer_workaround(fmu_path):
    """See conftest.fmpy_input_derivatives: without it, FMPy 0.3.32 fails before calling the FMU."""
    t = np.arange(11) * H
    with pytest.raises(ValueError, match="same size"):
        simulate_interpolated(fmu_path, t, lambda times: np.zeros((6, len(times))), t[-1])


@pytest.mark.parametrize("road_name", list(ref.STUDY_ROADS))
@pytest.mark.usefixtures("fmpy_input_derivatives")
def test_study_roads_within_a_tenth_of_a_percent_of_the_continuous_solution(fmu_path, road_name):
    road = ref.STUDY_ROADS[road_name]
    p = ref.params()
    t = np.arange(int(round(road.stop_time / H)) + 1) * H
    u = road.inputs(t).T
    result = simulate_interpolated(fmu_path, t, road.inputs, road.stop_time)
    continuous = ref.outputs(ref.study_road_continuous(road_name, H).T, u.T, p)
    ref.assert_signals_close(result, continuous, ref.ROAD_SIGNALS, CONTINUOUS_TOL, label=road_name)


@pytest.mark.usefixtures("fmpy_input_derivatives")
def test_piecewise_linear_road_is_exact(fmu_path):
    p = ref.params(c_t=500.0)  # tyre damping on, so the rate inputs matter too
    stop_time = 1.5
    t = np.arange(int(round(stop_time / H)) + 1) * H
    # Corners on the grid: a ramp up on the left, a later and steeper one on the right, an actuator
    # force following the left road; the rate inputs ramp too (between values unrelated to the
    # heights: each input is just a piecewise-linear signal here).
    corners = {
        0: ([0.0, 0.2, 0.5, 1.0], [0.0, 0.0, 0.04, 0.04]),
        1: ([0.0, 0.3, 0.45, 1.2], [0.0, 0.0, -0.03, 0.01]),
        2: ([0.0, 0.2, 0.5, 0.8], [0.0, 0.13, 0.13, 0.0]),
        3: ([0.0, 0.3, 0.45, 1.2], [0.0, -0.2, 0.05, 0.05]),
        5: ([0.0, 0.2, 0.5, 1.0], [0.0, 0.0, 120.0, 120.0]),
    }

    def inputs_at(times):
        u = np.zeros((6, len(times)))
        for i, (knots, values) in corners.items():
            u[i] = np.interp(times, knots, values)
        return u

    result = simulate_interpolated(fmu_path, t, inputs_at, stop_time, start_values={"c_t": 500.0})
    u = inputs_at(t).T
    phi, gamma0, gamma1 = ref.foh_matrices(p, H)
    gamma1 = gamma1 / H  # for the increment u[n + 1] - u[n]
    x = np.zeros((len(t), 8))
    for n in range(len(t) - 1):
        x[n + 1] = phi @ x[n] + gamma0 @ u[n] + gamma1 @ (u[n + 1] - u[n])
    expected = ref.outputs(x.T, u.T, p)
    # Exact but for the LEAD shift at the corners (~LEAD/H = 1e-7 of a slope change).
    ref.assert_signals_close(result, expected, ref.OUTPUT_NAMES, 1e-6, label="piecewise linear", atol=1e-12)
