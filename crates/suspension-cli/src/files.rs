//! Output files: CSV cells, the `-` convention for stdout, and writing a file whole.

use crate::error::CliError;
use crate::output::fmt_shortest;
use std::path::Path;

/// A CSV field: as it is, or quoted when it holds a comma, a quote or a line break.
pub fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// A CSV number: shortest round-trip decimal; empty for a missing or non-finite value.
pub fn csv_number(v: Option<f64>) -> String {
    match v {
        Some(x) if x.is_finite() => fmt_shortest(x),
        _ => String::new(),
    }
}

/// True when a `--csv` destination is standard output.
pub fn is_stdout(destination: &str) -> bool {
    destination == "-"
}

/// Write `contents` to `path`; `what` names the file in the message (e.g. `CSV`).
pub fn write_file(path: &Path, contents: &str, what: &str) -> Result<(), CliError> {
    write_atomically(path, contents.as_bytes()).map_err(|e| {
        CliError::input(format!(
            "cannot write the {what} file '{}': {e}",
            path.display()
        ))
        .with_hint("give a path in an existing, writable directory")
    })
}

/// Check, before any work or any write, that each output can be written: its directory
/// exists and the path is not a directory. So a bad `--csv` cannot fail after `--plot`
/// has already replaced its file. `plot` is a path; `csv` may be `-` (standard output).
pub fn check_outputs(plot: Option<&Path>, csv: Option<&str>) -> Result<(), CliError> {
    let csv = csv.filter(|d| !is_stdout(d)).map(Path::new);
    for (path, what) in [(plot, "plot"), (csv, "CSV")] {
        let Some(path) = path else { continue };
        let directory = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let problem = if !directory.is_dir() {
            Some(format!(
                "its directory '{}' does not exist",
                directory.display()
            ))
        } else if path.is_dir() {
            Some("it is a directory".to_string())
        } else {
            None
        };
        if let Some(problem) = problem {
            return Err(CliError::input(format!(
                "cannot write the {what} file '{}': {problem}",
                path.display()
            ))
            .with_hint("give a path in an existing, writable directory; nothing was written"));
        }
    }
    Ok(())
}

/// Write `contents` to `path` whole or not at all: into a temporary file beside it
/// (`.NAME.PID.tmp`, the same directory, so the rename cannot cross file systems), then
/// renamed over `path`. On any failure (a full disk, a closed directory) the temporary file
/// is removed and an existing `path` is left as it was.
pub fn write_atomically(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let mut file = AtomicFile::create(path)?;
    file.writer().write_all(contents)?;
    file.commit()
}

/// An output file written whole or not at all, row by row (a streamed CSV): the rows go
/// through a buffer to a temporary file beside `path`; [`AtomicFile::commit`] flushes,
/// syncs and renames it over `path`. Dropped without a commit (an error, a failed run),
/// the temporary file is removed and an existing `path` is left as it was.
pub struct AtomicFile {
    temporary: std::path::PathBuf,
    target: std::path::PathBuf,
    writer: Option<std::io::BufWriter<std::fs::File>>,
}

impl AtomicFile {
    /// Create the temporary file of `path`.
    pub fn create(path: &Path) -> std::io::Result<AtomicFile> {
        let name = path
            .file_name()
            .map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
        let temporary = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
        let file = std::fs::File::create(&temporary)?;
        Ok(AtomicFile {
            temporary,
            target: path.to_path_buf(),
            writer: Some(std::io::BufWriter::with_capacity(1 << 20, file)),
        })
    }

    /// The buffered writer of the temporary file.
    pub fn writer(&mut self) -> &mut std::io::BufWriter<std::fs::File> {
        self.writer
            .as_mut()
            .expect("the writer is present until commit consumes the file")
    }

    /// Flush and sync the temporary file and rename it over the target.
    pub fn commit(mut self) -> std::io::Result<()> {
        let writer = self
            .writer
            .take()
            .expect("the writer is present until commit consumes the file");
        let file = writer.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        drop(file);
        std::fs::rename(&self.temporary, &self.target)
        // On an error, drop removes the temporary file.
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        // Committed: the temporary was renamed and no longer exists; otherwise remove it.
        drop(self.writer.take());
        let _ = std::fs::remove_file(&self.temporary);
    }
}

/// Write a CSV number as [`csv_number`] does, without allocating (the streamed CSV's hot
/// path): shortest round-trip decimal, in exponent form outside [1e−3, 1e6); nothing for
/// a missing or non-finite value.
pub fn write_csv_number(w: &mut impl std::io::Write, v: Option<f64>) -> std::io::Result<()> {
    match v {
        Some(x) if x.is_finite() => {
            let a = x.abs();
            if a == 0.0 || (1e-3..1e6).contains(&a) {
                write!(w, "{x}")
            } else {
                write!(w, "{x:e}")
            }
        }
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streamed_numbers_are_the_csv_numbers() {
        for v in [
            0.0,
            -0.0,
            1e-3,
            9.99e-4,
            123.456,
            1e6,
            -2.5e-7,
            1.0 / 3.0,
            f64::NAN,
        ] {
            let mut out = Vec::new();
            write_csv_number(&mut out, Some(v)).unwrap();
            assert_eq!(String::from_utf8(out).unwrap(), csv_number(Some(v)), "{v}");
        }
    }

    #[test]
    fn csv_cells() {
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"x\""), "\"say \"\"x\"\"\"");
        assert_eq!(csv_number(None), "");
        assert_eq!(csv_number(Some(f64::NAN)), "");
        assert_eq!(csv_number(Some(0.25)), "0.25");
    }

    #[test]
    fn atomic_writes_replace_whole_or_leave_untouched() {
        let dir = std::env::temp_dir().join(format!("suspension-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("out.csv");
        write_atomically(&path, b"a,b\n1,2\n").unwrap();
        write_atomically(&path, b"a,b\n3,4\n").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "a,b\n3,4\n");
        // A target that cannot be replaced (a directory): the old content stays and no
        // temporary file is left behind.
        let blocked = dir.join("blocked");
        std::fs::create_dir_all(blocked.join("inner")).unwrap();
        assert!(write_atomically(&blocked, b"x").is_err());
        assert!(blocked.join("inner").is_dir());
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(Result::ok)
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(leftovers.is_empty(), "{leftovers:?}");
        // A directory that does not exist: an error, nothing created.
        assert!(write_atomically(&dir.join("missing/out.csv"), b"x").is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
