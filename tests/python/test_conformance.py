"""FMI 2.0 co-simulation conformance of every packaged FMU, driven through fmpy and ctypes
(fmi-conformance.md §8 A-E): package layout, XML, ABI symbols, call sequence, NULL
arguments, GUID, resource URIs, value references, logging, stop time, reset, FMU state,
unsupported functions, panic containment, independent instances and threads."""
import ctypes
import os
import pathlib
import shutil
import subprocess
import tempfile
import threading
import zipfile
from ctypes import POINTER, byref, c_char_p, c_double, c_int, c_size_t, c_uint, c_void_p

import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import ALL_FMUS, EXPECTED_FMUS, FMU_DIR, Logged, input_drive, raw, step_size

OK, WARNING, DISCARD, ERROR, FATAL = 0, 1, 2, 3, 4

COMMON = """GetTypesPlatform GetVersion SetDebugLogging Instantiate FreeInstance SetupExperiment
EnterInitializationMode ExitInitializationMode Terminate Reset GetReal GetInteger GetBoolean GetString
SetReal SetInteger SetBoolean SetString GetFMUstate SetFMUstate FreeFMUstate SerializedFMUstateSize
SerializeFMUstate DeSerializeFMUstate GetDirectionalDerivative""".split()
CS = """SetRealInputDerivatives GetRealOutputDerivatives DoStep CancelStep GetStatus GetRealStatus
GetIntegerStatus GetBooleanStatus GetStringStatus""".split()

pytestmark = pytest.mark.parametrize("name", ALL_FMUS)


def test_fmus_were_packaged(name):
    assert (FMU_DIR / f"{name}.fmu").is_file(), f"{name}.fmu was not packaged into {FMU_DIR}"
    # and nothing else was packaged that these tests would leave out
    assert sorted(p.stem for p in FMU_DIR.glob("*.fmu")) == EXPECTED_FMUS


def first_real_output(x):
    outs = [v for v in x.md.modelVariables if v.causality == "output" and v.type == "Real"]
    return outs[0] if outs else None


def test_package_layout_and_xml(name):
    path = FMU_DIR / f"{name}.fmu"
    assert validate_fmu(str(path)) == []
    md = read_model_description(str(path))
    ident = md.coSimulation.modelIdentifier
    with zipfile.ZipFile(path) as z:
        names = z.namelist()
    assert "modelDescription.xml" in names
    assert f"binaries/linux64/{ident}.so" in names
    assert "documentation/variables.md" in names
    for n in names:
        assert "\\" not in n and not n.startswith("/") and not n.startswith("./")
    # every output states its dependencies explicitly
    with zipfile.ZipFile(path) as z:
        xml = z.read("modelDescription.xml").decode()
    import re
    assert re.search(r'generationDateAndTime="\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ"', xml)
    outputs = xml.split("<Outputs>")[1].split("</Outputs>")[0] if "<Outputs>" in xml else ""
    for line in outputs.strip().splitlines():
        assert "dependencies=" in line, line


def test_abi_symbols_and_needed_libraries(name):
    md = read_model_description(str(FMU_DIR / f"{name}.fmu"))
    ident = md.coSimulation.modelIdentifier
    d = tempfile.mkdtemp()
    try:
        with zipfile.ZipFile(FMU_DIR / f"{name}.fmu") as z:
            z.extractall(d)
        so = pathlib.Path(d, "binaries", "linux64", f"{ident}.so")
        syms = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True, text=True, check=True).stdout
        exported = {l.split()[-1] for l in syms.splitlines() if l.split()[-1].startswith("fmi2")}
        assert exported == {f"fmi2{n}" for n in COMMON + CS}
        dyn = subprocess.run(["objdump", "-p", str(so)], capture_output=True, text=True, check=True).stdout
        needed = {l.split()[1] for l in dyn.splitlines() if l.strip().startswith("NEEDED")}
        allowed = {"libc.so.6", "libm.so.6", "libgcc_s.so.1", "libpthread.so.0", "libdl.so.2", "ld-linux-x86-64.so.2"}
        assert needed <= allowed, needed
        lib = ctypes.CDLL(str(so))
        lib.fmi2GetVersion.restype = c_char_p
        lib.fmi2GetTypesPlatform.restype = c_char_p
        assert lib.fmi2GetVersion() == b"2.0"
        assert lib.fmi2GetTypesPlatform() == b"default"
    finally:
        shutil.rmtree(d, ignore_errors=True)


def test_simulates_alone_in_fmpy(name):
    path = str(FMU_DIR / f"{name}.fmu")
    md = read_model_description(path)
    de = md.defaultExperiment
    stop = min(float(de.stopTime), 5.0)
    r = simulate_fmu(path, fmi_type="CoSimulation", stop_time=stop, output_interval=float(de.stepSize))
    assert abs(r["time"][-1] - stop) < 1e-9
    for col in r.dtype.names:
        if r[col].dtype.kind == "f":
            assert all(map(lambda v: v == v, r[col])), f"NaN in {col}"


@pytest.mark.parametrize("case", ["step_before_init", "setup_after_enter", "exit_twice", "get_in_instantiated", "cancel_step"])
def test_illegal_call_sequence(name, case, logged):
    x = logged(name).instantiate()
    c = x.fmu.component
    do_step = raw(x, "fmi2DoStep", [c_void_p, c_double, c_double, c_int])
    if case == "step_before_init":
        assert do_step(c, 0.0, 0.1, 1) == ERROR
    elif case == "setup_after_enter":
        x.fmu.setupExperiment(startTime=0.0)
        x.fmu.enterInitializationMode()
        setup = raw(x, "fmi2SetupExperiment", [c_void_p, c_int, c_double, c_double, c_int, c_double])
        assert setup(c, 0, 0.0, 0.0, 0, 0.0) == ERROR
    elif case == "exit_twice":
        x.fmu.setupExperiment(startTime=0.0)
        x.fmu.enterInitializationMode()
        x.fmu.exitInitializationMode()
        ex = raw(x, "fmi2ExitInitializationMode", [c_void_p])
        assert ex(c) == ERROR
    elif case == "get_in_instantiated":
        vr = (c_uint * 1)(0)
        val = (c_double * 1)()
        get = raw(x, "fmi2GetReal", [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_double)])
        assert get(c, vr, 1, val) == ERROR
    elif case == "cancel_step":
        x.init()
        assert raw(x, "fmi2CancelStep", [c_void_p])(c) == ERROR
    assert any(s == ERROR for s, _, _ in x.messages), x.messages
    # the instance can still be reset and used after an error
    assert raw(x, "fmi2Reset", [c_void_p])(c) == OK
    x.init()


def test_null_arguments(name, logged):
    x = logged(name).instantiate()
    lib = x.fmu.dll
    for fn in ["fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2CancelStep"]:
        f = getattr(lib, fn)
        f.argtypes = [c_void_p]
        f.restype = c_int
        assert f(None) == ERROR, fn
    ds = raw(x, "fmi2DoStep", [c_void_p, c_double, c_double, c_int])
    assert ds(None, 0.0, 0.1, 1) == ERROR
    x.init()
    c = x.fmu.component
    get = raw(x, "fmi2GetReal", [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_double)])
    assert get(c, None, 1, None) == ERROR
    x.fmu.reset()
    x.init()
    assert get(c, None, 0, None) == OK
    free = raw(x, "fmi2FreeInstance", [c_void_p], None)
    free(None)  # must not crash


def test_instantiate_refusals(name, logged):
    x = logged(name)
    inst = raw(x, "fmi2Instantiate", [c_char_p, c_int, c_char_p, c_char_p, c_void_p, c_int, c_int], c_void_p)
    uri = pathlib.Path(x.unzip, "resources").as_uri().encode()
    cb = ctypes.addressof(x.callbacks)
    assert inst(b"a", 1, b"{00000000-0000-0000-0000-000000000000}", uri, cb, 0, 0) is None
    assert any("GUID" in m for _, _, m in x.messages)
    assert inst(b"", 1, x.md.guid.encode(), uri, cb, 0, 0) is None
    assert inst(None, 1, x.md.guid.encode(), uri, cb, 0, 0) is None
    assert inst(b"a", 1, x.md.guid.encode(), uri, None, 0, 0) is None
    assert inst(b"a", 0, x.md.guid.encode(), uri, cb, 0, 0) is None  # model exchange not offered


@pytest.mark.parametrize("form", ["file:///", "file:/", "percent"])
def test_resource_uri_forms(name, form, logged):
    base = tempfile.mkdtemp(prefix="fmu with space ")
    try:
        x = logged(name)
        dst = pathlib.Path(base, "unz")
        shutil.copytree(x.unzip, dst)
        y = logged(name, unzip=str(dst))
        res = pathlib.Path(dst, "resources")
        if form == "file:///":
            uri = "file://" + str(res).replace(" ", "%20")
        elif form == "file:/":
            uri = "file:" + str(res).replace(" ", "%20")
        else:
            uri = res.as_uri()
        inst = raw(y, "fmi2Instantiate", [c_char_p, c_int, c_char_p, c_char_p, c_void_p, c_int, c_int], c_void_p)
        c = inst(b"r", 1, y.md.guid.encode(), uri.encode(), ctypes.addressof(y.callbacks), 0, 0)
        assert c is not None, y.messages
        y.fmu.component = c
        y.init()
        y.fmu.doStep(0.0, step_size(y))
    finally:
        shutil.rmtree(base, ignore_errors=True)


def test_unknown_vr_and_setting_an_output(name, logged):
    x = logged(name).instantiate().init()
    c = x.fmu.component
    setr = raw(x, "fmi2SetReal", [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_double)])
    getr = raw(x, "fmi2GetReal", [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_double)])
    val = (c_double * 1)(1.0)
    assert getr(c, (c_uint * 1)(999999), 1, val) == ERROR
    x.fmu.reset()
    x.init()
    out = first_real_output(x)
    assert setr(c, (c_uint * 1)(out.valueReference), 1, val) == ERROR
    assert any(out.name in m for _, _, m in x.messages)


def test_non_finite_input_refused(name, logged):
    x = logged(name).instantiate().init()
    inputs = [v for v in x.md.modelVariables if v.causality == "input" and v.type == "Real"]
    if not inputs:
        inputs = [v for v in x.md.modelVariables if v.causality == "parameter" and v.variability == "tunable" and v.type == "Real"]
    if not inputs:
        pytest.skip("no real input or tunable parameter")
    setr = raw(x, "fmi2SetReal", [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_double)])
    v = inputs[0]
    assert setr(x.fmu.component, (c_uint * 1)(v.valueReference), 1, (c_double * 1)(float("nan"))) == ERROR
    assert any(v.name in m and "nan" in m.lower() for _, _, m in x.messages)


def test_logging_categories_and_percent(name, logged):
    x = logged(name).instantiate()
    sdl = raw(x, "fmi2SetDebugLogging", [c_void_p, c_int, c_size_t, POINTER(c_char_p)])
    c = x.fmu.component
    assert sdl(c, 1, 0, None) == OK
    cats = [c_.name for c_ in x.md.logCategories]
    assert "logStatusError" in cats and "logEvents" in cats
    arr = (c_char_p * len(cats))(*[s.encode() for s in cats])
    assert sdl(c, 1, len(cats), arr) == OK
    bad = (c_char_p * 1)(b"%s%n%x")
    assert sdl(c, 1, 1, bad) == ERROR
    assert any("%s%n%x" in m for _, _, m in x.messages), x.messages
    assert sdl(c, 1, 1, None) == ERROR


def test_stop_time_and_drift(name, logged):
    x = logged(name).instantiate().init(stop=0.1)
    c = x.fmu.component
    ds = raw(x, "fmi2DoStep", [c_void_p, c_double, c_double, c_int])
    assert ds(c, 0.0, 0.05, 1) == OK
    assert ds(c, 0.05 + 1e-16, 0.05000000000000003, 1) == OK  # float drift accepted
    assert ds(c, 0.1, 0.05, 1) == ERROR  # past the stop time
    y = logged(name).instantiate().init(stop=None)
    dy = raw(y, "fmi2DoStep", [c_void_p, c_double, c_double, c_int])
    t, h = 0.0, 0.1
    for _ in range(10):
        assert dy(y.fmu.component, t, h, 1) == OK
        t += h
    # A negative step on a healthy instance at its own time is refused, with a message.
    z = logged(name).instantiate().init(stop=None)
    dz = raw(z, "fmi2DoStep", [c_void_p, c_double, c_double, c_int])
    assert dz(z.fmu.component, 0.0, 0.05, 1) == OK
    n = len(z.messages)
    assert dz(z.fmu.component, 0.05, -0.1, 1) == ERROR
    assert any("step" in m for _, _, m in z.messages[n:]), z.messages[n:]


def test_wrong_communication_point_and_zero_step(name, logged):
    x = logged(name).instantiate().init()
    ds = raw(x, "fmi2DoStep", [c_void_p, c_double, c_double, c_int])
    assert ds(x.fmu.component, 0.0, 0.0, 1) == ERROR
    x.fmu.reset()
    x.init()
    assert ds(x.fmu.component, 1.0, 0.1, 1) == ERROR
    assert any("communication point" in m for _, _, m in x.messages)


def run_outputs(x, n, h, t0=0.0, gain=1.0):
    """`n` steps of `h` from `t0` with the inputs of `input_drive`; the Real outputs after each."""
    for _ in stepper(x, n, h, t0, gain):
        pass
    return x.rows


def stepper(x, n, h, t0=0.0, gain=1.0):
    """Generator form of `run_outputs`: yields after each step, so two instances can be
    stepped in turn; the rows collect in `x.rows`."""
    vrs = [v.valueReference for v in x.md.modelVariables if v.type == "Real" and v.causality == "output"]
    in_vrs, values = input_drive(x, gain)
    x.rows = []
    t = t0
    for _ in range(n):
        if in_vrs:
            x.fmu.setReal(in_vrs, values(t))
        x.fmu.doStep(t, h)
        t += h
        x.rows.append(tuple(x.fmu.getReal(vrs)))
        yield


def assert_outputs_move(rows, name):
    assert len(set(rows)) > 1, f"{name}: the outputs did not change over {len(rows)} steps"


def test_reset_reproduces_bit_for_bit(name, logged):
    x = logged(name).instantiate().init()
    h = step_size(x)
    a = run_outputs(x, 50, h)
    assert_outputs_move(a, name)
    x.fmu.reset()
    x.init()
    b = run_outputs(x, 50, h)
    assert a == b


def test_fmu_state_round_trip(name, logged):
    x = logged(name).instantiate().init()
    h = step_size(x)
    run_outputs(x, 10, h)
    s = x.fmu.getFMUstate()
    t0 = 10 * h
    vrs = [v.valueReference for v in x.md.modelVariables if v.type == "Real" and v.causality == "output"]

    def cont():
        return run_outputs(x, 20, h, t0)

    a = cont()
    assert_outputs_move(a, name)
    x.fmu.setFMUstate(s)
    b = cont()
    assert a == b
    ser = x.fmu.serializeFMUstate(s)
    s2 = x.fmu.deSerializeFMUstate(ser)
    x.fmu.setFMUstate(s2)
    c = cont()
    assert a == c
    x.fmu.freeFMUstate(s)
    x.fmu.freeFMUstate(s2)
    # corrupted bytes are refused with a message, not a crash
    bad = bytes(ser[:-3])
    with pytest.raises(Exception):
        x.fmu.deSerializeFMUstate(bad)


def test_unsupported_functions_say_why(name, logged):
    x = logged(name).instantiate().init()
    c = x.fmu.component
    f = raw(x, "fmi2SetRealInputDerivatives", [c_void_p, c_void_p, c_size_t, c_void_p, c_void_p])
    assert f(c, None, 0, None, None) == ERROR
    x.fmu.reset(); x.init()
    f = raw(x, "fmi2GetRealOutputDerivatives", [c_void_p, c_void_p, c_size_t, c_void_p, c_void_p])
    assert f(c, None, 0, None, None) == ERROR
    x.fmu.reset(); x.init()
    f = raw(x, "fmi2GetDirectionalDerivative", [c_void_p, c_void_p, c_size_t, c_void_p, c_size_t, c_void_p, c_void_p])
    assert f(c, None, 0, None, 0, None, None) == ERROR
    assert sum("not supported" in m for _, _, m in x.messages) == 3


def test_panic_is_contained(name, logged, monkeypatch):
    monkeypatch.setenv("BUILD_FMU_INJECT_PANIC", "fmi2DoStep")
    x = logged(name).instantiate().init()
    ds = raw(x, "fmi2DoStep", [c_void_p, c_double, c_double, c_int])
    assert ds(x.fmu.component, 0.0, step_size(x), 1) == FATAL
    assert any(s == FATAL and "panic" in m for s, _, m in x.messages), x.messages
    assert ds(x.fmu.component, 0.0, step_size(x), 1) == ERROR  # unusable afterwards
    monkeypatch.setenv("BUILD_FMU_INJECT_PANIC", "fmi2Instantiate")
    y = logged(name)
    with pytest.raises(Exception):
        y.instantiate()
    monkeypatch.delenv("BUILD_FMU_INJECT_PANIC")


def test_two_instances_independent(name, logged):
    a = logged(name, instance_name="a").instantiate()
    b = logged(name, instance_name="b", unzip=a.unzip).instantiate()
    params = [v for v in a.md.modelVariables if v.causality == "parameter" and v.type == "Real" and v.start is not None]
    a.init()
    b.fmu.setupExperiment(startTime=0.0)
    b.fmu.enterInitializationMode()
    if params:
        p = params[0]
        start = float(p.start)
        newv = start * 0.5 if start != 0 else 0.1
        if p.min is not None and newv < float(p.min):
            newv = float(p.min)
        b.set(p.name, newv)
    b.fmu.exitInitializationMode()
    h = step_size(a)
    # a and b step in turn, b with other inputs (gain 3: with its first parameter halved,
    # gain 2 would give the Gain FMU a's outputs again) and its first Real parameter changed.
    for _ in zip(stepper(a, 20, h), stepper(b, 20, h, gain=3.0)):
        pass
    ra, rb = a.rows, b.rows
    assert_outputs_move(ra, name)
    assert rb != ra, f"{name}: b, with other inputs, gave a's outputs"
    a2 = logged(name, instance_name="a2", unzip=a.unzip).instantiate().init()
    assert run_outputs(a2, 20, h) == ra  # b did not disturb a's results


def test_eight_threads(name, logged):
    ref = logged(name).instantiate().init()
    h = step_size(ref)
    expected = run_outputs(ref, 200, h)
    assert_outputs_move(expected, name)
    results = [None] * 8
    errors = []
    # fmpy's FMU2Slave constructor changes the process's working directory while it
    # loads the library: construct in this thread, run in the eight.
    slaves = [Logged(name, instance_name=f"t{i}", unzip=ref.unzip) for i in range(8)]

    def work(i):
        try:
            x = slaves[i]
            x.instantiate().init()
            results[i] = run_outputs(x, 200, h)
            x.fmu.terminate()
            x.fmu.fmi2FreeInstance(x.fmu.component)
        except Exception as e:  # pragma: no cover - reported below
            errors.append(repr(e))

    ts = [threading.Thread(target=work, args=(i,)) for i in range(8)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert not errors, errors
    assert all(r == expected for r in results)
