"""Shared fixtures: the packaged FMUs under target/fmu and a logging FMU2Slave factory."""
import ctypes
import math
import os
import pathlib
import shutil
import tempfile

import pytest
from ctypes import byref
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, calloc, free
from fmpy.logging import addLoggerProxy

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU_DIR = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "fmu"

# Every FMU `cargo xtask package` builds (the four product FMUs and the export kit's
# examples). A fixed list, not a glob of FMU_DIR: a missing FMU fails its tests instead of
# leaving them out (`test_fmus_were_packaged`).
EXPECTED_FMUS = sorted(["Actuators", "Airframe", "FlightControl", "LandingGear",
                        "BouncingBall", "Gain", "OscillatorMass", "OscillatorSpring"])
ALL_FMUS = EXPECTED_FMUS

# Callback structures handed to fmpy's logger proxy (see `Logged.__init__`).
_KEEP_ALIVE = []


class Logged:
    """FMU2Slave with a logger that records every message (formatted by fmpy's native proxy)."""

    def __init__(self, name, instance_name="inst", unzip=None):
        self.path = FMU_DIR / f"{name}.fmu"
        self.md = read_model_description(str(self.path))
        self.unzip = unzip or extract(str(self.path))
        self.own_unzip = unzip is None
        self.messages = []
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(self._log)
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(self.callbacks))
        # fmpy's logger proxy keeps one process-wide pointer to the last callbacks
        # registered; an FMU logging through fmpy's defaults after this instance is gone
        # would call freed memory. Keep every registered set alive for the process.
        _KEEP_ALIVE.append(self.callbacks)
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.unzip,
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=instance_name)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.var = {v.name: v for v in self.md.modelVariables}

    def _log(self, env, name, status, category, message):
        self.messages.append((status, category.decode() if category else "", message.decode(errors="replace") if message else ""))

    def instantiate(self, logging_on=True):
        self.fmu.instantiate(callbacks=self.callbacks, loggingOn=logging_on)
        return self

    def init(self, start=0.0, stop=None, params=None):
        self.fmu.setupExperiment(startTime=start, stopTime=stop)
        self.fmu.enterInitializationMode()
        for k, v in (params or {}).items():
            self.set(k, v)
        self.fmu.exitInitializationMode()
        return self

    def set(self, name, value):
        v = self.var[name]
        if v.type == "Real":
            self.fmu.setReal([v.valueReference], [float(value)])
        elif v.type in ("Integer", "Enumeration"):
            self.fmu.setInteger([v.valueReference], [int(value)])
        elif v.type == "Boolean":
            self.fmu.setBoolean([v.valueReference], [bool(value)])
        else:
            self.fmu.setString([v.valueReference], [value])

    def real(self, name):
        return self.fmu.getReal([self.vr[name]])[0]

    def close(self):
        try:
            self.fmu.freeInstance()
        finally:
            if self.own_unzip:
                shutil.rmtree(self.unzip, ignore_errors=True)


@pytest.fixture(autouse=True)
def _keep_working_directory():
    """Every test starts and ends in this folder: fmpy changes the working directory while
    it loads a library, and a test that removes an unpacked FMU must not leave the process
    in a deleted directory."""
    here = pathlib.Path(__file__).resolve().parent
    os.chdir(here)
    yield
    os.chdir(here)


@pytest.fixture
def logged():
    made = []

    def factory(name, **kw):
        x = Logged(name, **kw)
        made.append(x)
        return x

    yield factory
    for x in made:
        try:
            x.close()
        except Exception:
            pass


def input_drive(x, gain=1.0):
    """The Real inputs of `x` and a function of time giving their values: each input's start
    plus a small sine of its own phase (amplitude `gain` times 1 % of max(1, |start|)),
    held inside [min, max]. Driven this way every FMU's outputs move, so the comparisons of
    two runs below compare something (at their start values the Actuators, Gain and
    OscillatorSpring outputs stay constant)."""
    ins = [v for v in x.md.modelVariables if v.causality == "input" and v.type == "Real"]
    vrs = [v.valueReference for v in ins]
    base = [float(v.start or 0.0) for v in ins]
    amp = [gain * 0.01 * max(1.0, abs(b)) for b in base]
    lo = [float(v.min) if v.min is not None else -math.inf for v in ins]
    hi = [float(v.max) if v.max is not None else math.inf for v in ins]

    def values(t):
        return [min(max(b + a * math.sin(2.0 * t + 0.7 * i), l), u)
                for i, (b, a, l, u) in enumerate(zip(base, amp, lo, hi))]
    return vrs, values


def raw(x, fn, argtypes, restype=ctypes.c_int):
    """The C function `fn` of `x`'s library with its argument and result types set."""
    f = getattr(x.fmu.dll, fn)
    f.argtypes = argtypes
    f.restype = restype
    return f


def step_size(x):
    """The default experiment's step size of `x` (0.01 s if it gives none)."""
    return float(x.md.defaultExperiment.stepSize or 0.01)
