"""FMI 2.0 initial unknowns in Initialization Mode: every FMU's outputs read between
fmi2EnterInitializationMode and fmi2ExitInitializationMode are the values it reports right
after fmi2ExitInitializationMode (libcosim iterates initial values between FMUs in that mode).
The model's initialisation runs on a copy for the reads (crates/build-fmu/src/instance.rs,
`initial_unknowns`)."""
import pytest

from conftest import ALL_FMUS, Logged, input_drive


@pytest.mark.parametrize("name", ALL_FMUS)
def test_outputs_in_initialization_mode_equal_those_after_it(name):
    x = Logged(name).instantiate()
    try:
        outs = [v for v in x.md.modelVariables if v.causality == "output" and v.type == "Real"]
        vrs = [v.valueReference for v in outs]
        x.fmu.setupExperiment(startTime=0.0)
        x.fmu.enterInitializationMode()
        # Inputs away from their start values, so outputs that follow them cannot be zero.
        in_vrs, values = input_drive(x)
        if in_vrs:
            x.fmu.setReal(in_vrs, values(0.5))
        during = x.fmu.getReal(vrs)
        x.fmu.exitInitializationMode()
        after = x.fmu.getReal(vrs)
        differ = [(v.name, a, b) for v, a, b in zip(outs, during, after) if a != b]
        assert not differ, differ[:5]
        # Something was computed: calculated outputs have no start value in the model
        # description, and the value store starts at zero. (Every one of these FMUs has an
        # output that is non-zero at the start: the airframe's trim, the gear's static load,
        # the actuators' and the gain's response to the driven inputs, the ball's height.)
        assert outs and any(a != 0.0 for a in during), list(zip([v.name for v in outs], during))[:5]
        x.fmu.terminate()
    finally:
        x.close()
