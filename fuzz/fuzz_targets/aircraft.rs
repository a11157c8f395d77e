//! Aircraft data folders of the Airframe FMU: `fmu_airframe::aircraft::Aircraft::load`.
//!
//! Input: one selector byte, then the text of one file; the other files of the folder
//! are the shipped A320 ones (or the NESC sphere's, by selector), so each file is
//! fuzzed in a realistic context. The folder lives in the temp dir, one per process.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

const FILES: [&str; 4] = ["geometry.toml", "mass.toml", "engines.toml", "aero.toml"];

fn base() -> &'static PathBuf {
    static B: OnceLock<PathBuf> = OnceLock::new();
    B.get_or_init(|| {
        let d = std::env::temp_dir().join(format!("fuzz-aircraft-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    })
}

fuzz_target!(|data: &[u8]| {
    let Some((&sel, rest)) = data.split_first() else {
        return;
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/aircraft");
    let src = root.join(if sel & 0x80 != 0 {
        "nesc-sphere"
    } else {
        "a320"
    });
    let dir = base().join("ac");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for e in std::fs::read_dir(&src).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_file() {
            std::fs::copy(e.path(), dir.join(e.file_name())).unwrap();
        }
    }
    if sel & 0x40 != 0 {
        // aero.toml and a CSV table it may reference (`csv = "t.csv"`), split at a NUL.
        let cut = rest.iter().position(|&b| b == 0).unwrap_or(rest.len());
        std::fs::write(dir.join("aero.toml"), &rest[..cut]).unwrap();
        std::fs::write(dir.join("t.csv"), rest.get(cut + 1..).unwrap_or(&[])).unwrap();
    } else {
        let file = FILES[(sel & 0x3f) as usize % FILES.len()];
        std::fs::write(dir.join(file), rest).unwrap();
    }
    if let Err(e) = fmu_airframe::aircraft::Aircraft::load(&dir) {
        let msg = e.to_string();
        assert!(!msg.is_empty());
    }
});
