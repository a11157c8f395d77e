//! The FMU crates of the workspace, linked as rlibs so their variable tables
//! (the single source of truth) produce the model descriptions in-process.

use build_fmu::{CoSimModel, ModelInfo};

/// What the packager needs to know about one FMU crate.
pub struct FmuCrate {
    /// Cargo package name.
    pub package: &'static str,
    /// Static model facts.
    pub info: ModelInfo,
    /// Workspace-relative resource paths.
    pub resources: &'static [&'static str],
    /// Writes `modelDescription.xml`.
    pub describe: fn() -> Result<String, String>,
    /// Writes the variable documentation.
    pub docs: fn() -> String,
    /// Whether this is a kit example (not a product FMU).
    pub example: bool,
}

const fn entry<M: CoSimModel>(package: &'static str, example: bool) -> FmuCrate {
    FmuCrate {
        package,
        info: M::INFO,
        resources: M::RESOURCES,
        describe: build_fmu_pack::model_description::<M>,
        docs: build_fmu_pack::variable_table_markdown::<M>,
        example,
    }
}

/// Every FMU crate present in the workspace.
pub fn all() -> Vec<FmuCrate> {
    vec![
        entry::<bouncing_ball::BouncingBall>("bouncing-ball", true),
        entry::<oscillator_mass::OscillatorMass>("oscillator-mass", true),
        entry::<oscillator_spring::OscillatorSpring>("oscillator-spring", true),
        entry::<gain::Gain>("gain", true),
        entry::<fmu_fcs::FlightControl>("fmu-fcs", false),
        entry::<fmu_gear::fmu::LandingGear>("fmu-gear", false),
        entry::<fmu_actuators::Actuators>("fmu-actuators", false),
    ]
}
