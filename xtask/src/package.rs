//! `cargo xtask package`: release cdylibs → `target/fmu/<Name>.fmu`.

use crate::fmus::FmuCrate;
use build_fmu_pack::FmuContents;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Workspace root (the parent of `xtask/`).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("workspace root")
        .to_path_buf()
}

/// Cargo's target directory.
pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target"))
}

/// Build the release cdylib of one crate with the link flags an FMU needs:
/// `-z nodelete` (no TLS destructors after dlclose, fmi-conformance §5.13) and
/// a statically linked libgcc.
fn build_cdylib(f: &FmuCrate) -> Result<PathBuf, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(cargo)
        .current_dir(root())
        .args([
            "rustc",
            "--release",
            "--quiet",
            "--lib",
            "--crate-type",
            "cdylib",
            "-p",
            f.package,
            "--",
        ])
        .args([
            "-C",
            "link-arg=-Wl,-z,nodelete",
            "-C",
            "link-arg=-static-libgcc",
        ])
        .status()
        .map_err(|e| format!("cargo rustc: {e}"))?;
    if !status.success() {
        return Err(format!("building {} failed", f.package));
    }
    let lib = target_dir()
        .join("release")
        .join(format!("lib{}.so", f.package.replace('-', "_")));
    if !lib.exists() {
        return Err(format!("{} was not produced", lib.display()));
    }
    Ok(lib)
}

/// Assemble the FMU file contents (binary built elsewhere).
pub fn contents(f: &FmuCrate, so: &Path) -> Result<FmuContents, String> {
    let id = &f.model_identifier;
    let mut c = FmuContents::default();
    c.add("modelDescription.xml", f.xml.clone().into_bytes())?;
    c.add(
        &format!("binaries/linux64/{id}.so"),
        std::fs::read(so).map_err(|e| format!("{}: {e}", so.display()))?,
    )?;
    // A Windows DLL built elsewhere can be merged: put it at target/fmu/win64/<id>.dll.
    let dll = target_dir()
        .join("fmu")
        .join("win64")
        .join(format!("{id}.dll"));
    if dll.exists() {
        c.add(
            &format!("binaries/win64/{id}.dll"),
            std::fs::read(&dll).map_err(|e| e.to_string())?,
        )?;
    }
    c.add("documentation/variables.md", f.docs.clone().into_bytes())?;
    for r in &f.resources {
        let src = root().join(r);
        let rel = r.strip_prefix("data/").unwrap_or(r);
        if src.is_dir() {
            c.add_dir(&src, &format!("resources/{rel}"))?;
        } else {
            let bytes =
                std::fs::read(&src).map_err(|e| format!("resource {}: {e}", src.display()))?;
            c.add(&format!("resources/{rel}"), bytes)?;
        }
    }
    Ok(c)
}

/// Package every FMU crate; returns the written paths.
pub fn package(only: Option<&str>) -> Result<Vec<PathBuf>, String> {
    let out_dir = target_dir().join("fmu");
    let mut written = Vec::new();
    for f in crate::fmus::all()? {
        if only.is_some_and(|o| o != f.model_identifier && o != f.package) {
            continue;
        }
        let so = build_cdylib(&f)?;
        let c = contents(&f, &so)?;
        let path = out_dir.join(format!("{}.fmu", f.model_identifier));
        build_fmu_pack::write_fmu(&c, &path)?;
        println!("packaged {}", path.display());
        written.push(path);
    }
    Ok(written)
}

/// Where the generated variable tables of the product FMUs live in the docs.
pub fn docs_path(f: &FmuCrate) -> PathBuf {
    root()
        .join("docs")
        .join("variables")
        .join(format!("{}.md", f.model_identifier))
}

/// `cargo xtask docs`: regenerate `docs/variables/<Name>.md` for every product FMU.
pub fn write_docs() -> Result<(), String> {
    for f in crate::fmus::all()?.into_iter().filter(|f| !f.example) {
        let p = docs_path(&f);
        std::fs::create_dir_all(p.parent().expect("docs dir")).map_err(|e| e.to_string())?;
        std::fs::write(&p, &f.docs).map_err(|e| format!("{}: {e}", p.display()))?;
        println!("wrote {}", p.display());
    }
    Ok(())
}

/// Fail when a committed variable table differs from the generated one.
pub fn check_docs() -> Result<(), String> {
    for f in crate::fmus::all()?.into_iter().filter(|f| !f.example) {
        let p = docs_path(&f);
        let have = std::fs::read_to_string(&p).unwrap_or_default();
        if have != f.docs {
            return Err(format!(
                "{} is out of date: run `cargo xtask docs` and commit",
                p.display()
            ));
        }
    }
    Ok(())
}
