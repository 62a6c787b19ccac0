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
    let name = path
        .file_name()
        .map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
    let temporary = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let written = (|| {
        let mut file = std::fs::File::create(&temporary)?;
        file.write_all(contents)?;
        file.sync_all()?;
        std::fs::rename(&temporary, path)
    })();
    if written.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    written
}

#[cfg(test)]
mod tests {
    use super::*;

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
