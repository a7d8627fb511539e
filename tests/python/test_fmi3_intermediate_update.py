"""FMI 3.0's input interpolation: Co-Simulation has no fmi2SetRealInputDerivatives; the standard's
way is Intermediate Update Mode (FMI 3.0.2, section 4.2.5: "the same input approximation that was
possible in FMI 2.0 with fmi2SetInputDerivatives, by evaluation of the approximation polynomial by
the importer"). An importer that registers inputs (requiredIntermediateVariables) is called back
once per step, at its end, sets the inputs there, and the FMU follows the straight line to them.

The reference is the exact first-order-hold solution of the docs' equations (scipy expm of the
augmented matrix, reference.foh_matrices), independent of the FMU's code.
"""


import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave

import reference as ref

H = 1e-3
STOP = 1.0
INPUTS = [1, 2, 3, 4, 5, 6]  # z0l, z0r, dz0l, dz0r, Fa_l, Fa_r
OUTPUTS = {name: None for name in ref.OUTPUT_NAMES}


def piecewise_linear(times):
    """Each input a piecewise-linear signal with its corners on the communication grid."""
    corners = {
        0: ([0.0, 0.2, 0.5, 1.0], [0.0, 0.0, 0.04, 0.04]),
        1: ([0.0, 0.3, 0.45, 1.0], [0.0, 0.0, -0.03, 0.01]),
        2: ([0.0, 0.2, 0.5, 0.8], [0.0, 0.13, 0.13, 0.0]),
        3: ([0.0, 0.3, 0.45, 1.0], [0.0, -0.2, 0.05, 0.05]),
        5: ([0.0, 0.2, 0.5, 1.0], [0.0, 0.0, 120.0, 120.0]),
    }
    u = np.zeros((len(times), 6))
    for i, (knots, values) in corners.items():
        u[:, i] = np.interp(times, knots, values)
    return u


def run(fmi3_fmu_path, fmi3_unzipdir, model_description, registered, sets_in_callback=INPUTS):
    """Steps the FMU over the grid; with `registered` inputs, the callback sets `sets_in_callback`
    at each step's end. Returns the outputs after each step, named."""
    t = np.arange(int(round(STOP / H)) + 1) * H
    u = piecewise_linear(t)
    vrs = {v.name: v.valueReference for v in model_description.modelVariables}
    out_vrs = [vrs[name] for name in ref.OUTPUT_NAMES]
    fmu = FMU3Slave(guid=model_description.instantiationToken, unzipDirectory=fmi3_unzipdir,
                    modelIdentifier=model_description.coSimulation.modelIdentifier, instanceName="iu")
    step = {"n": 0, "calls": [], "refused": None}

    def update(env, time, set_requested, get_allowed, finished, can_return_early, early, early_time):
        step["calls"].append((time, bool(set_requested), bool(get_allowed), bool(can_return_early)))
        n = step["n"] + 1
        try:
            fmu.setFloat64(sets_in_callback, [u[n, i - 1] for i in sets_in_callback])
        except FMICallException as refused:  # an exception cannot cross the C callback
            step["refused"] = refused

    fmu.instantiate(intermediateUpdate=update if registered else None, requiredIntermediateVariables=registered)
    try:
        fmu.enterInitializationMode(startTime=0.0, stopTime=STOP)
        fmu.setFloat64(INPUTS, list(u[0]))
        fmu.exitInitializationMode()
        rows = []
        for n in range(len(t) - 1):
            step["n"] = n
            fmu.setFloat64(INPUTS, list(u[n]))
            try:
                fmu.doStep(currentCommunicationPoint=t[n], communicationStepSize=H)
            except FMICallException:
                assert step["refused"] is not None, "the step failed, but the callback's set did not"
                raise
            rows.append(fmu.getFloat64(out_vrs))
    finally:
        fmu.freeInstance()
    rows = np.array(rows)
    return t, u, {name: rows[:, i] for i, name in enumerate(ref.OUTPUT_NAMES)}, step["calls"]


def foh_reference(t, u, p):
    phi, gamma0, gamma1 = ref.foh_matrices(p, H)
    gamma1 = gamma1 / H
    x = np.zeros((len(t), 8))
    for n in range(len(t) - 1):
        x[n + 1] = phi @ x[n] + gamma0 @ u[n] + gamma1 @ (u[n + 1] - u[n])
    expected = ref.outputs(x.T, u.T, p)
    return {name: np.asarray(expected[name])[1:] for name in ref.OUTPUT_NAMES}


def test_registered_inputs_follow_the_straight_line_to_the_step_end_exactly(fmi3_fmu_path, fmi3_unzipdir, fmi3_model_description):
    t, u, got, calls = run(fmi3_fmu_path, fmi3_unzipdir, fmi3_model_description, INPUTS)
    # One callback per step, at its end, inputs to be set, nothing to read, no early return.
    assert len(calls) == len(t) - 1
    assert all(abs(time - t[n + 1]) <= 1e-15 and s and not g and not e for n, (time, s, g, e) in enumerate(calls))
    ref.assert_signals_close(got, foh_reference(t, u, ref.params()), ref.OUTPUT_NAMES, 1e-9,
                             label="intermediate update", atol=1e-12)


def test_without_the_callback_the_inputs_are_held_over_the_step(fmi3_fmu_path, fmi3_unzipdir, fmi3_model_description):
    """What the mechanism buys: held inputs are a step late on the same grid."""
    t, u, held, calls = run(fmi3_fmu_path, fmi3_unzipdir, fmi3_model_description, [])
    assert calls == []
    expected = foh_reference(t, u, ref.params())
    errors = [np.max(np.abs(held[n] - expected[n])) / np.max(np.abs(expected[n])) for n in ("zv", "f1", "za_ddot")]
    assert max(errors) > 1e-3, errors


def test_only_intermediate_update_inputs_can_be_registered(fmi3_fmu_path, fmi3_unzipdir, fmi3_model_description):
    md = fmi3_model_description
    fmu = FMU3Slave(guid=md.instantiationToken, unzipDirectory=fmi3_unzipdir,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="iu")
    messages = []
    with pytest.raises(Exception):
        fmu.instantiate(intermediateUpdate=lambda *args: None, requiredIntermediateVariables=[1, 101],
                        logMessage=lambda env, status, category, message: messages.append(message.decode()))
    assert any("requiredIntermediateVariables" in m and "101" in m for m in messages), messages


def test_setting_an_unregistered_input_in_the_callback_fails_the_step(fmi3_fmu_path, fmi3_unzipdir, fmi3_model_description):
    with pytest.raises(FMICallException):
        run(fmi3_fmu_path, fmi3_unzipdir, fmi3_model_description, [1], sets_in_callback=[1, 2])


def test_freeing_the_instance_from_the_callback_is_refused_and_the_step_fails(fmi3_unzipdir, fmi3_model_description):
    """The step resumes on the instance when the callback returns: it must outlive the callback."""
    md = fmi3_model_description
    fmu = FMU3Slave(guid=md.instantiationToken, unzipDirectory=fmi3_unzipdir,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="iu")
    messages = []

    def update(env, time, set_requested, get_allowed, finished, can_return_early, early, early_time):
        fmu.fmi3FreeInstance(fmu.component)

    fmu.instantiate(intermediateUpdate=update, requiredIntermediateVariables=[1],
                    logMessage=lambda env, status, category, message: messages.append(message.decode()))
    try:
        fmu.enterInitializationMode(startTime=0.0, stopTime=STOP)
        fmu.exitInitializationMode()
        with pytest.raises(FMICallException):
            fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=H)
        assert any("fmi3FreeInstance" in m and "IntermediateUpdateMode" in m for m in messages), messages
        fmu.getFloat64([101])  # still alive, in Terminated: the values stay readable
    finally:
        fmu.freeInstance()
