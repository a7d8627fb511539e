"""The road FMU, RoadProfile, through FMPy, against references written here independently:

- the study's three roads against `reference.py`'s roads (the ones the vehicle tests drive with),
  to 1e-12 m and m/s, through fmpy.simulate_fmu with its start values;
- ISO 8608 random roads against the standard's class values (G_d(0.1 cycles/m) = 16e-6 m³ for A,
  ×4 per class): the RMS height over a 20 km run and the displacement PSD of a sampled profile,
  the left/right coherence, seeds, and the fade-in from flat;
- exact output derivatives; and bad parameters refused with fmi2Error and a message.

The statistical bounds are those of the road library's own tests (crates/roads): a finite run of a
sum of harmonics estimates the class variance within a few percent, see there for why.
"""

import fmpy
import numpy as np
import pytest
from fmpy.fmi2 import fmi2Error
from scipy.signal import welch

import reference as ref
from fmu_driver import FMICallException

OUTPUTS = ("z0l", "z0r", "dz0l", "dz0r")
ISO_BAND = (0.011, 2.83)  # cycles/m, ISO 8608's
CLASSES = "ABCDEFGH"


def iso_psd(letter, n):
    """ISO 8608 displacement PSD G_d(n) = G_d(n0) (n/n0)^-2, n0 = 0.1 cycles/m, m³."""
    g0 = 16e-6 * 4 ** CLASSES.index(letter)
    return g0 * (np.asarray(n) / 0.1) ** -2.0


def iso_rms(letter):
    """sqrt(∫ G_d dn) over ISO 8608's band."""
    n1, n2 = ISO_BAND
    g0 = 16e-6 * 4 ** CLASSES.index(letter)
    return np.sqrt(g0 * 0.1**2 * (1 / n1 - 1 / n2))


def sampled(slave, dt, count, t0=0.0):
    """The four outputs at t0, t0 + dt, …, t0 + (count - 1) dt, stepping the slave from t0."""
    vrs = [slave.vr[name] for name in OUTPUTS]
    samples = np.empty((count, 4))
    for i in range(count):
        samples[i] = slave.fmu.getReal(vrs)
        slave.step(t0 + i * dt, dt)
    return samples


@pytest.mark.parametrize("name", list(ref.STUDY_ROADS))
def test_the_study_roads_are_the_references(road_fmu_path, name):
    road = ref.STUDY_ROADS[name]
    code, start_values = {
        "sinusoidal": (1, {}),
        "obstacle": (2, {"V": 8.33}),
        "double_bump": (3, {"V": 8.33}),
    }[name]
    result = fmpy.simulate_fmu(
        road_fmu_path,
        stop_time=road.stop_time,
        output_interval=1e-3,
        start_values={"road": code, **start_values},
        output=list(OUTPUTS),
    )
    expected = road.heights_and_rates(result["time"])
    for name_, reference in zip(OUTPUTS, expected):
        np.testing.assert_allclose(result[name_], reference, rtol=0, atol=1e-12, err_msg=f"{name}: {name_}")
    assert np.ptp(result["z0l"]) > 0.05, "the road moves"


def test_settings_shape_the_road(road_fmu_path):
    """A settable road: the obstacle twice as high and half as long, later, at another speed."""
    result = fmpy.simulate_fmu(
        road_fmu_path,
        stop_time=3.0,
        output_interval=1e-3,
        start_values={"road": 2, "V": 5.0, "obstacle_h": 0.116, "obstacle_L": 0.485, "obstacle_t1": 2.0},
        output=list(OUTPUTS),
    )
    expected = ref.obstacle_road(height=0.116, length=0.485, speed=5.0, start=2.0).heights_and_rates(result["time"])
    for name, reference in zip(OUTPUTS, expected):
        np.testing.assert_allclose(result[name], reference, rtol=0, atol=1e-12, err_msg=name)


@pytest.mark.parametrize("letter", ["A", "C", "F"])
def test_random_roads_have_the_class_rms_and_the_coherence_asked_for(make_road_slave, letter):
    """20 km at 24.4 m/s sampled every 0.5 m: both tracks' RMS height is the class's within 5 %,
    and with ρ = 0.5 their correlation is 0.5 within 0.15."""
    slave = make_road_slave()
    slave.initialize({"road": 4, "iso_class": CLASSES.index(letter) + 1, "iso_rho": 0.5, "iso_seed": 11})
    speed, dx, length = 24.4, 0.5, 20_000.0
    z = sampled(slave, dx / speed, int(length / dx))
    for track, heights in (("left", z[:, 0]), ("right", z[:, 1])):
        rms = np.sqrt(np.mean(heights**2))
        assert rms == pytest.approx(iso_rms(letter), rel=0.05), f"class {letter} {track}"
    correlation = np.corrcoef(z[:, 0], z[:, 1])[0, 1]
    assert abs(correlation - 0.5) < 0.15, correlation


def test_a_random_roads_psd_follows_the_class_line(make_road_slave):
    """Class D over 4 km sampled every 0.1 m (Nyquist 5 cycles/m, above the band): Welch estimates in
    octave bands from 0.05 to 1.6 cycles/m lie within a factor 1.5 of ISO 8608's G_d."""
    slave = make_road_slave()
    slave.initialize({"road": 4, "iso_class": 4, "V": 10.0, "iso_seed": 5})
    dx = 0.1
    z = sampled(slave, dx / 10.0, 40_000)[:, 0]
    n, psd = welch(z, fs=1 / dx, nperseg=2048)  # one-sided, m²/(cycles/m) = m³
    edges = 0.05 * 2.0 ** np.arange(6)
    for low, high in zip(edges[:-1], edges[1:]):
        inside = (n >= low) & (n < high)
        ratio = np.mean(psd[inside]) / np.mean(iso_psd("D", n[inside]))
        assert 1 / 1.5 < ratio < 1.5, f"[{low}, {high}) cycles/m: PSD / ISO = {ratio:.3f}"


def test_seeds_coherence_and_the_fade_in(make_road_slave):
    def first_second(**start_values):
        slave = make_road_slave()
        slave.initialize({"road": 4, **start_values})
        return sampled(slave, 0.01, 100)

    same, again, other = first_second(iso_seed=3), first_second(iso_seed=3), first_second(iso_seed=4)
    np.testing.assert_array_equal(same, again)
    assert np.all(same[20:, 0] != other[20:, 0])
    identical = first_second(iso_rho=1.0)
    np.testing.assert_array_equal(identical[:, 0], identical[:, 1])
    # Flat and at rest at t = 0, the full road after iso_fade_in / V = 10 m / 24.4 m/s.
    np.testing.assert_array_equal(same[0], np.zeros(4))
    untapered = first_second(iso_seed=3, iso_fade_in=0.0)
    assert np.all(untapered[0, :2] != 0.0)
    np.testing.assert_array_equal(same[42:], untapered[42:])


def test_output_derivatives_are_exact(make_road_slave):
    """der(z0) is dz0 exactly; der(dz0) is the forward difference of dz0 over 1e-7 s to its
    truncation error (h·jerk/2, ~1e-5 relative here)."""
    slave = make_road_slave()
    slave.initialize({"road": 4, "iso_class": 6})
    vrs = [slave.vr[name] for name in OUTPUTS]
    slave.step(0.0, 0.3)
    derivatives = slave.fmu.getRealOutputDerivatives(vrs, [1] * 4)
    before = slave.fmu.getReal(vrs)
    assert derivatives[:2] == before[2:], (derivatives, before)
    h = 1e-7
    slave.step(0.3, h)
    after = slave.fmu.getReal(vrs)
    for i in (2, 3):
        assert (after[i] - before[i]) / h == pytest.approx(derivatives[i], rel=1e-3), OUTPUTS[i]


@pytest.mark.parametrize(
    "start_values, words",
    [
        ({"road": 9}, ["road = 9", "[1, 4]"]),
        ({"V": 0.0}, ["V = 0"]),
        ({"road": 4, "iso_rho": 1.5}, ["1.5", "[0, 1]"]),
        ({"road": 2, "obstacle_L": -1.0}, ["L = -1"]),
        ({"iso_class": 0}, ["iso_class = 0", "[1, 8]"]),
        # Beyond what can be computed (they once gave NaN or infinite outputs with fmi2OK): the
        # bounds the README's table states.
        ({"V": 1e300}, ["V = 1e300", "at most 1000 m/s"]),
        ({"sinusoid_lambda": 1e-300}, ["lambda = 1e-300", "0.001 m to 1e6 m"]),
        ({"sinusoid_h": 1e308}, ["h = 1e308", "within ±10 m"]),
        ({"road": 4, "iso_fade_in": 1e-320}, ["iso_fade_in = 1e-320", "0.001 m to 1e6 m"]),
        ({"road": 3, "bumps_t1": 1e12}, ["t1 = 1e12", "0 to 1e9 s"]),
    ],
)
def test_bad_parameters_are_refused_with_a_reason(make_road_slave, start_values, words):
    slave = make_road_slave()
    slave.fmu.setupExperiment(startTime=0.0)
    with pytest.raises(FMICallException):
        slave.set(**start_values)
    errors = " ".join(slave.error_messages())
    assert all(word in errors for word in words), slave.log_text()


def test_parameters_are_fixed_after_initialization_and_types_are_kept(make_road_slave):
    slave = make_road_slave()
    slave.initialize()
    with pytest.raises(FMICallException):
        slave.set(V=10.0)
    assert "fixed" in " ".join(slave.error_messages()), slave.log_text()
    other = make_road_slave()
    with pytest.raises(FMICallException):
        other.fmu.setReal([other.vr["road"]], [2.0])
    assert "fmi2SetInteger" in " ".join(other.error_messages()), other.log_text()


def test_fmu_states_restore_the_road_in_this_instance_and_in_another(make_road_slave):
    """canGetAndSetFMUstate and canSerializeFMUstate: a random road saved at t = 1 s and restored
    (here, and serialized into a fresh instance that was set up with other parameters) goes on
    exactly as the original."""
    slave = make_road_slave()
    slave.initialize({"road": 4, "iso_class": 5, "iso_seed": 21, "iso_rho": 0.3})
    slave.step(0.0, 1.0)
    state = slave.fmu.getFMUstate()
    ahead = sampled(slave, 0.01, 50, t0=1.0)
    slave.fmu.setFMUstate(state)
    np.testing.assert_array_equal(sampled(slave, 0.01, 50, t0=1.0), ahead)
    serialized = slave.fmu.serializeFMUstate(state)
    slave.fmu.freeFMUstate(state)

    other = make_road_slave()
    other.initialize({"road": 1})
    restored = other.fmu.deSerializeFMUstate(serialized)
    other.fmu.setFMUstate(restored)
    other.fmu.freeFMUstate(restored)
    np.testing.assert_array_equal(sampled(other, 0.01, 50, t0=1.0), ahead)
    assert other.fmu.getInteger([other.vr["iso_seed"]]) == [21]


def test_an_instance_handed_to_the_other_fmus_library_is_refused(make_road_slave, make_slave):
    """Both libraries share the FMI layer's code, but each instance is tagged with its own FMU's
    GUID: a road instance given to the vehicle's fmi2DoStep (and the reverse) is refused with
    fmi2Error instead of being read as the wrong type, and both instances go on unharmed."""
    road, vehicle = make_road_slave(), make_slave()
    road.initialize()
    vehicle.initialize()
    assert vehicle.fmu.dll.fmi2DoStep(road.fmu.component, 0.0, 0.01, 1) == fmi2Error
    assert road.fmu.dll.fmi2DoStep(vehicle.fmu.component, 0.0, 0.01, 1) == fmi2Error
    road.step(0.0, 0.25)
    vehicle.step(0.0, 0.25)
    assert road.get("z0l")[0] == pytest.approx(-0.051, abs=1e-12)
