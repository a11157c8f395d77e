//! Outputs of the airframe: ideal sensors (IMU, air data, GNSS, attitude, radio
//! altitude, ILS), fuel and thrust, and the runway-relative kinematics the landing
//! gear needs (docs/interfaces.md). Ideal means no noise or lag; those belong to the
//! sensor models of the consumers.

use environment::Vec3;
use environment::atmosphere;
use environment::ils::Ils;

use crate::engine::{EngineAmbient, EngineOutput};
use crate::model::Airframe;

/// Kinematics relative to the runway (docs/interfaces.md, "Airframe → LandingGear").
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunwayKinematics {
    /// CG position in the runway frame (m; z < 0 above the runway).
    pub pos: Vec3,
    /// Attitude relative to the runway frame (φ, θ, ψ) (rad).
    pub euler: (f64, f64, f64),
    /// CG velocity relative to the runway surface, body axes (m/s).
    pub vel_body: Vec3,
    /// Angular velocity relative to the runway, body axes (rad/s).
    pub omega_body: Vec3,
}

/// All outputs at one instant (SI, rad).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Outputs {
    /// Specific force (non-gravitational acceleration) at the CG, body axes (m/s²).
    pub imu_specific_force: Vec3,
    /// Body rates relative to inertial space (rad/s).
    pub imu_rates: Vec3,
    /// True airspeed (m/s).
    pub tas: f64,
    /// Calibrated airspeed (m/s).
    pub cas: f64,
    /// Mach number.
    pub mach: f64,
    /// Angle of attack (rad).
    pub alpha: f64,
    /// Sideslip (rad).
    pub beta: f64,
    /// Dynamic pressure (Pa).
    pub qbar: f64,
    /// Pressure altitude (m, ISA).
    pub h_pressure: f64,
    /// Static pressure (Pa).
    pub static_pressure: f64,
    /// Static temperature (K).
    pub static_temperature: f64,
    /// Latitude (rad).
    pub lat: f64,
    /// Longitude (rad).
    pub lon: f64,
    /// Height above the ellipsoid (m).
    pub h: f64,
    /// Earth-relative velocity, NED (m/s).
    pub vel_ned: Vec3,
    /// Ground speed (m/s).
    pub ground_speed: f64,
    /// Track angle (rad, true).
    pub track: f64,
    /// Euler angles relative to NED (φ, θ, ψ) (rad); ψ is the true heading.
    pub euler: (f64, f64, f64),
    /// Radio altitude above the runway plane: CG height minus the CG height at rest on
    /// the gear (m); 0 without a runway.
    pub radio_alt: f64,
    /// ILS localizer deviation (rad).
    pub ils_loc_dev: f64,
    /// ILS glide-path deviation (rad).
    pub ils_gs_dev: f64,
    /// Both ILS signals valid.
    pub ils_valid: bool,
    /// Fuel on board (kg).
    pub fuel_mass: f64,
    /// Total fuel flow (kg/s).
    pub fuel_flow: f64,
    /// Net thrust per engine (N).
    pub thrust: Vec<f64>,
    /// N1 per engine (fraction).
    pub n1: Vec<f64>,
    /// Total mass (kg).
    pub mass: f64,
    /// CG in R (m).
    pub cg: Vec3,
    /// Runway-relative kinematics (zero without a runway).
    pub runway: RunwayKinematics,
}

impl Airframe {
    /// Per-engine outputs at the current state.
    pub fn engine_outputs(&self) -> Vec<EngineOutput> {
        let ad = self.air_data(&self.state.body);
        let amb = EngineAmbient {
            pressure: ad.atm.p,
            temperature: ad.atm.t,
            mach: ad.mach,
            cas: ad.cas,
            altitude: ad.pos.h,
        };
        self.aircraft
            .engines
            .iter()
            .zip(&self.state.engines)
            .map(|(e, s)| e.output(s, &amb))
            .collect()
    }

    /// Kinematics relative to the ground runway ([`Airframe::ground_frame`]; None without
    /// a runway).
    pub fn runway_kinematics(&self) -> Option<RunwayKinematics> {
        let s = &self.state.body;
        let f = self.ground_frame(s.pos_ecef)?;
        let mut pos = f.ecef_to_runway(s.pos_ecef);
        // x, y in the runway's tangent plane; z from the height above the runway elevation
        // over the curved Earth: the plane departs from the surface by d²/2R (1.3 m at the
        // end of a 4 km runway, 12 km at 390 km), so far from the runway a plane height would
        // put a cruising aircraft on the ground.
        pos.z = -(self.air_data(s).pos.h - f.runway.elevation);
        // C_b,rwy = C_be · C_erwy (C_re is ECEF → runway).
        let c_eb = s.q_eb.to_dcm();
        let c_b_rwy = f.c_re.mul_mat(&c_eb).transpose();
        Some(RunwayKinematics {
            pos,
            euler: c_b_rwy.to_euler_321(),
            vel_body: s.vel_body,
            omega_body: self.eom.omega_be(s),
        })
    }

    /// Evaluate all outputs. Fills `out` in place (its vectors keep their length, so
    /// nothing allocates after the first call). `ils` is the receiver for ILS outputs.
    pub fn outputs_into(&mut self, ils: Option<&Ils>, out: &mut Outputs) {
        let s = self.state.body;
        let m = self.mass_props();
        let ad = self.air_data(&s);
        out.imu_specific_force = self.specific_force(&s, &m);
        out.imu_rates = s.omega_bi;
        out.tas = ad.tas;
        out.cas = ad.cas;
        out.mach = ad.mach;
        out.alpha = ad.alpha;
        out.beta = ad.beta;
        out.qbar = ad.qbar;
        out.h_pressure = atmosphere::pressure_altitude(ad.atm.p);
        out.static_pressure = ad.atm.p;
        out.static_temperature = ad.atm.t;
        out.lat = ad.pos.lat;
        out.lon = ad.pos.lon;
        out.h = ad.pos.h;
        let v = self.eom.vel_ned(&s);
        out.vel_ned = v;
        out.ground_speed = v.x.hypot(v.y);
        out.track = v.y.atan2(v.x);
        out.euler = ad.c_bn.to_euler_321();
        let rk = self.runway_kinematics().unwrap_or_default();
        out.runway = rk;
        out.radio_alt = if self.runway.is_some() || self.departure.is_some() {
            -rk.pos.z - self.aircraft.ground.map(|g| g.cg_height).unwrap_or(0.0)
        } else {
            0.0
        };
        if let (Some(ils), Some(dest)) = (ils, self.runway.as_ref()) {
            // The emitters stand at the destination runway.
            let sig = ils.deviations(dest.ecef_to_runway(s.pos_ecef));
            out.ils_loc_dev = sig.loc_dev;
            out.ils_gs_dev = sig.gs_dev;
            out.ils_valid = sig.loc_valid && sig.gs_valid;
        } else {
            out.ils_loc_dev = 0.0;
            out.ils_gs_dev = 0.0;
            out.ils_valid = false;
        }
        out.fuel_mass = self.aircraft.mass.fuel(&self.state.mass);
        let amb = EngineAmbient {
            pressure: ad.atm.p,
            temperature: ad.atm.t,
            mach: ad.mach,
            cas: ad.cas,
            altitude: ad.pos.h,
        };
        let n = self.aircraft.engines.len();
        out.thrust.resize(n, 0.0);
        out.n1.resize(n, 0.0);
        out.fuel_flow = 0.0;
        let mut prev = None;
        for (i, (e, st)) in self
            .aircraft
            .engines
            .iter()
            .zip(&self.state.engines)
            .enumerate()
        {
            let tmax = e.max_available_after(prev, &amb);
            prev = Some((e, tmax));
            let o = e.output_at_max(st, &amb, tmax);
            out.thrust[i] = o.thrust;
            out.n1[i] = o.n1;
            out.fuel_flow += o.fuel_flow;
        }
        out.mass = m.mass;
        out.cg = m.cg;
    }

    /// Evaluate all outputs into a new [`Outputs`].
    pub fn outputs(&mut self, ils: Option<&Ils>) -> Outputs {
        let mut o = Outputs::default();
        self.outputs_into(ils, &mut o);
        o
    }
}
