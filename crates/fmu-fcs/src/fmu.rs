//! The `FlightControl` FMU: [`build_fmu::CoSimModel`] around [`Fcs`].
//!
//! The FCS is discrete-time at `fcs.rate` (50 Hz). Its ticks are at
//! `t0 + k/rate`; tick 0 runs in `fmi2ExitInitializationMode` with the initial
//! inputs, and `fmi2DoStep(t, h)` runs every later tick in `[t, t + h)` with the
//! inputs held. The outputs are the commands of the last tick, so none of them
//! depends directly on the inputs of the same communication point.
#![forbid(unsafe_code)]

use crate::fcs::{Fcs, FcsMode, FcsParams, Sensors};
use crate::mission;
use crate::variables::{ENUMERATIONS, VARIABLES, vr};
use build_fmu::{
    CoSimModel, DefaultExperiment, EnumType, FmuError, InstantiateContext, Log, ModelInfo, StepOk,
    Values, VarSpec,
};
use snapshot::{Reader, Snapshot, SnapshotError};
use std::path::PathBuf;

/// Tolerance of the tick schedule, as a fraction of the FCS period (float drift of
/// the communication points).
const TICK_TOL: f64 = 1e-6;

/// The `FlightControl` model.
#[derive(Debug, Clone)]
pub struct FlightControl {
    /// The FMU's resources folder.
    resources: Option<PathBuf>,
    /// The FCS, built at the end of initialization (mission known then).
    fcs: Option<Fcs>,
    /// Start time (s).
    t0: f64,
    /// FCS period (s).
    dt: f64,
    /// Index of the next tick (tick k is at `t0 + k·dt`).
    next_tick: u64,
    /// Whether `fms.finished` was reported.
    finished: bool,
}

impl Snapshot for FlightControl {
    fn save(&self, out: &mut Vec<u8>) {
        self.t0.save(out);
        self.dt.save(out);
        self.next_tick.save(out);
        self.finished.save(out);
        self.fcs.is_some().save(out);
        if let Some(f) = &self.fcs {
            f.save(out);
        }
    }
    fn load(&mut self, input: &mut Reader<'_>) -> Result<(), SnapshotError> {
        self.t0.load(input)?;
        self.dt.load(input)?;
        if !(self.t0.is_finite() && self.dt.is_finite() && self.dt > 0.0) {
            return Err(SnapshotError::Invalid(
                "FlightControl: start time not finite or FCS period not positive",
            ));
        }
        self.next_tick.load(input)?;
        self.finished.load(input)?;
        let mut some = false;
        some.load(input)?;
        match (&mut self.fcs, some) {
            (Some(f), true) => f.load(input),
            (_, false) => {
                self.fcs = None;
                Ok(())
            }
            (None, true) => Err(SnapshotError::Invalid(
                "FMU state of an initialized FlightControl restored into an uninitialized one",
            )),
        }
    }
}

/// Sensor values from the inputs.
fn sensors(v: &Values) -> Sensors {
    let r = |i: u32| v.real[i as usize];
    Sensors {
        tas: r(vr::TAS),
        cas: r(vr::CAS),
        mach: r(vr::MACH),
        alpha: r(vr::ALPHA),
        beta: r(vr::BETA),
        h_pressure: r(vr::H_PRESSURE),
        p: r(vr::P),
        q: r(vr::Q),
        r: r(vr::R),
        ax: r(vr::AX),
        ay: r(vr::AY),
        az: r(vr::AZ),
        phi: r(vr::PHI),
        theta: r(vr::THETA),
        psi: r(vr::PSI),
        lat: r(vr::LAT),
        lon: r(vr::LON),
        h: r(vr::H),
        vn: r(vr::VN),
        ve: r(vr::VE),
        vd: r(vr::VD),
        gs: r(vr::GS),
        track: r(vr::TRACK),
        radio_alt: r(vr::RADIO_ALT),
        loc_dev: r(vr::LOC_DEV),
        gs_dev: r(vr::GS_DEV),
        ils_valid: v.boolean[vr::ILS_VALID as usize],
        wow: v.boolean[vr::WOW as usize],
        trim_elevator: r(vr::TRIM_ELEVATOR),
        trim_throttle: r(vr::TRIM_THROTTLE),
    }
}

/// Write the outputs of the last tick.
fn write_outputs(f: &Fcs, v: &mut Values) {
    let c = f.commands();
    let g = f.guidance();
    let out = &mut v.real;
    let mut set = |i: u32, x: f64| out[i as usize] = x;
    set(vr::ELEVATOR, c.elevator);
    set(vr::STABILIZER, c.stabilizer);
    set(vr::AILERON_LEFT, c.aileron_left);
    set(vr::AILERON_RIGHT, c.aileron_right);
    set(vr::RUDDER, c.rudder);
    set(vr::SPOILER, c.spoiler);
    set(vr::FLAP, c.flap);
    set(vr::THROTTLE1, c.throttle[0]);
    set(vr::THROTTLE2, c.throttle[1]);
    set(vr::REVERSE1, c.reverse[0]);
    set(vr::REVERSE2, c.reverse[1]);
    set(vr::BRAKE_LEFT, c.brake_left);
    set(vr::BRAKE_RIGHT, c.brake_right);
    set(vr::STEER, c.steer);
    set(vr::H_CMD, g.h_cmd);
    set(vr::GAMMA_CMD, g.gamma_cmd);
    set(vr::V_CMD, g.v_cmd);
    set(vr::CHI_CMD, g.chi_cmd);
    set(vr::BETA_CMD, g.beta_cmd);
    set(vr::THETA_CMD, g.theta_cmd);
    set(vr::PHI_CMD, g.phi_cmd);
    set(vr::T_REF, g.t_ref);
    set(vr::DIST_TO_GO, g.dist_to_threshold);
    set(vr::ALONG_TRACK, g.along_track);
    set(vr::CROSS_TRACK, g.cross_track);
    v.int[vr::STATE as usize] = f.state() as i32;
    v.boolean[vr::GEAR_DOWN as usize] = c.gear_down;
    v.boolean[vr::FINISHED as usize] = f.finished();
}

/// Whether a mission name is a plain file stem (no path separators, no `..`).
fn valid_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
        && !name.starts_with('.')
}

impl FlightControl {
    /// The FCS of the parameters in `v`: the mission file `missions/<mission>.toml` from
    /// the resources, the trajectory and the parameters (no initial state).
    fn build(&self, v: &Values) -> Result<Fcs, FmuError> {
        let name = v.string[vr::MISSION as usize].clone();
        if !valid_name(&name) {
            return Err(FmuError::Error(format!(
                "parameter `mission`: `{name}` is not a mission name (file missions/<name>.toml)"
            )));
        }
        let Some(res) = &self.resources else {
            return Err(FmuError::Error(
                "no resources folder given: cannot load missions/<name>.toml".into(),
            ));
        };
        let path = res.join("missions").join(format!("{name}.toml"));
        let m = mission::load(&path).map_err(|e| FmuError::Error(format!("mission: {e}")))?;
        Ok(Fcs::new(&m, Self::params(v)?))
    }

    fn params(v: &Values) -> Result<FcsParams, FmuError> {
        let r = |i: u32| v.real[i as usize];
        let mode = match v.int[vr::MODE as usize] {
            1 => FcsMode::Mission,
            2 => FcsMode::RejectedTakeoff,
            3 => FcsMode::CourseChange,
            m => {
                return Err(FmuError::Error(format!(
                    "parameter `mode`: unknown value {m}"
                )));
            }
        };
        let p = FcsParams {
            mode,
            decision_speed: r(vr::DECISION_SPEED),
            vr: r(vr::VR),
            v2: r(vr::V2),
            v_app: r(vr::V_APP),
            phi_max: r(vr::PHI_MAX),
            turn_time: r(vr::TURN_TIME),
            turn_angle: r(vr::TURN_ANGLE),
            taxi_in: v.boolean[vr::TAXI_IN as usize],
            ..FcsParams::default()
        };
        if p.v2 < p.vr {
            return Err(FmuError::Error(format!(
                "parameters `v2` ({} m/s) must not be below `vr` ({} m/s)",
                p.v2, p.vr
            )));
        }
        Ok(p)
    }

    /// Run every tick whose time is before `t_end` (within the tolerance).
    fn run_ticks(&mut self, v: &Values, t_end: f64) {
        let Some(f) = self.fcs.as_mut() else { return };
        let s = sensors(v);
        let tol = TICK_TOL * self.dt;
        while self.t0 + self.next_tick as f64 * self.dt < t_end - tol {
            f.step(&s, self.dt);
            self.next_tick += 1;
        }
    }
}

impl CoSimModel for FlightControl {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "FlightControl",
        model_name: "FlightControl",
        description: "Flight management and flight control of an A320-class aircraft \
                      (trajectory manager, flight states, autopilot and autothrust)",
        version: env!("CARGO_PKG_VERSION"),
        author: "fmu-aircraft contributors",
        license: "MIT OR Apache-2.0",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 7200.0,
            step_size: 0.02,
        },
        variable_step: true,
    };
    const VARIABLES: &'static [VarSpec] = VARIABLES;
    const ENUMERATIONS: &'static [EnumType] = ENUMERATIONS;
    const RESOURCES: &'static [&'static str] = &["missions"];

    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String> {
        Ok(Self {
            resources: ctx.resources.clone(),
            fcs: None,
            t0: 0.0,
            dt: 1.0 / crate::FCS_RATE_HZ,
            next_tick: 0,
            finished: false,
        })
    }

    fn prepare_restore(&mut self, v: &Values) -> Result<(), String> {
        // The FCS (mission, trajectory, parameters) is built from the parameters; the
        // snapshot carries its run-time state.
        self.fcs = Some(self.build(v).map_err(|e| e.to_string())?);
        Ok(())
    }

    fn exit_initialization(
        &mut self,
        v: &mut Values,
        start_time: f64,
        log: &mut Log,
    ) -> Result<(), FmuError> {
        let name = v.string[vr::MISSION as usize].clone();
        let mut f = self.build(v)?;
        for i in &f.traj.infeasible {
            log.warning(format!(
                "mission {name}: segment {} breaks the longitudinal acceleration limit",
                i + 1
            ));
        }
        let s = sensors(v);
        f.initialise(&s);
        self.t0 = start_time;
        self.dt = 1.0 / v.real[vr::RATE as usize];
        self.next_tick = 0;
        self.finished = false;
        self.fcs = Some(f);
        // Tick 0 at the start time with the initial inputs.
        self.run_ticks(v, start_time + 0.5 * self.dt);
        if let Some(f) = &self.fcs {
            write_outputs(f, v);
            log.event(format!(
                "FlightControl: mission `{name}`, initial flight state {:?}",
                f.state()
            ));
        }
        Ok(())
    }

    fn max_step_size(&self) -> f64 {
        // FCS ticks of `dt`.
        f64::from(build_fmu::MAX_SUBSTEPS_PER_STEP) * self.dt
    }

    fn do_step(
        &mut self,
        v: &mut Values,
        t: f64,
        h: f64,
        _log: &mut Log,
    ) -> Result<StepOk, FmuError> {
        // Ticks still to run up to t + h: at most what `max_step_size` allows for one call
        // (a restored state whose tick count lags its time would otherwise tick for ages).
        let ticks = (t + h - self.t0) / self.dt - self.next_tick as f64;
        if ticks > f64::from(build_fmu::MAX_SUBSTEPS_PER_STEP) {
            return Err(FmuError::Error(format!(
                "FlightControl: {ticks:e} FCS ticks to run up to t = {:e} s, more than {} in one \
                 step (start time {:e} s, next tick {})",
                t + h,
                build_fmu::MAX_SUBSTEPS_PER_STEP,
                self.t0,
                self.next_tick
            )));
        }
        self.run_ticks(v, t + h);
        let Some(f) = &self.fcs else {
            return Err(FmuError::Error("FlightControl is not initialized".into()));
        };
        write_outputs(f, v);
        if f.finished() {
            self.finished = true;
            if v.boolean[vr::STOP_WHEN_FINISHED as usize] {
                return Ok(StepOk::Terminate);
            }
        }
        Ok(StepOk::Continue)
    }
}

impl FlightControl {
    /// The FCS (after initialization).
    pub fn fcs(&self) -> Option<&Fcs> {
        self.fcs.as_ref()
    }
    /// The FCS, mutable (tests and tools).
    pub fn fcs_mut(&mut self) -> Option<&mut Fcs> {
        self.fcs.as_mut()
    }
}
