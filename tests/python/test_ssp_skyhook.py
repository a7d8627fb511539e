"""The closed-loop SSP package `cargo xtask ssp` writes (HalfVehicleOnRoadSkyhook.ssp: RoadProfile.fmu
drives HalfVehicleRoll.fmu, whose body rates feed Skyhook.fmu, whose forces drive the vehicle's
actuators), simulated by FMPy's SSP support and by libcosim, against the master-side loop of
examples/skyhook.py on the same road with the same gain.

The delays, and why the example runs with delay=1
-------------------------------------------------
Both masters are weakly coupled (Jacobi): at communication point t_k they step every FMU, reading
its outputs right after its step, and only then copy outputs to inputs (test_ssp.py says how each
treats its first step and labels its rows). The controller has direct feedthrough, but its output
is read after its own step, from the inputs it was given at the previous exchange: the body rates
read at t_k reach the controller at t_k, its forces law(rates(t_k)) are read at t_k+1 and reach the
vehicle for the step from t_k+1. So over the step from t_n the vehicle holds the forces of the rates
at t_n-1: one step of delay in the feedback. examples/skyhook.py sets the forces of the rates it
has just read (no delay); with delay=1 it applies those of the rates read one point earlier (zero
before), which is what both masters do. The road path is the one of test_ssp.py: over the step from
t_n the vehicle holds road(t_n) (FMPy: 0 over the first step; the study's road is 0 there anyway).

Compared: the vehicle's states (they depend on the history only, not on when a master reads them)
and the controller's forces, within 1e-9 of each signal's peak; without the delay the example misses
by far more, so the accounting is real. The forces stay below the controller's F_max (5 kN) on this
road, so its limit does not act and the example's unlimited law is the same.
"""

import xml.etree.ElementTree as ElementTree
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd

import reference as ref
from conftest import SSP_ENV_VAR, SSP_STEP, SSP_STEPS, packaged
from libcosim_workarounds import NS_SSD, run_ssp

SSP_VAR = "HALFVEHICLEROLL_SKYHOOK_SSP"
H, N = SSP_STEP, SSP_STEPS
STOP_TIME = N * H
STATES = ("zv", "zv_dot", "theta_v", "theta_v_dot", "za", "theta_a")
FORCES = ("Fa_l", "Fa_r")
TOL = 1e-9  # of each signal's peak
MISSED_BY = 1e-4  # of peak, at least, without the delay


@pytest.fixture(scope="module")
def ssp_path():
    return packaged(SSP_VAR)


@pytest.fixture(scope="module")
def loop(skyhook_example, fmu_path):
    """loop(delay): the example's closed loop at its gain, samples 0..N of the states and forces."""
    runs = {}

    def run(delay):
        if delay not in runs:
            result = skyhook_example.simulate(fmu_path, c_sky=skyhook_example.C_SKY, delay=delay)
            runs[delay] = {name: result[name] for name in STATES + FORCES}
        return runs[delay]

    return run


def worst_error(got, expected, names=STATES + FORCES):
    return max(ref.peak_relative_error(got[name], expected[name]) for name in names)


# -- the package -----------------------------------------------------------------------------------

def test_the_package_holds_the_three_fmus_and_closes_the_loop(ssp_path, fmu_path, road_fmu_path, skyhook_fmu_path):
    members = {"resources/RoadProfile.fmu": road_fmu_path, "resources/HalfVehicleRoll.fmu": fmu_path,
               "resources/Skyhook.fmu": skyhook_fmu_path}
    with zipfile.ZipFile(ssp_path) as z:
        assert z.namelist() == ["SystemStructure.ssd", *members]
        for name, path in members.items():
            assert z.read(name) == Path(path).read_bytes(), f"{name} is not {path}"
        ssd = ElementTree.fromstring(z.read("SystemStructure.ssd"))
    read_ssd(ssp_path, validate=True)  # FMPy checks it against the SSP 1.0 schema
    system = ssd.find("ssd:System", NS_SSD)
    connections = {(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
                   for c in system.iterfind("ssd:Connections/ssd:Connection", NS_SSD)}
    assert {("vehicle", "zv_dot", "skyhook", "zv_dot"), ("vehicle", "theta_v_dot", "skyhook", "theta_v_dot"),
            ("skyhook", "Fa_l", "vehicle", "Fa_l"), ("skyhook", "Fa_r", "vehicle", "Fa_r")} < connections
    assert len(connections) == 8


@pytest.mark.parametrize("variable", [SSP_VAR, SSP_ENV_VAR])
def test_both_systems_carry_the_annotation_omsimulator_imports_them_by(variable):
    """OMSimulator's importer takes the system type and step from the first ssc:Annotation of the
    system's ssd:Annotations, of type org.openmodelica: oms:Annotations / oms:SimulationInformation /
    oms:FixedStepMaster (description oms-ma, stepSize). Namespace-aware parsing finds it there."""
    with zipfile.ZipFile(packaged(variable)) as z:
        ssd = ElementTree.fromstring(z.read("SystemStructure.ssd"))
    annotations = ssd.findall("ssd:System/ssd:Annotations/ssc:Annotation", NS_SSD)
    assert annotations and annotations[0].get("type") == "org.openmodelica"
    master = annotations[0].find("oms:Annotations/oms:SimulationInformation/oms:FixedStepMaster", NS_SSD)
    assert master is not None and master.get("description") == "oms-ma"
    assert float(master.get("stepSize")) == H


def test_without_the_delay_the_example_is_another_run(loop):
    """The accounting is real: the loop without the masters' delay differs by far more than TOL."""
    error = worst_error(loop(0), loop(1))
    assert error > MISSED_BY, f"the feedback delay changes the run by only {error:.2e} of peak"
    assert max(np.max(np.abs(loop(1)[name])) for name in FORCES) < 5000.0, "F_max does not act"


# -- FMPy ------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def fmpy_run(ssp_path):
    result = simulate_ssp(ssp_path, start_time=0.0, stop_time=STOP_TIME, step_size=H)
    assert len(result) == N
    states = {name: result[f"vehicle.{name}"] for name in STATES}
    forces = {name: result[f"skyhook.{name}"] for name in FORCES}
    return {**states, **forces}


def test_fmpy_runs_the_closed_loop_as_the_example_with_the_delay(fmpy_run, loop):
    """FMPy's row k, read after the step to t_k+1, is the example's sample k + 1; the controller's
    forces in it are those it hands the vehicle for the step from t_k+1, the example's at k + 1."""
    expected = {name: values[1:] for name, values in loop(1).items()}
    ref.assert_signals_close(fmpy_run, expected, STATES + FORCES, TOL, label="FMPy SSP vs examples/skyhook.py")
    undelayed = {name: values[1:] for name, values in loop(0).items()}
    assert worst_error(fmpy_run, undelayed) > MISSED_BY


# -- libcosim --------------------------------------------------------------------------------------

def libcosim_run(path, components):
    """libcosim runs the .ssp as it is; samples 0..N of `components`' {name: [variables]}."""
    _, _, samples = run_ssp(path, components, N)
    return {name: np.array(values) for name, (_, values) in samples.items()}


@pytest.fixture(scope="module")
def libcosim_closed_loop(ssp_path):
    return libcosim_run(ssp_path, {"vehicle": STATES + ("zv_ddot", "f3"), "skyhook": FORCES})


def test_libcosim_runs_the_closed_loop_as_the_example_with_the_delay(libcosim_closed_loop, loop):
    """libcosim's sample n is the example's sample n: the forces it records for the controller at
    t_n are those the vehicle holds from t_n."""
    ref.assert_signals_close(libcosim_closed_loop, loop(1), STATES + FORCES, TOL,
                             label="libcosim SSP vs examples/skyhook.py")
    assert worst_error(libcosim_closed_loop, loop(0)) > MISSED_BY


def test_the_controller_in_the_ssp_improves_comfort(libcosim_closed_loop, libcosim_passive_ssp, skyhook_example):
    """The comfort gain of the SSP run against the passive system (HalfVehicleOnRoad.ssp), as the
    README reports it: the example's figures with the masters' one-step delay in the loop."""
    no_force = np.zeros(1)
    p = skyhook_example.metrics({**libcosim_passive_ssp, "Fa_l": no_force, "Fa_r": no_force})
    s = skyhook_example.metrics(libcosim_closed_loop)
    print("\n" + skyhook_example.table(p, s, skyhook_example.C_SKY))
    # The README's table, to its digits.
    expected_passive = {"max |zv_ddot| (m/s2)": 7.203, "RMS zv_ddot (m/s2)": 4.611, "max |theta_v| (rad)": 0.1006,
                        "max f3 = |zv - za| (m)": 0.1166}
    expected_active = {"max |zv_ddot| (m/s2)": 4.322, "RMS zv_ddot (m/s2)": 2.887, "max |theta_v| (rad)": 0.0784,
                       "max f3 = |zv - za| (m)": 0.07634, "max |Fa| (N)": 2415}
    for key, value in expected_passive.items():
        assert p[key] == pytest.approx(value, rel=5e-4), key
    for key, value in expected_active.items():
        assert s[key] == pytest.approx(value, rel=5e-4), key
