//! Shared helpers: locating (or building) the example FMUs, scratch directories.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// The workspace root.
pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

const NEEDED: [&str; 3] = [
    "OscillatorMass.fmu",
    "OscillatorSpring.fmu",
    "BouncingBall.fmu",
];

fn has_all(dir: &Path) -> bool {
    NEEDED.iter().all(|f| dir.join(f).is_file())
}

/// Directory holding the example FMUs: `$MASTER_FMU_DIR`, `$CARGO_TARGET_DIR/fmu` or
/// `<workspace>/target/fmu` when they are there; otherwise they are built once with
/// `cargo xtask package` into a separate target directory (so the nested cargo never waits
/// on the outer build's lock).
pub fn fmu_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let mut candidates = Vec::new();
        if let Some(d) = std::env::var_os("MASTER_FMU_DIR") {
            candidates.push(PathBuf::from(d));
        }
        if let Some(d) = std::env::var_os("CARGO_TARGET_DIR") {
            candidates.push(PathBuf::from(d).join("fmu"));
        }
        candidates.push(workspace().join("target/fmu"));
        let target = std::env::var_os("CARGO_TARGET_DIR")
            .map(PathBuf::from)
            .unwrap_or_else(|| workspace().join("target"));
        let own = target.join("master-test-fmus");
        candidates.push(own.join("fmu"));
        if let Some(d) = candidates.iter().find(|d| has_all(d)) {
            return d.clone();
        }
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        eprintln!(
            "building the example FMUs into {} (cargo xtask package)",
            own.display()
        );
        let status = Command::new(cargo)
            .current_dir(workspace())
            .env("CARGO_TARGET_DIR", &own)
            .args([
                "run",
                "--quiet",
                "--release",
                "-p",
                "xtask",
                "--",
                "package",
            ])
            .status()
            .expect("run cargo xtask package");
        assert!(status.success(), "cargo xtask package failed");
        let dir = own.join("fmu");
        assert!(
            has_all(&dir),
            "cargo xtask package did not produce {NEEDED:?} in {}",
            dir.display()
        );
        dir
    })
}

/// A fresh scratch directory under Cargo's per-target temporary directory (left in place for
/// inspection; each run starts it afresh).
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("master-it-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Loads a scenario and points its FMU paths at [`fmu_dir`] (by file name).
pub fn load_scenario(path: &Path) -> master::Scenario {
    let mut s = master::Scenario::load(path).unwrap();
    retarget(&mut s);
    s
}

/// Parses scenario text (as `<dir>/<name>.toml`) and retargets its FMU paths.
pub fn parse_scenario(text: &str, dir: &Path, name: &str) -> master::Scenario {
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(&file, text).unwrap();
    let mut s = master::Scenario::load(&file).unwrap();
    retarget(&mut s);
    s
}

/// Points every FMU path at [`fmu_dir`], keeping the file name.
pub fn retarget(s: &mut master::Scenario) {
    for f in &mut s.fmus {
        let file = f.path.file_name().unwrap().to_owned();
        f.candidates = vec![fmu_dir().join(file)];
    }
}

/// Exact solution of the scenarios' oscillator (m = k = kc = 1, x1(0) = 1): (x1, x2).
pub fn exact(t: f64) -> (f64, f64) {
    let (a, b) = (t.cos(), (3f64.sqrt() * t).cos());
    ((a + b) / 2.0, (a - b) / 2.0)
}

/// The bouncing ball with the variable step (refined near the floor) and a stop condition
/// gated by the first bounce.
#[allow(dead_code)] // not every test binary that includes this module uses it
pub const BALL_SCENARIO: &str = r#"
name = "ball"
stop_time = 10.0
[step]
policy = "variable"
size = 0.05
min_size = 0.0005
refine_when = ["ball.h < 0.02"]
[stop]
condition = "ball.h < 0.3 and ball.v < 0"
after = "ball.bounces >= 1"
[output]
variables = ["ball.h", "ball.v", "ball.bounces"]
[[fmu]]
name = "ball"
path = "BouncingBall.fmu"
[fmu.parameters]
h0 = 1.0
e = 0.7
"#;
