"""Workarounds for the pinned libcosimpy (0.0.6), shared by the tests that run libcosim.

libcosimpy is imported only when a helper is called, as the tests that use it do."""


def log_warnings_only():
    """libcosim's default log level traces every FMI call: keep warnings and errors only."""
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.WARNING)


def real_samples(observer, slave_index, value_reference, steps):
    """Samples 0..steps of one Real variable recorded by a time-series observer, as three lists:
    time points (integer nanoseconds), step numbers and values.

    libcosimpy 0.0.6 trims the sample arrays it returns by counting the step numbers equal to 0,
    the genuine step 0 included, so a request that starts at step 0 loses its last sample: step 0
    is asked for on its own (with room for 2), then steps 1..steps."""
    t0, s0, y0 = observer.time_series_real_samples(slave_index, value_reference, from_step=0, sample_count=2)
    t1, s1, y1 = observer.time_series_real_samples(slave_index, value_reference, from_step=1, sample_count=steps)
    return list(t0) + list(t1), list(s0) + list(s1), list(y0) + list(y1)
