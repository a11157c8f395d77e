//! End-to-end tests and benchmarks across the packaged FMUs (`target/fmu/*.fmu`,
//! written by `cargo xtask package`).

use std::path::PathBuf;

/// Folder of the packaged FMUs.
pub fn fmu_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("target"));
    target.join("fmu")
}

/// The workspace root.
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("workspace root")
        .to_path_buf()
}

/// Path of a packaged FMU, or `None` when it has not been packaged yet.
pub fn packaged(name: &str) -> Option<PathBuf> {
    let p = fmu_dir().join(format!("{name}.fmu"));
    p.exists().then_some(p)
}
