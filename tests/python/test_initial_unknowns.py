"""FMI 2.0 initial unknowns in Initialization Mode: every FMU's outputs read between
fmi2EnterInitializationMode and fmi2ExitInitializationMode are the values it reports right
after fmi2ExitInitializationMode (libcosim iterates initial values between FMUs in that mode).
The model's initialisation runs on a copy for the reads (crates/build-fmu/src/instance.rs,
`initial_unknowns`)."""
import pytest

from conftest import ALL_FMUS, Logged


@pytest.mark.parametrize("name", ALL_FMUS)
def test_outputs_in_initialization_mode_equal_those_after_it(name):
    x = Logged(name).instantiate()
    try:
        outs = [v for v in x.md.modelVariables if v.causality == "output" and v.type == "Real"]
        vrs = [v.valueReference for v in outs]
        x.fmu.setupExperiment(startTime=0.0)
        x.fmu.enterInitializationMode()
        during = x.fmu.getReal(vrs)
        x.fmu.exitInitializationMode()
        after = x.fmu.getReal(vrs)
        differ = [(v.name, a, b) for v, a, b in zip(outs, during, after) if a != b]
        assert not differ, differ[:5]
        # Not trivially the start values: something was computed.
        assert any(v.start is None or float(v.start) != a for v, a in zip(outs, after)) or not outs
        x.fmu.terminate()
    finally:
        x.close()
