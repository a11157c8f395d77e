"""Every importer agrees: the same two-mass oscillator system (two FMUs, Jacobi coupling,
fixed step) run by our master (`cargo xtask run`), by fmpy.ssp from the SSP our master
exported, and by libcosimpy from the same SSP."""
import csv
import json
import math
import pathlib
import subprocess
import tempfile
import types

import numpy as np
import pytest

from conftest import ROOT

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
