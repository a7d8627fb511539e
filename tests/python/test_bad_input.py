"""Bad input is refused the FMI way: fmi2Error, a log message naming the culprit, nothing applied,
and the instance in the FMI error state (values readable, doStep refused) until fmi2Reset."""

import math

import numpy as np
import pytest
from fmpy.fmi2 import fmi2Error

import reference as ref
from fmu_driver import FMICallException, names_in, run_steps

H = 1e-3
NAN, INF = math.nan, math.inf
DOSTEP_NAMES = ("fmi2DoStep", "doStep", "DoStep", "do_step")

NON_FINITE = [
    ("z0l", NAN), ("z0r", INF), ("dz0l", -INF), ("dz0r", NAN), ("Fa_l", INF), ("Fa_r", NAN),
    ("k", NAN), ("m_v", INF), ("c_t", NAN), ("b", -INF),
]
# Masses, inertias, stiffnesses and lever arms must be > 0; dampings >= 0.
PHYSICALLY_INVALID = [
    ("m_v", 0.0), ("m_v", -1.0), ("I_vx", 0.0), ("m_a", -232.0), ("I_ax", 0.0),
    ("k", 0.0), ("k", -55000.0), ("k_t", 0.0), ("d", 0.0), ("b", 0.0), ("b", -0.743),
    ("c", -1.0), ("c_t", -1.0),
]


def case_id(case):
    name, value = case
    return f"{name}={value}"


def start_running(make_slave):
    """An initialized instance that has moved away from rest, so 'unchanged' means something."""
    slave = make_slave(logging_on=True)
    slave.initialize()
    u = [0.02, -0.01, 0.1, 0.0, 300.0, -200.0]
    run_steps(slave, np.tile(u, (50, 1)), H)
    return slave, 50 * H


def expect_error(slave, call, mentions):
    """call() must fail with fmi2Error and log an error message naming one of `mentions`."""
    mentions = (mentions,) if isinstance(mentions, str) else mentions
    logged_before = len(slave.messages)
    with pytest.raises(FMICallException) as info:
        call()
    assert info.value.status == fmi2Error, f"expected fmi2Error (3), got {info.value}"
    new_errors = [m for (s, _, m) in slave.messages[logged_before:] if s == fmi2Error]
    assert any(names_in(m, name) for m in new_errors for name in mentions), (
        f"no fmi2Error log message names {' or '.join(mentions)}; log:\n{slave.log_text()}"
    )


def same_values(a, b):
    """Bitwise-equal snapshots (NaN equal to NaN, which no correct value here should be anyway)."""
    return {n: (a[n], b[n]) for n in a
            if not (a[n] == b[n] or (math.isnan(a[n]) and math.isnan(b[n])))}


def assert_error_state_then_reset_works(slave, expected_values, t):
    """In the error state values are still readable and unchanged, doStep is refused, and after
    fmi2Reset the instance is as freshly instantiated (start values back) and runs again."""
    now = slave.get_dict(tuple(expected_values))
    changed = same_values(now, expected_values)
    assert not changed, f"values changed by the refused call (now, before): {changed}"

    with pytest.raises(FMICallException) as info:
        slave.step(t, H)
    assert info.value.status == fmi2Error, f"doStep in the error state: expected fmi2Error, got {info.value}"

    slave.fmu.reset()
    slave.initialize()
    assert slave.get_dict(ref.STATE_NAMES) == dict.fromkeys(ref.STATE_NAMES, 0.0)
    assert slave.get_dict(tuple(ref.DEFAULT_PARAMS)) == ref.DEFAULT_PARAMS
    assert slave.get_dict(ref.INPUT_NAMES) == dict.fromkeys(ref.INPUT_NAMES, 0.0)
    slave.step(0.0, H)  # must not raise


def start_value(variable):
    """A variable's declared start value as its type's Python value: xs:boolean is "true", "false",
    "1" or "0" (tyre_lift_off's start="false" is no float), Integer an int, Real a float."""
    if variable.type == "Boolean":
        return {"true": True, "1": True, "false": False, "0": False}[variable.start.strip()]
    if variable.type in ("Integer", "Enumeration"):
        return int(variable.start)
    return float(variable.start)


def start_values(model_description):
    return {v.name: start_value(v) for v in model_description.modelVariables if v.start is not None}


@pytest.mark.parametrize("case", NON_FINITE + PHYSICALLY_INVALID, ids=case_id)
def test_bad_value_while_running_is_refused(make_slave, case):
    name, value = case
    slave, t = start_running(make_slave)
    before = slave.snapshot()
    expect_error(slave, lambda: slave.set(**{name: value}), name)
    assert_error_state_then_reset_works(slave, before, t)


@pytest.mark.parametrize(
    "case", [("k", 0.0), ("m_v", -1.0), ("c", NAN), ("z0l", INF), ("zv_start", NAN),
             ("theta_a_dot_start", -INF)],
    ids=case_id,
)
def test_bad_value_before_initialization_is_refused(make_slave, model_description, case):
    name, value = case
    slave = make_slave(logging_on=True)
    slave.fmu.setupExperiment(startTime=0.0)
    expect_error(slave, lambda: slave.set(**{name: value}), name)
    # Nothing has been computed yet, so 'unchanged' means: still the start values.
    assert_error_state_then_reset_works(slave, start_values(model_description), 0.0)


def test_zero_damping_is_valid(make_slave):
    """c = 0 and c_t = 0 (the default) are physical: the bound is >= 0 for dampings, not > 0."""
    slave, t = start_running(make_slave)
    slave.set(c=0.0, c_t=0.0)
    slave.step(t, H)
    assert slave.get("c", "c_t") == [0.0, 0.0]
    assert not slave.error_messages()


def test_fixed_start_parameter_cannot_change_after_initialization(make_slave):
    """*_start are variability="fixed": FMI 2.0 allows setting them only before initialization
    ends; afterwards it is a wrong call order and must be refused, not silently ignored."""
    slave, t = start_running(make_slave)
    before = slave.snapshot()
    expect_error(slave, lambda: slave.set(zv_start=0.1), "zv_start")
    assert_error_state_then_reset_works(slave, before, t)


def test_unknown_value_reference_in_set_is_refused(make_slave):
    slave, t = start_running(make_slave)
    before = slave.snapshot()
    expect_error(slave, lambda: slave.fmu.setReal([999], [1.0]), "999")
    assert_error_state_then_reset_works(slave, before, t)


def test_unknown_value_reference_in_get_is_refused(make_slave):
    slave, t = start_running(make_slave)
    before = slave.snapshot()
    expect_error(slave, lambda: slave.fmu.getReal([999]), "999")
    assert_error_state_then_reset_works(slave, before, t)


def test_do_step_before_initialization_is_refused(make_slave, model_description):
    slave = make_slave(logging_on=True)
    slave.fmu.setupExperiment(startTime=0.0)
    expect_error(slave, lambda: slave.step(0.0, H), DOSTEP_NAMES)
    assert_error_state_then_reset_works(slave, start_values(model_description), 0.0)


def test_do_step_in_initialization_mode_is_refused(make_slave, model_description):
    slave = make_slave(logging_on=True)
    slave.fmu.setupExperiment(startTime=0.0)
    slave.fmu.enterInitializationMode()
    expect_error(slave, lambda: slave.step(0.0, H), DOSTEP_NAMES)
    assert_error_state_then_reset_works(slave, start_values(model_description), 0.0)


def test_wrong_guid_is_refused_at_instantiate(make_slave):
    """fmi2Instantiate returns NULL for another FMU's GUID (FMPy raises), and says why."""
    log = []
    with pytest.raises(Exception, match="Failed to instantiate"):
        make_slave(guid="{00000000-0000-0000-0000-000000000000}", logging_on=True, messages=log)
    assert any("guid" in m.lower() for (_, _, m) in log), f"no log message mentions the GUID: {log}"
