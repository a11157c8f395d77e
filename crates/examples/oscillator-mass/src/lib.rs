//! First half of the two-mass oscillator: mass 1 on a spring and damper to the
//! wall, pushed by the coupling force from the other half.
//!
//! ```text
//!  wall ──k1,d1── [m1] ──kc,dc── [m2] ──k2,d2── wall
//!                  x1              x2
//! ```
//! m1·ẍ1 = −k1·x1 − d1·ẋ1 + F, where F is the input (the coupling force on m1,
//! computed by `OscillatorSpring`). Outputs x1, v1 are states: no direct
//! feed-through. Integration: classical RK4 with substeps of at most 1 ms, so
//! the internal error (≈ 1e-13) is far below the coupling error under study.

use build_fmu::{
    CoSimModel, DefaultExperiment, FmuError, InstantiateContext, Log, ModelInfo, StepOk, Values,
    VarSpec,
};

/// Value references (Real namespace).
pub mod vr {
    /// Position of m1, m.
    pub const X: u32 = 0;
    /// Velocity of m1, m/s.
    pub const V: u32 = 1;
    /// Coupling force on m1, N.
    pub const F: u32 = 2;
    /// Mass, kg.
    pub const M: u32 = 3;
    /// Wall spring stiffness, N/m.
    pub const K: u32 = 4;
    /// Wall damper, N·s/m.
    pub const D: u32 = 5;
    /// Initial position, m.
    pub const X0: u32 = 6;
    /// Initial velocity, m/s.
    pub const V0: u32 = 7;
}

/// The variable table.
pub const VARIABLES: &[VarSpec] = &[
    VarSpec::real("x", vr::X)
        .output()
        .no_feedthrough()
        .unit("m")
        .describe("Position of mass 1"),
    VarSpec::real("v", vr::V)
        .output()
        .no_feedthrough()
        .unit("m/s")
        .describe("Velocity of mass 1"),
    VarSpec::real("F", vr::F)
        .input()
        .start_real(0.0)
        .range(-1e15, 1e15)
        .unit("N")
        .describe("Coupling force acting on mass 1"),
    VarSpec::real("m", vr::M)
        .parameter()
        .start_real(1.0)
        .range(1e-9, 1e12)
        .unit("kg")
        .describe("Mass 1"),
    VarSpec::real("k", vr::K)
        .parameter()
        .start_real(1.0)
        .range(0.0, 1e15)
        .unit("N/m")
        .describe("Spring to the wall"),
    VarSpec::real("d", vr::D)
        .parameter()
        .start_real(0.0)
        .range(0.0, 1e15)
        .unit("N.s/m")
        .describe("Damper to the wall"),
    VarSpec::real("x0", vr::X0)
        .parameter()
        .start_real(1.0)
        .range(-1e6, 1e6)
        .unit("m")
        .describe("Initial position"),
    VarSpec::real("v0", vr::V0)
        .parameter()
        .start_real(0.0)
        .range(-1e6, 1e6)
        .unit("m/s")
        .describe("Initial velocity"),
];

/// Largest internal RK4 step, s.
const DT_MAX: f64 = 1e-3;

/// Mass 1 of the oscillator.
#[derive(Debug, Clone, Default)]
pub struct OscillatorMass {
    x: f64,
    v: f64,
}
snapshot::impl_snapshot!(OscillatorMass { x, v });

/// Largest communication step: more would take over 10^7 internal steps.
const H_MAX: f64 = 1e4;

/// Refuse parameters the fixed RK4 step cannot integrate stably: the fastest
/// eigenvalue |λ| <= ω + c (ω² = k/m, c = d/m) must satisfy |λ| · DT_MAX <= 2.5
/// (RK4's stability limit is 2.78 on the real and 2.83 on the imaginary axis).
fn check_stiffness(m: f64, k: f64, d: f64) -> Result<(), FmuError> {
    let rate = (k / m).sqrt() + d / m;
    if rate * DT_MAX > 2.5 {
        return Err(FmuError::Error(format!(
            "m = {m} kg, k = {k} N/m, d = {d} N.s/m: the oscillator is too stiff for the \
             internal RK4 step of {DT_MAX} s (sqrt(k/m) + d/m = {rate:e} 1/s, at most {:e})",
            2.5 / DT_MAX
        )));
    }
    Ok(())
}

/// Acceleration of a mass on a wall spring and damper with an external force.
fn accel(x: f64, v: f64, m: f64, k: f64, d: f64, f: f64) -> f64 {
    (-k * x - d * v + f) / m
}

impl OscillatorMass {
    /// Integrate over `h` with the force held constant (RK4, substeps ≤ 1 ms).
    pub fn advance(&mut self, m: f64, k: f64, d: f64, f: f64, h: f64) {
        let n = (h / DT_MAX).ceil().max(1.0) as usize;
        let dt = h / n as f64;
        for _ in 0..n {
            let (x, v) = (self.x, self.v);
            let a1 = accel(x, v, m, k, d, f);
            let (x2, v2) = (x + 0.5 * dt * v, v + 0.5 * dt * a1);
            let a2 = accel(x2, v2, m, k, d, f);
            let (x3, v3) = (x + 0.5 * dt * v2, v + 0.5 * dt * a2);
            let a3 = accel(x3, v3, m, k, d, f);
            let (x4, v4) = (x + dt * v3, v + dt * a3);
            let a4 = accel(x4, v4, m, k, d, f);
            self.x += dt / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4);
            self.v += dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
        }
    }
}

impl CoSimModel for OscillatorMass {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "OscillatorMass",
        model_name: "OscillatorMass",
        description: "Mass 1 of a two-mass oscillator, driven by a coupling force (export kit example)",
        version: env!("CARGO_PKG_VERSION"),
        author: "fmu-aircraft contributors",
        license: "MIT OR Apache-2.0",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 10.0,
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
        let r = &v.real;
        check_stiffness(r[vr::M as usize], r[vr::K as usize], r[vr::D as usize])?;
        self.x = v.real[vr::X0 as usize];
        self.v = v.real[vr::V0 as usize];
        v.real[vr::X as usize] = self.x;
        v.real[vr::V as usize] = self.v;
        Ok(())
    }

    fn do_step(
        &mut self,
        v: &mut Values,
        _t: f64,
        h: f64,
        _log: &mut Log,
    ) -> Result<StepOk, FmuError> {
        if h > H_MAX {
            return Err(FmuError::Error(format!(
                "communication step h = {h:e} s is longer than {H_MAX:e} s (10^7 internal steps)"
            )));
        }
        let r = &v.real;
        self.advance(
            r[vr::M as usize],
            r[vr::K as usize],
            r[vr::D as usize],
            r[vr::F as usize],
            h,
        );
        v.real[vr::X as usize] = self.x;
        v.real[vr::V as usize] = self.v;
        Ok(StepOk::Continue)
    }
}

build_fmu::export_fmu!(OscillatorMass);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_valid() {
        build_fmu::check_model::<OscillatorMass>().unwrap();
    }

    #[test]
    fn free_oscillation_matches_cosine() {
        // m = 1, k = 4: ω = 2 rad/s, x(t) = cos 2t.
        let mut o = OscillatorMass { x: 1.0, v: 0.0 };
        for _ in 0..100 {
            o.advance(1.0, 4.0, 0.0, 0.0, 0.05);
        }
        assert!((o.x - (2.0f64 * 5.0).cos()).abs() < 1e-10, "{}", o.x);
        assert!((o.v + 2.0 * (2.0f64 * 5.0).sin()).abs() < 1e-10);
    }

    #[test]
    fn constant_force_gives_static_deflection() {
        // Heavily damped: x → F/k.
        let mut o = OscillatorMass { x: 0.0, v: 0.0 };
        o.advance(1.0, 10.0, 20.0, 5.0, 50.0);
        assert!((o.x - 0.5).abs() < 1e-9);
    }
}
