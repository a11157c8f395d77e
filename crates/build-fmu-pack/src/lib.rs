//! Packaging side of the export kit, kept out of the FMU binaries: the
//! `modelDescription.xml` writer, the generated variable documentation, and a
//! deterministic `.fmu` (zip) writer.
//!
//! Everything is derived from the model's [`build_fmu::CoSimModel`] constants, so
//! the XML and the binary come from the same source.

pub mod archive;
pub mod describe;
pub mod docs;

pub use archive::{FmuContents, write_fmu};
pub use describe::{ModelDescription, model_description};
pub use docs::variable_table_markdown;

/// Entry point of each FMU crate's `examples/describe.rs`: writes
/// `modelDescription.xml`, `variables.md` and `info.txt` (model identifier
/// and resource paths, one `key=value` per line) for `M` into the folder given
/// as the first argument. `cargo xtask package` runs it, so the packager gets
/// the description from the same variable table the binary is built from,
/// without linking several FMU crates (and their exported C symbols) into one
/// program.
pub fn describe_main<M: build_fmu::CoSimModel>() {
    let Some(dir) = std::env::args().nth(1) else {
        eprintln!("usage: describe <out-dir>");
        std::process::exit(2);
    };
    let dir = std::path::PathBuf::from(dir);
    let result = (|| -> Result<(), String> {
        std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let xml = model_description::<M>()?;
        std::fs::write(dir.join("modelDescription.xml"), xml).map_err(|e| e.to_string())?;
        std::fs::write(dir.join("variables.md"), variable_table_markdown::<M>())
            .map_err(|e| e.to_string())?;
        let mut info = format!("model_identifier={}\n", M::INFO.model_identifier);
        for r in M::RESOURCES {
            info.push_str(&format!("resource={r}\n"));
        }
        std::fs::write(dir.join("info.txt"), info).map_err(|e| e.to_string())
    })();
    if let Err(e) = result {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}
