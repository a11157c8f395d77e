//! The complete airframe: vehicle data + rigid body + engines + fuel, advanced in time.
//!
//! [`Airframe::step`] advances by a communication step in `n` fixed RK4 substeps.
//! Within a substep the mass properties, engine spool state, α̇ estimate and the
//! external (gear) loads are held; aerodynamic and thrust loads are re-evaluated at
//! every RK4 stage from the stage state. Between substeps the engines advance
//! (exact first-order lag + rate limits), fuel is burnt and α̇ is updated from the
//! change of α over the substep. Nothing allocates during a step.

use environment::atmosphere::{self, AtmosphereState};
use environment::runway::RunwayFrame;
use environment::wgs84::{EarthModel, Ellipsoid, Geodetic};
use environment::{Mat3, Vec3};

use crate::aero::{AeroInputs, Part};
use crate::aircraft::Aircraft;
use crate::engine::{EngineAmbient, EngineState};
use crate::eom::{Eom, Loads, RigidBodyState};
use crate::mass::{MassProps, MassState};

/// Control inputs (rad for surfaces; conventions in docs/interfaces.md).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Controls {
    /// Elevator (rad, TE down +).
    pub elevator: f64,
    /// Stabiliser (rad).
    pub stabilizer: f64,
    /// Left aileron (rad, TE down +).
    pub aileron_left: f64,
    /// Right aileron (rad, TE down +).
    pub aileron_right: f64,
    /// Rudder (rad, TE left +).
    pub rudder: f64,
    /// Spoilers (rad, up +).
    pub spoiler: f64,
    /// Flaps (rad).
    pub flap: f64,
    /// Slats (rad).
    pub slat: f64,
    /// Landing-gear extension (0…1).
    pub gear: f64,
    /// Throttle per engine (0 idle … 1 take-off).
    pub throttle: Vec<f64>,
    /// Reverser command per engine (0…1).
    pub reverse: Vec<f64>,
}

/// Run-time state (everything that evolves; see [`snapshot::Snapshot`]).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AirframeState {
    /// Simulation time (s).
    pub time: f64,
    /// Rigid body.
    pub body: RigidBodyState,
    /// Engines.
    pub engines: Vec<EngineState>,
    /// Fuel and payload.
    pub mass: MassState,
    /// α at the end of the last substep (rad), for α̇.
    pub alpha_prev: f64,
    /// α̇ estimate (rad/s).
    pub alpha_dot: f64,
    /// Fuel burnt since the start (kg).
    pub fuel_used: f64,
}
snapshot::impl_snapshot!(AirframeState {
    time,
    body,
    engines,
    mass,
    alpha_prev,
    alpha_dot,
    fuel_used
});

/// Air data at one state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AirData {
    /// Geodetic position of the CG.
    pub pos: Geodetic,
    /// Atmosphere at the CG.
    pub atm: AtmosphereState,
    /// Air-relative velocity, body axes (m/s).
    pub v_air: Vec3,
    /// True airspeed (m/s).
    pub tas: f64,
    /// Angle of attack (rad).
    pub alpha: f64,
    /// Sideslip (rad).
    pub beta: f64,
    /// Mach number.
    pub mach: f64,
    /// Dynamic pressure (Pa).
    pub qbar: f64,
    /// Calibrated airspeed (m/s).
    pub cas: f64,
    /// C_bn (NED → body).
    pub c_bn: Mat3,
}

/// Loads broken down by source (body axes, about the CG).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LoadBreakdown {
    /// Aerodynamic force (N).
    pub aero_force: Vec3,
    /// Aerodynamic moment (N·m).
    pub aero_moment: Vec3,
    /// Propulsive force (N).
    pub thrust_force: Vec3,
    /// Propulsive moment (N·m).
    pub thrust_moment: Vec3,
    /// Coefficients of the aerodynamic evaluation.
    pub coeffs: crate::aero::Coefficients,
}

/// The airframe model.
#[derive(Debug, Clone)]
pub struct Airframe {
    /// Vehicle data.
    pub aircraft: Aircraft,
    /// Equations of motion (Earth model).
    pub eom: Eom,
    /// State.
    pub state: AirframeState,
    /// Controls.
    pub controls: Controls,
    /// External loads at the CG, body axes (the landing gear's force and moment).
    pub external: Loads,
    /// Wind, NED (m/s), towards which the air moves.
    pub wind_ned: Vec3,
    /// ISA temperature offset (K).
    pub delta_isa: f64,
    /// Destination runway frame: ILS emitters, and ground effect, radio altitude and gear
    /// kinematics near it.
    pub runway: Option<RunwayFrame>,
    /// Departure runway frame (a mission from one airport to another): ground effect, radio
    /// altitude and gear kinematics refer to whichever of the two thresholds is nearer.
    pub departure: Option<RunwayFrame>,
    /// Use inertial (instead of Earth-relative) body rates in the aerodynamic damping terms.
    pub damping_uses_inertial_rates: bool,
    /// Air data of the state at the end of the last substep (a cache, see [`AirCache`]).
    air_cache: Option<AirCache>,
}

/// Air data computed for one state, Earth model, wind and ISA offset. The end of a
/// substep needs it (engines, α̇), and the same state is the first RK4 stage of the
/// next substep and the state the outputs are computed at; a lookup compares every
/// input bit for bit, so a hit returns exactly what [`air_data`] would.
#[derive(Debug, Clone, Copy)]
struct AirCache {
    body: RigidBodyState,
    eom: Eom,
    wind_ned: Vec3,
    delta_isa: f64,
    air: AirData,
}

/// Thrust fractions held over a substep, for up to this many engines (more engines
/// are evaluated at every stage).
const HELD_ENGINES: usize = 8;

/// Atmosphere at geometric altitude `h` (clamped to the US76 range).
pub fn atmosphere_at(h: f64, delta_isa: f64) -> AtmosphereState {
    atmosphere::at_geometric(h.clamp(atmosphere::Z_MIN, 80_000.0), delta_isa)
}

impl Airframe {
    /// A model of `aircraft` over `earth`, at rest at lat = lon = 0, h = 0, with the
    /// default payload and fuel.
    pub fn new(aircraft: Aircraft, earth: EarthModel) -> Self {
        let n = aircraft.engines.len();
        let mass = aircraft
            .mass
            .state_with(aircraft.default_fuel, aircraft.default_payload);
        let eom = Eom::new(earth);
        let body = eom.state_from(Geodetic::default(), Vec3::ZERO, (0.0, 0.0, 0.0), Vec3::ZERO);
        Self {
            state: AirframeState {
                body,
                engines: aircraft.engines.iter().map(|e| e.steady(0.0)).collect(),
                mass,
                ..Default::default()
            },
            controls: Controls {
                throttle: vec![0.0; n],
                reverse: vec![0.0; n],
                ..Default::default()
            },
            aircraft,
            eom,
            external: Loads::default(),
            wind_ned: Vec3::ZERO,
            delta_isa: 0.0,
            runway: None,
            departure: None,
            damping_uses_inertial_rates: false,
            air_cache: None,
        }
    }

    /// The cached air data if it was computed for exactly this state and environment.
    fn cached_air(&self, s: &RigidBodyState) -> Option<AirData> {
        let c = self.air_cache.as_ref()?;
        (c.body == *s
            && c.eom == self.eom
            && c.wind_ned == self.wind_ned
            && c.delta_isa.to_bits() == self.delta_isa.to_bits())
        .then_some(c.air)
    }

    /// Current mass properties.
    pub fn mass_props(&self) -> MassProps {
        self.aircraft.mass.props(&self.state.mass)
    }

    /// Air data at a rigid-body state.
    pub fn air_data(&self, s: &RigidBodyState) -> AirData {
        self.cached_air(s)
            .unwrap_or_else(|| air_data(&self.eom, s, self.wind_ned, self.delta_isa))
    }

    /// Height of the ground-effect wing point above the runway plane over span (h/b);
    /// 10 (no ground effect) without a runway.
    pub fn h_over_b(&self, s: &RigidBodyState, cg: Vec3) -> f64 {
        h_over_b(
            &self.aircraft,
            &self.eom.earth.ellipsoid(),
            self.ground_frame(s.pos_ecef),
            s,
            cg,
        )
    }

    /// The runway frame the ground refers to at ECEF position `p` (m): the departure or the
    /// destination runway, whichever threshold is nearer; `None` without a runway. The two
    /// are far apart on a mission, so the switch happens high in cruise, where no output
    /// derived from it (gear kinematics, radio altitude, ground effect) acts.
    pub fn ground_frame(&self, p: Vec3) -> Option<&RunwayFrame> {
        match (self.runway.as_ref(), self.departure.as_ref()) {
            (Some(a), Some(d)) => {
                if (p - d.origin_ecef).norm_squared() < (p - a.origin_ecef).norm_squared() {
                    Some(d)
                } else {
                    Some(a)
                }
            }
            (a, d) => a.or(d),
        }
    }

    /// Aerodynamic and propulsive loads at a state (engine state held).
    pub fn load_breakdown(&mut self, s: &RigidBodyState, m: &MassProps) -> LoadBreakdown {
        compute_loads(self, s, m, None, Part::All)
    }

    /// Specific force at the CG (m/s², body axes), what an ideal accelerometer there
    /// measures: the aerodynamic and propulsive forces of [`Airframe::load_breakdown`] plus
    /// the external force (`external.force`, e.g. the gear's), over the mass; gravity is
    /// not part of it. Equal bit for bit to that sum from [`Airframe::load_breakdown`], but
    /// the moment terms are not evaluated.
    pub fn specific_force(&mut self, s: &RigidBodyState, m: &MassProps) -> Vec3 {
        let b = compute_loads(self, s, m, None, Part::Forces);
        (b.aero_force + b.thrust_force + self.external.force) / m.mass
    }

    /// Set α̇'s memory to the current α (call after changing the state by hand).
    pub fn reset_alpha_memory(&mut self) {
        let ad = self.air_data(&self.state.body);
        self.state.alpha_prev = ad.alpha;
        self.state.alpha_dot = 0.0;
    }

    /// Advance by `dt` in `substeps` RK4 steps.
    pub fn step(&mut self, dt: f64, substeps: usize) {
        let n = substeps.max(1);
        let h = dt / n as f64;
        for _ in 0..n {
            let m = self.mass_props();
            let mut body = self.state.body;
            let eom = self.eom;
            let external = self.external;
            // N1 and the reverser are held over the substep, so are the thrust fractions.
            let mut held = [0.0; HELD_ENGINES];
            let n_eng = self.aircraft.engines.len();
            for ((f, e), st) in held
                .iter_mut()
                .zip(&self.aircraft.engines)
                .zip(&self.state.engines)
            {
                *f = e.thrust_fraction(st.n1);
            }
            let held = (n_eng <= HELD_ENGINES && self.state.engines.len() == n_eng)
                .then_some(&held[..n_eng]);
            eom.rk4_step(&mut body, h, &m, |s| {
                let b = compute_loads(self, s, &m, held, Part::All);
                Loads {
                    force: b.aero_force + b.thrust_force + external.force,
                    moment: b.aero_moment + b.thrust_moment + external.moment,
                    rotor_momentum: external.rotor_momentum,
                }
            });
            self.state.body = body;
            // Engines, fuel and α̇ between substeps.
            let ad = self.air_data(&self.state.body);
            self.air_cache = Some(AirCache {
                body: self.state.body,
                eom: self.eom,
                wind_ned: self.wind_ned,
                delta_isa: self.delta_isa,
                air: ad,
            });
            let amb = EngineAmbient {
                pressure: ad.atm.p,
                temperature: ad.atm.t,
                mach: ad.mach,
                cas: ad.cas,
                altitude: ad.pos.h,
            };
            let mut ff = 0.0;
            let mut prev = None;
            for (i, e) in self.aircraft.engines.iter().enumerate() {
                let thr = self.controls.throttle.get(i).copied().unwrap_or(0.0);
                let rev = self.controls.reverse.get(i).copied().unwrap_or(0.0);
                e.advance(&mut self.state.engines[i], thr, rev, h);
                let tmax = e.max_available_after(prev, &amb);
                prev = Some((e, tmax));
                ff += e
                    .output_at_max(&self.state.engines[i], &amb, tmax)
                    .fuel_flow;
            }
            self.state.fuel_used += self.aircraft.mass.burn(&mut self.state.mass, ff * h);
            self.state.alpha_dot = alpha_rate(
                ad.alpha,
                self.state.alpha_prev,
                h,
                ad.tas > self.aircraft.aero.reference.min_airspeed,
            );
            self.state.alpha_prev = ad.alpha;
            self.state.time += h;
        }
    }
}

/// α̇ (rad/s) over a step `h` from `alpha_prev` to `alpha` (rad), 0 when the airspeed is
/// below the aerodynamic floor (`flowing` false). The difference is taken on the circle: α is
/// atan2(w, u) in (−π, π], and in reversed flow (a tailwind over an aircraft at rest, u < 0 in
/// the air) it jumps between −π and π from one step to the next, which as a plain difference
/// was an α̇ of 2π/h and, through the α̇ terms, a force of hundreds of kN.
pub fn alpha_rate(alpha: f64, alpha_prev: f64, h: f64, flowing: bool) -> f64 {
    if flowing {
        environment::linalg::wrap_pi(alpha - alpha_prev) / h
    } else {
        0.0
    }
}

/// Air data for a state over an Earth model, with wind (NED) and ISA offset.
pub fn air_data(eom: &Eom, s: &RigidBodyState, wind_ned: Vec3, delta_isa: f64) -> AirData {
    let all = AirNeeds {
        lat_lon: true,
        cas: true,
    };
    air_data_with(eom, s, wind_ned, delta_isa, all)
}

/// What of [`AirData`] an evaluation needs beyond the height, the atmosphere and the
/// air-relative velocity: what an RK4 stage's loads need not read is skipped.
#[derive(Debug, Clone, Copy)]
struct AirNeeds {
    /// `pos.lat` and `pos.lon` (an `atan` and an `atan2`); else NaN.
    lat_lon: bool,
    /// `cas` (a `powf`); else 0.
    cas: bool,
}

/// [`air_data`] with only what `needs` asks for.
#[inline]
fn air_data_with(
    eom: &Eom,
    s: &RigidBodyState,
    wind_ned: Vec3,
    delta_isa: f64,
    needs: AirNeeds,
) -> AirData {
    let ellipsoid = eom.earth.ellipsoid();
    let (pos, trig) = if needs.lat_lon {
        ellipsoid.ecef_to_geodetic_trig(s.pos_ecef)
    } else {
        let (h, trig) = ellipsoid.ecef_to_height_trig(s.pos_ecef);
        (
            Geodetic {
                lat: f64::NAN,
                lon: f64::NAN,
                h,
            },
            trig,
        )
    };
    let c_ne = environment::wgs84::dcm_ecef_to_ned_trig(trig);
    let c_bn = c_ne.mul_mat(&s.q_eb.to_dcm()).transpose();
    let v_air = s.vel_body - c_bn.mul_vec(wind_ned);
    let tas = v_air.norm();
    let alpha = v_air.z.atan2(v_air.x);
    let beta = if tas > 0.0 {
        (v_air.y / tas).clamp(-1.0, 1.0).asin()
    } else {
        0.0
    };
    let atm = atmosphere_at(pos.h, delta_isa);
    let mach = tas / atm.a;
    AirData {
        pos,
        atm,
        v_air,
        tas,
        alpha,
        beta,
        mach,
        qbar: 0.5 * atm.rho * tas * tas,
        cas: if needs.cas {
            atmosphere::cas_from_mach(mach, atm.p)
        } else {
            0.0
        },
        c_bn,
    }
}

/// (cos α, sin α, cos β, sin β) from the air-relative velocity: with
/// u_xz = √(u² + w²), cos α = u/u_xz, sin α = w/u_xz, sin β = v/V, cos β = u_xz/V
/// (α = atan2(w, u), β = asin(v/V) of [`air_data`]); the angles' own sines and
/// cosines where those quotients are undefined.
fn flow_trig(ad: &AirData) -> [f64; 4] {
    let v = ad.v_air;
    let uxz = (v.x * v.x + v.z * v.z).sqrt();
    if uxz > 0.0 && ad.tas > 0.0 && uxz.is_finite() {
        [
            v.x / uxz,
            v.z / uxz,
            uxz / ad.tas,
            (v.y / ad.tas).clamp(-1.0, 1.0),
        ]
    } else {
        let (sa, ca) = ad.alpha.sin_cos();
        let (sb, cb) = ad.beta.sin_cos();
        [ca, sa, cb, sb]
    }
}

fn h_over_b(
    ac: &Aircraft,
    ellipsoid: &Ellipsoid,
    runway: Option<&RunwayFrame>,
    s: &RigidBodyState,
    cg: Vec3,
) -> f64 {
    match runway {
        None => 10.0,
        Some(f) => {
            let r = s.pos_ecef + s.q_eb.rotate(ac.wing_point - cg);
            let h = ellipsoid.ecef_to_geodetic(r).h - f.runway.elevation;
            h / ac.aero.reference.span
        }
    }
}

/// [`h_over_b`] from air data already computed for the state: the wing point's height above
/// the runway elevation (the height above the curved runway surface, not above the tangent
/// plane at the threshold, which far from the runway lies kilometres above or below the
/// aircraft), from the CG's geodetic height and the wing point's offset along the local down.
fn h_over_b_air(ac: &Aircraft, runway: Option<&RunwayFrame>, ad: &AirData, cg: Vec3) -> f64 {
    match runway {
        None => 10.0,
        Some(f) => {
            let down = ad.c_bn.tmul_vec(ac.wing_point - cg).z;
            (ad.pos.h - f.runway.elevation - down) / ac.aero.reference.span
        }
    }
}

/// Loads at a state; `held` are the engines' thrust fractions if the caller holds them
/// (one per engine), else they are computed from the engine states. With
/// [`Part::Forces`] the moments are NaN and not evaluated.
fn compute_loads(
    af: &mut Airframe,
    s: &RigidBodyState,
    m: &MassProps,
    held: Option<&[f64]>,
    part: Part,
) -> LoadBreakdown {
    // Only the Bartel & Young lapse reads the calibrated airspeed; nothing here the
    // latitude or longitude.
    let ad = af.cached_air(s).unwrap_or_else(|| {
        let cas = af
            .aircraft
            .engines
            .iter()
            .any(|e| !matches!(e.lapse, crate::engine::Lapse::Mattingly { .. }));
        let needs = AirNeeds {
            lat_lon: false,
            cas,
        };
        air_data_with(&af.eom, s, af.wind_ned, af.delta_isa, needs)
    });
    let rates = if af.damping_uses_inertial_rates {
        s.omega_bi
    } else {
        af.eom.omega_be(s)
    };
    let hat = af
        .aircraft
        .aero
        .hat_rates(ad.tas, rates.to_array(), af.state.alpha_dot);
    let c = &af.controls;
    let inputs = AeroInputs {
        alpha: ad.alpha,
        beta: ad.beta,
        mach: ad.mach,
        reynolds: atmosphere::reynolds_number(
            ad.atm.rho,
            ad.tas,
            af.aircraft.aero.reference.chord,
            ad.atm.mu,
        ),
        altitude: ad.pos.h,
        flap: c.flap,
        slat: c.slat,
        elevator: c.elevator,
        stabilizer: c.stabilizer,
        aileron_left: c.aileron_left,
        aileron_right: c.aileron_right,
        rudder: c.rudder,
        spoiler: c.spoiler,
        gear: c.gear,
        p_hat: hat[0],
        q_hat: hat[1],
        r_hat: hat[2],
        alpha_dot_hat: hat[3],
        h_over_b: h_over_b_air(&af.aircraft, af.ground_frame(s.pos_ecef), &ad, m.cg),
    };
    let coeffs = af.aircraft.aero.coefficients_of(&inputs, part);
    let (f, mo) = af
        .aircraft
        .aero
        .loads_trig(&coeffs, ad.qbar, flow_trig(&ad), m.cg.to_array());
    let amb = EngineAmbient {
        pressure: ad.atm.p,
        temperature: ad.atm.t,
        mach: ad.mach,
        cas: ad.cas,
        altitude: ad.pos.h,
    };
    let mut tf = Vec3::ZERO;
    let mut tm = Vec3::ZERO;
    let mut prev = None;
    for (i, (e, st)) in af
        .aircraft
        .engines
        .iter()
        .zip(&af.state.engines)
        .enumerate()
    {
        let fraction = match held {
            Some(f) => f[i],
            None => e.thrust_fraction(st.n1),
        };
        let tmax = e.max_available_after(prev, &amb);
        prev = Some((e, tmax));
        let fv = e.direction * e.net_thrust_at_max(st, fraction, tmax);
        tf += fv;
        if part == Part::All {
            tm += (e.position - m.cg).cross(fv);
        }
    }
    if part == Part::Forces {
        tm = Vec3::new(f64::NAN, f64::NAN, f64::NAN);
    }
    LoadBreakdown {
        aero_force: Vec3::from_array(f),
        aero_moment: Vec3::from_array(mo),
        thrust_force: tf,
        thrust_moment: tm,
        coeffs,
    }
}

#[cfg(test)]
mod ground_frame_tests {
    use super::*;
    use environment::runway::Runway;
    use environment::wgs84;

    fn runway(lat_deg: f64, lon_deg: f64) -> RunwayFrame {
        Runway {
            lat: lat_deg.to_radians(),
            lon: lon_deg.to_radians(),
            elevation: 110.0,
            heading: 1.0,
            length: 4000.0,
            width: 45.0,
        }
        .frame()
    }

    fn a320() -> Airframe {
        let ac = crate::aircraft::Aircraft::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../data/aircraft/a320"
        )))
        .expect("a320 data");
        Airframe::new(ac, EarthModel::default())
    }

    fn at(lat_deg: f64, lon_deg: f64) -> Vec3 {
        wgs84::geodetic_to_ecef(Geodetic::new(
            lat_deg.to_radians(),
            lon_deg.to_radians(),
            500.0,
        ))
    }

    #[test]
    fn the_nearer_threshold_is_the_ground() {
        let mut af = a320();
        let dest = runway(50.0, 8.6);
        let dep = runway(52.4, 23.0);
        // Without a departure runway, the destination everywhere.
        af.runway = Some(dest);
        assert_eq!(af.ground_frame(at(52.4, 23.0)), Some(&dest));
        af.departure = Some(dep);
        assert_eq!(af.ground_frame(at(52.41, 22.95)), Some(&dep));
        assert_eq!(af.ground_frame(at(50.01, 8.7)), Some(&dest));
        // Only a departure runway.
        af.runway = None;
        assert_eq!(af.ground_frame(at(50.0, 8.6)), Some(&dep));
    }

    /// Far from the runway the tangent plane at its threshold is no ground: 390 km away it
    /// lies 11.9 km above the ellipsoid. Heights refer to the curved surface.
    #[test]
    fn ground_heights_follow_the_curved_earth_far_from_the_runway() {
        let mut af = a320();
        let dest = runway(50.0, 8.6);
        af.runway = Some(dest);
        // 3.5 deg of longitude east at 50 N: about 250 km; then 5.4 deg: about 390 km.
        for dlon in [3.5_f64, 5.4] {
            let g = Geodetic::new(50.0_f64.to_radians(), (8.6 + dlon).to_radians(), 12_000.0);
            af.state.body = af
                .eom
                .state_from(g, Vec3::ZERO, (0.0, 0.0, 0.0), Vec3::ZERO);
            let plane = dest.ecef_to_runway(af.state.body.pos_ecef).z;
            let k = af.runway_kinematics().expect("runway");
            assert!((k.pos.z + (12_000.0 - 110.0)).abs() < 1e-6, "{}", k.pos.z);
            // The plane height would be kilometres off (and below zero at 390 km).
            assert!(
                (plane - k.pos.z).abs() > 4000.0,
                "plane {plane}, curved {}",
                k.pos.z
            );
            let hb = af.h_over_b(&af.state.body, Vec3::ZERO);
            assert!(hb > 300.0, "h/b {hb}");
        }
    }
}

#[cfg(test)]
mod specific_force_tests {
    use super::*;
    use environment::runway::Runway;

    /// The forces-only evaluation behind the IMU output gives the specific force of the
    /// full load evaluation bit for bit: in cruise, and low over the runway in ground
    /// effect with the surfaces, flaps, gear, engines and an external force all acting.
    #[test]
    fn specific_force_equals_the_full_evaluation_bit_for_bit() {
        let ac = crate::aircraft::Aircraft::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../data/aircraft/a320"
        )))
        .expect("a320 data");
        let n_eng = ac.engines.len();
        let mut af = Airframe::new(ac, EarthModel::default());
        let rwy = Runway {
            lat: 0.87,
            lon: 0.15,
            elevation: 110.0,
            heading: 1.0,
            length: 4000.0,
            width: 45.0,
        };
        af.runway = Some(rwy.frame());
        af.controls.throttle = vec![0.6; n_eng];
        af.controls.reverse = vec![0.0; n_eng];
        for e in &mut af.state.engines {
            e.n1 = 0.8;
        }
        af.external.force = Vec3::new(-1200.0, 300.0, -45_000.0);
        let cases = [
            // (height, speed, pitch, elevator, aileron, rudder, flap, gear)
            (11_000.0, 230.0, 0.03, -0.01, 0.0, 0.0, 0.0, 0.0),
            (118.0, 70.0, 0.09, -0.08, 0.05, -0.03, 0.4, 1.0),
            (140.0, 75.0, 0.05, 0.02, -0.1, 0.06, 0.6, 1.0),
        ];
        for (h, v, pitch, elevator, aileron, rudder, flap, gear) in cases {
            af.state.body = af.eom.state_from(
                Geodetic::new(0.87, 0.15, h),
                Vec3::new(v * 1.0f64.cos(), v * 1.0f64.sin(), 1.5),
                (0.04, pitch, 0.98),
                Vec3::new(0.01, -0.02, 0.015),
            );
            af.state.alpha_dot = 0.01;
            af.controls.elevator = elevator;
            af.controls.aileron_left = -aileron;
            af.controls.aileron_right = aileron;
            af.controls.rudder = rudder;
            af.controls.flap = flap;
            af.controls.slat = flap;
            af.controls.gear = gear;
            let s = af.state.body;
            let m = af.mass_props();
            let b = af.load_breakdown(&s, &m);
            let full = (b.aero_force + b.thrust_force + af.external.force) / m.mass;
            let forces = af.specific_force(&s, &m);
            for (a, e) in forces.to_array().iter().zip(full.to_array()) {
                assert_eq!(
                    a.to_bits(),
                    e.to_bits(),
                    "h {h}: {forces:?} against {full:?}"
                );
            }
            assert!(b.aero_moment.norm() > 0.0);
            // The forces-only evaluation leaves the moments out (NaN), not at zero.
            let f = compute_loads(&mut af, &s, &m, None, Part::Forces);
            assert!(f.coeffs.c_roll.is_nan() && f.coeffs.cm.is_nan() && f.coeffs.cn.is_nan());
            assert!(f.aero_moment.x.is_nan() && f.thrust_moment.y.is_nan());
            assert_eq!(f.coeffs.cl.to_bits(), b.coeffs.cl.to_bits());
            assert_eq!(f.coeffs.cd.to_bits(), b.coeffs.cd.to_bits());
            assert_eq!(f.coeffs.cy.to_bits(), b.coeffs.cy.to_bits());
        }
    }
}

#[cfg(test)]
mod alpha_rate_tests {
    use super::alpha_rate;
    use std::f64::consts::PI;

    /// In reversed flow α sits at ±π and crosses from one sign to the other between steps:
    /// the rate is the small turn on the circle, not 2π/h.
    #[test]
    fn alpha_rate_is_taken_on_the_circle() {
        let h = 0.02;
        let (a0, a1) = (PI - 0.001, -PI + 0.002);
        let r = alpha_rate(a1, a0, h, true);
        assert!((r - 0.003 / h).abs() < 1e-9, "{r}");
        assert!((alpha_rate(a0, a1, h, true) + 0.003 / h).abs() < 1e-9);
        // Forward flow: the plain difference, bit for bit.
        let (b0, b1) = (0.05, 0.0512);
        assert_eq!(alpha_rate(b1, b0, h, true), (b1 - b0) / h);
        // Below the aerodynamic airspeed floor: no rate.
        assert_eq!(alpha_rate(a1, a0, h, false), 0.0);
    }
}
