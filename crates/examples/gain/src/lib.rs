//! Twenty independent gains `y[i] = k · u[i]`: the trivial model of the ABI
//! benchmark (`cargo xtask bench`: one `fmi2DoStep` plus set/get of 20 reals)
//! and of the master's overhead measurement. Outputs depend directly on their
//! inputs (declared feed-through) and are updated lazily after a set.

use build_fmu::{
    CoSimModel, DefaultExperiment, FmuError, InstantiateContext, Log, ModelInfo, StepOk, Values,
    VarSpec,
};

/// Number of channels.
pub const N: usize = 20;

macro_rules! channels {
    ($($i:literal),*) => {
        /// The variable table: inputs `u[i]` at VR i, outputs `y[i]` at VR N + i, gain `k` at 2N.
        pub const VARIABLES: &[VarSpec] = &[
            $(VarSpec::real(concat!("u[", $i, "]"), $i).input().start_real(0.0).range(-1e150, 1e150).describe("Input channel"),)*
            $(VarSpec::real(concat!("y[", $i, "]"), N as u32 + $i).output().depends_on(&[concat!("u[", $i, "]")]).describe("Output channel, k · u"),)*
            VarSpec::real("k", 2 * N as u32).tunable().start_real(2.0).range(-1e150, 1e150).describe("Gain (|k|, |u| <= 1e150 keep k u finite)"),
        ];
    };
}
channels!(
    0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19
);

/// The gain model (stateless apart from a step counter).
#[derive(Debug, Clone, Default)]
pub struct Gain {
    steps: u64,
}
snapshot::impl_snapshot!(Gain { steps });

impl Gain {
    fn compute(v: &mut Values) {
        let k = v.real[2 * N];
        for i in 0..N {
            v.real[N + i] = k * v.real[i];
        }
    }
}

impl CoSimModel for Gain {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "Gain",
        model_name: "Gain",
        description: "Twenty gains y = k u (export kit benchmark model)",
        version: env!("CARGO_PKG_VERSION"),
        author: "fmu-aircraft contributors",
        license: "MIT OR Apache-2.0",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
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
        Self::compute(v);
        Ok(())
    }
    fn update_outputs(&mut self, v: &mut Values) {
        Self::compute(v);
    }
    fn do_step(
        &mut self,
        v: &mut Values,
        _t: f64,
        _h: f64,
        _log: &mut Log,
    ) -> Result<StepOk, FmuError> {
        self.steps += 1;
        Self::compute(v);
        Ok(StepOk::Continue)
    }
}

build_fmu::export_fmu!(Gain);

#[cfg(test)]
mod tests {
    use super::*;
    use build_fmu::harness::Harness;

    #[test]
    fn outputs_follow_inputs_immediately() {
        build_fmu::check_model::<Gain>().unwrap();
        let mut h = Harness::<Gain>::new(None).unwrap();
        h.init(0.0, None).unwrap();
        h.set_real("u[3]", 1.5).unwrap();
        assert_eq!(h.real("y[3]"), 3.0, "feed-through visible before the step");
        h.step(0.01).unwrap();
        h.set_real("k", -1.0).unwrap();
        assert_eq!(h.real("y[3]"), -1.5);
        assert!(h.set_real("y[0]", 1.0).is_err(), "outputs cannot be set");
    }

    /// `fmi2SetReal` refuses a non-finite or out-of-range value and keeps the previous
    /// one (each case on a fresh instance: a refusal puts the instance in the Error state);
    /// the limit itself is accepted.
    #[test]
    fn set_real_refuses_and_keeps_the_value() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 2e150, -2e150] {
            let mut h = Harness::<Gain>::new(None).unwrap();
            h.init(0.0, None).unwrap();
            h.set_real("u[1]", 0.25).unwrap();
            assert!(h.set_real("u[1]", bad).is_err(), "{bad} accepted");
            assert_eq!(h.real("y[1]"), 0.5, "after refusing {bad}");
        }
        let mut h = Harness::<Gain>::new(None).unwrap();
        h.init(0.0, None).unwrap();
        h.set_real("u[1]", 1e150).unwrap();
        assert_eq!(h.real("y[1]"), 2e150, "the limit itself is inside");
    }

    /// A batch with one refused value stores none of its values.
    #[test]
    fn set_real_batch_is_all_or_nothing() {
        let mut h = Harness::<Gain>::new(None).unwrap();
        h.init(0.0, None).unwrap();
        h.set_reals(&["u[0]", "u[2]"], &[0.5, 1.5]).unwrap();
        assert_eq!((h.real("y[0]"), h.real("y[2]")), (1.0, 3.0));
        assert!(h.set_reals(&["u[0]", "u[2]"], &[0.75, f64::NAN]).is_err());
        assert_eq!(
            (h.real("y[0]"), h.real("y[2]")),
            (1.0, 3.0),
            "nothing stored"
        );
        let mut h = Harness::<Gain>::new(None).unwrap();
        h.init(0.0, None).unwrap();
        assert!(
            h.set_reals(&["u[0]", "y[2]"], &[0.75, 0.0]).is_err(),
            "an output in the batch"
        );
        assert_eq!(h.real("y[0]"), 0.0, "nothing stored");
    }
}
