//! Deterministic `.fmu` archives: entries sorted by name, a fixed timestamp,
//! fixed permissions and deflate level, so the same inputs give byte-identical
//! files.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;
use zip::write::SimpleFileOptions;

/// The files of an FMU, by archive path (`/`-separated, no leading `/`).
#[derive(Debug, Default, Clone)]
pub struct FmuContents {
    files: BTreeMap<String, Vec<u8>>,
}

impl FmuContents {
    /// Add a file; `path` must be relative and use `/`.
    pub fn add(&mut self, path: &str, bytes: Vec<u8>) -> Result<(), String> {
        if path.starts_with('/')
            || path.contains('\\')
            || path
                .split('/')
                .any(|c| c == "." || c == ".." || c.is_empty())
        {
            return Err(format!("invalid archive path `{path}`"));
        }
        self.files.insert(path.to_owned(), bytes);
        Ok(())
    }

    /// Add every file below `dir` under the archive folder `prefix`.
    pub fn add_dir(&mut self, dir: &Path, prefix: &str) -> Result<(), String> {
        let mut stack = vec![(dir.to_path_buf(), prefix.trim_end_matches('/').to_owned())];
        while let Some((d, p)) = stack.pop() {
            let rd = std::fs::read_dir(&d).map_err(|e| format!("{}: {e}", d.display()))?;
            for entry in rd {
                let entry = entry.map_err(|e| format!("{}: {e}", d.display()))?;
                let name = entry.file_name().to_string_lossy().into_owned();
                let path = entry.path();
                let arch = if p.is_empty() {
                    name
                } else {
                    format!("{p}/{name}")
                };
                if path.is_dir() {
                    stack.push((path, arch));
                } else {
                    let bytes =
                        std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
                    self.add(&arch, bytes)?;
                }
            }
        }
        Ok(())
    }

    /// Archive paths, sorted.
    pub fn paths(&self) -> impl Iterator<Item = &str> {
        self.files.keys().map(String::as_str)
    }
}

/// Write the archive to `out`.
pub fn write_fmu(contents: &FmuContents, out: &Path) -> Result<(), String> {
    if let Some(parent) = out.parent() {
        std::fs::create_dir_all(parent).map_err(|e| format!("{}: {e}", parent.display()))?;
    }
    let file = std::fs::File::create(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .compression_level(Some(6))
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    for (path, bytes) in &contents.files {
        zip.start_file(path.as_str(), opts)
            .map_err(|e| format!("{}: {e}", out.display()))?;
        zip.write_all(bytes)
            .map_err(|e| format!("{}: {e}", out.display()))?;
    }
    zip.finish()
        .map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_inputs_give_identical_archives() {
        let dir = std::env::temp_dir().join(format!("bfp-{}", std::process::id()));
        let mut c = FmuContents::default();
        c.add("modelDescription.xml", b"<x/>".to_vec()).unwrap();
        c.add("binaries/linux64/A.so", vec![1, 2, 3]).unwrap();
        write_fmu(&c, &dir.join("a.fmu")).unwrap();
        write_fmu(&c, &dir.join("b.fmu")).unwrap();
        assert_eq!(
            std::fs::read(dir.join("a.fmu")).unwrap(),
            std::fs::read(dir.join("b.fmu")).unwrap()
        );
        assert!(c.add("/abs", vec![]).is_err());
        assert!(c.add("a\\b", vec![]).is_err());
        assert!(c.add("./a", vec![]).is_err());
        let _ = std::fs::remove_dir_all(dir);
    }
}
