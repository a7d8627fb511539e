"""The Python side of `cargo xtask bench`: what a Python user would run instead of, or around, the
FMU. FMPy's simulate_fmu of the sinusoidal road for 10 s at 1 ms, with inputs held and with input
derivatives, against scipy's solve_ivp (RK45 at rtol 1e-6 and 1e-9) on the same equations.

Each is timed (best of a few runs) and its maximum error taken against the exact solution of the
continuous road (DOP853 at rtol 1e-12), as the largest error of the four positions relative to
their peaks. Usage: python fmpy_vs_scipy.py FMU OUTPUT.json
"""

import json
import os
import sys
import time

import fmpy
import numpy as np
import scipy.integrate

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests", "python"))
import reference as ref  # noqa: E402  (the tests' independent model and roads)
from fmpy_workarounds import input_derivative_buffer_fix  # noqa: E402
from fmu_driver import input_signals  # noqa: E402

STOP_TIME, H, REPEATS = 10.0, 1e-3, 3
POSITIONS = ("zv", "theta_v", "za", "theta_a")


def best_time(run):
    times, result = [], None
    for _ in range(REPEATS):
        start = time.perf_counter()
        result = run()
        times.append(time.perf_counter() - start)
    return min(times), result


def max_relative_error(trajectory, exact):
    """trajectory, exact: (4, n) positions at the same times."""
    return float(max(ref.peak_relative_error(a, e) for a, e in zip(trajectory, exact)))


def main(fmu_path, output_path):
    road = ref.sinusoidal_road(stop_time=STOP_TIME)
    p = ref.params()
    t = np.arange(int(round(STOP_TIME / H)) + 1) * H
    rhs = lambda time_, y: ref.rhs(y, road.inputs(time_), p)  # noqa: E731
    exact = scipy.integrate.solve_ivp(
        rhs, (0.0, STOP_TIME), np.zeros(8), method="DOP853", rtol=1e-12, atol=1e-15, t_eval=t
    ).y[:4]

    signals = input_signals(t, road.inputs(t).T)
    # Tabulated just before each point, so that FMPy's slope at a point is the step's own chord
    # (it takes the segment that ends at a table point): see tests/python/test_input_interpolation.
    lead = input_signals(t - 1e-10, road.inputs(t - 1e-10).T)

    def fmpy_run(table, derivatives):
        def run():
            return fmpy.simulate_fmu(
                fmu_path, stop_time=STOP_TIME, output_interval=H, input=table,
                set_input_derivatives=derivatives, output=list(POSITIONS),
            )
        return run

    rows = []
    seconds, result = best_time(fmpy_run(signals, False))
    rows.append(("FMPy simulate_fmu, inputs held", seconds, max_relative_error([result[n] for n in POSITIONS], exact)))
    with input_derivative_buffer_fix():
        seconds, result = best_time(fmpy_run(lead, True))
    rows.append(("FMPy simulate_fmu, input derivatives", seconds, max_relative_error([result[n] for n in POSITIONS], exact)))
    for rtol in (1e-6, 1e-9):
        seconds, solution = best_time(lambda: scipy.integrate.solve_ivp(
            rhs, (0.0, STOP_TIME), np.zeros(8), method="RK45", rtol=rtol, atol=rtol * 1e-3, t_eval=t))
        rows.append((f"scipy solve_ivp RK45, rtol {rtol:g}", seconds, max_relative_error(solution.y[:4], exact)))

    with open(output_path, "w") as f:
        json.dump([{"method": m, "seconds": s, "max_relative_error": e} for m, s, e in rows], f, indent=2)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
