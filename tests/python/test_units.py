"""Units of every packaged FMU: the SI base-unit exponents of each unit, the display units a tool
shows (roll in deg, travel in mm, speed in km/h, accelerations in g), nominal magnitudes, and the
packaged modelDescription.xml against the FMI 2.0 schema.

The expected exponents and factors are written here from the SI and the standard's definitions
(N = kg·m·s⁻², 1 deg = π/180 rad, 1 km/h = 1/3.6 m/s, g = 9.80665 m/s²), never read from the
FMUs' XML; the magnitudes come from docs/model.md."""

import math
import zipfile
from pathlib import Path

import fmpy
import pytest
from fmpy import read_model_description
from lxml import etree

import reference as ref

FMUS = ["fmu_path", "road_fmu_path", "skyhook_fmu_path"]
BASE_UNITS = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")


def product(*factors):
    """The exponents of a product of units, each factor an (exponents, power) pair."""
    exponents = {}
    for unit, power in factors:
        for base, exponent in unit.items():
            exponents[base] = exponents.get(base, 0) + power * exponent
    return {base: exponent for base, exponent in exponents.items() if exponent}


KG, M, S, RAD = {"kg": 1}, {"m": 1}, {"s": 1}, {"rad": 1}
N = product((KG, 1), (M, 1), (S, -2))  # newton: the force that accelerates 1 kg by 1 m/s²
SI_EXPONENTS = {
    "1": {},
    "s": S,
    "kg": KG,
    "m": M,
    "m/s": product((M, 1), (S, -1)),
    "m/s2": product((M, 1), (S, -2)),
    "rad": RAD,
    "rad/s": product((RAD, 1), (S, -1)),
    "rad/s2": product((RAD, 1), (S, -2)),
    "kg.m2": product((KG, 1), (M, 2)),
    "N": N,
    "N/m": product((N, 1), (M, -1)),
    "N.s/m": product((N, 1), (S, 1), (M, -1)),
    # ISO 2631-1 in Model Exchange: the filters' rates, ∫aw² and its rate, the mean square's rate,
    # ∫aw_z⁴ and its rate.
    "m/s3": product((M, 1), (S, -3)),
    "rad/s3": product((RAD, 1), (S, -3)),
    "m2/s3": product((M, 2), (S, -3)),
    "m2/s4": product((M, 2), (S, -4)),
    "m2/s5": product((M, 2), (S, -5)),
    "rad2/s3": product((RAD, 2), (S, -3)),
    "rad2/s4": product((RAD, 2), (S, -4)),
    "m4/s7": product((M, 4), (S, -7)),
    "m4/s8": product((M, 4), (S, -8)),
}
# ISO 2631-1's vibration dose value is in m/s^1.75 (Eq. 5): FMI's BaseUnit exponents are integers,
# so that unit can have none, and must say so by having no BaseUnit rather than a wrong one.
WITHOUT_BASE_UNIT = {"m/s1.75"}

STANDARD_GRAVITY = 9.80665  # m/s², by definition (3rd CGPM, 1901)
# (unit, display unit) -> factor, displayed = factor * value: every display unit an FMU may define.
DISPLAY_FACTORS = {
    ("rad", "deg"): 180 / math.pi,
    ("rad/s", "deg/s"): 180 / math.pi,
    ("rad/s2", "deg/s2"): 180 / math.pi,
    ("m", "mm"): 1000.0,
    ("m/s", "km/h"): 3600 / 1000,
    ("m/s2", "g"): 1 / STANDARD_GRAVITY,
}

# What users read each variable in: (unit, display unit), per FMU.
SHOWN_AS = {
    "fmu_path": {
        **{name: ("rad", "deg") for name in ("theta_v", "theta_a", "f4", "theta_v_start", "theta_a_start")},
        **{name: ("rad/s", "deg/s") for name in ("theta_v_dot", "theta_a_dot")},
        **{name: ("rad/s2", "deg/s2") for name in ("theta_v_ddot", "theta_a_ddot")},
        **{name: ("m", "mm") for name in (
            "z0l", "z0r", "zv", "za", "f2l", "f2r", "f3", "spring_defl_l", "spring_defl_r", "zv_start", "za_start",
        )},
        **{name: ("m/s2", "g") for name in ("zv_ddot", "za_ddot", "f1")},
    },
    "road_fmu_path": {
        "V": ("m/s", "km/h"),
        **{name: ("m", "mm") for name in ("z0l", "z0r", "sinusoid_h", "obstacle_h", "bumps_h")},
    },
    "skyhook_fmu_path": {"theta_v_dot": ("rad/s", "deg/s")},
}

# The maxima the study publishes for its ADAMS/CAR model on its three roads (docs/model.md,
# "Validation against the study"): a nominal is the magnitude of its variable, so each lies within
# a factor of ten of it.
STUDY_MAXIMA = {
    "f1": (6.96, 2.79, 5.34),
    "f2l": (0.083, 0.049, 0.086),
    "f2r": (0.058, 0.021, 0.077),
    "f3": (0.113, 0.0172, 0.024),
    "f4": (0.101, 0.011, 0.00962),
}
STATIC_TYRE_LOAD = 11.56e3  # N, (m_v + m_a) g / 2 (docs/model.md, "Limits of the linear model")


@pytest.fixture(params=FMUS)
def which(request):
    return request.param


@pytest.fixture
def described(request, which):
    """The FMU's model description as FMPy reads it, validated (schema and FMPy's own checks)."""
    return read_model_description(request.getfixturevalue(which), validate=True)


def test_every_unit_has_its_si_exponents(described):
    for unit in described.unitDefinitions:
        if unit.name in WITHOUT_BASE_UNIT:
            assert unit.baseUnit is None and not unit.displayUnits, f"{unit.name} has no integer SI exponents"
            continue
        assert unit.name in SI_EXPONENTS, f"unit {unit.name} is not one this test knows"
        assert unit.baseUnit is not None, f"unit {unit.name} has no BaseUnit"
        exponents = {base: getattr(unit.baseUnit, base) for base in BASE_UNITS}
        expected = {base: SI_EXPONENTS[unit.name].get(base, 0) for base in BASE_UNITS}
        assert exponents == expected, unit.name
        # Each is the coherent SI unit itself, not a multiple of it.
        assert (unit.baseUnit.factor, unit.baseUnit.offset) == (1.0, 0.0), unit.name


def test_every_unit_a_variable_uses_is_defined(described):
    defined = {unit.name for unit in described.unitDefinitions}
    for v in described.modelVariables:
        if v.type == "Real":
            assert v.unit in defined, f"{v.name}: unit {v.unit}"
        else:
            assert v.unit is None and v.displayUnit is None and v.nominal is None, v.name


def test_display_units_convert_by_the_standard_factors(described):
    for unit in described.unitDefinitions:
        for display in unit.displayUnits:
            key = (unit.name, display.name)
            assert key in DISPLAY_FACTORS, f"display unit {display.name} of {unit.name} is not one this test knows"
            assert display.factor == pytest.approx(DISPLAY_FACTORS[key], rel=1e-15), key
            assert display.offset == 0.0, key


def test_users_read_roll_in_degrees_travel_in_mm_speed_in_km_h(described, which):
    variables = {v.name: v for v in described.modelVariables}
    displays = {unit.name: {d.name for d in unit.displayUnits} for unit in described.unitDefinitions}
    for name, (unit, display) in SHOWN_AS[which].items():
        v = variables[name]
        assert (v.unit, v.displayUnit) == (unit, display), name
        assert display in displays[unit], f"{name}: {display} is not a DisplayUnit of {unit}"
    # Any other display unit set belongs to its variable's unit too.
    for v in described.modelVariables:
        assert v.displayUnit is None or v.displayUnit in displays[v.unit], v.name


def test_a_roll_of_one_degree_displays_as_one_degree(model_description):
    rad = next(u for u in model_description.unitDefinitions if u.name == "rad")
    deg = next(d for d in rad.displayUnits if d.name == "deg")
    assert deg.factor * math.radians(1.0) + deg.offset == pytest.approx(1.0, rel=1e-15)


def test_nominals_are_the_magnitudes_of_their_variables(model_description):
    variables = {v.name: v for v in model_description.modelVariables}
    for v in variables.values():
        assert v.nominal is None or (math.isfinite(float(v.nominal)) and float(v.nominal) > 0), v.name
    for name, maxima in STUDY_MAXIMA.items():
        nominal = float(variables[name].nominal)
        assert all(nominal / 10 <= peak <= nominal * 10 for peak in maxima), (name, nominal, maxima)
    for name in ("Ft_l", "Ft_r"):
        nominal = float(variables[name].nominal)
        assert nominal / 10 <= STATIC_TYRE_LOAD <= nominal * 10, name
    for name, default in ref.DEFAULT_PARAMS.items():
        if default:
            nominal = float(variables[name].nominal)
            assert nominal / 10 <= default <= nominal * 10, (name, nominal, default)
    # Roll angles and forces are where the default nominal of 1 is furthest off.
    assert float(variables["theta_v"].nominal) < 1 < float(variables["Fs_l"].nominal)


# --------------------------------------------------------------------------------------------------
# The FMI 2.0 schema
# --------------------------------------------------------------------------------------------------

SCHEMA = Path(fmpy.__file__).parent / "schema" / "fmi2" / "fmi2ModelDescription.xsd"


@pytest.fixture(scope="module")
def fmi2_schema():
    return etree.XMLSchema(etree.parse(str(SCHEMA)))


def packaged_xml(fmu):
    with zipfile.ZipFile(fmu) as archive:
        return archive.read("modelDescription.xml")


def test_the_packaged_model_description_is_valid_fmi_2_0(request, which, fmi2_schema):
    document = etree.fromstring(packaged_xml(request.getfixturevalue(which)))
    valid = fmi2_schema.validate(document)
    assert valid, "\n".join(f"line {e.line}: {e.message}" for e in fmi2_schema.error_log)


@pytest.mark.parametrize("break_it", [
    lambda xml: xml.replace(b'<DisplayUnit name="mm"', b'<DisplayUnit label="mm"', 1),
    lambda xml: xml.replace(b'factor="1000"', b'factor="a thousand"', 1),
    lambda xml: xml.replace(b'displayUnit="mm"', b'displayUnit="mm" display="mm"', 1),
    lambda xml: xml.replace(b'nominal="0.05"', b'nominal="small"', 1),
    lambda xml: xml.replace(b'<BaseUnit m="1"/>', b'<BaseUnit m="1.5"/>', 1),
], ids=["DisplayUnit without name", "factor not a number", "unknown attribute", "nominal not a number",
        "exponent not an integer"])
def test_the_schema_refuses_a_broken_unit(fmu_path, fmi2_schema, break_it):
    """The schema check is not vacuous: each unit attribute it would let through broken fails."""
    xml = packaged_xml(fmu_path)
    broken = break_it(xml)
    assert broken != xml, "the test's edit found nothing to break"
    assert not fmi2_schema.validate(etree.fromstring(broken))
