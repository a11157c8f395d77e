//! The FMU crates of the workspace.
//!
//! To add an FMU crate: give it `examples/describe.rs` calling
//! `build_fmu_pack::describe_main::<YourModel>()` (dev-dependency
//! `build-fmu-pack`) and add its package name to [`PACKAGES`]. The packager
//! runs that example to get the model description from the same variable
//! table the binary is built from. xtask does not link the FMU crates itself:
//! each exports the same C symbols, so two of them cannot share one program.

use std::path::PathBuf;
use std::process::Command;

/// Package names of every FMU crate; the kit examples first.
pub const PACKAGES: &[&str] = &[
    "bouncing-ball",
    "oscillator-mass",
    "oscillator-spring",
    "gain",
    "fmu-airframe",
    "fmu-fcs",
    "fmu-gear",
    "fmu-actuators",
];

/// What the packager needs to know about one FMU crate.
pub struct FmuCrate {
    /// Cargo package name.
    pub package: &'static str,
    /// `modelIdentifier`.
    pub model_identifier: String,
    /// Workspace-relative resource paths.
    pub resources: Vec<String>,
    /// `modelDescription.xml`.
    pub xml: String,
    /// Generated variable documentation.
    pub docs: String,
    /// A kit example rather than a product FMU.
    pub example: bool,
}

/// Whether the package exists in this checkout.
fn present(package: &str) -> bool {
    let dir = if package.starts_with("fmu-") {
        "crates"
    } else {
        "crates/examples"
    };
    crate::package::root()
        .join(dir)
        .join(package)
        .join("examples/describe.rs")
        .exists()
}

/// Run the crate's `describe` example and read what it wrote.
pub fn describe(package: &'static str) -> Result<FmuCrate, String> {
    let out: PathBuf = crate::package::target_dir().join("describe").join(package);
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let st = Command::new(cargo)
        .current_dir(crate::package::root())
        .args([
            "run",
            "--release",
            "--quiet",
            "-p",
            package,
            "--example",
            "describe",
            "--",
        ])
        .arg(&out)
        .status()
        .map_err(|e| format!("cargo run: {e}"))?;
    if !st.success() {
        return Err(format!("describing {package} failed"));
    }
    let read = |f: &str| {
        std::fs::read_to_string(out.join(f)).map_err(|e| format!("{}: {e}", out.join(f).display()))
    };
    let info = read("info.txt")?;
    let mut model_identifier = String::new();
    let mut resources = Vec::new();
    for line in info.lines() {
        match line.split_once('=') {
            Some(("model_identifier", v)) => model_identifier = v.to_owned(),
            Some(("resource", v)) => resources.push(v.to_owned()),
            _ => {}
        }
    }
    Ok(FmuCrate {
        package,
        model_identifier,
        resources,
        xml: read("modelDescription.xml")?,
        docs: read("variables.md")?,
        example: !package.starts_with("fmu-"),
    })
}

/// Every FMU crate present in the workspace, described.
pub fn all() -> Result<Vec<FmuCrate>, String> {
    PACKAGES
        .iter()
        .filter(|p| present(p))
        .map(|p| describe(p))
        .collect()
}
