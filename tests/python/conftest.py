"""Fixtures shared by the Python suite: where the FMUs are, their model descriptions, instances."""

import importlib.util
import os
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description

import reference as ref
from fmpy_workarounds import input_derivative_buffer_fix
from fmu_driver import Slave, instances
from libcosim_workarounds import run_ssp

ENV_VAR = "HALFVEHICLEROLL_FMU"
FMI3_ENV_VAR = "HALFVEHICLEROLL_FMI3_FMU"  # the vehicle's FMI 3.0 package
ROAD_ENV_VAR = "ROADPROFILE_FMU"
SKYHOOK_ENV_VAR = "SKYHOOK_FMU"
# Every FMU of the workspace (xtask's fmus::FMUS), separated as PATH is: the checks every FMU must
# pass run on each, so a new FMU is covered without a line here.
ALL_ENV_VAR = "HALFVEHICLEROLL_ALL_FMUS"
ALL_FMUS = [path for path in os.environ.get(ALL_ENV_VAR, "").split(os.pathsep) if path]
SSP_ENV_VAR = "HALFVEHICLEROLL_SSP"  # the passive system, HalfVehicleOnRoad.ssp
SSP_STEP, SSP_STEPS = 1e-3, 5000  # the systems' step (their SSDs' 1 ms), and 5 s of it


def packaged(env_var):
    """The FMU that `cargo xtask test` packaged fresh and pointed `env_var` at. Testing whatever
    stale file happens to lie around would prove nothing, so there is no default and no skip."""
    path = os.environ.get(env_var)
    if not path:
        pytest.fail(
            f"{env_var} is not set. Run the Python tests through `cargo xtask test`, which builds and "
            f"packages the FMUs and sets {ENV_VAR}, {ROAD_ENV_VAR}, {SKYHOOK_ENV_VAR} and {ALL_ENV_VAR}.",
            pytrace=False,
        )
    if not os.path.isfile(path):
        pytest.fail(f"{env_var}={path} does not exist. Run `cargo xtask test` to package it.", pytrace=False)
    return path


def declare_fixtures(prefix, env_var, what):
    """The fixtures of one FMU: `{prefix}fmu_path`, `{prefix}model_description` (read once, not
    validated here: test_model_description does that and should be the one test that fails on an
    invalid file), `{prefix}unzipdir` (extracted once per session) and `make_{prefix}slave` (a
    factory of Slave instances, freed after the test)."""

    def path():
        return packaged(env_var)

    def model_description(request):
        return read_model_description(request.getfixturevalue(f"{prefix}fmu_path"), validate=False)

    def unzipdir(request, tmp_path_factory):
        fmu = request.getfixturevalue(f"{prefix}fmu_path")
        return str(extract(fmu, tmp_path_factory.mktemp(prefix or "vehicle")))

    def make_slave(request):
        unzipped = request.getfixturevalue(f"{prefix}unzipdir")
        yield from instances(Slave, unzipped, request.getfixturevalue(f"{prefix}model_description"))

    for name, function, scope in [
        (f"{prefix}fmu_path", path, "session"),
        (f"{prefix}model_description", model_description, "session"),
        (f"{prefix}unzipdir", unzipdir, "session"),
        (f"make_{prefix}slave", make_slave, "function"),
    ]:
        function.__doc__ = f"{what}: {name}"
        globals()[name] = pytest.fixture(scope=scope, name=name)(function)


declare_fixtures("", ENV_VAR, "The vehicle FMU, HalfVehicleRoll")
declare_fixtures("fmi3_", FMI3_ENV_VAR, "The vehicle's FMI 3.0 FMU, HalfVehicleRoll")
declare_fixtures("road_", ROAD_ENV_VAR, "The road FMU, RoadProfile")
declare_fixtures("skyhook_", SKYHOOK_ENV_VAR, "The controller FMU, Skyhook")


@pytest.fixture(scope="session")
def skyhook_example():
    """examples/skyhook.py as a module: the master-side closed loop the tests compare with."""
    path = Path(__file__).resolve().parents[2] / "examples" / "skyhook.py"
    spec = importlib.util.spec_from_file_location("skyhook_example", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="session")
def libcosim_passive_ssp():
    """libcosim runs HalfVehicleOnRoad.ssp as it is: step size from its OSP annotation, SSP_STEPS
    steps, every vehicle output recorded by a time-series observer, samples 0..N. Run once a
    session: test_ssp.py checks it, test_ssp_skyhook.py compares the controller's loop with it."""
    names, status, samples = run_ssp(packaged(SSP_ENV_VAR), {"vehicle": ref.OUTPUT_NAMES}, SSP_STEPS)
    step_ns = round(SSP_STEP * 1e9)  # libcosim's time is integer nanoseconds
    assert names == ["road", "vehicle"]
    assert status.current_time == SSP_STEPS * step_ns, "the SSD's 1 ms step"
    outputs = {}
    for name, (times, values) in samples.items():
        assert times == [n * step_ns for n in range(SSP_STEPS + 1)], name
        outputs[name] = np.array(values)
    return outputs


@pytest.fixture(scope="session", params=ALL_FMUS or [None],
                ids=[os.path.splitext(os.path.basename(p))[0] for p in ALL_FMUS] or ["unset"])
def each_fmu_path(request):
    """Each FMU of the project in turn, for the checks every FMU must pass."""
    if request.param is None:
        packaged(ALL_ENV_VAR)  # fails with what to do
    if not os.path.isfile(request.param):
        pytest.fail(f"{request.param} (in {ALL_ENV_VAR}) does not exist. Run `cargo xtask test`.", pytrace=False)
    return request.param


@pytest.fixture
def fmpy_input_derivatives():
    """FMPy 0.3.32 cannot set input derivatives for an FMU without exactly 9 inputs: see
    fmpy_workarounds.input_derivative_buffer_fix. test_input_interpolation checks that the bug is
    still there, so the workaround goes when the pin moves past it."""
    with input_derivative_buffer_fix():
        yield
