//! The `Actuators` FMU: [`build_fmu::CoSimModel`] glue between the variable
//! table ([`crate::variables`]) and the physics ([`crate::ActuatorSystem`]).
//!
//! `instantiate` loads `<resources>/aircraft/a320/actuators.toml` (a malformed
//! file refuses instantiation with a message naming file, line and field);
//! `exit_initialization` applies the `ff.*` parameters, builds and trims the
//! system at the initial inputs; `do_step` copies the inputs, steps the physics
//! (internal sub-steps, no allocation) and writes the outputs.
#![forbid(unsafe_code)]

use crate::config::ActuatorConfig;
use crate::force_fight::ForceFightCase;
use crate::system::{ActuatorSystem, Inputs, N_SURFACES, Surface};
use crate::variables::{VARIABLES, vr};
use build_fmu::{
    CoSimModel, DefaultExperiment, FmuError, InstantiateContext, Log, ModelInfo, StepOk, Values,
    VarSpec,
};
use snapshot::{Reader, Snapshot, SnapshotError};
use std::path::Path;
use std::sync::Arc;

/// Data file below the FMU's `resources/` folder.
pub const RESOURCE_FILE: &str = "aircraft/a320/actuators.toml";

/// Value references of the surface commands in [`crate::Surface`] order.
const CMD_VR: [u32; N_SURFACES] = [
    vr::CMD_ELEVATOR,
    vr::CMD_STABILIZER,
    vr::CMD_AILERON_LEFT,
    vr::CMD_AILERON_RIGHT,
    vr::CMD_RUDDER,
    vr::CMD_SPOILER,
    vr::CMD_FLAP,
];

/// Value references of the surface outputs in [`crate::Surface`] order.
const SURF_VR: [u32; N_SURFACES] = [
    vr::SURF_ELEVATOR,
    vr::SURF_STABILIZER,
    vr::SURF_AILERON_LEFT,
    vr::SURF_AILERON_RIGHT,
    vr::SURF_RUDDER,
    vr::SURF_SPOILER,
    vr::SURF_FLAP,
];

/// The `Actuators` FMU model.
#[derive(Debug, Clone)]
pub struct Actuators {
    /// Configuration from the data file (read-only, shared between clones).
    cfg: Arc<ActuatorConfig>,
    /// The physics.
    sys: ActuatorSystem,
    /// Inputs of the current step (scratch, rebuilt every step).
    inputs: Inputs,
}

impl Snapshot for Actuators {
    fn save(&self, out: &mut Vec<u8>) {
        self.sys.save(out);
    }
    fn load(&mut self, input: &mut Reader<'_>) -> Result<(), SnapshotError> {
        self.sys.load(input)
    }
}

impl Actuators {
    /// Build from a configuration (the FMU path uses the resources folder).
    pub fn from_config(cfg: ActuatorConfig) -> Self {
        let sys = ActuatorSystem::new(&cfg);
        Self {
            cfg: Arc::new(cfg),
            sys,
            inputs: Inputs::default(),
        }
    }

    /// The physics (for tests and diagnostics).
    pub fn system(&self) -> &ActuatorSystem {
        &self.sys
    }

    fn read_inputs(&mut self, v: &Values) {
        for (c, r) in self.inputs.cmd.iter_mut().zip(CMD_VR) {
            *c = v.real[r as usize];
        }
        self.inputs.qbar = v.real[vr::QBAR as usize];
        self.inputs.mach = v.real[vr::MACH as usize];
    }

    /// The configuration of the parameters in `v`: the data file's with the force-fight
    /// parameters and the right-aileron model switch applied.
    fn config(&self, v: &Values, mut log: Option<&mut Log>) -> Result<ActuatorConfig, FmuError> {
        let mut cfg = (*self.cfg).clone();
        let ff = &mut cfg.force_fight;
        ff.case = ForceFightCase::from_index(i64::from(v.int[vr::FF_CASE as usize]))
            .map_err(|e| FmuError::Error(format!("ff.case: {e}")))?;
        ff.start_time = v.real[vr::FF_START_TIME as usize];
        ff.gain = v.real[vr::FF_GAIN as usize];
        ff.delay = v.real[vr::FF_DELAY as usize];
        ff.offset = v.real[vr::FF_OFFSET as usize];
        ff.runaway_rate = v.real[vr::FF_RUNAWAY_RATE as usize];
        if !v.boolean[vr::DUAL_EMA as usize] {
            if ff.case != ForceFightCase::None {
                return Err(FmuError::Error(format!(
                    "ff.case = {} needs the dual-EMA right aileron (aileron_right.dual_ema = true)",
                    v.int[vr::FF_CASE as usize]
                )));
            }
            let left = Surface::ALL
                .iter()
                .position(|s| *s == Surface::AileronLeft)
                .expect("left aileron");
            let right = Surface::ALL
                .iter()
                .position(|s| *s == Surface::AileronRight)
                .expect("right aileron");
            cfg.surfaces[right] = cfg.surfaces[left];
            if let Some(log) = log.as_deref_mut() {
                log.event(
                    "right aileron: the left aileron's filter actuator (aileron_right.dual_ema = false)"
                        .to_string(),
                );
            }
        }
        let ff = &mut cfg.force_fight;
        if let (true, Some(log)) = (ff.case != ForceFightCase::None, log) {
            log.event(format!(
                "EMA 2 force-fight case {:?} from t = {} s",
                ff.case, ff.start_time
            ));
        }
        Ok(cfg)
    }

    fn write_outputs(&self, v: &mut Values) {
        let o = self.sys.outputs();
        for (r, s) in SURF_VR.iter().zip(o.surface) {
            v.real[*r as usize] = s;
        }
        let ema = [
            [
                vr::EMA1_FORCE,
                vr::EMA1_TORQUE,
                vr::EMA1_HINGE_TORQUE,
                vr::EMA1_CURRENT,
                vr::EMA1_VOLTAGE,
                vr::EMA1_POSITION,
                vr::EMA1_SPEED,
            ],
            [
                vr::EMA2_FORCE,
                vr::EMA2_TORQUE,
                vr::EMA2_HINGE_TORQUE,
                vr::EMA2_CURRENT,
                vr::EMA2_VOLTAGE,
                vr::EMA2_POSITION,
                vr::EMA2_SPEED,
            ],
        ];
        for (refs, e) in ema.iter().zip(o.ema) {
            let vals = [
                e.force,
                e.motor_torque,
                e.hinge_torque,
                e.current,
                e.voltage,
                e.position,
                e.speed,
            ];
            for (r, x) in refs.iter().zip(vals) {
                v.real[*r as usize] = x;
            }
        }
        v.real[vr::TWIST as usize] = o.aileron.twist_moment;
        v.real[vr::STATION1_DEFLECTION as usize] = o.aileron.station_deflection[0];
        v.real[vr::STATION2_DEFLECTION as usize] = o.aileron.station_deflection[1];
        v.real[vr::STATION1_RATE as usize] = o.aileron.station_rate[0];
        v.real[vr::STATION2_RATE as usize] = o.aileron.station_rate[1];
    }
}

impl CoSimModel for Actuators {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "Actuators",
        model_name: "Actuators",
        description: "Control-surface actuators of an A320-class aircraft: filter actuators and a dual-EMA flexible right aileron with force-fight and failure cases",
        version: env!("CARGO_PKG_VERSION"),
        author: "fmu-aircraft contributors",
        license: "MIT OR Apache-2.0",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 20.0,
            step_size: 0.01,
        },
        variable_step: true,
    };
    const VARIABLES: &'static [VarSpec] = VARIABLES;
    const RESOURCES: &'static [&'static str] = &["data/aircraft/a320/actuators.toml"];

    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String> {
        let dir = ctx
            .resources
            .as_deref()
            .ok_or_else(|| format!("Actuators needs its resources folder (for {RESOURCE_FILE})"))?;
        let cfg =
            ActuatorConfig::load(&Path::new(dir).join(RESOURCE_FILE)).map_err(|e| e.to_string())?;
        Ok(Self::from_config(cfg))
    }

    fn prepare_restore(&mut self, v: &Values) -> Result<(), String> {
        // Force-fight parameters, sub-step and the surfaces' models come from the
        // parameters; the snapshot carries the surfaces' states.
        let cfg = self.config(v, None).map_err(|e| e.to_string())?;
        self.sys = ActuatorSystem::new(&cfg);
        Ok(())
    }

    fn exit_initialization(
        &mut self,
        v: &mut Values,
        start_time: f64,
        log: &mut Log,
    ) -> Result<(), FmuError> {
        let cfg = self.config(v, Some(log))?;
        self.sys = ActuatorSystem::new(&cfg);
        self.read_inputs(v);
        self.sys.initialize(start_time, &self.inputs);
        self.write_outputs(v);
        Ok(())
    }

    fn max_step_size(&self) -> f64 {
        // Sub-steps of at most `numerics.max_substep`.
        f64::from(build_fmu::MAX_SUBSTEPS_PER_STEP) * self.sys.max_substep
    }

    fn do_step(
        &mut self,
        v: &mut Values,
        _t: f64,
        h: f64,
        _log: &mut Log,
    ) -> Result<StepOk, FmuError> {
        self.read_inputs(v);
        self.sys.step(&self.inputs, h);
        self.write_outputs(v);
        Ok(StepOk::Continue)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use build_fmu::harness::Harness;
    use std::path::PathBuf;

    fn resources() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data")
    }

    #[test]
    fn table_is_valid() {
        build_fmu::check_model::<Actuators>().unwrap();
    }

    #[test]
    fn model_description_is_generated() {
        build_fmu_pack::model_description::<Actuators>().unwrap();
    }

    #[test]
    fn offset_case_through_the_fmu_interface() {
        // Same scenario as the physics test: 5 mm offset at q̄ = 4 kPa, command 0;
        // steady twist −183.9 N·m from the static solve, EMA 1 countering.
        let mut h = Harness::<Actuators>::new(Some(resources())).unwrap();
        h.set_int("ff.case", 3).unwrap();
        h.set_real("air.qbar", 4000.0).unwrap();
        h.init(0.0, None).unwrap();
        for _ in 0..300 {
            h.step(0.01).unwrap();
        }
        let mt = h.real("aileron.twist_moment");
        assert!((mt + 183.9).abs() < 0.03 * 183.9, "{mt}");
        assert!(h.real("ema1.force") * h.real("ema2.force") < 0.0);
        assert!(h.real("aileron.station2.deflection") > h.real("aileron.station1.deflection"));
    }

    #[test]
    fn elevator_command_moves_the_elevator() {
        let mut h = Harness::<Actuators>::new(Some(resources())).unwrap();
        h.init(0.0, None).unwrap();
        h.set_real("cmd.elevator", 0.05).unwrap();
        for _ in 0..100 {
            h.step(0.01).unwrap();
        }
        // τ = 0.06 s: after 1 s the step is complete to e^{-16.7}.
        assert!((h.real("surface.elevator") - 0.05).abs() < 1e-6);
    }

    #[test]
    fn missing_resources_refuse_instantiation() {
        let Err(err) = Harness::<Actuators>::new(Some(PathBuf::from("/nonexistent"))) else {
            panic!("instantiation must fail");
        };
        assert!(err.contains("actuators.toml"), "{err}");
    }
}
