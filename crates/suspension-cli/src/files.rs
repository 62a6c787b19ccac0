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
    std::fs::write(path, contents).map_err(|e| {
        CliError::input(format!(
            "cannot write the {what} file '{}': {e}",
            path.display()
        ))
        .with_hint("give a path in an existing, writable directory")
    })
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
}
