"""An importer's mistakes must not crash or hang the host (docs/robustness.md): a pointer of
another of our FMUs, a huge step, a corrupted serialized state, a step that diverges.

Found by probing the packaged FMUs through ctypes on 2026-12-17: all FMUs built with our kit
shared one magic number, so an instance or FMU state of one FMU passed to another FMU's
functions was taken for its own (SIGSEGV/SIGABRT); a step of 1e300 s never returned; a
serialized state with a zero FCS period or a subnormal tank mass deserialised and then hung the
next step; and a diverging step overwrote the last good outputs."""
import subprocess
import sys
import textwrap
from ctypes import POINTER, byref, c_double, c_int, c_size_t, c_uint, c_void_p

import pytest

from conftest import ALL_FMUS, ROOT, raw, step_size

OK, WARNING, DISCARD, ERROR, FATAL = 0, 1, 2, 3, 4
PRODUCT_FMUS = ["Actuators", "Airframe", "FlightControl", "LandingGear"]


@pytest.mark.parametrize("name", ALL_FMUS)
def test_an_instance_or_state_of_another_of_our_fmus_is_refused(name, logged):
    other = ALL_FMUS[(ALL_FMUS.index(name) + 1) % len(ALL_FMUS)]
    x = logged(name).instantiate().init()
    y = logged(other).instantiate().init()
    state = x.fmu.getFMUstate()
    foreign = x.fmu.component
    ds = raw(y, "fmi2DoStep", [c_void_p, c_double, c_double, c_int])
    assert ds(foreign, 0.0, step_size(y), 1) == ERROR
    vr, out = (c_uint * 1)(0), (c_double * 1)()
    gr = raw(y, "fmi2GetReal", [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_double)])
    assert gr(foreign, vr, 1, out) == ERROR
    assert raw(y, "fmi2Reset", [c_void_p])(foreign) == ERROR
    # y's state functions with x's state
    assert raw(y, "fmi2SetFMUstate", [c_void_p, c_void_p])(y.fmu.component, state) == ERROR
    size = c_size_t()
    assert raw(y, "fmi2SerializedFMUstateSize", [c_void_p, c_void_p, POINTER(c_size_t)])(
        y.fmu.component, state, byref(size)) == ERROR
    held = c_void_p(state.value)
    assert raw(y, "fmi2FreeFMUstate", [c_void_p, POINTER(c_void_p)])(y.fmu.component, byref(held)) == ERROR
    # *state holding a state that is not y's: y makes a new one instead of reusing it
    assert raw(y, "fmi2GetFMUstate", [c_void_p, POINTER(c_void_p)])(y.fmu.component, byref(held)) == OK
    assert held.value != state.value
    y.fmu.freeFMUstate(held)
    raw(y, "fmi2FreeInstance", [c_void_p], None)(foreign)  # not y's: ignored
    assert any("FMUstate" in m or "state" in m for _, _, m in y.messages), y.messages
    # x and its state are intact
    x.fmu.setFMUstate(state)
    x.fmu.doStep(0.0, step_size(x))
    x.fmu.freeFMUstate(state)


@pytest.mark.parametrize("name", PRODUCT_FMUS)
def test_a_huge_step_is_refused_at_once(name, logged):
    x = logged(name).instantiate().init()
    ds = raw(x, "fmi2DoStep", [c_void_p, c_double, c_double, c_int])
    assert ds(x.fmu.component, 0.0, 1e300, 1) == ERROR
    assert any("longer than this FMU takes in one call" in m for _, _, m in x.messages), x.messages
    # a step of a few thousand of its internal steps still runs
    y = logged(name).instantiate().init()
    assert raw(y, "fmi2DoStep", [c_void_p, c_double, c_double, c_int])(y.fmu.component, 0.0, 1.0, 1) == OK


CORRUPT = textwrap.dedent("""
    import math, struct, sys
    sys.path.insert(0, {here!r})
    from conftest import Logged
    name = sys.argv[1]
    x = Logged(name).instantiate().init()
    h = float(x.md.defaultExperiment.stepSize or 0.01)
    t = 0.0
    for _ in range(20):
        x.fmu.doStep(t, h)
        t += h
    ser = bytes(x.fmu.serializeFMUstate(x.fmu.getFMUstate()))
    cases = refused = 0
    for off in range(0, len(ser) - 8):
        for bad in (0.0, -1.0, math.nan, math.inf, 1e300, 1e-300, 5e-324):
            b = ser[:off] + struct.pack("<d", bad) + ser[off + 8:]
            cases += 1
            try:
                s = x.fmu.deSerializeFMUstate(b)
            except Exception:
                refused += 1
                continue
            try:
                x.fmu.setFMUstate(s)
                x.fmu.doStep(t, h)
            except Exception:
                pass
            x.fmu.freeFMUstate(s)
            x.fmu.reset()
            x.init()
            for k in range(20):
                x.fmu.doStep(k * h, h)
    print(name, cases, "cases,", refused, "refused at deserialisation")
""")


@pytest.mark.parametrize("name", ["Airframe", "FlightControl"])
def test_a_corrupted_state_neither_crashes_nor_hangs(name):
    """Every 8-byte window of a serialized state overwritten by a bad double (zero, negative,
    NaN, inf, huge, tiny, subnormal): the deserialisation refuses it, or the next step runs
    or fails; none crashes or hangs (the subprocess has 10 minutes)."""
    script = CORRUPT.format(here=str(ROOT / "tests" / "python"))
    r = subprocess.run([sys.executable, "-c", script, name], capture_output=True, text=True,
                       timeout=600, cwd=str(ROOT / "tests" / "python"))
    assert r.returncode == 0, r.stderr[-2000:]
    assert " cases," in r.stdout, r.stdout


def test_a_diverging_step_keeps_the_last_good_outputs(logged):
    """A declared-range input that the airframe cannot fly (a gear roll moment of 1e9 N.m, the
    variable's max) makes the step diverge: fmi2Error, and the outputs are still those of the
    last successful time, readable for the report."""
    x = logged("Airframe").instantiate().init()
    outs = [v.valueReference for v in x.md.modelVariables if v.causality == "output" and v.type == "Real"]
    x.fmu.setReal([x.vr["gear.moment.l"]], [1e9])
    ds = raw(x, "fmi2DoStep", [c_void_p, c_double, c_double, c_int])
    t, h, last = 0.0, 0.02, None
    for _ in range(500):
        before = x.fmu.getReal(outs)
        status = ds(x.fmu.component, t, h, 1)
        if status != OK:
            last = before
            break
        t += h
    assert status == ERROR and last is not None, "the step did not diverge"
    assert any("outputs stay those of t" in m for _, _, m in x.messages), x.messages[-3:]
    lst = (c_double * 1)()
    assert raw(x, "fmi2GetRealStatus", [c_void_p, c_int, POINTER(c_double)])(x.fmu.component, 2, lst) == OK
    assert lst[0] == pytest.approx(t)
    after = x.fmu.getReal(outs)
    assert list(after) == list(last)
