"""Conformance of the packaged FMU as third-party tools and a C master see it:

- FMPy's validator and the FMU Manipulation Toolbox's `fmutool -check` find no problem;
- the logger callback receives the exact componentEnvironment the master gave, for every message
  (also from a failing fmi2Instantiate), and the FMU passes its messages as data behind "%s";
- a `%` in the instance name, the GUID, the category names or the resource location is only text;
- fmi2SetDebugLogging with the declared categories works: logCalls messages appear only while that
  category is on, errors and warnings are reported always, every message uses a declared category.

The logger here is a ctypes callback called by the FMU directly (no FMPy logger proxy): it sees the
raw arguments. FMI 2.0's logger is variadic; on x86-64 System V a variadic argument travels like a
fixed one, so a callback declared with a sixth `char*` parameter receives the message behind "%s".
"""

import os
import platform
import re
import shutil
import subprocess
import sys
from ctypes import CFUNCTYPE, c_char_p, c_int, c_size_t, c_uint, c_void_p, cast

import pytest
from fmpy import extract
from fmpy.fmi2 import (
    fmi2CallbackLoggerTYPE,
    fmi2Error,
    fmi2OK,
    fmi2Warning,
)
from fmpy.validation import validate_fmu

from fmu_driver import FMICallException, callbacks, instances, instantiated

assert platform.machine() in ("x86_64", "AMD64"), "the raw logger callback below relies on the x86-64 ABI"

# (env, instanceName, status, category, format, message-after-format)
RawLogger = CFUNCTYPE(None, c_void_p, c_char_p, c_int, c_char_p, c_char_p, c_char_p)

ENVIRONMENT = 0x5EED_F00D_CAFE  # a pointer value no allocator would hand out by chance


class Master:
    """One FMU2Slave with a raw logger that keeps every call's arguments."""

    def __init__(self, unzipdir, model_description, *, name="conformance", env=ENVIRONMENT, guid=None, logging_on=False):
        self.vr = {v.name: v.valueReference for v in model_description.modelVariables}
        self.calls = []

        def record(env_, instance_name, status, category, fmt, message):
            self.calls.append((env_, instance_name, status, category, fmt, message))

        self._logger = RawLogger(record)  # kept alive as long as the instance
        # fmi2CallbackFunctions.logger has FMPy's 5-argument type: same address, wider view.
        self.callbacks = callbacks(cast(self._logger, fmi2CallbackLoggerTYPE), env)
        self.fmu = instantiated(unzipdir, model_description, name, self.callbacks, guid, logging_on)
        self.live = True

    def free(self):
        if self.live:
            self.fmu.freeInstance()
            self.live = False

    def set_debug_logging(self, on, categories):
        """fmi2SetDebugLogging's status (FMPy's wrapper raises instead of returning it)."""
        array = (c_char_p * max(len(categories), 1))(*[c.encode() for c in categories])
        return raw_set_debug_logging(self.fmu)(self.fmu.component, int(on), len(categories), array)

    def messages(self, category=None):
        return [(s, c.decode(), m.decode()) for (_, _, s, c, _, m) in self.calls if category is None or c.decode() == category]


def raw_set_debug_logging(fmu):
    """The FMU's fmi2SetDebugLogging as a function object of its own (FMPy's shares the CDLL's and
    sets its argtypes), taking any pointer for the category array."""
    return CFUNCTYPE(c_uint, c_void_p, c_int, c_size_t, c_void_p)(("fmi2SetDebugLogging", fmu.dll))


@pytest.fixture
def master(unzipdir, model_description):
    yield from instances(Master, unzipdir, model_description)


def initialized(m):
    m.fmu.setupExperiment(startTime=0.0)
    m.fmu.enterInitializationMode()
    m.fmu.exitInitializationMode()
    return m


# -------------------------------------------------------------------------------------------------
# Validators
# -------------------------------------------------------------------------------------------------


def test_fmpy_validation_finds_no_problem(each_fmu_path, tmp_path):
    for target in (each_fmu_path, str(extract(each_fmu_path, tmp_path / "unzipped"))):
        problems = validate_fmu(target)
        assert problems == [], f"fmpy.validation.validate_fmu({target}):\n" + "\n".join(problems)


ANSI = re.compile(r"\x1b\[[0-9;]*m")


def test_fmutool_check_finds_no_problem(each_fmu_path):
    """`fmutool -input FMU -check` (fmu-manipulation-toolbox 2.0) validates modelDescription.xml
    against the FMI 2.0 XSD ("FMU Generic Conformity Checks") and the rules the schema cannot
    express ("FMU Semantic Checks"). It prints `LEVEL | message` lines and exits with 7 when a
    check logged an error; warnings do not change the exit code, so they are looked for here."""
    fmutool = shutil.which("fmutool", path=os.path.dirname(sys.executable))
    assert fmutool, f"fmutool is not installed next to {sys.executable}: pip install -r tests/requirements.txt"
    result = subprocess.run([fmutool, "-input", each_fmu_path, "-check"], capture_output=True, text=True, timeout=300)
    lines = [ANSI.sub("", line).strip() for line in (result.stdout + result.stderr).splitlines() if line.strip()]
    report = "\n".join(lines)
    assert result.returncode == 0, f"fmutool exited with {result.returncode}:\n{report}"
    entries = [tuple(part.strip() for part in line.split("|", 1)) for line in lines if "|" in line]
    levels = {level for level, _ in entries}
    assert levels <= {"INFO", "DEBUG"}, f"fmutool reported problems:\n{report}"
    messages = [message for _, message in entries]
    assert "=> FMU Generic Conformity Checks" in messages, report
    assert "This FMU seems to be compliant with FMI-2.0." in messages, report
    assert "=> FMU Semantic Checks" in messages, report
    assert "No semantic error against the FMI-2 standard." in messages, report


# -------------------------------------------------------------------------------------------------
# The logger callback's arguments
# -------------------------------------------------------------------------------------------------


def test_the_logger_receives_the_masters_component_environment(master):
    m = initialized(master(logging_on=True))
    with pytest.raises(FMICallException):
        m.fmu.setReal([m.vr["k"]], [-1.0])
    assert m.set_debug_logging(True, ["noSuchCategory"]) == fmi2Warning
    assert any(s == fmi2Error and "k" in msg for s, _, msg in m.messages()), m.messages()
    assert any(s == fmi2Warning and "noSuchCategory" in msg for s, _, msg in m.messages()), m.messages()
    assert any(c == "logCalls" for _, c, _ in m.messages()), "loggingOn=True traces the calls"
    assert {env for env, *_ in m.calls} == {ENVIRONMENT}
    assert {name for _, name, *_ in m.calls} == {b"conformance"}
    assert {fmt for *_, fmt, _ in m.calls} == {b"%s"}, "the message is data behind a %s format"


def test_a_refused_instantiation_still_reports_to_the_masters_environment(unzipdir, model_description):
    calls = []
    logger = RawLogger(lambda *args: calls.append(args))
    functions = callbacks(cast(logger, fmi2CallbackLoggerTYPE), ENVIRONMENT + 8)
    with pytest.raises(Exception, match="Failed to instantiate"):
        instantiated(unzipdir, model_description, "refused", functions, guid="{00000000-%s%n-0000}")
    assert calls, "fmi2Instantiate returned NULL without a message"
    for env, name, status, category, fmt, message in calls:
        assert (env, name, status, category, fmt) == (ENVIRONMENT + 8, b"refused", fmi2Error, b"logStatusError", b"%s")
        assert b"{00000000-%s%n-0000}" in message


def test_several_instances_each_report_to_their_own_environment(master):
    a, b = master(name="a", env=ENVIRONMENT + 16), master(name="b", env=ENVIRONMENT + 32)
    for m in (a, b):
        with pytest.raises(FMICallException):
            m.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)  # before initialization
    assert {(env, name) for env, name, *_ in a.calls} == {(ENVIRONMENT + 16, b"a")}
    assert {(env, name) for env, name, *_ in b.calls} == {(ENVIRONMENT + 32, b"b")}


# -------------------------------------------------------------------------------------------------
# % is only text
# -------------------------------------------------------------------------------------------------


def test_a_percent_sign_in_names_and_values_does_no_harm(master, fmu_path, model_description, tmp_path):
    # The instance name, the category names and, through the extraction folder, the resource
    # location (a file URI, where % is also an escape: %25, %20) all carry % conversions.
    folder = tmp_path / "100%s %n%d%%"
    unzipdir = str(extract(fmu_path, str(folder)))
    name = "hvr %s%n%d%%%x"
    m = initialized(Master(unzipdir, model_description, name=name))
    try:
        with pytest.raises(FMICallException):
            m.fmu.setReal([m.vr["m_v"]], [-2125.0])
        assert m.set_debug_logging(True, ["log%s%n%d", "logCalls"]) == fmi2Warning
        m.fmu.reset()
        # A String value with conversions (the FMU has no String variables: refused, as text).
        with pytest.raises(FMICallException):
            m.fmu.setString([m.vr["z0l"]], ["%s%n%d%%"])
        m.fmu.reset()
        initialized(m)
        m.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
        assert {name_ for _, name_, *_ in m.calls} == {name.encode()}
        assert {fmt for *_, fmt, _ in m.calls} == {b"%s"}
        messages = [msg for _, _, msg in m.messages()]
        assert any("log%s%n%d" in msg for msg in messages), messages
        assert any("m_v" in msg and "-2125" in msg for msg in messages), messages
        assert m.fmu.getReal([m.vr["m_v"]]) == [2125.0]
    finally:
        m.free()


def test_a_percent_sign_does_no_harm_through_fmpys_formatting_logger(make_slave):
    """The same through FMPy's logger proxy, which runs the FMU's format through vsnprintf: a
    message used as a format would read arguments that are not there (%s, %n)."""
    slave = make_slave(logging_on=True, instance_name="%s%s%s%n%n%n")
    with pytest.raises(FMICallException):
        slave.fmu.setReal([4242], [1.0])
    slave.fmu.reset()
    array = (c_char_p * 1)(b"%s%n%s%n")
    assert raw_set_debug_logging(slave.fmu)(slave.fmu.component, 1, 1, array) == fmi2Warning
    texts = [message for _, _, message in slave.messages]
    assert any("4242" in t for t in texts), texts
    assert any("%s%n%s%n" in t for t in texts), texts


# -------------------------------------------------------------------------------------------------
# fmi2SetDebugLogging and the declared categories
# -------------------------------------------------------------------------------------------------


def declared_categories(model_description):
    return [category.name for category in model_description.logCategories]


def a_few_calls(m, t):
    m.fmu.setReal([m.vr["z0l"]], [0.01])
    m.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=1e-3)
    return t + 1e-3


def test_debug_logging_follows_the_declared_categories(master, model_description):
    categories = declared_categories(model_description)
    # logEvents: the tyre contact and bump-stop switches (docs/model.md, "Tyre contact and bump
    # stops"; test_tyre_contact checks what it logs). a_few_calls switches none of them.
    assert categories == ["logStatusError", "logStatusWarning", "logCalls", "logEvents"]
    m = initialized(master())
    t = a_few_calls(m, 0.0)
    assert m.messages("logCalls") == [], "no call tracing with loggingOn=False"

    # Each declared category is accepted as it is: fmi2OK, no warning.
    for category in categories:
        assert m.set_debug_logging(False, [category]) == fmi2OK
    assert m.messages() == []

    phases = [
        ((True, ["logCalls"]), True),
        ((False, ["logCalls"]), False),
        ((True, []), True),  # no categories: all of them
        ((False, []), False),
        ((True, categories), True),
        ((False, ["logStatusError", "logStatusWarning"]), True),  # logCalls stays on
        ((False, ["logCalls"]), False),
    ]
    for (on, names), traced in phases:
        assert m.set_debug_logging(on, names) == fmi2OK
        before = len(m.messages("logCalls"))
        t = a_few_calls(m, t)
        new = m.messages("logCalls")[before:]
        if traced:
            assert any("fmi2DoStep" in msg for _, _, msg in new), (on, names, new)
            assert any("fmi2SetReal" in msg for _, _, msg in new), (on, names, new)
            assert all(status == fmi2OK for status, _, _ in new)
        else:
            assert new == [], (on, names, new)

    # Errors and warnings are reported whatever the settings, under their categories.
    assert m.set_debug_logging(False, []) == fmi2OK
    assert m.set_debug_logging(True, ["notDeclared"]) == fmi2Warning
    with pytest.raises(FMICallException):
        m.fmu.setReal([m.vr["c"]], [float("nan")])
    statuses = {(status, category) for status, category, _ in m.messages() if status != fmi2OK}
    assert (fmi2Warning, "logStatusWarning") in statuses and (fmi2Error, "logStatusError") in statuses, statuses
    assert {category for _, category, _ in m.messages()} <= set(categories)


def test_logging_on_at_instantiation_traces_from_the_first_call(master, model_description):
    m = initialized(master(logging_on=True))
    traced = [msg for _, _, msg in m.messages("logCalls")]
    assert any(msg.startswith("fmi2SetupExperiment") for msg in traced), traced
    assert m.set_debug_logging(False, ["logCalls"]) == fmi2OK
    before = len(m.messages("logCalls"))
    a_few_calls(m, 0.0)
    assert len(m.messages("logCalls")) == before
    assert {category for _, category, _ in m.messages()} <= set(declared_categories(model_description))


def test_null_category_arguments_are_errors_not_crashes(master):
    m = initialized(master())
    function = raw_set_debug_logging(m.fmu)
    assert function(m.fmu.component, 1, 2, None) == fmi2Error  # NULL array, two announced
    m.fmu.reset()
    array = (c_char_p * 2)(b"logCalls", None)
    assert function(m.fmu.component, 1, 2, array) == fmi2Error  # a NULL entry
    m.fmu.reset()
    assert function(m.fmu.component, 1, 0, None) == fmi2OK  # nothing announced: all categories
    assert any(s == fmi2Error and "NULL" in msg for s, _, msg in m.messages()), m.messages()
