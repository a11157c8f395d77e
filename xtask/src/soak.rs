//! Memory checks: every packaged FMU under Valgrind memcheck, instantiate →
//! run → save/restore state → free, repeated. `cargo xtask test` runs a small
//! count; `cargo xtask soak` the full 1,000 runs of 10 s per FMU.

use crate::package::{root, target_dir};
use std::process::Command;

/// Make sure valgrind is there (Debian package `valgrind`; installed with apt when missing).
fn ensure_valgrind() -> Result<(), String> {
    let have = Command::new("valgrind")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if have {
        return Ok(());
    }
    println!("valgrind missing: installing the Debian package");
    let ok = Command::new("apt-get")
        .args(["install", "-y", "-q", "valgrind"])
        .env("DEBIAN_FRONTEND", "noninteractive")
        .status()
        .is_ok_and(|s| s.success());
    if ok {
        Ok(())
    } else {
        Err("valgrind is not installed and `apt-get install valgrind` failed".into())
    }
}

/// Run the soak driver under memcheck for every packaged FMU.
pub fn memcheck(count: usize, seconds: f64) -> Result<(), String> {
    ensure_valgrind()?;
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let st = Command::new(cargo)
        .current_dir(root())
        .args([
            "build",
            "--release",
            "--quiet",
            "-p",
            "tests",
            "--bin",
            "fmu-soak",
        ])
        .status()
        .map_err(|e| e.to_string())?;
    if !st.success() {
        return Err("building fmu-soak failed".into());
    }
    let driver = target_dir().join("release").join("fmu-soak");
    let mut fmus: Vec<_> = std::fs::read_dir(target_dir().join("fmu"))
        .map_err(|e| e.to_string())?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "fmu"))
        .collect();
    fmus.sort();
    for fmu in fmus {
        let out = Command::new("valgrind")
            .args([
                "--leak-check=full",
                "--show-leak-kinds=definite,indirect",
                "--errors-for-leak-kinds=definite,indirect",
                "--error-exitcode=99",
                "-q",
            ])
            .arg(&driver)
            .arg(&fmu)
            .arg(count.to_string())
            .arg(seconds.to_string())
            .output()
            .map_err(|e| format!("valgrind: {e} (install the Debian package valgrind)"))?;
        let text = format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        if !out.status.success() {
            return Err(format!("memcheck failed for {}:\n{text}", fmu.display()));
        }
        println!("memcheck clean: {}", text.trim());
    }
    Ok(())
}
