"""Workarounds for bugs in the pinned FMPy, shared by the tests and the benchmarks."""

import contextlib

import fmpy.simulation


@contextlib.contextmanager
def input_derivative_buffer_fix():
    """FMPy 0.3.32's `Input.__init__` allocates the buffer for the input derivatives with room for
    exactly 9 values (`derivatives=(value_type * 9)()` in fmpy/simulation.py), so
    `simulate_fmu(..., set_input_derivatives=True)` raises "ValueError: Can only assign sequence of
    same size" for any FMU with another number of continuous inputs (this one has 6). Within this
    context the buffer is resized to the inputs after FMPy built it; what FMPy then calls on the
    FMU is unchanged."""
    original = fmpy.simulation.Input.__init__

    def init(self, *args, **kwargs):
        original(self, *args, **kwargs)
        self.continuous = [
            info._replace(derivatives=(info.values._type_ * len(info.vrs))()) for info in self.continuous
        ]

    fmpy.simulation.Input.__init__ = init
    try:
        yield
    finally:
        fmpy.simulation.Input.__init__ = original
