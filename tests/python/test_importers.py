"""Every importer agrees (issue 7).

Two-mass oscillator (two FMUs, Jacobi, fixed step): our master (`cargo xtask run`), fmpy.ssp and
libcosimpy from the SSP our master exported agree to 1e-9.

Four-FMU aircraft (Airframe, FlightControl, Actuators, LandingGear; aircraft-system.toml:
Gauss-Seidel gear -> fcs -> actuators -> airframe, sequential init_order, 10 ms; the rto use case
itself steps 20 ms), on
scenarios/xcheck-{cruise-turn,rto,city-pair}.toml (every output at every step) and on the use
cases cruise-turn, rto and city-pair-short themselves:

- pymaster.py, a pure-Python master on fmpy's FMU2Slave that makes our master's FMI calls in our
  master's order, agrees with our master bit for bit on every CSV column, Gauss-Seidel and
  Jacobi (all runs use the FMU binaries of the SSP the master run exported, i.e. the ones it
  ran: target/fmu is rebuilt by others at any time).
- libcosimpy 0.0.6 agrees with our master on all three (Jacobi with init_iterations = 4,
  libcosim's initialization) within GRID_TOL, and on the whole autoland and a force-fight case
  (WHOLE_USE_CASES); fmpy.ssp 0.3.32 does not, for reasons found
  here and written as strict xfails. Each importer is reproduced bit for bit by an emulation
  of its own algorithm in pymaster.py (LibcosimAlgorithm; FmpySspAlgorithm, against fmpy.ssp
  with String support added), which shows that this is all they do differently:
  * libcosim initialises by Jacobi iterations in Initialization Mode (one per FMU) and then
    exits all instances; our master does the same with `init_iterations = 4` (its default,
    the sequential init_order, trims the airframe before the other FMUs' initial outputs exist,
    which changes the initial trim elevator by 1.1e-5 rad on city-pair).
  * fmpy.ssp makes no initial exchange: the instances initialise with the start values of
    their inputs (FlightControl: the city-pair gate) and the first step runs with every
    connected input at 0.
  * fmpy.ssp cannot set String parameters: "Unsupported type: String" for fcs.mission = "rto"
    (the SSD leaves out Strings at the FMU's start value, so the other two run as they are).
- Three importer limits are met on our side, each with a test here: libcosim drops FMI 2.0
  Enumeration variables, so the FMUs declare their enumerations as Integer; fmpy.ssp wires an
  unconnected input connector to the source of the connector before it (a stale loop variable
  in get_connections), so the SSD lists connected inputs only; and the String parameters
  above.
- Their time grids differ from ours by an ulp here and there (libcosim: integer nanoseconds;
  fmpy: t += h); how much that alone changes is measured by pymaster on those grids and is the
  tolerance the agreement tests apply (libcosim; fmpy.ssp's are xfailed): GRID_TOL.
"""
import csv
import hashlib
import json
import math
import pathlib
import shutil
import subprocess
import tempfile
import time
import types
import zipfile

import numpy as np
import pytest

from conftest import FMU_DIR, ROOT
import pymaster

SCENARIO = "twomass-crosscheck"
STOP, STEP = 10.0, 0.01


@pytest.fixture(scope="module")
def ours():
    out = pathlib.Path(tempfile.mkdtemp(prefix="xcheck-"))
    subprocess.run(["cargo", "xtask", "run", SCENARIO, "--no-package", "--out", str(out)], cwd=ROOT, check=True)
    with open(out / f"{SCENARIO}.csv") as f:
        rows = list(csv.DictReader(f))
    summary = json.loads((out / f"{SCENARIO}.summary.json").read_text())
    return out, rows, summary


def parameter_set(ssd):
    """fmpy's simulate_ssp applies parameters only from an explicit parameter set; build it
    from the SSD's inline ParameterBindings (names prefixed with the component path)."""
    params = []
    for comp in ssd.system.elements:
        for b in comp.parameterBindings:
            for pset in b.parameterValues:
                for p in pset.parameters:
                    params.append(types.SimpleNamespace(name=f"{comp.name}.{p.name}", value=p.value))
    return types.SimpleNamespace(parameters=params)


def test_master_matches_analytic_solution(ours):
    _, rows, summary = ours
    assert summary["status"] == "completed"
    assert summary["macro_steps"] == round(STOP / STEP)
    # Jacobi with zero-order hold is first order: at h = 0.01 the error stays below 3e-2 m.
    assert summary["metrics"]["max_error_vs_analytic_m"] < 3e-2


def test_fmpy_ssp_agrees(ours):
    from fmpy.ssp.ssd import read_ssd
    from fmpy.ssp.simulation import simulate_ssp

    out, rows, _ = ours
    ssp = str(out / f"{SCENARIO}.ssp")
    ssd = read_ssd(ssp)
    r = simulate_ssp(ssp, stop_time=STOP, step_size=STEP, parameter_set=parameter_set(ssd))
    # fmpy stamps each row with the time at the start of the step; our row k is at t = k h.
    ours_by_t = {round(float(row["time"]) / STEP): row for row in rows}
    n = 0
    for rec in r:
        k = round(rec["time"] / STEP) + 1
        if k not in ours_by_t:
            continue
        for col in ["mass.x", "spring.x", "spring.F"]:
            a, b = float(ours_by_t[k][col]), float(rec[col])
            assert abs(a - b) <= 1e-9 * max(1.0, abs(a)), (k, col, a, b)
        n += 1
    assert n >= 990


def test_libcosimpy_agrees(ours):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver

    out, rows, _ = ours
    ex = CosimExecution.from_ssp_file(ssp_path=str(out / f"{SCENARIO}.ssp"), step_size=int(STEP * 1e9))
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    ex.simulate_until(target_time=int(STOP * 1e9))
    infos = ex.slave_infos()
    idx = {s.name.decode(): s.index for s in infos}
    final = rows[-1]
    for inst, var in [("mass", "x"), ("spring", "x"), ("spring", "F")]:
        vrs = {v.name.decode(): v.reference for v in ex.slave_variables(idx[inst])}
        got = obs.last_real_values(idx[inst], [vrs[var]])[0]
        want = float(final[f"{inst}.{var}"])
        assert abs(got - want) <= 1e-9 * max(1.0, abs(want)), (inst, var, got, want)


# ---- the four-FMU aircraft ----------------------------------------------------------------------

AIRCRAFT = ["cruise-turn", "rto", "city-pair"]
# The use-case scenario each xcheck scenario is cut from.
ORIGINAL = {"cruise-turn": "cruise-turn", "rto": "rto", "city-pair": "city-pair-short"}
PRODUCT_FMUS = ["Airframe", "FlightControl", "Actuators", "LandingGear"]
XSTEP = 0.01

# What the time grid of libcosim (t = integer ns / 1e9) or of fmpy.ssp (t += h, h fixed) alone
# changes in our Jacobi run (test_time_grid_alone): max over columns of max|difference| /
# max|value| (the column's peak). Measured on the FMUs of 2026-12-16 (they change with the
# models): cruise-turn 3e-12 .. 3e-10; city-pair 1.5e-7 .. 2.3e-6, the upper end in the EMA
# torques and currents of the right aileron before city-pair-short switched its EMAs off
# (peaks of 0.03 N m and 0.05 A), now in fcs.cmd.aileron.left; rto 3e-4 (libcosim's grid) and 3e-3
# (fmpy's), where the stick/slip friction and anti-skid cycling of the gear amplify ulp changes
# of t and h (2026-12-17, gear sub-step 2 ms: rto 7.8e-3 "ns" and 4.3e-3 "accumulate", both in the
# nose strut rate; the track of the stopped aircraft, 0.18 on fmpy's grid, is left out, see
# UNDEFINED_BELOW). The amplification depends erratically on the gear sub-step: measured with
# xcheck-rto's filter actuator, 2.5 ms gave 2.6e-2, 5 ms 1.0 (an event near the stop moved by one
# step on fmpy's grid), and the data file's 4 ms 6e-11 (both grids; cruise-turn 3e-10,
# city-pair 2e-7). 2026-12-17 night (after the physics review): "ns" / "accumulate" cruise-turn
# 2.3e-10 / 1.7e-10, city-pair 6.3e-9 / 5.1e-9, rto 2.2e-6 / 2.2e-6; libcosimpy's error against
# our run is its grid's to the digit on all three.
# The tolerances leave a margin of 4 (rto) to 400 for model changes. They are what an importer with
# our initialization and Jacobi coupling would have to meet (test_*_agrees_with_master).
GRID_TOL = {"cruise-turn": 1e-8, "city-pair": 1e-4, "rto": 3e-2}


def _digests(paths):
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in paths}


class MasterRun:
    """One `cargo xtask run`: the CSV, the summary, and the FMUs it ran (from its SSP)."""

    def __init__(self, scenario, name, out):
        self.scenario, self.name, self.out = scenario, name, out
        self.summary = json.loads((out / f"{name}.summary.json").read_text())
        self.ssp = out / f"{name}.ssp"
        with open(out / f"{name}.csv") as f:
            header = f.readline().strip().split(",")
        assert header[0] == "time"
        self.columns = header[1:]
        data = np.loadtxt(out / f"{name}.csv", delimiter=",", skiprows=1, ndmin=2)
        self.times, self.data = data[:, 0], data[:, 1:]
        self.fmu_dir = out / "ssp" / "resources"
        with zipfile.ZipFile(self.ssp) as z:
            z.extractall(out / "ssp")

    def column(self, name):
        return self.data[:, self.columns.index(name)]


_RUNS = {}


@pytest.fixture(scope="module", autouse=True)
def _remove_runs():
    yield
    for run in _RUNS.values():
        shutil.rmtree(run.out, ignore_errors=True)
    _RUNS.clear()


def run_master(scenario, name):
    """Runs `cargo xtask run <scenario> --no-package` once per session. Retries when a product
    FMU is missing, or was rebuilt between the start of the run and the SSP export (the SSP's
    FMUs must be the ones the run used)."""
    key = str(scenario)
    if key in _RUNS:
        return _RUNS[key]
    fmus = [FMU_DIR / f"{n}.fmu" for n in PRODUCT_FMUS]
    for attempt in range(5):
        try:
            before = _digests(fmus)
        except FileNotFoundError:
            time.sleep(5)
            continue
        out = pathlib.Path(tempfile.mkdtemp(prefix="xcheck-"))
        p = subprocess.run(["cargo", "xtask", "run", str(scenario), "--no-package", "--out", str(out)],
                           cwd=ROOT, capture_output=True, text=True)
        if p.returncode != 0:
            text = p.stdout + p.stderr
            # an FMU missing or half written while it is being rebuilt
            if attempt < 4 and any(m in text for m in ("invalid FMU", "No such file", "not found")):
                shutil.rmtree(out, ignore_errors=True)
                time.sleep(5)
                continue
            raise AssertionError(f"cargo xtask run {scenario} failed:\n{text}")
        run = MasterRun(scenario, name, out)
        if _digests([run.fmu_dir / f.name for f in fmus]) == before:
            _RUNS[key] = run
            return run
        shutil.rmtree(out, ignore_errors=True)
    raise AssertionError(f"{scenario}: the FMUs in target/fmu kept changing during the run")


def jacobi_variant(name, tag="jacobi", edit=None):
    """scenarios/<name>.toml with `coupling = "jacobi"` and libcosim's initialization (one pass
    of the exchange in Initialization Mode per FMU: `init_iterations = 4`), written under the
    target directory (inside the workspace, so that the FMU paths resolve as for the original)
    as <name>-<tag>.toml; `edit` = (old, new) replaces one more line's text."""
    src = ROOT / "scenarios" / f"{name}.toml"
    text = src.read_text()
    inc = 'include = ["aircraft-system.toml"]'
    assert inc in text and f'name = "{name}"' in text
    text = text.replace(f'name = "{name}"', f'name = "{name}-{tag}"').replace(
        inc, f'include = ["{(ROOT / "scenarios" / "aircraft-system.toml").as_posix()}"]\n'
             'coupling = "jacobi"\ninit_iterations = 4')
    if edit is not None:
        assert text.count(edit[0]) == 1, edit
        text = text.replace(*edit)
    d = FMU_DIR.parent / "xcheck-scenarios"
    d.mkdir(parents=True, exist_ok=True)
    path = d / f"{name}-{tag}.toml"
    path.write_text("# Generated by tests/python/test_importers.py from scenarios/"
                    f"{name}.toml: the same with Jacobi coupling and iterated initialization.\n" + text)
    return path


def ours_gs(s):
    return run_master(f"xcheck-{s}", f"xcheck-{s}")


def ours_jacobi(s):
    return run_master(jacobi_variant(f"xcheck-{s}"), f"xcheck-{s}-jacobi")


def assert_bit_exact(ours, columns, times, rows, what):
    assert columns == ours.columns, what
    b = np.asarray(rows, dtype=float)
    assert b.shape == ours.data.shape, (what, b.shape, ours.data.shape)
    assert np.array_equal(np.asarray(times), ours.times), what
    if not np.array_equal(b, ours.data):
        diff = b != ours.data
        k, j = np.argwhere(diff)[0]
        rel = np.abs(b - ours.data) / np.maximum(1.0, np.abs(ours.data))
        raise AssertionError(
            f"{what}: {diff.sum()} values differ; first at t = {ours.times[k]}, {columns[j]}: "
            f"ours {ours.data[k, j]!r}, other {b[k, j]!r}; max relative difference {rel.max():.3g}")


# Angles of a velocity vector are undefined where it vanishes: the track below 0.1 m/s of
# ground speed, α and β below 1 m/s of airspeed (a stopped aircraft's track is atan2 of two
# velocities of 1e-7 m/s, which a ulp of t or h turns by a radian). scaled_error leaves those
# rows of those columns out.
UNDEFINED_BELOW = {
    "airframe.nav.track": ("airframe.nav.gs", 0.1),
    "airframe.air.alpha": ("airframe.air.tas", 1.0),
    "airframe.air.beta": ("airframe.air.tas", 1.0),
}


def scaled_error(ours, columns, rows, first_row=0):
    """max over the common columns of max|difference| / max|ours| (the column's peak), for
    rows[i] against our row first_row + i, without the rows where a column is undefined
    (UNDEFINED_BELOW); returns (error, column)."""
    b = np.asarray(rows, dtype=float)
    idx = [(ours.columns.index(c), i) for i, c in enumerate(columns) if c in ours.columns]
    n = min(len(b), len(ours.data) - first_row)
    a = ours.data[first_row:first_row + n, [j for j, _ in idx]]
    b = b[:n, [i for _, i in idx]]
    diff = np.abs(a - b)
    size = np.abs(a)
    for k, (j, _) in enumerate(idx):
        ref = UNDEFINED_BELOW.get(ours.columns[j])
        if ref and ref[0] in ours.columns:
            speed = ours.data[first_row:first_row + n, ours.columns.index(ref[0])]
            undefined = np.abs(speed) < ref[1]
            # left out of the difference and of the peak it is scaled by
            diff[undefined, k] = 0.0
            size[undefined, k] = 0.0
    peak = size.max(axis=0)
    err = diff.max(axis=0) / np.where(peak > 0, peak, 1.0)
    j = int(np.argmax(err))
    return float(err[j]), ours.columns[idx[j][0]]


@pytest.mark.parametrize("s", AIRCRAFT)
def test_xcheck_scenario_is_the_use_case(s):
    """Each xcheck scenario is its use case cut short: the same system, parameters, step (10 ms;
    the rto use case itself steps 20 ms) and stop condition (so the parameters cannot drift
    apart), every output recorded."""
    x = pymaster.Scenario(ROOT / "scenarios" / f"xcheck-{s}.toml")
    o = pymaster.Scenario(ROOT / "scenarios" / f"{ORIGINAL[s]}.toml")
    assert x.names == o.names and x.connections == o.connections
    assert (x.order, x.init_order, x.coupling) == (o.order, o.init_order, o.coupling)
    for n in x.names:
        assert x.fmus[n]["parameters"] == o.fmus[n]["parameters"], n
        assert x.fmus[n]["path"][1] == o.fmus[n]["path"][1]
    # The rto use case steps 20 ms (test_use_cases.py shows it equal to 10 ms); its cross-check
    # runs at the system's 10 ms like the others.
    assert o.step_size == (2 * XSTEP if s == "rto" else XSTEP)
    assert (x.stop, x.start_time) == (o.stop, o.start_time) and x.step_size == XSTEP
    assert x.stop_time <= o.stop_time
    assert x.output_variables == [] and x.output_interval is None


@pytest.mark.parametrize("scenario", [f"xcheck-{s}" for s in AIRCRAFT] + list(ORIGINAL.values()))
def test_pymaster_gauss_seidel_is_bit_exact(scenario):
    """pymaster.py repeats our master's Gauss-Seidel algorithm (init_order initialization, set /
    doStep / get in stepping order, stop condition, output interval): every CSV value equal."""
    ours = run_master(scenario, scenario)
    r = pymaster.run_scenario(ROOT / "scenarios" / f"{scenario}.toml", fmu_dir=ours.fmu_dir)
    assert r.status == ours.summary["status"] and r.macro_steps == ours.summary["macro_steps"]
    assert_bit_exact(ours, r.columns, r.times, r.rows, f"pymaster vs master, {scenario}")


@pytest.mark.parametrize("s", AIRCRAFT)
def test_pymaster_jacobi_is_bit_exact(s):
    """The same in our master's Jacobi mode, the one compared with libcosim and fmpy.ssp."""
    ours = ours_jacobi(s)
    assert ours.summary["coupling"] == "jacobi"
    r = pymaster.run_scenario(ours.scenario, fmu_dir=ours.fmu_dir)
    assert r.status == ours.summary["status"] and r.macro_steps == ours.summary["macro_steps"]
    assert_bit_exact(ours, r.columns, r.times, r.rows, f"pymaster vs master, {s}, Jacobi")


@pytest.mark.parametrize("grid", ["ns", "accumulate"])
@pytest.mark.parametrize("s", AIRCRAFT)
def test_time_grid_alone(s, grid):
    """Our Jacobi algorithm on libcosim's time grid ("ns") or fmpy.ssp's ("accumulate"): the
    difference that grid alone makes is within GRID_TOL."""
    ours = ours_jacobi(s)
    r = pymaster.run_scenario(ours.scenario, fmu_dir=ours.fmu_dir, time_grid=grid)
    assert abs(len(r.rows) - len(ours.data)) <= 1
    err, col = scaled_error(ours, r.columns, r.rows)
    print(f"{s}, {grid} grid: scaled error {err:.3g} ({col})")
    assert err <= GRID_TOL[s], (err, col)


# ---- libcosimpy --------------------------------------------------------------------------------

def run_libcosim(ssp, columns, n_steps):
    """libcosimpy in a child process (pymaster.run_libcosim_isolated): (rows, failed step or
    None, stderr if the process died)."""
    return pymaster.run_libcosim_isolated(ssp, columns, n_steps, XSTEP)


@pytest.mark.parametrize("s", AIRCRAFT)
def test_libcosimpy_follows_its_own_algorithm(s):
    """libcosimpy runs our SSP exactly as pymaster.LibcosimAlgorithm says (initialization
    iterations in Initialization Mode, Jacobi on the nanosecond grid): bit for bit, and it
    fails at the same step where the emulation fails (none does)."""
    ours = ours_gs(s)
    emu = pymaster.LibcosimAlgorithm(ours.ssp, XSTEP, ours.summary["end_time_s"])
    try:
        e = emu.run()
    finally:
        emu.close()
    rows, failed, died = run_libcosim(ours.ssp, e.columns, emu.n_steps)
    if e.failed_step == -1:
        # the emulation failed in initialization: libcosim fails before its first step, by
        # returning an error or by aborting the process (an exception in a worker thread)
        assert len(rows) == 0 and failed in (0, -1), (failed, died)
        if died is not None:
            assert "fmi2ExitInitializationMode" in died, died
    else:
        assert died is None, died
        assert failed == e.failed_step, (failed, e.failed_step)
        assert len(rows) == len(e.rows)
        if not np.array_equal(np.asarray(rows), np.asarray(e.rows)):
            d = np.abs(np.asarray(rows) - np.asarray(e.rows))
            raise AssertionError(f"libcosimpy vs its emulation: {int((d > 0).sum())} values differ, max {d.max():.3g}")
    assert e.failed_step is None, f"{s}: the emulation of libcosim fails at step {e.failed_step}"


def test_no_enumeration_variables():
    """libcosim 0.0.6 drops FMI 2.0 Enumeration variables ("Enumeration variable type not
    supported"), so parameters such as airframe.init.mode or fcs.mode could not be set there:
    the product FMUs declare their enumerations as Integer (build-fmu's
    ENUMERATIONS_AS_INTEGER), with the items in the description."""
    from fmpy import read_model_description
    for name in PRODUCT_FMUS:
        md = read_model_description(str(FMU_DIR / f"{name}.fmu"), validate=False)
        enums = [v.name for v in md.modelVariables if v.type == "Enumeration"]
        assert enums == [], (name, enums)
    md = read_model_description(str(FMU_DIR / "FlightControl.fmu"), validate=False)
    mode = next(v for v in md.modelVariables if v.name == "mode")
    assert mode.type == "Integer" and "3 = CourseChange" in mode.description, mode.description
    assert (int(mode.min), int(mode.max)) == (1, 3)


@pytest.mark.parametrize("s", AIRCRAFT)
def test_libcosimpy_agrees_with_master(s):
    """libcosim couples by Jacobi and iterates the initial exchange in Initialization Mode, so it
    is compared with our Jacobi run with `init_iterations = 4`, within the time-grid tolerance
    GRID_TOL."""
    ours = ours_jacobi(s)
    columns = list(ours.columns)
    n = len(ours.data) - 1
    rows, failed, died = run_libcosim(ours.ssp, columns, n)
    assert failed is None, f"libcosim failed at step {failed} (-1: in initialization) {died or ''}"
    err, col = scaled_error(ours, columns, rows, first_row=1)
    print(f"{s}, libcosimpy: scaled error {err:.3g} ({col})")
    assert err <= GRID_TOL[s], f"scaled error {err:.3g} ({col})"


# The other two use cases, whole, beyond the three scenarios issue 7 names: (scenario, variant
# tag, edit, stated tolerance). The tolerance is 10 to 100 times the measured scaled error, which
# is (2026-12-17 night) exactly what libcosim's nanosecond time grid alone does to our run
# (pymaster with time_grid="ns"): autoland 9.2e-7 (fcs.steer.cmd), force fight with EMA 2 running
# away upwards 6.9e-11 (actuators.ema1.torque).
WHOLE_USE_CASES = [
    ("autoland", "jacobi", None, 1e-5),
    ("force-fight", "runaway-up-jacobi", ('"ff.case" = 0 ', '"ff.case" = 5 '), 1e-8),
]


@pytest.mark.parametrize("s, tag, edit, tol", WHOLE_USE_CASES, ids=[f"{s}-{t}" for s, t, _, _ in WHOLE_USE_CASES])
def test_libcosimpy_flies_the_other_use_cases_whole(s, tag, edit, tol):
    """libcosimpy runs the SSP of the whole autoland (approach to the stop) and of a force-fight
    case (EMA 2 running away on the flexible aileron) and agrees with our master, Jacobi with
    libcosim's initialization, on every recorded column: our rows come every output interval,
    libcosim's every step."""
    ours = run_master(jacobi_variant(s, tag, edit), f"{s}-{tag}")
    n = round(ours.summary["end_time_s"] / XSTEP)
    rows, failed, died = run_libcosim(ours.ssp, ours.columns, n)
    assert failed is None and died is None, (failed, died)
    every = round((ours.times[1] - ours.times[0]) / XSTEP)
    rows = np.asarray(rows)[every - 1::every]
    # ours has one more row when the run stops between two output points (the stop's own row)
    assert len(ours.data) - 1 - len(rows) in (0, 1), (len(rows), len(ours.data))
    err, col = scaled_error(ours, ours.columns, rows, first_row=1)
    print(f"{s} ({tag}), libcosimpy: scaled error {err:.3g} ({col})")
    assert err <= tol, f"scaled error {err:.3g} ({col})"


# ---- fmpy.ssp ----------------------------------------------------------------------------------

def typed_parameter_set(ssd):
    """The SSD's inline parameters as a parameter set for simulate_ssp, with Python values:
    fmpy's set_value compares a Boolean with `value != 0.0`, so the SSD's text "false" would
    set true."""
    conv = {"Real": float, "Integer": int, "Boolean": lambda v: v in ("true", "1"), "String": str}
    params = []
    for comp in ssd.system.elements:
        for b in comp.parameterBindings:
            for pset in b.parameterValues:
                for p in pset.parameters:
                    params.append(types.SimpleNamespace(name=f"{comp.name}.{p.name}", value=conv[p.type](p.value)))
    return types.SimpleNamespace(parameters=params)


@pytest.fixture
def fmpy_with_strings(monkeypatch):
    """fmpy.ssp with String support added to its set_value (fmpy 0.3.32 raises
    "Unsupported type: String"), nothing else changed."""
    import fmpy.ssp.simulation as sim
    orig = sim.set_value

    def set_value(component, name, value):
        v = component.variables[name]
        if v.type == "String":
            component.fmu.setString([v.valueReference], [str(value)])
        else:
            orig(component, name, value)

    monkeypatch.setattr(sim, "set_value", set_value)
    return sim


def run_fmpy(sim, ssp, stop_time):
    from fmpy.ssp.ssd import read_ssd
    pymaster.fmpy_callbacks()  # fmpy's log proxy away from a freed conftest.Logged logger
    return sim.simulate_ssp(str(ssp), stop_time=stop_time, step_size=XSTEP,
                            parameter_set=typed_parameter_set(read_ssd(str(ssp))))


class UnsupportedString(Exception):
    pass


@pytest.mark.parametrize("s", [
    "cruise-turn",
    pytest.param("rto", marks=pytest.mark.xfail(
        strict=True, raises=UnsupportedString,
        reason='fmpy 0.3.32 fmpy.ssp.simulation.set_value knows Real, Integer, Enumeration and '
               'Boolean only: the String parameter fcs.mission = "rto" raises "Unsupported type: '
               'String" when the FMUs are instantiated')),
    "city-pair",
])
def test_fmpy_ssp_runs_the_aircraft(s):
    """fmpy.ssp as it is instantiates our SSP: its String parameters at the FMUs' start values
    (airframe.aircraft = "a320", fcs.mission = "city-pair") are not in the SSD."""
    import fmpy.ssp.simulation as sim
    ssp = ours_gs(s).ssp
    try:
        run_fmpy(sim, ssp, XSTEP)
    except Exception as e:
        if "Unsupported type: String" in str(e):
            raise UnsupportedString(str(e)) from e
        raise


def test_fmpy_ssp_connects_only_the_ssd_connections():
    """fmpy 0.3.32 fmpy.ssp.ssd.get_connections wires an input connector without a connection to
    the source of the connector before it (start_p is left over): with the unconnected inputs
    listed, airframe.gear.position <- fcs.eng[2].reverse and airframe.wind.{n,e,d} <-
    gear.gear.moment.n. Our SSD lists connected inputs only, so fmpy connects what it says."""
    from fmpy.ssp.simulation import add_path
    from fmpy.ssp.ssd import get_connections, read_ssd

    ours = ours_gs("city-pair")
    ssd = read_ssd(str(ours.ssp))
    add_path(ssd.system)
    got = {(a.path, b.path) for a, b in get_connections(ssd.system)}
    want = {(f"{c.startElement}.{c.startConnector}", f"{c.endElement}.{c.endConnector}")
            for c in ssd.system.connections}
    # what the emulation predicts fmpy does (checked outside the xfail: a mismatch is an error)
    ssp = pymaster.Ssp(ours.ssp)
    try:
        predicted = {(f"{a}.{b}", f"{c}.{d}") for (a, b), (c, d) in pymaster.FmpySspAlgorithm.fmpy_connections(ssp)}
    finally:
        ssp.close()
    if got != predicted:
        raise RuntimeError(f"fmpy's connections are not what FmpySspAlgorithm predicts: {sorted(got ^ predicted)}")
    assert got == want, sorted(got - want)


@pytest.mark.parametrize("s", AIRCRAFT)
def test_fmpy_ssp_follows_its_own_algorithm(s, fmpy_with_strings):
    """fmpy.ssp (with String parameters) runs our SSP exactly as pymaster.FmpySspAlgorithm says
    (parameters before initialization, no initial exchange, every input set each step, Jacobi,
    t += h, the connections as get_connections resolves them): bit for bit; in rto both fail
    at the same step."""
    ours = ours_gs(s)
    emu = pymaster.FmpySspAlgorithm(ours.ssp, XSTEP, ours.summary["end_time_s"])
    try:
        e = emu.run()
    finally:
        emu.close()
    stop = ours.summary["end_time_s"]
    if e.failed_step is not None:
        # fmpy fails at the same step (-1: in initialization) and agrees up to it
        from fmpy.fmi1 import FMICallException
        with pytest.raises(FMICallException):
            run_fmpy(fmpy_with_strings, ours.ssp, (max(e.failed_step, 0) + 0.5) * XSTEP)
        if e.failed_step <= 0:
            return
        stop = (e.failed_step - 0.5) * XSTEP
    r = run_fmpy(fmpy_with_strings, ours.ssp, stop)
    assert np.array_equal(r["time"], np.asarray(e.times))
    got = np.column_stack([r[c].astype(float) for c in e.columns])
    assert np.array_equal(got, np.asarray(e.rows, dtype=float).reshape(got.shape))
    assert e.failed_step is None, f"{s}: the emulation of fmpy.ssp fails at step {e.failed_step}"


FMPY_XFAIL = ("fmpy.ssp makes no initial exchange: FlightControl, LandingGear and Actuators "
              "initialise with the start values of their inputs (FlightControl: at the city-pair "
              "gate) and the first step runs with every input at 0")


@pytest.mark.parametrize("s", [
    pytest.param("cruise-turn", marks=pytest.mark.xfail(strict=True, raises=AssertionError, reason=FMPY_XFAIL)),
    pytest.param("rto", marks=pytest.mark.xfail(strict=True, raises=AssertionError, reason=FMPY_XFAIL)),
    pytest.param("city-pair", marks=pytest.mark.xfail(strict=True, raises=AssertionError, reason=FMPY_XFAIL)),
])
def test_fmpy_ssp_agrees_with_master(s, fmpy_with_strings):
    """fmpy.ssp couples by Jacobi, so it is compared with our Jacobi run, within GRID_TOL.
    fmpy stamps a row with the time at the start of its step: its row k is our row k + 1."""
    ours = ours_jacobi(s)
    r = run_fmpy(fmpy_with_strings, ours.ssp, ours.summary["end_time_s"])
    columns = [c for c in r.dtype.names[1:] if c in ours.columns]
    err, col = scaled_error(ours, columns, np.column_stack([r[c].astype(float) for c in columns]), first_row=1)
    assert err <= GRID_TOL[s], f"scaled error {err:.3g} ({col})"
