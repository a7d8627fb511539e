"""Step-size independence: with inputs that only change at multiples of 0.1 s, stepping at 1 ms,
10 ms or 100 ms must give the same states at the common points (the FMU integrates each step
exactly), and all of them the exact expm solution."""

import numpy as np
import pytest

import reference as ref
from fmu_driver import run_steps

SEGMENT = 0.1  # inputs change only here
N_SEGMENTS = 20
STEPS = (1e-3, 1e-2, 1e-1)
TOL = 1e-9  # of each signal's peak
# Tyre damping on, so the road-rate inputs dz0l/dz0r take part too (at the default c_t = 0 they
# would have no effect at all and a mistake in their wiring would go unnoticed).
P = ref.params(c_t=800.0)


def segment_levels():
    """A fixed, varied sequence of input levels: heights, rates and actuator forces in all signs."""
    rng = np.random.default_rng(20240607)
    scale = np.array([0.05, 0.05, 0.5, 0.5, 2000.0, 2000.0])
    return rng.uniform(-1.0, 1.0, (N_SEGMENTS, 6)) * scale


def inputs_for_step(h):
    per_segment = int(round(SEGMENT / h))
    return np.repeat(segment_levels(), per_segment, axis=0)


def run_fmu(make_slave, h):
    """State outputs at the 0.1 s points, stepping at h."""
    u_steps = inputs_for_step(h)
    slave = make_slave()
    slave.initialize(start_values={"c_t": P["c_t"]}, inputs=u_steps[0])
    got = run_steps(slave, u_steps, h, names=ref.STATE_OUTPUT_NAMES)
    every = int(round(SEGMENT / h))
    return {name: values[::every] for name, values in got.items()}


def expm_reference(h):
    u_steps = inputs_for_step(h)
    x = ref.zoh_simulate(np.zeros(8), u_steps, h, P)[:: int(round(SEGMENT / h))]
    return dict(zip(ref.STATE_NAMES, x.T))


def test_same_states_at_any_step_size(make_slave):
    runs = {h: run_fmu(make_slave, h) for h in STEPS}
    coarse = runs[STEPS[-1]]
    for h in STEPS[:-1]:
        ref.assert_signals_close(runs[h], coarse, ref.STATE_OUTPUT_NAMES, TOL,
                                 f"states stepped at {h} s vs at {STEPS[-1]} s")


@pytest.mark.parametrize("h", STEPS)
def test_each_step_size_matches_expm(make_slave, h):
    ref.assert_signals_close(run_fmu(make_slave, h), expm_reference(h), ref.STATE_OUTPUT_NAMES,
                             TOL, f"stepped at {h} s vs expm reference")
