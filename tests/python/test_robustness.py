"""Robustness of every packaged FMU against bad values (docs/robustness.md).

1. NaN, +Inf, -Inf and 1e300 on each Real input and parameter in turn: the FMU must refuse
   with fmi2Error (3) or fmi2Discard (2) and log a message naming the variable -- either at
   fmi2SetReal (the ABI checks finiteness and the declared min/max) or, for a value the
   table allows, at the first call that uses it (fmi2ExitInitializationMode for a
   parameter, fmi2DoStep for an input). Inputs are also tried while stepping.
2. After a refused value, fmi2Reset returns fmi2OK and the instance runs again.
3. Extreme but legal values (each variable's declared min and max, one at a time, then all
   at min and all at max): a few steps never give a non-finite Real, unless the FMU refused
   the combination with 2/3 and a message.

Figures (cases tried, refusals per phase) are written to
$CARGO_TARGET_DIR/robustness/python-<FMU>.json for docs/robustness.md.
"""
import json
import math
import os
import pathlib
from ctypes import POINTER, c_double, c_int, c_uint, c_void_p

import pytest

from conftest import ALL_FMUS, FMU_DIR, Logged

OK, WARNING, DISCARD, ERROR, FATAL = 0, 1, 2, 3, 4
BAD = [float("nan"), float("inf"), float("-inf"), 1e300]
STEPS = 5

pytestmark = pytest.mark.parametrize("name", ALL_FMUS)

# Open findings in crates this test's author must not edit (routed to their owners, see
# docs/robustness.md): the test still runs and reports them, as an expected failure.
KNOWN_BAD_VALUES = {}


def known(name, table):
    if name in table:
        pytest.xfail(table[name])


class Raw:
    """Status-returning ctypes calls on an fmpy instance (fmpy raises on non-OK)."""

    def __init__(self, x):
        self.x = x
        d = x.fmu.dll

        def f(fn, argtypes):
            g = getattr(d, fn)
            g.argtypes = argtypes
            g.restype = c_int
            return g

        self._set = f("fmi2SetReal", [c_void_p, POINTER(c_uint), c_int, POINTER(c_double)])
        self._get = f("fmi2GetReal", [c_void_p, POINTER(c_uint), c_int, POINTER(c_double)])
        self._setup = f("fmi2SetupExperiment", [c_void_p, c_int, c_double, c_double, c_int, c_double])
        self._enter = f("fmi2EnterInitializationMode", [c_void_p])
        self._exit = f("fmi2ExitInitializationMode", [c_void_p])
        self._step = f("fmi2DoStep", [c_void_p, c_double, c_double, c_int])
        self._reset = f("fmi2Reset", [c_void_p])

    @property
    def c(self):
        return self.x.fmu.component

    def set(self, vr, value):
        return self._set(self.c, (c_uint * 1)(vr), 1, (c_double * 1)(value))

    def get(self, vrs):
        out = (c_double * len(vrs))()
        st = self._get(self.c, (c_uint * len(vrs))(*vrs), len(vrs), out)
        return st, list(out)

    def setup(self):
        return self._setup(self.c, 0, 0.0, 0.0, 0, 0.0)

    def enter(self):
        return self._enter(self.c)

    def exit(self):
        return self._exit(self.c)

    def step(self, t, h):
        return self._step(self.c, t, h, 1)

    def reset(self):
        return self._reset(self.c)


def settable_reals(x):
    return [v for v in x.md.modelVariables
            if v.type == "Real" and v.causality in ("parameter", "input")]


def all_reals(x):
    return [v for v in x.md.modelVariables if v.type == "Real"]


def h_of(x):
    return float(x.md.defaultExperiment.stepSize or 0.01) if x.md.defaultExperiment else 0.01


def names_var(msgs, var):
    return any(var.name in m for (_, _, m) in msgs)


def write_summary(name, key, data):
    out = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", FMU_DIR.parent)) / "robustness"
    out.mkdir(parents=True, exist_ok=True)
    p = out / f"python-{name}.json"
    cur = json.loads(p.read_text()) if p.exists() else {}
    cur[key] = data
    p.write_text(json.dumps(cur, indent=1, sort_keys=True))


def fresh(r):
    """Reset and bring the instance to initialization mode."""
    assert r.reset() == OK, "fmi2Reset failed"
    assert r.setup() == OK
    assert r.enter() == OK


def test_bad_values_are_refused_and_reset_recovers(name):
    x = Logged(name).instantiate()
    r = Raw(x)
    h = h_of(x)
    failures = []
    tally = {"cases": 0, "refused_at_set": 0, "refused_at_init": 0, "refused_at_step": 0,
             "refused_while_stepping": 0}
    try:
        for v in settable_reals(x):
            for bad in BAD:
                tally["cases"] += 1
                fresh(r)
                mark = len(x.messages)
                st = r.set(v.valueReference, bad)
                where = "set"
                if st == OK and not math.isfinite(bad):
                    failures.append(f"{v.name} = {bad}: fmi2SetReal accepted a non-finite value")
                    continue
                if st == OK:
                    st = r.exit()
                    where = "init"
                    if st == OK and v.causality == "input":
                        st = r.step(0.0, h)
                        where = "step"
                if st in (DISCARD, ERROR):
                    if not names_var(x.messages[mark:], v):
                        failures.append(f"{v.name} = {bad}: refused at {where} with status {st} "
                                        f"but no message names the variable: {x.messages[mark:]}")
                    tally[f"refused_at_{where}"] += 1
                else:
                    failures.append(f"{v.name} = {bad}: not refused (last status {st} at {where})")
                # After the refusal the instance must recover with fmi2Reset.
                assert r.reset() == OK, f"{v.name} = {bad}: fmi2Reset failed after the refusal"
                assert r.setup() == OK and r.enter() == OK and r.exit() == OK, \
                    f"{v.name} = {bad}: no clean re-initialization after fmi2Reset"
            if v.causality == "input":
                # Non-finite input while stepping.
                tally["cases"] += 1
                fresh(r)
                assert r.exit() == OK
                assert r.step(0.0, h) == OK
                mark = len(x.messages)
                st = r.set(v.valueReference, float("nan"))
                if st in (DISCARD, ERROR) and names_var(x.messages[mark:], v):
                    tally["refused_while_stepping"] += 1
                else:
                    failures.append(f"{v.name} = nan while stepping: status {st}")
                assert r.reset() == OK
    finally:
        write_summary(name, "bad_values", {**tally, "failures": failures})
        x.close()
    if failures:
        known(name, KNOWN_BAD_VALUES)
    assert not failures, f"{len(failures)} of {tally['cases']} cases failed:\n" + "\n".join(failures)


def run_steps(r, x, steps=STEPS):
    """Exit init, step; returns (status, where, non-finite outputs)."""
    h = h_of(x)
    vrs = [v.valueReference for v in all_reals(x)]
    names = [v.name for v in all_reals(x)]
    st = r.exit()
    if st not in (OK, WARNING):
        return st, "init", []
    t = 0.0
    for _ in range(steps):
        st = r.step(t, h)
        if st not in (OK, WARNING):
            return st, "step", []
        t += h
        g, vals = r.get(vrs)
        assert g == OK
        bad = [f"{n}={val}" for n, val in zip(names, vals) if not math.isfinite(val)]
        if bad:
            return st, "step", bad
    return OK, "done", []


def test_extreme_legal_values_stay_finite(name):
    x = Logged(name).instantiate()
    r = Raw(x)
    failures = []
    tally = {"cases": 0, "ran_finite": 0, "refused": 0, "refusals": []}
    bounded = [v for v in settable_reals(x) if v.min is not None or v.max is not None]

    def lim(v, which):
        s = v.min if which == "min" else v.max
        return None if s is None else float(s)

    def case(label, assignments):
        tally["cases"] += 1
        fresh(r)
        mark = len(x.messages)
        for v, val in assignments:
            st = r.set(v.valueReference, val)
            if st != OK:
                failures.append(f"{label}: fmi2SetReal({v.name}, {val}) inside the declared range gave {st}")
                return
        st, where, bad = run_steps(r, x)
        if bad:
            failures.append(f"{label}: non-finite outputs after OK steps: {bad[:6]}")
        elif st in (DISCARD, ERROR):
            if x.messages[mark:]:
                tally["refused"] += 1
                tally["refusals"].append(f"{label}: {x.messages[mark:][-1][2][:300]}")
            else:
                failures.append(f"{label}: status {st} at {where} without a message")
        elif st != OK:
            failures.append(f"{label}: status {st} at {where}")
        else:
            tally["ran_finite"] += 1

    try:
        for v in bounded:
            for which in ("min", "max"):
                val = lim(v, which)
                if val is not None:
                    case(f"{v.name} = {which} {val}", [(v, val)])
        for which in ("min", "max"):
            a = [(v, lim(v, which)) for v in bounded if lim(v, which) is not None]
            if a:
                case(f"all at {which}", a)
    finally:
        write_summary(name, "extreme_legal", {**tally, "failures": failures})
        x.close()
    assert not failures, f"{len(failures)} of {tally['cases']} cases failed:\n" + "\n".join(failures)
