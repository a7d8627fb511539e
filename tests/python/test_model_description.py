"""The packaged FMU is valid and its interface is the one the other tools are written against."""

import pytest
from fmpy.validation import validate_fmu

import reference as ref

# The interface contract (modelDescription/modelDescription.xml), written out here on purpose: a
# rename or a dropped variable in the packaged FMU must fail this test, not silently follow along.
EXPECTED_INPUTS = {"z0l": 1, "z0r": 2, "dz0l": 3, "dz0r": 4, "Fa_l": 5, "Fa_r": 6}
# The study's 23 outputs, then tyre lift-off's and the bump stops' (docs/model.md, "Tyre lift-off",
# "Tyre contact and bump stops"): five Real outputs and the two Boolean contact flags.
TYRE_REAL_OUTPUTS = {"Fz_l": 124, "Fz_r": 125, "LTR": 126, "Fstop_l": 127, "Fstop_r": 128}
BOOLEAN_OUTPUTS = {"contact_l": 129, "contact_r": 130}
# ISO 2631-1's comfort outputs (docs/model.md, "ISO 2631-1 comfort").
COMFORT_OUTPUTS = dict(zip(ref.COMFORT_OUTPUT_NAMES, range(131, 140)))
EXPECTED_OUTPUTS = {**dict(zip(ref.OUTPUT_NAMES, range(101, 124))), **TYRE_REAL_OUTPUTS, **BOOLEAN_OUTPUTS,
                    **COMFORT_OUTPUTS}
# The study's ten parameters, then g, the bump stops' stiffness and clearances, and the seat's
# lateral offset for aw_seat, with their defaults.
EXTRA_TUNABLE = {"g": (211, 9.81), "k_stop": (212, 0.0), "clearance_jounce": (213, 0.1),
                 "clearance_rebound": (214, 0.1), "y_seat": (216, 0.4)}
EXPECTED_TUNABLE = {**dict(zip(ref.DEFAULT_PARAMS, range(201, 211))),
                    **{n: vr for n, (vr, _) in EXTRA_TUNABLE.items()}}
EXPECTED_DEFAULTS = {**ref.DEFAULT_PARAMS, **{n: start for n, (_, start) in EXTRA_TUNABLE.items()}}
EXPECTED_START = dict(zip(ref.START_NAMES, range(301, 309)))
# The one Boolean parameter: fixed, the study's linear tyre by default.
EXPECTED_FIXED = {**EXPECTED_START, "tyre_lift_off": 215, "comfort": 217}


def by_causality(md, causality):
    return {v.name: v for v in md.modelVariables if v.causality == causality}


def test_validate_fmu_reports_no_problems(fmu_path):
    problems = validate_fmu(fmu_path)
    assert problems == [], "fmpy.validation.validate_fmu found:\n" + "\n".join(problems)


def test_is_a_co_simulation_fmu_with_a_real_guid(model_description):
    md = model_description
    assert md.fmiVersion == "2.0"
    assert md.modelName == "HalfVehicleRoll"
    assert md.coSimulation is not None and md.coSimulation.modelIdentifier == "HalfVehicleRoll"
    assert md.coSimulation.canHandleVariableCommunicationStepSize
    # The packaged copy must have the @GUID@ placeholder replaced.
    assert md.guid and "@" not in md.guid


def test_inputs(model_description):
    inputs = by_causality(model_description, "input")
    assert {n: v.valueReference for n, v in inputs.items()} == EXPECTED_INPUTS
    for v in inputs.values():
        assert v.type == "Real" and v.variability == "continuous"
        assert float(v.start) == 0.0, f"{v.name} should start at 0 (static equilibrium)"


def test_outputs(model_description):
    outputs = by_causality(model_description, "output")
    assert {n: v.valueReference for n, v in outputs.items()} == EXPECTED_OUTPUTS
    assert {n for n, v in outputs.items() if v.type != "Real"} == set(BOOLEAN_OUTPUTS)
    for name in BOOLEAN_OUTPUTS:
        # A Boolean can only be discrete (FMI 2.0, 2.2.7): it changes at the tyre's events.
        assert outputs[name].type == "Boolean" and outputs[name].variability == "discrete", name
    assert all(v.variability == "continuous" for n, v in outputs.items() if n not in BOOLEAN_OUTPUTS)


def test_parameters_and_their_defaults(model_description):
    params = by_causality(model_description, "parameter")
    tunable = {n: v for n, v in params.items() if v.variability == "tunable"}
    fixed = {n: v for n, v in params.items() if v.variability == "fixed"}
    assert {n: v.valueReference for n, v in tunable.items()} == EXPECTED_TUNABLE
    assert {n: v.valueReference for n, v in fixed.items()} == EXPECTED_FIXED
    assert all(v.type == "Real" for v in tunable.values())
    # The defaults are the study's numbers (docs/model.md, "Parameters"), which the references here
    # use too, and the documented g and bump stops (k_stop = 0: none).
    assert {n: float(v.start) for n, v in tunable.items()} == EXPECTED_DEFAULTS
    assert all(v.type == "Real" and float(v.start) == 0.0 for n, v in fixed.items() if n in EXPECTED_START)
    # tyre_lift_off is a Boolean whose start is the literal xs:boolean "false", not a number.
    lift_off = fixed["tyre_lift_off"]
    assert lift_off.type == "Boolean" and lift_off.start == "false", (lift_off.type, lift_off.start)
    # comfort switches the ISO 2631-1 outputs, on unless set otherwise.
    comfort = fixed["comfort"]
    assert comfort.type == "Boolean" and comfort.start == "true", (comfort.type, comfort.start)


def test_default_experiment(model_description):
    exp = model_description.defaultExperiment
    assert exp is not None
    assert float(exp.startTime) == 0.0
    assert float(exp.stopTime) == 5.0
    assert float(exp.stepSize) == pytest.approx(1e-3, rel=1e-12)


def test_every_variable_has_a_declared_unit_and_a_description(model_description):
    """Every Real a declared unit and every variable a description. FMI 2.0 gives only Real
    variables a unit attribute (a Boolean has none to declare), so the Booleans need a description."""
    md = model_description
    declared = {u.name for u in md.unitDefinitions}
    missing = [
        v.name for v in md.modelVariables
        if (v.type == "Real" and (not v.unit or v.unit not in declared)) or not (v.description or "").strip()
    ]
    assert not missing, f"variables without a declared unit or a description: {missing}"
    assert {v.type for v in md.modelVariables} == {"Real", "Boolean"}, "a new type: does it take a unit?"
    assert all(v.unit is None for v in md.modelVariables if v.type != "Real")
