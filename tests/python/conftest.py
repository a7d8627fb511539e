"""Fixtures shared by the Python suite: where the FMUs are, their model descriptions, instances."""

import os

import pytest
from fmpy import extract, read_model_description

from fmpy_workarounds import input_derivative_buffer_fix
from fmu_driver import Slave, instances

ENV_VAR = "HALFVEHICLEROLL_FMU"
ROAD_ENV_VAR = "ROADPROFILE_FMU"


def packaged(env_var):
    """The FMU that `cargo xtask test` packaged fresh and pointed `env_var` at. Testing whatever
    stale file happens to lie around would prove nothing, so there is no default and no skip."""
    path = os.environ.get(env_var)
    if not path:
        pytest.fail(
            f"{env_var} is not set. Run the Python tests through `cargo xtask test`, which builds and "
            f"packages the FMUs and sets {ENV_VAR} and {ROAD_ENV_VAR}.",
            pytrace=False,
        )
    if not os.path.isfile(path):
        pytest.fail(f"{env_var}={path} does not exist. Run `cargo xtask test` to package it.", pytrace=False)
    return path


@pytest.fixture(scope="session")
def fmu_path():
    """The vehicle FMU, HalfVehicleRoll."""
    return packaged(ENV_VAR)


@pytest.fixture(scope="session")
def road_fmu_path():
    """The road FMU, RoadProfile."""
    return packaged(ROAD_ENV_VAR)


@pytest.fixture(scope="session", params=[ENV_VAR, ROAD_ENV_VAR], ids=["HalfVehicleRoll", "RoadProfile"])
def each_fmu_path(request):
    """Each FMU of the project in turn, for the checks every FMU must pass."""
    return packaged(request.param)


@pytest.fixture(scope="session")
def model_description(fmu_path):
    """The packaged modelDescription.xml, read once. Not validated here: test_model_description
    does that and should be the one test that fails on an invalid file."""
    return read_model_description(fmu_path, validate=False)


@pytest.fixture(scope="session")
def unzipdir(fmu_path, tmp_path_factory):
    """The FMU extracted once per session, for FMU2Slave instances."""
    return str(extract(fmu_path, tmp_path_factory.mktemp("fmu")))


@pytest.fixture(scope="session")
def road_model_description(road_fmu_path):
    return read_model_description(road_fmu_path, validate=False)


@pytest.fixture(scope="session")
def road_unzipdir(road_fmu_path, tmp_path_factory):
    return str(extract(road_fmu_path, tmp_path_factory.mktemp("road")))


@pytest.fixture
def make_slave(unzipdir, model_description):
    """Factory for vehicle Slave instances, freed after the test."""
    yield from instances(Slave, unzipdir, model_description)


@pytest.fixture
def make_road_slave(road_unzipdir, road_model_description):
    """Factory for road Slave instances, freed after the test."""
    yield from instances(Slave, road_unzipdir, road_model_description)


@pytest.fixture
def fmpy_input_derivatives():
    """FMPy 0.3.32 cannot set input derivatives for an FMU without exactly 9 inputs: see
    fmpy_workarounds.input_derivative_buffer_fix. test_input_interpolation checks that the bug is
    still there, so the workaround goes when the pin moves past it."""
    with input_derivative_buffer_fix():
        yield
