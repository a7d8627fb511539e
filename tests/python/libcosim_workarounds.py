"""Workarounds for the pinned libcosimpy (0.0.6), shared by the tests that run libcosim, and the
one way they run an SSP package through it.

libcosimpy is imported only when a helper is called, as the tests that use it do."""

# The SSD's namespaces, as the tests read them (OSP's for libcosim, OMSimulator's annotation).
NS_SSD = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
          "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
          "oms": "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"}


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


def run_ssp(path, recorded, steps):
    """libcosim runs the .ssp as it is (its step from the SSD's OSP annotation) for `steps` steps,
    a time-series observer recording {component: [Real variables]}. Returns the components'
    names, the final status and {variable: (times in ns, values)} for samples 0..steps."""
    from libcosimpy.CosimEnums import CosimErrorCode, CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver

    log_warnings_only()
    execution = CosimExecution.from_ssp_file(ssp_path=path)
    names = sorted(info.name.decode() for info in execution.slave_infos())
    observer = CosimObserver.create_time_series(buffer_size=steps + 1)
    assert execution.add_observer(observer=observer)
    series = []
    for component, variables in recorded.items():
        index = execution.slave_index_from_instance_name(component)
        vr = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
        for name in variables:
            assert observer.start_time_series(index, vr[name], CosimVariableType.REAL), name
            series.append((name, index, vr[name]))
    assert execution.step(steps)
    status = execution.status()
    assert CosimErrorCode(status.error_code) == CosimErrorCode.SUCCESS, status
    samples = {}
    for name, index, reference in series:
        times, numbers, values = real_samples(observer, index, reference, steps)
        assert numbers == list(range(steps + 1)), name
        samples[name] = (times, values)
    return names, status, samples
