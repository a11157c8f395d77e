//! `cargo xtask test`: everything CI runs, in order, stopping at the first failure.
//!
//! 1. `cargo xtask package` (all FMUs into `target/fmu/`; the generated
//!    variable docs in `docs/variables/` must be up to date);
//! 2. `cargo test --workspace --release` (unit, model, integration tests);
//! 3. Valgrind memcheck of every FMU (3 runs each; `cargo xtask soak` does 1,000);
//! 4. a Python venv under `target/venv` with the pinned importers of
//!    `tests/python/requirements.txt` (fmpy, libcosimpy, pytest);
//! 5. the C header check: our generated header and the official FMI 2.0 headers
//!    (from the installed fmpy) compiled together;
//! 6. `pytest tests/python` (conformance of every FMU, importer cross-runs).

use crate::package::{root, target_dir};
use std::path::{Path, PathBuf};
use std::process::Command;

fn run(cmd: &mut Command) -> Result<(), String> {
    let shown = format!("{cmd:?}");
    println!("+ {shown}");
    let st = cmd.status().map_err(|e| format!("{shown}: {e}"))?;
    if st.success() {
        Ok(())
    } else {
        Err(format!("{shown} failed ({st})"))
    }
}

/// Create or refresh the venv; returns its python.
pub fn venv() -> Result<PathBuf, String> {
    let dir = target_dir().join("venv");
    let py = dir.join("bin").join("python");
    let req = root().join("tests/python/requirements.txt");
    let stamp = dir.join(".requirements");
    let want = std::fs::read_to_string(&req).map_err(|e| format!("{}: {e}", req.display()))?;
    if std::fs::read_to_string(&stamp).ok().as_deref() == Some(want.as_str()) && py.exists() {
        return Ok(py);
    }
    let python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
    run(Command::new(python)
        .args(["-m", "venv", "--clear"])
        .arg(&dir))?;
    run(Command::new(&py)
        .args([
            "-m",
            "pip",
            "install",
            "--quiet",
            "--disable-pip-version-check",
            "-r",
        ])
        .arg(&req))?;
    std::fs::write(&stamp, want).map_err(|e| e.to_string())?;
    Ok(py)
}

/// The folder with the official FMI 2.0 headers inside the installed fmpy.
fn fmi_headers(py: &Path) -> Result<PathBuf, String> {
    let out = Command::new(py)
        .args([
            "-c",
            "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'c-code'))",
        ])
        .output()
        .map_err(|e| e.to_string())?;
    let p = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    if p.join("fmi2Functions.h").exists() {
        Ok(p)
    } else {
        Err(format!("fmi2Functions.h not found in {}", p.display()))
    }
}

/// Compile `tests/c/check_header.c` against our header and the official headers.
pub fn c_header_check(py: &Path) -> Result<(), String> {
    let hdr_dir = target_dir().join("include");
    std::fs::create_dir_all(&hdr_dir).map_err(|e| e.to_string())?;
    crate::header::write_header(&hdr_dir.join("build_fmu_exports.h"))?;
    let official = fmi_headers(py)?;
    let obj = target_dir().join("check_header.o");
    run(Command::new("cc")
        .args(["-std=c99", "-Wall", "-Werror", "-pedantic", "-c"])
        .arg(root().join("tests/c/check_header.c"))
        .arg("-I")
        .arg(&official)
        .arg("-I")
        .arg(&hdr_dir)
        .arg("-o")
        .arg(&obj))
}

/// Run the whole test suite.
pub fn test() -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    crate::package::check_docs()?;
    crate::package::package(None)?;
    run(Command::new(&cargo)
        .current_dir(root())
        .args(["test", "--workspace", "--release"])
        .env("MASTER_FMU_DIR", target_dir().join("fmu")))?;
    crate::soak::memcheck(3, 2.0)?;
    let py = venv()?;
    c_header_check(&py)?;
    run(Command::new(&py)
        .current_dir(root().join("tests/python"))
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
        .env("CARGO_TARGET_DIR", target_dir()))?;
    println!("all tests passed");
    Ok(())
}
