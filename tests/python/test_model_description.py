"""The packaged FMU is valid and its interface is the one the other tools are written against."""

import pytest
from fmpy.validation import validate_fmu

import reference as ref

# The interface contract (modelDescription/modelDescription.xml), written out here on purpose: a
# rename or a dropped variable in the packaged FMU must fail this test, not silently follow along.
EXPECTED_INPUTS = {"z0l": 1, "z0r": 2, "dz0l": 3, "dz0r": 4, "Fa_l": 5, "Fa_r": 6}
EXPECTED_OUTPUTS = dict(zip(ref.OUTPUT_NAMES, range(101, 124)))
EXPECTED_TUNABLE = dict(zip(ref.DEFAULT_PARAMS, range(201, 211)))
EXPECTED_START = dict(zip(ref.START_NAMES, range(301, 309)))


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
    assert all(v.type == "Real" for v in outputs.values())


def test_parameters_and_their_defaults(model_description):
    params = by_causality(model_description, "parameter")
    tunable = {n: v for n, v in params.items() if v.variability == "tunable"}
    fixed = {n: v for n, v in params.items() if v.variability == "fixed"}
    assert {n: v.valueReference for n, v in tunable.items()} == EXPECTED_TUNABLE
    assert {n: v.valueReference for n, v in fixed.items()} == EXPECTED_START
    # The defaults are the study's numbers (docs/model.md, "Parameters"), which the references here
    # use too.
    assert {n: float(v.start) for n, v in tunable.items()} == ref.DEFAULT_PARAMS
    assert all(float(v.start) == 0.0 for v in fixed.values())


def test_default_experiment(model_description):
    exp = model_description.defaultExperiment
    assert exp is not None
    assert float(exp.startTime) == 0.0
    assert float(exp.stopTime) == 5.0
    assert float(exp.stepSize) == pytest.approx(1e-3, rel=1e-12)


def test_every_variable_has_a_declared_unit_and_a_description(model_description):
    md = model_description
    declared = {u.name for u in md.unitDefinitions}
    missing = [
        v.name for v in md.modelVariables
        if not v.unit or v.unit not in declared or not (v.description or "").strip()
    ]
    assert not missing, f"variables without a declared unit or a description: {missing}"
