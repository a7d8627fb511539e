"""Physical behaviour with known answers: rest, static equilibria (derived by hand below), tunable
parameters, initial state and the actuator inputs."""

import numpy as np
import pytest

import reference as ref
from fmu_driver import held_inputs, reference_outputs, run_steps

P = ref.params()
SETTLE_STEP = 0.1
SETTLE_TIME = 20.0  # slowest mode decays at ~1.4 /s (body roll/heave): e^-28 after 20 s
SETTLE_TOL = 1e-9   # relative to the expected static deflection


def constant_input(z0l=0.0, z0r=0.0, fa_l=0.0, fa_r=0.0):
    return np.array([z0l, z0r, 0.0, 0.0, fa_l, fa_r])


def settle(make_slave, u):
    """Outputs after SETTLE_TIME under a constant input, stepped coarsely (the FMU is exact at any
    step size, test_step_size checks that), plus the whole run for a transient comparison."""
    n = int(round(SETTLE_TIME / SETTLE_STEP))
    u_steps = np.tile(u, (n, 1))
    slave = make_slave()
    slave.initialize(inputs=u)
    run = run_steps(slave, u_steps, SETTLE_STEP)
    final = {name: values[-1] for name, values in run.items()}
    x = ref.zoh_simulate(np.zeros(8), u_steps, SETTLE_STEP, P)
    # atol: in these symmetric cases some signals are zero in exact arithmetic (e.g. roll under an
    # equal raise) and only rounding noise remains; 1e-9 (m, rad, N, m/s2) is far below anything
    # physical and far above that noise.
    ref.assert_signals_close(run, reference_outputs(x, held_inputs(u_steps), P),
                             ref.OUTPUT_NAMES, 1e-6, "transient vs expm reference", atol=1e-9)
    return final


def assert_static(final, expected, scale, tol=SETTLE_TOL):
    """final[name] == expected[name] to tol * scale[name]; zero for every rate and acceleration."""
    rates = ("zv_dot", "theta_v_dot", "za_dot", "theta_a_dot")
    bad = []
    for name, value in expected.items():
        if not abs(final[name] - value) <= tol * scale[name]:
            bad.append(f"{name} = {final[name]!r}, expected {value!r} (+- {tol * scale[name]:.1e})")
    for name in rates:
        if not abs(final[name]) <= tol:
            bad.append(f"{name} = {final[name]!r}, expected 0 at rest")
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("h", [1e-3, 0.1, 5.0])
def test_zero_input_stays_exactly_at_rest(make_slave, h):
    """Static equilibrium is the origin (gravity excluded): nothing may move, not even by rounding."""
    slave = make_slave()
    slave.initialize(inputs=np.zeros(6))
    n = int(round(5.0 / h))
    got = run_steps(slave, np.zeros((n, 6)), h)
    moved = {name: float(np.max(np.abs(v))) for name, v in got.items() if np.any(v != 0.0)}
    assert not moved, f"outputs left zero at rest (step {h} s): {moved}"


def test_equal_road_raise_lifts_body_and_axle_by_the_same_amount(make_slave):
    """Both tyres raised by r: the tyres are unloaded again when the axle sits at r, the springs
    when the body does too, so zv = za = r with no roll and no force left anywhere."""
    r = 0.04
    final = settle(make_slave, constant_input(z0l=r, z0r=r))
    force = P["k_t"] * r
    assert_static(
        final,
        {"zv": r, "za": r, "theta_v": 0.0, "theta_a": 0.0, "spring_defl_l": 0.0,
         "spring_defl_r": 0.0, "Fs_l": 0.0, "Fs_r": 0.0, "Ft_l": 0.0, "Ft_r": 0.0,
         "f2l": 0.0, "f2r": 0.0, "f3": 0.0, "zv_ddot": 0.0, "za_ddot": 0.0},
        {"zv": r, "za": r, "theta_v": r / P["b"], "theta_a": r / P["b"], "spring_defl_l": r,
         "spring_defl_r": r, "Fs_l": force, "Fs_r": force, "Ft_l": force, "Ft_r": force,
         "f2l": r, "f2r": r, "f3": r, "zv_ddot": force / P["m_v"], "za_ddot": force / P["m_a"]},
    )


def test_road_difference_rolls_body_and_axle_by_delta_over_track(make_slave):
    """Left road higher by delta (plus a common raise): unloaded tyres need
    za + b theta_a = z0l and za - b theta_a = z0r, so za = (z0l + z0r)/2 and
    theta_a = delta/(2b); unloaded springs need the body to follow, zv = za, theta_v = theta_a.
    Positive delta (left higher) must give positive roll: positive roll lifts the left side."""
    z0l, z0r = 0.03, -0.01
    delta = z0l - z0r
    final = settle(make_slave, constant_input(z0l=z0l, z0r=z0r))
    roll = delta / (2 * P["b"])
    mean = (z0l + z0r) / 2
    assert final["theta_v"] > 0 and final["theta_a"] > 0, "left side higher must roll positive"
    assert_static(
        final,
        {"theta_v": roll, "theta_a": roll, "zv": mean, "za": mean, "f4": roll,
         "Ft_l": 0.0, "Ft_r": 0.0, "Fs_l": 0.0, "Fs_r": 0.0,
         "spring_defl_l": 0.0, "spring_defl_r": 0.0},
        {"theta_v": roll, "theta_a": roll, "zv": delta, "za": delta, "f4": roll,
         "Ft_l": P["k_t"] * delta, "Ft_r": P["k_t"] * delta,
         "Fs_l": P["k"] * delta, "Fs_r": P["k"] * delta,
         "spring_defl_l": delta, "spring_defl_r": delta},
    )


def test_equal_actuator_forces_lift_the_body_by_f_over_k(make_slave):
    """Fa_l = Fa_r = F pushes body up and axle down by the same force, an internal force pair.
    Axle + body together: only the tyres act from outside, so at rest Ft_l + Ft_r = 0, and by
    symmetry Ft_l = Ft_r = 0, so za = 0 and theta_a = 0. Body at rest: Fs_l = -k (zv - za) + F = 0,
    so zv = F/k * 1 (the tyre stiffness does not enter) and the spring stretches by F/k."""
    f = 1500.0
    final = settle(make_slave, constant_input(fa_l=f, fa_r=f))
    lift = f / P["k"]
    assert_static(
        final,
        {"zv": lift, "za": 0.0, "theta_v": 0.0, "theta_a": 0.0, "spring_defl_l": lift,
         "spring_defl_r": lift, "Fs_l": 0.0, "Fs_r": 0.0, "Ft_l": 0.0, "Ft_r": 0.0},
        {"zv": lift, "za": lift, "theta_v": lift / P["d"], "theta_a": lift / P["d"],
         "spring_defl_l": lift, "spring_defl_r": lift, "Fs_l": f, "Fs_r": f, "Ft_l": f, "Ft_r": f},
    )


def test_opposite_actuator_forces_roll_the_body(make_slave):
    """Fa_l = -Fa_r = F: a pure moment 2 F d on the body and -2 F d on the axle. As above the tyres
    end unloaded (za = theta_a = 0) and each spring must cancel its actuator:
    -k (d theta_v) + F = 0 on the left, so theta_v = F/(k d), positive (left pushed up)."""
    f = 1500.0
    final = settle(make_slave, constant_input(fa_l=f, fa_r=-f))
    roll = f / (P["k"] * P["d"])
    assert final["theta_v"] > 0, "pushing the left side up must roll positive"
    assert_static(
        final,
        {"theta_v": roll, "theta_a": 0.0, "zv": 0.0, "za": 0.0,
         "spring_defl_l": f / P["k"], "spring_defl_r": -f / P["k"],
         "Fs_l": 0.0, "Fs_r": 0.0, "Ft_l": 0.0, "Ft_r": 0.0},
        {"theta_v": roll, "theta_a": roll, "zv": roll * P["d"], "za": roll * P["d"],
         "spring_defl_l": f / P["k"], "spring_defl_r": f / P["k"],
         "Fs_l": f, "Fs_r": f, "Ft_l": f, "Ft_r": f},
    )


def test_parameter_change_between_steps_takes_effect_from_the_next_step(make_slave):
    """Sinusoidal road for 2 s; after the step ending at 1 s, stiffer/softer values are set. The
    reference switches (A, B) at exactly that step."""
    h = 1e-3
    n = 2000
    change_at = 1000
    new = {"k": 80000.0, "c": 3000.0, "m_v": 2400.0, "I_ax": 50.0, "k_t": 180000.0,
           "c_t": 400.0, "d": 0.5, "b": 0.8, "m_a": 250.0, "I_vx": 800.0}
    p_new = ref.params(**new)
    road = ref.sinusoidal_road()
    u_steps = road.inputs(np.arange(n) * h).T

    slave = make_slave()
    slave.initialize(inputs=u_steps[0])
    got = run_steps(slave, u_steps, h, param_changes={change_at: new})

    per_step = [P] * change_at + [p_new] * (n - change_at)
    x = ref.zoh_simulate(np.zeros(8), u_steps, h, per_step)
    uh = held_inputs(u_steps)
    # Samples up to change_at were computed with the old values; from change_at + 1 on, the state
    # came from a step with the new values and the outputs use them too.
    before = reference_outputs(x[: change_at + 1], uh[: change_at + 1], P)
    after = reference_outputs(x[change_at + 1:], uh[change_at + 1:], p_new)
    expected = {name: np.concatenate([before[name], after[name]]) for name in ref.OUTPUT_NAMES}
    ref.assert_signals_close(got, expected, ref.OUTPUT_NAMES, 1e-6,
                             "parameter change at t = 1 s vs expm reference switching there")

    # The change must matter, or this test would prove nothing.
    x_unchanged = ref.zoh_simulate(np.zeros(8), u_steps, h, P)
    assert ref.peak_relative_error(x[:, 0], x_unchanged[:, 0]) > 1e-2


def test_initial_state_from_start_parameters_gives_the_free_response(make_slave):
    start = {"zv_start": 0.05, "theta_v_start": -0.02, "za_start": 0.01, "theta_a_start": 0.004,
             "zv_dot_start": -0.3, "theta_v_dot_start": 0.1, "za_dot_start": 0.5,
             "theta_a_dot_start": -0.8}
    x0 = np.array([start[name] for name in ref.START_NAMES])
    h, n = 1e-3, 2000
    u_steps = np.zeros((n, 6))

    slave = make_slave()
    slave.initialize(start_values=start, inputs=u_steps[0])
    # Right after initialization the state outputs are exactly the start values.
    at_start = slave.get_dict(ref.STATE_NAMES)
    assert at_start == dict(zip(ref.STATE_NAMES, x0))

    got = run_steps(slave, u_steps, h)
    x = ref.zoh_simulate(x0, u_steps, h, P)
    ref.assert_signals_close(got, reference_outputs(x, held_inputs(u_steps), P),
                             ref.OUTPUT_NAMES, 1e-6, "free response from the start state")
