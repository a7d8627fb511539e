"""The SSP package `cargo xtask ssp` writes (HalfVehicleOnRoad.ssp: RoadProfile.fmu drives
HalfVehicleRoll.fmu), simulated by FMPy's SSP support and by libcosim, against the vehicle FMU run on
its own in FMPy on the road the road FMU gives when it runs on its own in FMPy.

What a weakly coupled master passes on, and when
-------------------------------------------------
Both masters are weakly coupled (Jacobi) with a fixed step: at communication point t_k they step
every FMU from t_k to t_k+1, and only after that copy each connected output to its input. The
road's output at t_k+1 therefore reaches the vehicle for the vehicle's *next* step. Over the step
from t_k to t_k+1 the vehicle holds road(t_k), the road's output one communication point before the
end of the step: the one-step delay. (A Gauss-Seidel master that steps the road first would pass
road(t_k+1), the output of the same step.) The road FMU has no inputs, so the delay is all there is
to the coupling.

The reference: the vehicle alone in fmpy.simulate_fmu with an input table. FMPy applies the table at
the start of each step and holds it over the step (co-simulation), so table row k is what the
vehicle holds from t_k to t_k+1, and a master with a delay of D steps is reproduced by row k =
road(t_k+1-D), taken from the road FMU's own FMPy run (sample n is road(t_n)). With the master's
D = 1, row k is road sample k: the recorded road on the communication grid, as it is, because the
one-step delay of the exchange is the same zero-order hold that FMPy's input table applies. The
tests also show that D = 0 (no delay) and D = 2 miss by far more than the tolerance: one step of
the 1 Hz road moves zv, theta_v, za, theta_a by 3e-3 to 4e-3 of their peaks, their rates by ~6e-3
and theta_a_ddot by ~4e-2, against 1e-9 allowed, so the delay accounting is real.

What differs between the two masters, established with a stand-in system before the road FMU
existed (a vehicle released from an initial heave driving a second vehicle):

- FMPy 0.3.32 (fmpy.ssp.simulation.simulate_ssp) starts every connector at 0 and does not pass
  initial outputs on, so over the first step the vehicle holds 0, not road(t_0). It ignores the
  SSD's DefaultExperiment (its defaults are stop 1 s, step stop/100), so the tests pass 0 to 5 s
  at 1 ms and check that the SSD says the same. It adds the step to its time (t += h), runs while t < stop, and labels each result row with
  the time at the *start* of the step that produced it: row k holds the values read after the step
  to t_k+1 (reference sample k+1), and has no row for t_0. Its input connectors in row k hold what
  the vehicle is given for the next step, road(t_k+1). It records only the SSD's connectors, named
  `vehicle.zv` and so on.
- libcosim (libcosimpy 0.0.6, CosimExecution.from_ssp_file) reads the .ssp zip, takes its step from
  the SSD's OSP annotation (osp:FixedStepAlgorithm baseStepSize; without one, from_ssp_file without
  a step size crashes), and passes the outputs on during initialisation too, so over the first step
  the vehicle holds road(t_0). Its time-series observer samples after initialisation (sample 0, at
  t_0) and after each step, with that step's inputs still set, like the reference.

For the study's sinusoidal road road(t_0) = 0, so the first step cannot tell the two apart here;
the tests still model each master's own first step. The remaining differences are the masters'
time points (FMPy's sums t += h, libcosim's integer nanoseconds): ~2e-12 and ~9e-13 of peak.
"""

import xml.etree.ElementTree as ElementTree
import zipfile

import fmpy
import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd

import reference as ref
from conftest import SSP_ENV_VAR, SSP_STEP, SSP_STEPS, packaged
from fmu_driver import input_signals
from libcosim_workarounds import NS_SSD

H, N = SSP_STEP, SSP_STEPS
STOP_TIME = N * H
T = np.arange(N + 1) * H  # the floats fmpy.simulate_fmu computes for its communication points
ROAD_OUTPUTS = ("z0l", "z0r", "dz0l", "dz0r")
CONNECTIONS = [("road", name, "vehicle", name) for name in ROAD_OUTPUTS]
SIGNALS = ref.OUTPUT_NAMES  # every vehicle output: zv, theta_v, za, theta_a, their rates, ...
TOL = 1e-9  # of each output's peak
DELAY = 1  # steps: what a weakly coupled master gives the vehicle (see the module docstring)
MISSED_BY = 1e-4  # of peak, at least, for a wrong delay (one step is ~6e-3 of peak here)


@pytest.fixture(scope="module")
def ssp_path():
    """The SSP package `cargo xtask test` writes (as `cargo xtask ssp` does) and points this at."""
    return packaged(SSP_ENV_VAR)


@pytest.fixture(scope="module")
def ssd(ssp_path):
    with zipfile.ZipFile(ssp_path) as z:
        return ElementTree.fromstring(z.read("SystemStructure.ssd"))


@pytest.fixture(scope="module")
def road(road_fmu_path):
    """The road FMU alone in FMPy with its defaults, sample n at t_n: (N + 1, 4)."""
    result = fmpy.simulate_fmu(road_fmu_path, stop_time=STOP_TIME, output_interval=H, output=list(ROAD_OUTPUTS))
    np.testing.assert_array_equal(result["time"], T)
    return np.column_stack([result[name] for name in ROAD_OUTPUTS])


def held_road(road, delay, first):
    """The input table for the vehicle alone: row k is what it holds from t_k to t_k+1 when the
    master hands it the road's output at t_k+1-delay. Rows that would need road(t_0) or earlier
    get `first`, what the master gives before its first exchange after a step."""
    index = np.arange(N + 1) + 1 - delay
    held = road[np.clip(index, 0, N)].copy()
    held[index <= 0] = first
    return np.column_stack([held, np.zeros((N + 1, 2))])  # Fa_l, Fa_r unconnected: 0


@pytest.fixture(scope="module")
def vehicle_alone(fmu_path, road):
    """vehicle_alone(delay, first): every output of the vehicle alone in FMPy, samples 0..N."""
    runs = {}

    def run(delay, first):
        key = (delay, tuple(first))
        if key not in runs:
            u = held_road(road, delay, np.asarray(first, dtype=float))
            result = fmpy.simulate_fmu(fmu_path, stop_time=STOP_TIME, output_interval=H,
                                       input=input_signals(T, u), output=list(SIGNALS))
            np.testing.assert_array_equal(result["time"], T)
            runs[key] = {name: result[name] for name in SIGNALS}
        return runs[key]

    return run


def worst_error(got, expected):
    return max(ref.peak_relative_error(got[name], expected[name]) for name in SIGNALS)


# -- the package -----------------------------------------------------------------------------------

def test_the_package_holds_both_fmus_and_connects_the_road_to_the_vehicle(ssp_path, ssd, fmu_path, road_fmu_path):
    with zipfile.ZipFile(ssp_path) as z:
        assert z.namelist() == ["SystemStructure.ssd", "resources/RoadProfile.fmu", "resources/HalfVehicleRoll.fmu"]
        for name, path in [("resources/HalfVehicleRoll.fmu", fmu_path), ("resources/RoadProfile.fmu", road_fmu_path)]:
            with open(path, "rb") as f:
                assert z.read(name) == f.read(), f"{name} is not {path}"
    read_ssd(ssp_path, validate=True)  # FMPy checks it against the SSP 1.0 schema

    system = ssd.find("ssd:System", NS_SSD)
    assert ssd.get("version") == "1.0" and system.get("name") == "HalfVehicleOnRoad"
    sources = {c.get("name"): c.get("source") for c in system.iterfind("ssd:Elements/ssd:Component", NS_SSD)}
    assert sources == {"road": "resources/RoadProfile.fmu", "vehicle": "resources/HalfVehicleRoll.fmu"}
    connections = [tuple(c.get(a) for a in ("startElement", "startConnector", "endElement", "endConnector"))
                   for c in system.iterfind("ssd:Connections/ssd:Connection", NS_SSD)]
    assert connections == CONNECTIONS


def test_the_default_experiment_is_5_s_at_1_ms(ssd):
    experiment = ssd.find("ssd:DefaultExperiment", NS_SSD)
    assert float(experiment.get("startTime")) == 0.0 and float(experiment.get("stopTime")) == STOP_TIME
    algorithm = experiment.find("ssd:Annotations/ssc:Annotation[@type='com.opensimulationplatform']"
                                "/osp:Algorithm/osp:FixedStepAlgorithm", NS_SSD)
    assert float(algorithm.get("baseStepSize")) == H


def test_the_road_fmu_gives_the_study_road_by_default(road):
    """The reference input is not trivial: the road FMU's defaults are the study's sinusoidal road."""
    expected = ref.STUDY_ROADS["sinusoidal"].heights_and_rates(T)
    ref.assert_signals_close(dict(zip(ROAD_OUTPUTS, road.T)), dict(zip(ROAD_OUTPUTS, expected)), ROAD_OUTPUTS, TOL,
                             label="RoadProfile.fmu vs the study's sinusoidal road")


# -- FMPy ------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def fmpy_ssp(ssp_path):
    """FMPy's SSP simulation, with the SSD's times (FMPy ignores its DefaultExperiment)."""
    result = simulate_ssp(ssp_path, start_time=0.0, stop_time=STOP_TIME, step_size=H)
    assert len(result) == N, "FMPy runs while its summed time is below the stop time"
    np.testing.assert_allclose(result["time"], T[:-1], rtol=0, atol=1e-9)  # each step's start
    return result


def test_fmpy_passes_the_road_on_after_each_step(fmpy_ssp, road):
    """Row k, read after the step to t_k+1, holds the road's output at t_k+1 in the vehicle's
    input connectors: copied after the step, for the vehicle's next step."""
    got = {name: fmpy_ssp[f"vehicle.{name}"] for name in ROAD_OUTPUTS}
    ref.assert_signals_close(got, dict(zip(ROAD_OUTPUTS, road[1:].T)), ROAD_OUTPUTS, TOL, label="FMPy connectors")


def test_fmpy_ssp_is_the_vehicle_alone_with_the_one_step_delay(fmpy_ssp, vehicle_alone):
    """FMPy's row k is the reference's sample k + 1 (its rows are labelled with each step's start);
    FMPy gives the vehicle 0 over the first step (its connectors start at 0)."""
    expected = vehicle_alone(DELAY, np.zeros(4))
    got = {name: fmpy_ssp[f"vehicle.{name}"] for name in SIGNALS}
    ref.assert_signals_close(got, {name: expected[name][1:] for name in SIGNALS}, SIGNALS, TOL,
                             label="FMPy SSP vs the vehicle alone in FMPy")
    assert np.max(np.abs(expected["zv_ddot"])) == pytest.approx(7.203, abs=5e-4)  # the study's road


def test_fmpy_ssp_is_missed_without_the_delay_or_by_a_step_more(fmpy_ssp, vehicle_alone):
    got = {name: fmpy_ssp[f"vehicle.{name}"] for name in SIGNALS}
    for delay in (DELAY - 1, DELAY + 1):
        expected = vehicle_alone(delay, np.zeros(4))
        error = worst_error(got, {name: expected[name][1:] for name in SIGNALS})
        assert error > MISSED_BY, f"a delay of {delay} steps also matches ({error:.2e} of peak)"
    # The right delay, but FMPy's row k taken as sample k (at its label's time): missed as well.
    expected = vehicle_alone(DELAY, np.zeros(4))
    assert worst_error(got, {name: expected[name][:-1] for name in SIGNALS}) > MISSED_BY


# -- libcosim --------------------------------------------------------------------------------------

def test_libcosim_ssp_is_the_vehicle_alone_with_the_one_step_delay(libcosim_passive_ssp, vehicle_alone, road):
    """libcosim's sample n is the reference's sample n; over the first step the vehicle holds
    road(t_0), which libcosim passes on during initialisation."""
    expected = vehicle_alone(DELAY, road[0])
    ref.assert_signals_close(libcosim_passive_ssp, expected, SIGNALS, TOL, label="libcosim SSP vs the vehicle alone in FMPy")


def test_libcosim_ssp_is_missed_without_the_delay_or_by_a_step_more(libcosim_passive_ssp, vehicle_alone, road):
    for delay in (DELAY - 1, DELAY + 1):
        error = worst_error(libcosim_passive_ssp, vehicle_alone(delay, road[0]))
        assert error > MISSED_BY, f"a delay of {delay} steps also matches ({error:.2e} of peak)"
