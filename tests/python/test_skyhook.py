"""The closed-loop example examples/skyhook.py: a skyhook controller in an FMPy master loop that
reads the body's heave velocity and roll rate and writes the actuator forces Fa_l, Fa_r.

- With c_sky = 0 the loop must be the passive vehicle, bit for bit: the same samples fmpy.simulate_fmu
  records on the same road (for the outputs that do not feed through from the road inputs: there the
  two masters pair a sample with different inputs, see below).
- With the example's c_sky on the sinusoidal road, the body's RMS and peak acceleration must drop
  clearly (the run gives about -38 % and -40 %; the bounds leave room), and roll with them.
- The forces must be the skyhook law of the recorded velocities, with the sign that opposes them.
"""

import subprocess
import sys
from pathlib import Path

import fmpy
import numpy as np
import pytest

import reference as ref
from fmu_driver import input_signals

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "skyhook.py"


@pytest.fixture(scope="module")
def skyhook(skyhook_example):
    return skyhook_example


@pytest.fixture(scope="module")
def passive(skyhook, fmu_path):
    return skyhook.simulate(fmu_path, c_sky=0.0)


@pytest.fixture(scope="module")
def active(skyhook, fmu_path):
    return skyhook.simulate(fmu_path, c_sky=skyhook.C_SKY)


def test_without_gain_the_loop_is_fmpys_passive_run_bit_for_bit(skyhook, fmu_path, passive):
    """The loop samples t_n after setting u(t_n); simulate_fmu samples t_n after the step from t_n-1,
    with u(t_n-1) still set. The state is the same either way, and so is every recorded output that
    depends on the state and the actuator forces only (none of them on the road inputs directly),
    so these must agree exactly."""
    t = passive["time"]
    road = skyhook.sinusoidal_road(t)  # z0l, z0r, dz0l, dz0r; the actuator forces stay 0
    u = np.column_stack([road.get(name, np.zeros(len(t))) for name in ref.INPUT_NAMES])
    reference = fmpy.simulate_fmu(fmu_path, stop_time=skyhook.STOP_TIME, output_interval=skyhook.H,
                                  input=input_signals(t, u), output=list(skyhook.RECORDED))
    np.testing.assert_array_equal(reference["time"], t)
    for name in skyhook.RECORDED:
        np.testing.assert_array_equal(passive[name], reference[name], err_msg=name)
    assert not np.any(passive["Fa_l"]) and not np.any(passive["Fa_r"])


def test_forces_are_the_skyhook_law_opposing_the_body_velocity(skyhook, active):
    d = 0.47  # the FMU's default lever arm, which the example reads from the FMU
    v_l = active["zv_dot"] + d * active["theta_v_dot"]
    v_r = active["zv_dot"] - d * active["theta_v_dot"]
    np.testing.assert_array_equal(active["Fa_l"], -skyhook.C_SKY * v_l)
    np.testing.assert_array_equal(active["Fa_r"], -skyhook.C_SKY * v_r)
    # They do work against the body: the power F v is never positive.
    assert np.all(active["Fa_l"] * v_l <= 0) and np.all(active["Fa_r"] * v_r <= 0)
    assert 2000 < np.max(np.abs(active["Fa_r"])) < 3000  # N: the ~2.4 kN the README reports


def test_skyhook_improves_comfort_on_the_sinusoidal_road(skyhook, passive, active):
    p, s = skyhook.metrics(passive), skyhook.metrics(active)
    print("\n" + skyhook.table(p, s, skyhook.C_SKY))
    rms, peak = "RMS zv_ddot (m/s2)", "max |zv_ddot| (m/s2)"
    # Passive: the study's road as in the README (max z̈_v 7.203 m/s2).
    assert p[peak] == pytest.approx(7.203, abs=5e-4)
    assert p[rms] == pytest.approx(4.611, abs=5e-4)
    # Skyhook: 4.310 and 2.879 m/s2, -40 % and -38 %.
    assert s[peak] < 0.7 * p[peak], (s[peak], p[peak])
    assert s[rms] < 0.7 * p[rms], (s[rms], p[rms])
    assert s["max |theta_v| (rad)"] < 0.85 * p["max |theta_v| (rad)"]
    # And it does not buy that with suspension travel on this road (0.0765 m against 0.1166 m).
    assert s["max f3 = |zv - za| (m)"] < p["max f3 = |zv - za| (m)"]


def test_the_example_runs_as_a_script(fmu_path):
    done = subprocess.run([sys.executable, str(EXAMPLE), fmu_path], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert r"| max \|zv_ddot\| (m/s2) | 7.203 | 4.31 | -40.2 % |" in done.stdout, done.stdout
