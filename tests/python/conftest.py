"""Fixtures shared by the Python suite: where the FMU is, its model description, its instances."""

import os

import pytest
from fmpy import extract, read_model_description

from fmpy_workarounds import input_derivative_buffer_fix
from fmu_driver import Slave

ENV_VAR = "HALFVEHICLEROLL_FMU"


@pytest.fixture(scope="session")
def fmu_path():
    """The FMU under test. `cargo xtask test` packages it fresh and points this variable at it;
    testing whatever stale file happens to lie around would prove nothing, so there is no default
    and no skip."""
    path = os.environ.get(ENV_VAR)
    if not path:
        pytest.fail(
            f"{ENV_VAR} is not set. Run the Python tests through `cargo xtask test`, which builds and "
            f"packages the FMU and sets {ENV_VAR} to it.",
            pytrace=False,
        )
    if not os.path.isfile(path):
        pytest.fail(
            f"{ENV_VAR}={path} does not exist. Run `cargo xtask test` to package the FMU.",
            pytrace=False,
        )
    return path


@pytest.fixture(scope="session")
def model_description(fmu_path):
    """The packaged modelDescription.xml, read once. Not validated here: test_model_description
    does that and should be the one test that fails on an invalid file."""
    return read_model_description(fmu_path, validate=False)


@pytest.fixture(scope="session")
def unzipdir(fmu_path, tmp_path_factory):
    """The FMU extracted once per session, for FMU2Slave instances."""
    return str(extract(fmu_path, tmp_path_factory.mktemp("fmu")))


@pytest.fixture
def make_slave(unzipdir, model_description):
    """Factory for Slave instances; every instance it made is freed after the test."""
    made = []

    def make(**kwargs):
        slave = Slave(unzipdir, model_description, **kwargs)
        made.append(slave)
        return slave

    yield make
    for slave in made:
        slave.free()


@pytest.fixture
def fmpy_input_derivatives():
    """FMPy 0.3.32 cannot set input derivatives for an FMU without exactly 9 inputs: see
    fmpy_workarounds.input_derivative_buffer_fix. test_input_interpolation checks that the bug is
    still there, so the workaround goes when the pin moves past it."""
    with input_derivative_buffer_fix():
        yield
