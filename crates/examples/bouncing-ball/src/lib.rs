//! A bouncing ball, the smallest complete FMU of the export kit: a point mass
//! falling under constant gravity and bouncing on the ground with a
//! coefficient of restitution.
//!
//! Physics: ḣ = v, v̇ = g (g < 0, upwards positive). At ground contact (h = 0
//! while falling) the speed reverses and is scaled by `e`. Below
//! `v_min` = 0.1 m/s the ball comes to rest. Contacts are located exactly
//! inside a step (the motion is a parabola), so the result does not depend on
//! the communication step.
//!
//! This crate shows the pattern every FMU crate follows: physics in plain
//! Rust, a [`VARIABLES`] table, a [`build_fmu::CoSimModel`] impl that copies
//! between the table's values and the physics, and one `export_fmu!` line.

use build_fmu::{
    CoSimModel, DefaultExperiment, FmuError, InstantiateContext, Log, ModelInfo, StepOk, Values,
    VarSpec,
};

/// Value references (Real namespace).
pub mod vr {
    /// Height, m.
    pub const H: u32 = 0;
    /// Velocity, m/s.
    pub const V: u32 = 1;
    /// Gravity, m/s².
    pub const G: u32 = 2;
    /// Coefficient of restitution.
    pub const E: u32 = 3;
    /// Initial height, m.
    pub const H0: u32 = 4;
    /// Number of bounces (Integer namespace).
    pub const BOUNCES: u32 = 0;
}

/// The variable table.
pub const VARIABLES: &[VarSpec] = &[
    VarSpec::real("h", vr::H)
        .output()
        .no_feedthrough()
        .unit("m")
        .display("ft")
        .describe("Height of the ball above the ground"),
    VarSpec::real("v", vr::V)
        .output()
        .no_feedthrough()
        .unit("m/s")
        .describe("Vertical velocity, positive up"),
    VarSpec::real("g", vr::G)
        .parameter()
        .start_real(-9.81)
        .range(-100.0, 0.0)
        .unit("m/s2")
        .describe("Gravity acceleration, positive up"),
    VarSpec::real("e", vr::E)
        .tunable()
        .start_real(0.7)
        .range(0.0, 1.0)
        .unit("1")
        .describe("Coefficient of restitution"),
    VarSpec::real("h0", vr::H0)
        .parameter()
        .start_real(1.0)
        .range(0.0, 1e6)
        .unit("m")
        .describe("Initial height"),
    VarSpec::integer("bounces", vr::BOUNCES)
        .output()
        .no_feedthrough()
        .describe("Number of ground contacts so far"),
];

/// Speed below which the ball rests on the ground, m/s.
const V_MIN: f64 = 0.1;

/// The bouncing ball.
#[derive(Debug, Clone, Default)]
pub struct BouncingBall {
    h: f64,
    v: f64,
    bounces: i32,
}
snapshot::impl_snapshot!(BouncingBall { h, v, bounces });

impl BouncingBall {
    /// Advance the exact parabola by `dt`, with every contact located exactly.
    fn advance(&mut self, g: f64, e: f64, mut dt: f64) {
        while dt > 0.0 {
            if self.h <= 0.0 && self.v.abs() < V_MIN && g <= 0.0 {
                self.h = 0.0;
                self.v = 0.0;
                return;
            }
            // Time to the next contact: h + v t + g t²/2 = 0, the positive root.
            let disc = self.v * self.v - 2.0 * g * self.h;
            let t_hit = if g < 0.0 && disc >= 0.0 {
                let r = (-self.v - disc.sqrt()) / g;
                if r > 1e-12 { r } else { f64::INFINITY }
            } else {
                f64::INFINITY
            };
            if t_hit > dt {
                self.h += self.v * dt + 0.5 * g * dt * dt;
                self.v += g * dt;
                return;
            }
            let v_hit = self.v + g * t_hit;
            self.h = 0.0;
            self.v = -e * v_hit;
            self.bounces += 1;
            dt -= t_hit;
        }
    }
}

impl CoSimModel for BouncingBall {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "BouncingBall",
        model_name: "BouncingBall",
        description: "A ball bouncing on the ground (export kit example)",
        version: env!("CARGO_PKG_VERSION"),
        author: "fmu-aircraft contributors",
        license: "MIT OR Apache-2.0",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 3.0,
            step_size: 0.01,
        },
        variable_step: true,
    };
    const VARIABLES: &'static [VarSpec] = VARIABLES;

    fn instantiate(_ctx: &InstantiateContext) -> Result<Self, String> {
        Ok(Self::default())
    }

    fn exit_initialization(
        &mut self,
        v: &mut Values,
        _t0: f64,
        _log: &mut Log,
    ) -> Result<(), FmuError> {
        self.h = v.real[vr::H0 as usize];
        self.v = 0.0;
        self.bounces = 0;
        self.write(v);
        Ok(())
    }

    fn do_step(
        &mut self,
        v: &mut Values,
        _t: f64,
        h: f64,
        _log: &mut Log,
    ) -> Result<StepOk, FmuError> {
        self.advance(v.real[vr::G as usize], v.real[vr::E as usize], h);
        self.write(v);
        Ok(StepOk::Continue)
    }
}

impl BouncingBall {
    fn write(&self, v: &mut Values) {
        v.real[vr::H as usize] = self.h;
        v.real[vr::V as usize] = self.v;
        v.int[vr::BOUNCES as usize] = self.bounces;
    }
}

build_fmu::export_fmu!(BouncingBall);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_valid() {
        build_fmu::check_model::<BouncingBall>().unwrap();
    }

    /// `fmi2SetReal` follows the table's causality and variability: a fixed parameter
    /// (`g`) is settable before initialization and refused after it, a tunable one (`e`)
    /// in both, an output (`h`) in neither; a value outside [min, max] is refused.
    #[test]
    fn set_real_follows_causality_and_variability() {
        use build_fmu::harness::Harness;
        let fresh = || Harness::<BouncingBall>::new(None).unwrap();
        let mut b = fresh();
        b.set_real("g", -3.71).unwrap();
        b.set_real("e", 0.5).unwrap();
        assert!(
            b.set_real("h", 2.0).is_err(),
            "output before initialization"
        );
        let mut b = fresh();
        assert!(b.set_real("g", 1.0).is_err(), "g above its max 0");
        let mut b = fresh();
        b.set_real("g", -3.71).unwrap();
        b.init(0.0, None).unwrap();
        b.step(0.01).unwrap();
        b.set_real("e", 0.6).unwrap();
        assert_eq!(b.real("e"), 0.6);
        assert!(
            b.set_real("g", -9.81).is_err(),
            "fixed parameter after initialization"
        );
        let mut b = fresh();
        b.init(0.0, None).unwrap();
        b.step(0.01).unwrap();
        assert!(b.set_real("e", 1.5).is_err(), "e above its max 1");
        let mut b = fresh();
        b.init(0.0, None).unwrap();
        b.step(0.01).unwrap();
        assert!(b.set_real("h", 2.0).is_err(), "output after initialization");
    }

    #[test]
    fn first_contact_at_free_fall_time() {
        // Dropped from 1 m: contact at t = sqrt(2 h / g) = 0.451524 s with v = -4.42945 m/s.
        let mut b = BouncingBall {
            h: 1.0,
            v: 0.0,
            bounces: 0,
        };
        b.advance(-9.81, 0.7, 0.451);
        assert_eq!(b.bounces, 0);
        b.advance(-9.81, 0.7, 0.001);
        assert_eq!(b.bounces, 1);
        let t_hit = (2.0f64 / 9.81).sqrt();
        let v_after = 0.7 * 9.81 * t_hit;
        let dt = 0.452 - t_hit;
        assert!((b.v - (v_after - 9.81 * dt)).abs() < 1e-12);
    }

    #[test]
    fn result_independent_of_step() {
        let run = |n: usize| {
            let mut b = BouncingBall {
                h: 1.0,
                v: 0.0,
                bounces: 0,
            };
            for _ in 0..n {
                b.advance(-9.81, 0.7, 2.0 / n as f64);
            }
            (b.h, b.v, b.bounces)
        };
        let (h1, v1, n1) = run(10);
        let (h2, v2, n2) = run(1000);
        assert_eq!(n1, n2);
        assert!((h1 - h2).abs() < 1e-9 && (v1 - v2).abs() < 1e-9);
    }
}
