//! Second half of the two-mass oscillator: mass 2 with its wall spring, and the
//! coupling spring and damper to mass 1.
//!
//! ```text
//!  wall ──k1,d1── [m1] ──kc,dc── [m2] ──k2,d2── wall
//!                  x1              x2
//! ```
//! m2·ẍ2 = −k2·x2 − d2·ẋ2 − kc·(x2 − x1) − dc·(ẋ2 − ẋ1).
//! Output `F` = kc·(x2 − x1) + dc·(ẋ2 − ẋ1) is the force on mass 1: it depends
//! directly on the inputs x1, v1 (declared feed-through), so the master must
//! step this FMU after `OscillatorMass` in Gauss-Seidel order. Inside a step the
//! inputs are held constant (zero-order hold, the standard co-simulation
//! assumption), which gives first-order convergence in the communication step.

use build_fmu::{
    CoSimModel, DefaultExperiment, FmuError, InstantiateContext, Log, ModelInfo, StepOk, Values,
    VarSpec,
};

/// Value references (Real namespace).
pub mod vr {
    /// Position of m2, m.
    pub const X: u32 = 0;
    /// Velocity of m2, m/s.
    pub const V: u32 = 1;
    /// Coupling force on m1, N.
    pub const F: u32 = 2;
    /// Position of m1 (input), m.
    pub const X1: u32 = 3;
    /// Velocity of m1 (input), m/s.
    pub const V1: u32 = 4;
    /// Mass 2, kg.
    pub const M: u32 = 5;
    /// Wall spring of m2, N/m.
    pub const K: u32 = 6;
    /// Wall damper of m2, N·s/m.
    pub const D: u32 = 7;
    /// Coupling spring, N/m.
    pub const KC: u32 = 8;
    /// Coupling damper, N·s/m.
    pub const DC: u32 = 9;
    /// Initial position, m.
    pub const X0: u32 = 10;
    /// Initial velocity, m/s.
    pub const V0: u32 = 11;
}

/// The variable table.
pub const VARIABLES: &[VarSpec] = &[
    VarSpec::real("x", vr::X)
        .output()
        .no_feedthrough()
        .unit("m")
        .describe("Position of mass 2"),
    VarSpec::real("v", vr::V)
        .output()
        .no_feedthrough()
        .unit("m/s")
        .describe("Velocity of mass 2"),
    VarSpec::real("F", vr::F)
        .output()
        .depends_on(&["x1", "v1"])
        .unit("N")
        .describe("Coupling force acting on mass 1"),
    VarSpec::real("x1", vr::X1)
        .input()
        .start_real(0.0)
        .range(-1e6, 1e6)
        .unit("m")
        .describe("Position of mass 1"),
    VarSpec::real("v1", vr::V1)
        .input()
        .start_real(0.0)
        .range(-1e6, 1e6)
        .unit("m/s")
        .describe("Velocity of mass 1"),
    VarSpec::real("m", vr::M)
        .parameter()
        .start_real(1.0)
        .range(1e-9, 1e12)
        .unit("kg")
        .describe("Mass 2"),
    VarSpec::real("k", vr::K)
        .parameter()
        .start_real(1.0)
        .range(0.0, 1e15)
        .unit("N/m")
        .describe("Spring of mass 2 to the wall"),
    VarSpec::real("d", vr::D)
        .parameter()
        .start_real(0.0)
        .range(0.0, 1e15)
        .unit("N.s/m")
        .describe("Damper of mass 2 to the wall"),
    VarSpec::real("kc", vr::KC)
        .parameter()
        .start_real(1.0)
        .range(0.0, 1e15)
        .unit("N/m")
        .describe("Coupling spring"),
    VarSpec::real("dc", vr::DC)
        .parameter()
        .start_real(0.0)
        .range(0.0, 1e15)
        .unit("N.s/m")
        .describe("Coupling damper"),
    VarSpec::real("x0", vr::X0)
        .parameter()
        .start_real(0.0)
        .range(-1e6, 1e6)
        .unit("m")
        .describe("Initial position of mass 2"),
    VarSpec::real("v0", vr::V0)
        .parameter()
        .start_real(0.0)
        .range(-1e6, 1e6)
        .unit("m/s")
        .describe("Initial velocity of mass 2"),
];

/// Largest internal RK4 step, s.
const DT_MAX: f64 = 1e-3;

/// Largest communication step: more would take over 10^7 internal steps.
const H_MAX: f64 = 1e4;

/// Mass 2 and the coupling spring.
#[derive(Debug, Clone, Default)]
pub struct OscillatorSpring {
    x: f64,
    v: f64,
}
snapshot::impl_snapshot!(OscillatorSpring { x, v });

/// Parameters of mass 2 and the coupling.
#[derive(Debug, Clone, Copy)]
struct Params {
    m: f64,
    k: f64,
    d: f64,
    kc: f64,
    dc: f64,
}

impl Params {
    fn from(v: &Values) -> Self {
        let r = &v.real;
        Params {
            m: r[vr::M as usize],
            k: r[vr::K as usize],
            d: r[vr::D as usize],
            kc: r[vr::KC as usize],
            dc: r[vr::DC as usize],
        }
    }
    /// Refuse parameters the fixed RK4 step cannot integrate stably: |λ| <= ω + c
    /// (ω² = (k + kc)/m, c = (d + dc)/m) must satisfy |λ| · DT_MAX <= 2.5.
    fn check_stiffness(&self) -> Result<(), FmuError> {
        let rate = ((self.k + self.kc) / self.m).sqrt() + (self.d + self.dc) / self.m;
        if rate * DT_MAX > 2.5 {
            return Err(FmuError::Error(format!(
                "m = {} kg, k = {} N/m, d = {} N.s/m, kc = {} N/m, dc = {} N.s/m: the oscillator \
                 is too stiff for the internal RK4 step of {DT_MAX} s (sqrt((k + kc)/m) + (d + dc)/m \
                 = {rate:e} 1/s, at most {:e})",
                self.m,
                self.k,
                self.d,
                self.kc,
                self.dc,
                2.5 / DT_MAX
            )));
        }
        Ok(())
    }

    fn accel(&self, x: f64, v: f64, x1: f64, v1: f64) -> f64 {
        (-self.k * x - self.d * v - self.kc * (x - x1) - self.dc * (v - v1)) / self.m
    }
}

impl OscillatorSpring {
    fn advance(&mut self, p: Params, x1: f64, v1: f64, h: f64) {
        let n = (h / DT_MAX).ceil().max(1.0) as usize;
        let dt = h / n as f64;
        for _ in 0..n {
            let (x, v) = (self.x, self.v);
            let a1 = p.accel(x, v, x1, v1);
            let (x2, v2) = (x + 0.5 * dt * v, v + 0.5 * dt * a1);
            let a2 = p.accel(x2, v2, x1, v1);
            let (x3, v3) = (x + 0.5 * dt * v2, v + 0.5 * dt * a2);
            let a3 = p.accel(x3, v3, x1, v1);
            let (x4, v4) = (x + dt * v3, v + dt * a3);
            let a4 = p.accel(x4, v4, x1, v1);
            self.x += dt / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4);
            self.v += dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
        }
    }

    fn write(&self, v: &mut Values) {
        let p = Params::from(v);
        let (x1, v1) = (v.real[vr::X1 as usize], v.real[vr::V1 as usize]);
        v.real[vr::X as usize] = self.x;
        v.real[vr::V as usize] = self.v;
        v.real[vr::F as usize] = p.kc * (self.x - x1) + p.dc * (self.v - v1);
    }
}

impl CoSimModel for OscillatorSpring {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "OscillatorSpring",
        model_name: "OscillatorSpring",
        description: "Mass 2 and the coupling spring of a two-mass oscillator (export kit example)",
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
        Params::from(v).check_stiffness()?;
        self.x = v.real[vr::X0 as usize];
        self.v = v.real[vr::V0 as usize];
        self.write(v);
        Ok(())
    }

    fn update_outputs(&mut self, v: &mut Values) {
        self.write(v);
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
        let p = Params::from(v);
        let (x1, v1) = (v.real[vr::X1 as usize], v.real[vr::V1 as usize]);
        self.advance(p, x1, v1, h);
        self.write(v);
        Ok(StepOk::Continue)
    }
}

build_fmu::export_fmu!(OscillatorSpring);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_valid() {
        build_fmu::check_model::<OscillatorSpring>().unwrap();
    }

    #[test]
    fn held_mass_one_gives_single_oscillator() {
        // x1 = 0 held: m2 on k2 + kc: ω² = (1 + 3)/1.
        let p = Params {
            m: 1.0,
            k: 1.0,
            d: 0.0,
            kc: 3.0,
            dc: 0.0,
        };
        let mut o = OscillatorSpring { x: 1.0, v: 0.0 };
        o.advance(p, 0.0, 0.0, 2.0);
        assert!((o.x - (2.0f64 * 2.0).cos()).abs() < 1e-10);
    }
}
