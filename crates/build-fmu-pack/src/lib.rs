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
