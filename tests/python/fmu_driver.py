"""Thin helpers to drive the FMU through FMPy 0.3.32, step by step or via fmpy.simulate_fmu.

Logger capture: FMI 2.0's logger is variadic (printf style), which ctypes cannot receive, so FMPy
puts a native proxy in front of it (fmpy.logging.addLoggerProxy) that formats the message and calls
the Python logger. That proxy keeps ONE global target (it is a single static in logging.so), so a
per-instance Python logger would silently steal every other instance's messages. Instead one
module-level dispatcher is always the target, and it files each message under the instance that
sent it (componentEnvironment, falling back to the instance name).
"""

from __future__ import annotations

import itertools
import re
from ctypes import byref

import numpy as np
from fmpy import calloc, free
from fmpy.fmi1 import FMICallException  # FMPy defines it here; fmpy.fmi2 raises the same class
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2Error,
)
from fmpy.logging import addLoggerProxy

import reference as ref

_by_env: dict[int, list] = {}
_by_name: dict[str, list] = {}
_ids = itertools.count(1)


def _dispatch(env, instance_name, status, category, message):
    entry = (
        int(status),
        (category or b"").decode("utf-8", "replace"),
        (message or b"").decode("utf-8", "replace"),
    )
    name = (instance_name or b"").decode("utf-8", "replace")
    sink = _by_env.get(env) if env else None
    if sink is None:
        sink = _by_name.get(name)
    if sink is None:  # e.g. an instance created by fmpy.simulate_fmu: behave like FMPy's default
        print(f"[{entry[0]}] {name}: {entry[2]}")
    else:
        sink.append(entry)


_DISPATCH = fmi2CallbackLoggerTYPE(_dispatch)  # module global: must outlive every instance


def callbacks(logger, env):
    """fmi2CallbackFunctions with `logger`, FMPy's calloc/free and `env` as componentEnvironment."""
    functions = fmi2CallbackFunctions()
    functions.logger = logger
    functions.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    functions.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    functions.componentEnvironment = env
    return functions


def instantiated(unzipdir, model_description, instance_name, functions, guid=None, logging_on=False):
    """An FMU2Slave of the extracted FMU, instantiated with `functions`; its library is unloaded
    again if fmi2Instantiate fails (the error propagates)."""
    fmu = FMU2Slave(
        guid=model_description.guid if guid is None else guid,
        modelIdentifier=model_description.coSimulation.modelIdentifier,
        unzipDirectory=unzipdir,
        instanceName=instance_name,
    )
    try:
        fmu.instantiate(callbacks=functions, loggingOn=logging_on)
    except Exception:
        fmu.freeLibrary()
        raise
    return fmu


def instances(make_one, unzipdir, model_description):
    """Yields a factory of `make_one(unzipdir, model_description, **kwargs)` instances of one FMU
    (Slave or the like, with a `free` method); frees every instance it made afterwards."""
    made = []

    def make(**kwargs):
        instance = make_one(unzipdir, model_description, **kwargs)
        made.append(instance)
        return instance

    yield make
    for instance in made:
        instance.free()


class Slave:
    """One co-simulation instance of the FMU, addressed by variable name, with captured log."""

    def __init__(self, unzipdir, model_description, *, guid=None, logging_on=False, messages=None, instance_name=None):
        """messages: a list to collect the log in (pass one to keep it when instantiation fails)."""
        self.vr = {v.name: v.valueReference for v in model_description.modelVariables}
        self.type = {v.name: v.type for v in model_description.modelVariables}
        # (status, category, message) per logger call
        self.messages: list[tuple[int, str, str]] = [] if messages is None else messages
        self.instance_name = f"hvr{next(_ids)}" if instance_name is None else instance_name

        env = next(_ids)
        _by_env[env] = self.messages
        _by_name[self.instance_name] = self.messages
        self.callbacks = callbacks(_DISPATCH, env)
        addLoggerProxy(byref(self.callbacks))
        self.fmu = instantiated(unzipdir, model_description, self.instance_name, self.callbacks, guid, logging_on)
        self.instantiated = True

    # -- variable access by name ------------------------------------------------------------------
    def set(self, **values):
        """Sets Real variables with fmi2SetReal, Integer ones with fmi2SetInteger and Boolean ones
        with fmi2SetBoolean (the FMU refuses a Boolean through fmi2SetReal, as FMI 2.0 says)."""
        reals = [n for n in values if self.type[n] == "Real"]
        integers = [n for n in values if self.type[n] == "Integer"]
        booleans = [n for n in values if self.type[n] == "Boolean"]
        if reals:
            self.fmu.setReal([self.vr[n] for n in reals], [float(values[n]) for n in reals])
        if integers:
            self.fmu.setInteger([self.vr[n] for n in integers], [int(values[n]) for n in integers])
        if booleans:
            self.fmu.setBoolean([self.vr[n] for n in booleans], [bool(values[n]) for n in booleans])

    def set_inputs(self, u):
        self.fmu.setReal([self.vr[n] for n in ref.INPUT_NAMES], [float(v) for v in u])

    def get(self, *names):
        """The values of `names`, in their order, each read with its type's getter: fmi2GetReal
        (float), fmi2GetInteger (int), fmi2GetBoolean (bool)."""
        getters = {"Real": self.fmu.getReal, "Integer": self.fmu.getInteger,
                   "Boolean": lambda vrs: [bool(v) for v in self.fmu.getBoolean(vrs)]}  # fmi2Boolean is an int
        if all(self.type[n] == "Real" for n in names):
            return self.fmu.getReal([self.vr[n] for n in names])
        values = [None] * len(names)
        for kind, getter in getters.items():
            indices = [i for i, n in enumerate(names) if self.type[n] == kind]
            if indices:
                for i, value in zip(indices, getter([self.vr[names[i]] for i in indices])):
                    values[i] = value
        unread = [n for n, v in zip(names, values) if v is None]
        if unread:
            raise TypeError(f"no getter for {unread} of types {[self.type[n] for n in unread]}")
        return values

    def get_dict(self, names=ref.OUTPUT_NAMES):
        return dict(zip(names, self.get(*names)))

    def snapshot(self):
        """Every Real, Integer and Boolean variable of the FMU (inputs, outputs, parameters), by
        name, each read with its own type's getter."""
        return self.get_dict(tuple(n for n in self.vr if self.type[n] in ("Real", "Integer", "Boolean")))

    # -- life cycle -------------------------------------------------------------------------------
    def initialize(self, start_values=None, inputs=None, start_time=0.0):
        """setupExperiment, set start values/parameters and inputs, enter and exit initialization."""
        self.fmu.setupExperiment(startTime=start_time)
        if start_values:
            self.set(**start_values)
        self.fmu.enterInitializationMode()
        if inputs is not None:
            self.set_inputs(inputs)
        self.fmu.exitInitializationMode()

    def step(self, t, h):
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def free(self):
        if self.instantiated:
            self.fmu.freeInstance()
            self.instantiated = False

    # -- log --------------------------------------------------------------------------------------
    def error_messages(self):
        return [m for (status, _, m) in self.messages if status == fmi2Error]

    def log_text(self):
        return "\n".join(f"  [{s}] {c}: {m}" for s, c, m in self.messages) or "  (nothing logged)"


def run_steps(slave, u_steps, h=None, t0=0.0, names=ref.OUTPUT_NAMES, param_changes=None, points=None):
    """Step an initialized slave through u_steps (one input vector per step, held over the step).

    Returns name -> array of N+1 samples with the same time semantics as fmpy.simulate_fmu in
    co-simulation: sample 0 is t0 right after initialization (inputs u_steps[0] set), sample n >= 1 is
    t0 + n h read right after the n-th doStep, so it belongs to state x(t_n) with input u_steps[n-1]
    still applied. param_changes maps a step index to parameters set just before that step.
    points: the N+1 communication points t_0..t_N instead of t0 + n h (h and t0 are then unused);
    step n is doStep(t_n, t_n+1 - t_n), as a master with its own time points sends it."""
    param_changes = param_changes or {}
    vrs_in = [slave.vr[n] for n in ref.INPUT_NAMES]
    vrs_out = [slave.vr[n] for n in names]
    fmu = slave.fmu
    rows = []
    for n, u in enumerate(np.asarray(u_steps, dtype=float)):
        fmu.setReal(vrs_in, list(u))
        if n == 0:
            rows.append(fmu.getReal(vrs_out))
        if n in param_changes:
            slave.set(**param_changes[n])
        if points is None:
            fmu.doStep(currentCommunicationPoint=t0 + n * h, communicationStepSize=h)
        else:
            fmu.doStep(currentCommunicationPoint=points[n], communicationStepSize=points[n + 1] - points[n])
        rows.append(fmu.getReal(vrs_out))
    data = np.array(rows)
    return {name: data[:, i] for i, name in enumerate(names)}


def input_signals(t, u):
    """The structured array fmpy.simulate_fmu takes as input: a time column and one per input.

    Given on exactly the communication grid, FMPy's linear interpolation at each step start
    (Input.apply(time) before every doStep) returns the grid value itself, so the FMU holds
    u(t_n) over [t_n, t_n+1) -- the same held values the ZOH reference uses."""
    dtype = [("time", np.float64)] + [(name, np.float64) for name in ref.INPUT_NAMES]
    signals = np.zeros(len(t), dtype=dtype)
    signals["time"] = t
    for i, name in enumerate(ref.INPUT_NAMES):
        signals[name] = u[:, i]
    return signals


def held_inputs(u_steps):
    """The input that is applied at each of the N+1 samples run_steps/simulate_fmu return."""
    u_steps = np.asarray(u_steps, dtype=float)
    return np.vstack([u_steps[:1], u_steps])  # [u0, u0, u1, ..., u_{N-1}]


def reference_outputs(x, u_held, p):
    """Reference outputs for states x (N+1, 8) with the held inputs (N+1, 6)."""
    return ref.outputs(np.asarray(x).T, np.asarray(u_held).T, p)


def names_in(message, name):
    """Whether a log message names a variable (as a whole word: 'k' must not match 'k_t')."""
    return re.search(rf"(?<![A-Za-z0-9_]){re.escape(name)}(?![A-Za-z0-9_])", message) is not None


__all__ = [
    "FMICallException", "Slave", "callbacks", "instantiated", "instances",
    "run_steps", "input_signals", "held_inputs", "reference_outputs", "names_in",
]
