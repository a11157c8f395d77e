//! The `Airframe` FMU: [`AirframeFmu`] wraps the physics ([`Airframe`]) as a
//! [`CoSimModel`]. The physics modules know nothing about FMI; this module maps the
//! variable table ([`crate::variables`]) onto them.
//!
//! - `instantiate` loads every vehicle folder under `<resources>/aircraft/` once (a
//!   folder that fails to load is only an error if it is selected) and shares them
//!   through an `Arc`, so cloning an instance copies only the selected vehicle.
//! - `exit_initialization` builds the model from the parameters and initialises the
//!   state: trim in flight, at rest on the runway, or the free state of the NESC cases.
//!   A failed trim is an `FmuError::Error` that names the condition and the reason.
//! - `do_step` holds the inputs over the step (zero-order hold), sub-steps RK4 at
//!   most `solver.dt` long and writes every output from the state at `t + h`; nothing
//!   allocates, but for the warning the first time an aerodynamic table clamps a term
//!   (once per term and run, at an airspeed of at least `min_airspeed` at the end of the
//!   step). The reporting state belongs to the model: `fmi2SetFMUstate` brings back that
//!   of the saved state, and a deserialized state reports every term anew.

use std::path::Path;
use std::sync::Arc;

use build_fmu::{
    CoSimModel, DefaultExperiment, EnumType, FmuError, InstantiateContext, Log, ModelInfo, StepOk,
    Values, VarSpec,
};
use environment::Vec3;
use environment::ils::Ils;
use environment::runway::Runway;
use environment::wgs84::{EarthModel, Geodetic};
use snapshot::{Reader, Snapshot, SnapshotError};

use crate::aero::GroundEffectModel;
use crate::aircraft::Aircraft;
use crate::model::Airframe;
use crate::sensors::Outputs;
use crate::trim::TrimTarget;
use crate::variables::{ENUMERATIONS, VARIABLES, bvr, earth, ground_effect, ivr, mode, svr, vr};

/// Vehicles found in the resources: folder name and the loaded data or the load error.
type Catalogue = Arc<Vec<(String, Result<Arc<Aircraft>, String>)>>;

/// The `Airframe` co-simulation model.
#[derive(Debug, Clone)]
pub struct AirframeFmu {
    catalogue: Catalogue,
    sim: Option<Box<Sim>>,
}

/// An initialised simulation.
#[derive(Debug, Clone)]
struct Sim {
    af: Airframe,
    ils: Ils,
    out: Outputs,
    cfg: Config,
}

/// Everything (besides the dynamic state) needed to rebuild a [`Sim`] from the
/// catalogue, e.g. when a serialized state is loaded.
#[derive(Debug, Clone, Copy, Default)]
struct Config {
    aircraft: usize,
    earth: i32,
    ground_effect: i32,
    damping_inertial: bool,
    delta_isa: f64,
    runway: [f64; 6],
    departure: Option<[f64; 4]>,
    dt: f64,
    relative_to_trim: bool,
    trim_elevator: f64,
    trim_throttle: f64,
    trim_alpha: f64,
}
snapshot::impl_snapshot!(Config {
    aircraft,
    earth,
    ground_effect,
    damping_inertial,
    delta_isa,
    runway,
    departure,
    dt,
    relative_to_trim,
    trim_elevator,
    trim_throttle,
    trim_alpha,
});

fn load_catalogue(resources: &Path) -> Result<Catalogue, String> {
    let root = resources.join("aircraft");
    let rd = std::fs::read_dir(&root).map_err(|e| {
        format!(
            "Airframe: cannot read the aircraft data folder {}: {e}",
            root.display()
        )
    })?;
    let mut dirs: Vec<_> = rd
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.is_dir() && p.join("mass.toml").is_file())
        .collect();
    dirs.sort();
    if dirs.is_empty() {
        return Err(format!(
            "Airframe: no aircraft folder (with a mass.toml) in {}",
            root.display()
        ));
    }
    let list = dirs
        .into_iter()
        .map(|d| {
            let name = d
                .file_name()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            let ac = Aircraft::load(&d)
                .map(Arc::new)
                .map_err(|e| format!("Airframe: aircraft `{name}`: {e}"));
            (name, ac)
        })
        .collect();
    Ok(Arc::new(list))
}

fn earth_model(v: i32) -> Option<EarthModel> {
    Some(match v {
        earth::WGS84_ROTATING => EarthModel::Wgs84Rotating,
        earth::ROUND_ROTATING => EarthModel::RoundRotating,
        earth::ROUND_NONROTATING => EarthModel::RoundNonRotating,
        earth::FLAT => EarthModel::Flat,
        _ => return None,
    })
}

fn ground_effect_model(v: i32) -> Option<Option<GroundEffectModel>> {
    Some(match v {
        ground_effect::DATA => None,
        ground_effect::NONE => Some(GroundEffectModel::None),
        ground_effect::WIESELSBERGER => Some(GroundEffectModel::Wieselsberger),
        ground_effect::PHILLIPS_HUNSAKER => Some(GroundEffectModel::PhillipsHunsaker),
        ground_effect::MCCORMICK => Some(GroundEffectModel::McCormick),
        _ => return None,
    })
}

fn r(v: &Values, i: u32) -> f64 {
    v.real[i as usize]
}

fn err(msg: impl Into<String>) -> FmuError {
    FmuError::Error(msg.into())
}

impl AirframeFmu {
    /// A model over an already loaded vehicle list (for tests and tools).
    fn with_catalogue(catalogue: Catalogue) -> Self {
        Self {
            catalogue,
            sim: None,
        }
    }

    /// Build the simulation for `cfg` (state at the default of [`Airframe::new`]).
    fn build(&self, cfg: &Config) -> Result<Sim, String> {
        let (_, ac) = self
            .catalogue
            .get(cfg.aircraft)
            .ok_or("Airframe: aircraft index out of range")?;
        let ac = ac.as_ref().map_err(Clone::clone)?;
        let earth = earth_model(cfg.earth)
            .ok_or_else(|| format!("Airframe: earth_model = {} is not defined", cfg.earth))?;
        let ge = ground_effect_model(cfg.ground_effect).ok_or_else(|| {
            format!(
                "Airframe: aero.ground_effect = {} is not defined",
                cfg.ground_effect
            )
        })?;
        let mut aircraft = Aircraft::clone(ac);
        if let Some(m) = ge {
            aircraft.aero.ground_effect.model = m;
        }
        let mut af = Airframe::new(aircraft, earth);
        af.delta_isa = cfg.delta_isa;
        af.damping_uses_inertial_rates = cfg.damping_inertial;
        let [lat, lon, elevation, heading, length, width] = cfg.runway;
        let rwy = Runway {
            lat,
            lon,
            elevation,
            heading,
            length,
            width,
        };
        let frame = rwy.frame();
        af.runway = Some(frame);
        af.departure = cfg.departure.map(|[lat, lon, elevation, heading]| {
            Runway {
                lat,
                lon,
                elevation,
                heading,
                length,
                width,
            }
            .frame()
        });
        let mut out = Outputs::default();
        af.outputs_into(None, &mut out); // sizes the per-engine vectors once
        Ok(Sim {
            af,
            ils: Ils::new(frame),
            out,
            cfg: *cfg,
        })
    }

    fn config(&self, v: &Values) -> Result<Config, FmuError> {
        let name = v.string[svr::AIRCRAFT as usize].as_str();
        let idx = self
            .catalogue
            .iter()
            .position(|(n, _)| n == name)
            .ok_or_else(|| {
                let known: Vec<&str> = self.catalogue.iter().map(|(n, _)| n.as_str()).collect();
                err(format!(
                    "Airframe: unknown aircraft `{name}` (parameter `aircraft`); the resources hold: {}",
                    known.join(", ")
                ))
            })?;
        let dt = r(v, vr::SOLVER_DT);
        if dt.is_nan() || dt <= 0.0 {
            return Err(err(format!("Airframe: solver.dt = {dt} s must be > 0")));
        }
        Ok(Config {
            aircraft: idx,
            earth: v.int[ivr::EARTH_MODEL as usize],
            ground_effect: v.int[ivr::GROUND_EFFECT as usize],
            damping_inertial: v.boolean[bvr::DAMPING_INERTIAL_RATES as usize],
            delta_isa: r(v, vr::ENV_DELTA_ISA),
            runway: [
                r(v, vr::RUNWAY_LAT),
                r(v, vr::RUNWAY_LON),
                r(v, vr::RUNWAY_ELEVATION),
                r(v, vr::RUNWAY_HEADING),
                r(v, vr::RUNWAY_LENGTH),
                r(v, vr::RUNWAY_WIDTH),
            ],
            departure: v.boolean[bvr::DEPARTURE_ENABLED as usize].then(|| {
                [
                    r(v, vr::DEPARTURE_LAT),
                    r(v, vr::DEPARTURE_LON),
                    r(v, vr::DEPARTURE_ELEVATION),
                    r(v, vr::DEPARTURE_HEADING),
                ]
            }),
            dt,
            relative_to_trim: v.boolean[bvr::INPUTS_RELATIVE_TO_TRIM as usize],
            ..Default::default()
        })
    }
}

impl Sim {
    /// Warn once per aerodynamic term whose table was looked up outside its breakpoints
    /// (the flags are cleared; a term already reported stays silent). The only formatting
    /// and allocation of a step, and only on a step that first clamps a term at an
    /// airspeed of at least the aerodynamic model's `min_airspeed` (slower, the clamps are
    /// cleared silently, see `do_step`).
    fn report_clamps(&mut self, t: f64, log: &mut Log) {
        let aircraft = &mut self.af.aircraft;
        let name = aircraft.name.as_str();
        aircraft.aero.report_new_clamps(|term| {
            let inputs: Vec<&str> = term.inputs().iter().map(|v| v.name()).collect();
            log.warning(format!(
                "aerodynamic table {}({}) of `{name}` was looked up outside its breakpoints \
                 in the step ending at t = {t:.3} s: the inputs are held at the table's end \
                 breakpoints (no extrapolation). Reported once per term and run.",
                term.name(),
                inputs.join(", ")
            ));
        });
    }

    /// Copy the inputs into the physics (controls, gear loads, wind).
    fn apply_inputs(&mut self, v: &Values) {
        let (de, dthr) = if self.cfg.relative_to_trim {
            (self.cfg.trim_elevator, self.cfg.trim_throttle)
        } else {
            (0.0, 0.0)
        };
        let c = &mut self.af.controls;
        c.elevator = de + r(v, vr::SURF_ELEVATOR);
        c.stabilizer = r(v, vr::SURF_STABILIZER);
        c.aileron_left = r(v, vr::SURF_AILERON_L);
        c.aileron_right = r(v, vr::SURF_AILERON_R);
        c.rudder = r(v, vr::SURF_RUDDER);
        c.spoiler = r(v, vr::SURF_SPOILER);
        c.flap = r(v, vr::SURF_FLAP);
        c.gear = r(v, vr::GEAR_POSITION);
        let thr = [r(v, vr::ENG1_THROTTLE), r(v, vr::ENG2_THROTTLE)];
        let rev = [r(v, vr::ENG1_REVERSE), r(v, vr::ENG2_REVERSE)];
        for (i, t) in c.throttle.iter_mut().enumerate() {
            *t = (dthr + thr[i.min(1)]).clamp(0.0, 1.0);
        }
        for (i, x) in c.reverse.iter_mut().enumerate() {
            *x = rev[i.min(1)];
        }
        self.af.external.force = Vec3::new(r(v, vr::GEAR_FX), r(v, vr::GEAR_FY), r(v, vr::GEAR_FZ));
        self.af.external.moment =
            Vec3::new(r(v, vr::GEAR_ML), r(v, vr::GEAR_MM), r(v, vr::GEAR_MN));
        self.af.wind_ned = Vec3::new(r(v, vr::WIND_N), r(v, vr::WIND_E), r(v, vr::WIND_D));
    }

    /// Evaluate the outputs at the current state and write them.
    fn write_outputs(&mut self, v: &mut Values) -> Result<(), FmuError> {
        self.af.outputs_into(Some(&self.ils), &mut self.out);
        let o = &self.out;
        let s = &self.af.state.body;
        let atm = self.af.air_data(s).atm;
        let x = &mut v.real;
        let mut set = |i: u32, val: f64| x[i as usize] = val;
        let k = &o.runway;
        set(vr::KIN_RWY_X, k.pos.x);
        set(vr::KIN_RWY_Y, k.pos.y);
        set(vr::KIN_RWY_Z, k.pos.z);
        set(vr::KIN_RWY_PHI, k.euler.0);
        set(vr::KIN_RWY_THETA, k.euler.1);
        set(vr::KIN_RWY_PSI, k.euler.2);
        set(vr::KIN_RWY_U, k.vel_body.x);
        set(vr::KIN_RWY_V, k.vel_body.y);
        set(vr::KIN_RWY_W, k.vel_body.z);
        set(vr::KIN_RWY_P, k.omega_body.x);
        set(vr::KIN_RWY_Q, k.omega_body.y);
        set(vr::KIN_RWY_R, k.omega_body.z);
        set(vr::MASS_CG_X, o.cg.x);
        set(vr::MASS_CG_Y, o.cg.y);
        set(vr::MASS_CG_Z, o.cg.z);
        set(vr::MASS_TOTAL, o.mass);
        set(vr::AIR_TAS, o.tas);
        set(vr::AIR_CAS, o.cas);
        set(vr::AIR_MACH, o.mach);
        set(vr::AIR_ALPHA, o.alpha);
        set(vr::AIR_BETA, o.beta);
        set(vr::AIR_QBAR, o.qbar);
        set(vr::AIR_H_PRESSURE, o.h_pressure);
        set(vr::AIR_P_STATIC, o.static_pressure);
        set(vr::AIR_T_STATIC, o.static_temperature);
        set(vr::AIR_RHO, atm.rho);
        set(vr::AIR_SOUND_SPEED, atm.a);
        set(vr::IMU_P, o.imu_rates.x);
        set(vr::IMU_Q, o.imu_rates.y);
        set(vr::IMU_R, o.imu_rates.z);
        set(vr::IMU_AX, o.imu_specific_force.x);
        set(vr::IMU_AY, o.imu_specific_force.y);
        set(vr::IMU_AZ, o.imu_specific_force.z);
        set(vr::ATT_PHI, o.euler.0);
        set(vr::ATT_THETA, o.euler.1);
        set(vr::ATT_PSI, o.euler.2);
        set(vr::NAV_LAT, o.lat);
        set(vr::NAV_LON, o.lon);
        set(vr::NAV_H, o.h);
        set(vr::NAV_VN, o.vel_ned.x);
        set(vr::NAV_VE, o.vel_ned.y);
        set(vr::NAV_VD, o.vel_ned.z);
        set(vr::NAV_GS, o.ground_speed);
        set(vr::NAV_TRACK, o.track);
        set(vr::RADIO_ALT, o.radio_alt);
        set(vr::ILS_LOC_DEV, o.ils_loc_dev);
        set(vr::ILS_GS_DEV, o.ils_gs_dev);
        set(vr::FUEL_MASS, o.fuel_mass);
        set(vr::FUEL_FLOW, o.fuel_flow);
        set(vr::ENG1_THRUST, o.thrust.first().copied().unwrap_or(0.0));
        set(vr::ENG2_THRUST, o.thrust.get(1).copied().unwrap_or(0.0));
        set(vr::ENG1_N1, o.n1.first().copied().unwrap_or(0.0));
        set(vr::ENG2_N1, o.n1.get(1).copied().unwrap_or(0.0));
        set(vr::ECEF_X, s.pos_ecef.x);
        set(vr::ECEF_Y, s.pos_ecef.y);
        set(vr::ECEF_Z, s.pos_ecef.z);
        set(vr::BODY_U, s.vel_body.x);
        set(vr::BODY_V, s.vel_body.y);
        set(vr::BODY_W, s.vel_body.z);
        set(vr::TRIM_ELEVATOR, self.cfg.trim_elevator);
        set(vr::TRIM_THROTTLE, self.cfg.trim_throttle);
        set(vr::TRIM_ALPHA, self.cfg.trim_alpha);
        v.boolean[bvr::ILS_VALID as usize] = o.ils_valid;
        let finite = s.pos_ecef.to_array().iter().all(|x| x.is_finite())
            && s.vel_body.to_array().iter().all(|x| x.is_finite())
            && s.omega_bi.to_array().iter().all(|x| x.is_finite());
        if finite {
            Ok(())
        } else {
            Err(err(
                "Airframe: the state is no longer finite (diverged); reduce solver.dt or check the inputs",
            ))
        }
    }

    /// Initialise the state from the parameters.
    fn initialise(&mut self, v: &Values, log: &mut Log) -> Result<(), FmuError> {
        let af = &mut self.af;
        let name = af.aircraft.name.clone();
        // Mass: 0 = the data folder's default loading.
        let m_req = r(v, vr::INIT_MASS);
        if m_req > 0.0 {
            let md = &af.aircraft.mass;
            let payload = af.aircraft.default_payload.clamp(0.0, md.max_payload);
            af.state.mass = md.state_for_mass(m_req, payload);
            let got = af.mass_props().mass;
            if (got - m_req).abs() > 1e-6 * m_req.max(1.0) {
                let lo = md.empty_mass;
                let hi = md.empty_mass + md.max_payload + md.fuel_capacity();
                return Err(err(format!(
                    "Airframe: init.mass = {m_req} kg is outside what `{name}` can weigh ({lo:.1} kg empty … {hi:.1} kg with full payload and fuel); use 0 for the default loading"
                )));
            }
        }
        let lat = r(v, vr::INIT_LAT);
        let lon = r(v, vr::INIT_LON);
        let alt = r(v, vr::INIT_ALT);
        match v.int[ivr::INIT_MODE as usize] {
            mode::TRIM_FLIGHT => {
                let target = TrimTarget {
                    lat,
                    lon,
                    altitude: alt,
                    tas: r(v, vr::INIT_TAS),
                    heading: r(v, vr::INIT_HEADING),
                    gamma: r(v, vr::INIT_GAMMA),
                    mass: af.mass_props().mass,
                };
                let res = af.trim_flight(&target).map_err(|e| {
                    err(format!(
                        "Airframe: trim of `{name}` failed at h = {:.0} m, TAS = {:.1} m/s, γ = {:.2}°, mass = {:.0} kg: {e}",
                        target.altitude,
                        target.tas,
                        target.gamma.to_degrees(),
                        target.mass
                    ))
                })?;
                self.cfg.trim_elevator = res.elevator;
                self.cfg.trim_throttle = res.throttle;
                self.cfg.trim_alpha = res.alpha;
                log.event(format!(
                    "Airframe: trimmed `{name}`: α = {:.3}°, elevator = {:.3}°, throttle = {:.4}, L/D = {:.2} ({} iterations)",
                    res.alpha.to_degrees(),
                    res.elevator.to_degrees(),
                    res.throttle,
                    res.lift_to_drag,
                    res.iterations
                ));
            }
            mode::RUNWAY_REST => {
                // On the departure runway if there is one.
                let frame = af
                    .departure
                    .or(af.runway)
                    .expect("runway frame set in build");
                af.trim_on_ground(frame, r(v, vr::INIT_RUNWAY_X));
            }
            mode::FREE_STATE => {
                let euler = (r(v, vr::INIT_PHI), r(v, vr::INIT_THETA), r(v, vr::INIT_PSI));
                let mut s = af.eom.state_from(
                    Geodetic::new(lat, lon, alt),
                    Vec3::ZERO,
                    euler,
                    Vec3::new(r(v, vr::INIT_P), r(v, vr::INIT_Q), r(v, vr::INIT_R)),
                );
                s.vel_body = Vec3::new(r(v, vr::INIT_U), r(v, vr::INIT_V), r(v, vr::INIT_W));
                af.state.body = s;
                af.reset_alpha_memory();
            }
            m => {
                return Err(err(format!("Airframe: init.mode = {m} is not defined")));
            }
        }
        Ok(())
    }
}

impl Snapshot for AirframeFmu {
    fn save(&self, out: &mut Vec<u8>) {
        match &self.sim {
            None => false.save(out),
            Some(s) => {
                true.save(out);
                s.cfg.save(out);
                s.af.state.save(out);
            }
        }
    }

    fn load(&mut self, input: &mut Reader<'_>) -> Result<(), SnapshotError> {
        let mut some = false;
        some.load(input)?;
        if !some {
            self.sim = None;
            return Ok(());
        }
        let mut cfg = Config::default();
        cfg.load(input)?;
        if !(cfg.dt.is_finite() && cfg.dt > 0.0) {
            return Err(SnapshotError::Invalid(
                "Airframe: integration step solver.dt not positive",
            ));
        }
        let mut sim =
            Box::new(self.build(&cfg).map_err(|_| {
                SnapshotError::Invalid("aircraft of the saved state not available")
            })?);
        // `build` sized the engine and tank vectors of the vehicle: the length checks apply.
        sim.af.state.load(input)?;
        if !sim
            .af
            .state
            .mass
            .fuel
            .iter()
            .all(|f| f.is_finite() && *f >= 0.0)
        {
            return Err(SnapshotError::Invalid(
                "Airframe: a fuel mass is negative or not finite",
            ));
        }
        self.sim = Some(sim);
        Ok(())
    }
}

impl CoSimModel for AirframeFmu {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "Airframe",
        model_name: "Airframe",
        description: "A320-class airframe: aerodynamics, engines, mass and fuel, 6-DoF equations of motion over the rotating WGS-84 Earth, air data, IMU, navigation, radio altitude and ILS",
        version: env!("CARGO_PKG_VERSION"),
        author: "fmu-aircraft contributors",
        license: "MIT OR Apache-2.0",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 60.0,
            step_size: 0.02,
        },
        variable_step: true,
    };
    const VARIABLES: &'static [VarSpec] = VARIABLES;
    const ENUMERATIONS: &'static [EnumType] = ENUMERATIONS;
    const RESOURCES: &'static [&'static str] = &["data/aircraft"];

    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String> {
        let res = ctx.resources.as_ref().ok_or(
            "Airframe: no resources folder given; the aircraft data are in the FMU's resources/aircraft/",
        )?;
        Ok(Self::with_catalogue(load_catalogue(res)?))
    }

    fn exit_initialization(
        &mut self,
        v: &mut Values,
        _t0: f64,
        log: &mut Log,
    ) -> Result<(), FmuError> {
        self.sim = None;
        let cfg = self.config(v)?;
        let mut sim = Box::new(self.build(&cfg).map_err(err)?);
        sim.apply_inputs(v);
        sim.initialise(v, log)?;
        sim.apply_inputs(v); // the trim offsets are known now
        sim.write_outputs(v)?;
        // The trim's search may have looked up the tables far from the trimmed state:
        // those clamps are not the flight's. A clamp at the trimmed state itself is
        // flagged again by the first step.
        sim.af.aircraft.aero.clear_clamped();
        self.sim = Some(sim);
        Ok(())
    }

    fn max_step_size(&self) -> f64 {
        // RK4 steps of `solver.dt`.
        self.sim.as_ref().map_or(f64::INFINITY, |s| {
            f64::from(build_fmu::MAX_SUBSTEPS_PER_STEP) * s.cfg.dt
        })
    }

    fn do_step(
        &mut self,
        v: &mut Values,
        t: f64,
        h: f64,
        log: &mut Log,
    ) -> Result<StepOk, FmuError> {
        let sim = self
            .sim
            .as_mut()
            .ok_or_else(|| err("Airframe: do_step before initialisation"))?;
        sim.apply_inputs(v);
        let n = ((h / sim.cfg.dt) - 1e-9).ceil().max(1.0) as usize;
        let clamps = crate::table::clamp_count();
        sim.af.step(h, n);
        let written = sim.write_outputs(v);
        // Did a table clamp in this step? The per-thread count answers that in O(1); only
        // then are the tables' flags visited. Also before a diverged step's error, whose
        // non-finite inputs clamp the tables: the notice says which.
        if crate::table::clamp_count() != clamps {
            if sim.out.tas < sim.af.aircraft.aero.reference.min_airspeed {
                // Below `min_airspeed` (at the end of the step) α and β are those of a
                // nearly vanishing air velocity, any angle at all, and the dynamic pressure
                // is nil: no notice.
                sim.af.aircraft.aero.clear_clamped();
            } else {
                sim.report_clamps(t + h, log);
            }
        }
        written?;
        Ok(StepOk::Continue)
    }
}

/// Load the vehicles of a data folder laid out like the FMU's resources
/// (`<root>/aircraft/<name>/`), for tests that drive the model without packaging.
pub fn resources_dir_of_workspace() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data")
}
