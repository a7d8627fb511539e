"""The packaged FMU in three importers: FMPy, libcosim (through libcosimpy) and the Rust `fmi` crate.

Each loads the .fmu file itself (unpacks it, reads modelDescription.xml, loads the binary), runs the
study's sinusoidal road for 5 s at 1 ms with the road held over each step, and must give every one
of the 23 outputs FMPy gives, at every one of the 5001 samples, to 1e-9 of that output's peak.

Sample semantics, the same in all three: sample 0 is read after initialisation, sample n >= 1 right
after the n-th step, with that step's inputs u(t_n-1) still set (which matters for the outputs with
direct feed-through: za_ddot, f2l, Ft_l, ...). Each master sends the step from t_n as
doStep(t_n, t_n+1 - t_n), a difference of communication points, so the step size varies by an ulp
from step to step, and the FMU keeps a discretisation per step size.

- FMPy and the Rust example take t_n = n * 0.001 and agree bit for bit here (the Rust road's cos
  and sin need not match numpy's to the last bit everywhere, so the test does not demand it).
- libcosim counts time in integer nanoseconds and converts each point as n * 10^6 / 10^9, whose ulps
  fall elsewhere: it agrees with FMPy to 6e-13 of peak. FMPy driven through libcosim's own time
  points reproduces libcosim bit for bit, so that difference is those ulps and nothing else.
"""

import csv
import os
import shutil
import subprocess
from pathlib import Path

import fmpy
import numpy as np
import pytest

import reference as ref
from fmu_driver import input_signals, run_steps
from libcosim_workarounds import log_warnings_only, real_samples

H = 1e-3
NS = 1_000_000  # H in libcosim's integer nanoseconds
ROAD = ref.STUDY_ROADS["sinusoidal"]
N = int(round(ROAD.stop_time / H))
TOL = 1e-9  # of each output's peak
ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def road():
    t = np.arange(N + 1) * H  # the floats FMPy computes as start_time + n * output_interval
    return t, ROAD.inputs(t).T  # (N + 1, 6): heights, rates and zero actuator forces


@pytest.fixture(scope="module")
def fmpy_run(fmu_path, road):
    """The reference: FMPy's own co-simulation loop, fed the road on the communication grid."""
    t, u = road
    result = fmpy.simulate_fmu(fmu_path, stop_time=ROAD.stop_time, output_interval=H,
                               input=input_signals(t, u), output=list(ref.OUTPUT_NAMES))
    np.testing.assert_array_equal(result["time"], t)
    return {name: result[name] for name in ref.OUTPUT_NAMES}


def assert_same_as_fmpy(got, fmpy_run, label):
    assert all(len(got[name]) == N + 1 for name in ref.OUTPUT_NAMES), label
    ref.assert_signals_close(got, fmpy_run, ref.OUTPUT_NAMES, TOL, label=f"{label} vs FMPy")


def test_fmpy_run_is_the_study_road(fmpy_run):
    """The reference is not trivial: the body acceleration peak the README reports for this road."""
    assert np.max(np.abs(fmpy_run["zv_ddot"])) == pytest.approx(7.203, abs=5e-4)


# -- libcosim --------------------------------------------------------------------------------------

def run_libcosim(fmu_path, u):
    """A libcosim execution with the FMU as its one slave: the road set through an override
    manipulator before each step (libcosim applies it as the step commences, before fmi2DoStep),
    every output recorded by a time-series observer (which samples after initialisation and after
    each step). Returns the outputs by name and the observer's time points in nanoseconds."""
    from libcosimpy.CosimEnums import CosimErrorCode, CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_warnings_only()
    execution = CosimExecution.from_step_size(step_size=NS)
    slave = CosimLocalSlave(fmu_path=fmu_path, instance_name="vehicle")
    index = execution.add_local_slave(local_slave=slave)
    assert index >= 0, "libcosim could not load the FMU"
    vr = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
    manipulator = CosimManipulator.create_override()
    observer = CosimObserver.create_time_series(buffer_size=N + 1)
    assert execution.add_manipulator(manipulator=manipulator)
    assert execution.add_observer(observer=observer)
    for name in ref.OUTPUT_NAMES:
        assert observer.start_time_series(index, vr[name], CosimVariableType.REAL), name

    input_vrs = [vr[name] for name in ref.INPUT_NAMES]
    for n in range(N):
        assert manipulator.slave_real_values(index, input_vrs, list(u[n]))
        assert execution.step(), f"step {n}: {execution.status()}"
    status = execution.status()
    assert status.current_time == N * NS
    assert CosimErrorCode(status.error_code) == CosimErrorCode.SUCCESS, status

    outputs, times = {}, None
    for name in ref.OUTPUT_NAMES:
        # libcosimpy 0.0.6 loses a sample of a request from step 0: see libcosim_workarounds.
        sample_times, steps, values = real_samples(observer, index, vr[name], N)
        assert steps == list(range(N + 1)), name
        outputs[name] = np.array(values)
        if times is None:
            times = np.array(sample_times)
    return outputs, times


@pytest.fixture(scope="module")
def libcosim_run(fmu_path, road):
    return run_libcosim(fmu_path, road[1])


def test_libcosim_gives_fmpys_outputs(libcosim_run, fmpy_run):
    outputs, times = libcosim_run
    np.testing.assert_array_equal(times, np.arange(N + 1) * NS)
    assert_same_as_fmpy(outputs, fmpy_run, "libcosim")


def test_libcosim_differs_from_fmpy_only_by_its_time_points(libcosim_run, road, make_slave):
    """FMPy's FMU2Slave stepped through libcosim's communication points (integer nanoseconds to
    seconds) with the same held inputs gives libcosim's samples exactly."""
    u = road[1]
    outputs, _ = libcosim_run
    points = [n * NS / 1e9 for n in range(N + 1)]
    slave = make_slave()
    slave.initialize(inputs=u[0])
    got = run_steps(slave, u[:N], points=points)
    for name in ref.OUTPUT_NAMES:
        np.testing.assert_array_equal(outputs[name], got[name], err_msg=name)


# -- the Rust fmi crate ------------------------------------------------------------------------------

def cargo():
    path = os.environ.get("CARGO") or shutil.which("cargo")
    if not path:
        pytest.fail("cargo is not on PATH: the Rust importer (examples/fmi_crate.rs) needs it", pytrace=False)
    return path


def test_rust_fmi_crate_gives_fmpys_outputs(fmu_path, road, fmpy_run, tmp_path):
    """examples/fmi_crate.rs drives the FMU through the `fmi` crate's own API (Fmi2Import,
    instantiate_cs, set_real, do_step, get_real) and writes every sample losslessly. It computes the
    road itself (Rust's cos, sin), so its inputs can differ from numpy's by an ulp."""
    out = tmp_path / "fmi_crate.csv"
    command = [cargo(), "run", "--quiet", "--manifest-path", str(ROOT / "Cargo.toml"), "--example", "fmi_crate",
               "--", fmu_path, str(out)]
    done = subprocess.run(command, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, f"{' '.join(command)} failed:\n{done.stdout}\n{done.stderr}"
    with open(out, newline="") as f:
        rows = list(csv.reader(f))
    real_outputs = [v.name for v in fmpy.read_model_description(fmu_path).modelVariables
                    if v.causality == "output" and v.type == "Real"]
    assert rows[0] == ["time", *real_outputs]
    data = np.array(rows[1:], dtype=float)
    np.testing.assert_array_equal(data[:, 0], road[0])
    columns = {name: data[:, i + 1] for i, name in enumerate(real_outputs)}
    assert_same_as_fmpy({name: columns[name] for name in ref.OUTPUT_NAMES}, fmpy_run, "Rust fmi crate")
