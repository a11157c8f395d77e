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

/// The NASA NESC check-case data (NASA/TM-2015-218675, the team's `shared/nesc`): `$NESC_DATA`,
/// else `shared/nesc` beside the workspace or inside it, else this workplace's
/// `/work/shared/nesc`. When none exists the first candidate is returned, so a test reading
/// it fails naming that path.
pub fn nesc_dir() -> PathBuf {
    if let Some(d) = std::env::var_os("NESC_DATA").filter(|d| !d.is_empty()) {
        return PathBuf::from(d);
    }
    let root = workspace_root();
    let candidates = [
        root.join("../shared/nesc"),
        root.join("shared/nesc"),
        PathBuf::from("/work/shared/nesc"),
    ];
    candidates
        .iter()
        .find(|c| c.is_dir())
        .unwrap_or(&candidates[0])
        .clone()
}
