//! Measured data files for `fit`: CSV with a header row, read into the library's
//! [`FrequencyData`] or [`StepData`]. Every error names the file, the line and the
//! column.
//!
//! * Frequency response: columns `freq_hz` and at least one of `body_db`, `axle_db`;
//!   a cell of these two may be empty (not measured at that frequency).
//! * Step test: columns `t` (s), `x1`, `x2` (m) and optionally `force` (N); every cell
//!   filled, `t` from 0 strictly increasing.
//!
//! Lines starting with `#` are comments (the synthetic examples say so there), blank
//! lines are skipped, cells are trimmed. Numbers are Rust floats (`1e-3`, `-2.5`).

use std::path::Path;

use suspension::analysis::identification::{FrequencyData, FrequencyPoint, StepData};

use crate::error::CliError;

/// A measured data file.
#[derive(Debug, Clone, PartialEq)]
pub enum Measured {
    /// A frequency response.
    Frequency(FrequencyData),
    /// A step test.
    Step(StepData),
}

const FREQUENCY_COLUMNS: [&str; 3] = ["freq_hz", "body_db", "axle_db"];
const STEP_COLUMNS: [&str; 4] = ["t", "x1", "x2", "force"];

fn located(file: &str, line: usize, column: Option<(usize, &str)>, what: &str) -> CliError {
    let place = match column {
        Some((index, name)) => format!("{file}:{line}: column {index} ({name})"),
        None => format!("{file}:{line}"),
    };
    CliError::input(format!("{place}: {what}"))
}

fn hint() -> String {
    "a frequency response has the header freq_hz,body_db,axle_db (either dB column may be \
     left out, cells may be empty); a step test has t,x1,x2[,force] in s, m, m, N"
        .to_string()
}

/// Read and parse `path`.
pub fn read(path: &Path) -> Result<Measured, CliError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| {
        CliError::input(format!("cannot read the measured data file {name}: {e}"))
            .with_hint("give an existing CSV file to --measured")
    })?;
    parse(&name, &text)
}

/// Parse the text of a measured data file named `file` (for the messages).
pub fn parse(file: &str, text: &str) -> Result<Measured, CliError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let Some((header_line, header)) = lines.next() else {
        return Err(CliError::input(format!(
            "{file}: no header row and no data (the file is empty or only comments)"
        ))
        .with_hint(hint()));
    };
    let columns: Vec<String> = header
        .split(',')
        .map(|c| c.trim().to_ascii_lowercase())
        .collect();
    for (i, c) in columns.iter().enumerate() {
        if columns[..i].contains(c) {
            return Err(located(
                file,
                header_line,
                Some((i + 1, c)),
                "this column is given twice",
            )
            .with_hint(hint()));
        }
    }
    let frequency = columns.iter().any(|c| c == "freq_hz");
    let step = columns.iter().any(|c| c == "t");
    let accepted: &[&str] = match (frequency, step) {
        (true, true) => {
            return Err(located(
                file,
                header_line,
                None,
                "the header has both freq_hz and t: a file holds a frequency response or a step test, not both",
            )
            .with_hint("put the two in separate files and give --measured twice"))
        }
        (true, false) => &FREQUENCY_COLUMNS,
        (false, true) => &STEP_COLUMNS,
        (false, false) => {
            return Err(located(
                file,
                header_line,
                None,
                &format!(
                    "the header '{header}' has neither freq_hz (frequency response) nor t (step test)"
                ),
            )
            .with_hint(hint()))
        }
    };
    for (i, c) in columns.iter().enumerate() {
        if !accepted.contains(&c.as_str()) {
            return Err(located(
                file,
                header_line,
                Some((i + 1, c)),
                &format!(
                    "unknown column; the columns of a {} are {}",
                    if frequency {
                        "frequency response"
                    } else {
                        "step test"
                    },
                    accepted.join(", ")
                ),
            )
            .with_hint(hint()));
        }
    }
    let index = |name: &str| columns.iter().position(|c| c == name);
    let required: &[&str] = if frequency { &[] } else { &["x1", "x2"] };
    for name in required {
        if index(name).is_none() {
            return Err(located(
                file,
                header_line,
                None,
                &format!("the step test's column {name} is missing"),
            )
            .with_hint(hint()));
        }
    }
    if frequency && index("body_db").is_none() && index("axle_db").is_none() {
        return Err(located(
            file,
            header_line,
            None,
            "a frequency response needs a body_db or an axle_db column",
        )
        .with_hint(hint()));
    }
    // Rows: one optional number per column.
    let mut rows: Vec<(usize, Vec<Option<f64>>)> = Vec::new();
    for (line, text) in lines {
        let cells: Vec<&str> = text.split(',').map(str::trim).collect();
        if cells.len() != columns.len() {
            return Err(located(
                file,
                line,
                None,
                &format!(
                    "{} cells where the header has {} columns",
                    cells.len(),
                    columns.len()
                ),
            )
            .with_hint(hint()));
        }
        let mut values = Vec::with_capacity(cells.len());
        for (i, cell) in cells.iter().enumerate() {
            if cell.is_empty() {
                values.push(None);
                continue;
            }
            match cell.parse::<f64>() {
                Ok(v) if v.is_finite() => values.push(Some(v)),
                _ => {
                    return Err(located(
                        file,
                        line,
                        Some((i + 1, &columns[i])),
                        &format!("'{cell}' is not a finite number"),
                    )
                    .with_hint(hint()))
                }
            }
        }
        rows.push((line, values));
    }
    if rows.is_empty() {
        return Err(located(
            file,
            header_line,
            None,
            "the header is followed by no data rows",
        )
        .with_hint(hint()));
    }
    let needed = |line: usize, values: &[Option<f64>], name: &str| -> Result<f64, CliError> {
        let i = index(name).unwrap_or(usize::MAX);
        values.get(i).copied().flatten().ok_or_else(|| {
            located(
                file,
                line,
                Some((i + 1, name)),
                "empty cell: every row of this column needs a value",
            )
            .with_hint(hint())
        })
    };
    if frequency {
        let mut points = Vec::with_capacity(rows.len());
        let mut seen: Vec<(f64, usize)> = Vec::new();
        for (line, values) in &rows {
            let f = needed(*line, values, "freq_hz")?;
            let fi = index("freq_hz").unwrap_or(0);
            if f <= 0.0 {
                return Err(located(
                    file,
                    *line,
                    Some((fi + 1, "freq_hz")),
                    &format!("{f} Hz: a frequency must be > 0 Hz"),
                ));
            }
            if let Some((_, first)) = seen.iter().find(|(g, _)| *g == f) {
                return Err(located(
                    file,
                    *line,
                    Some((fi + 1, "freq_hz")),
                    &format!("{f} Hz is given twice (first on line {first})"),
                )
                .with_hint("average repeated measurements into one row per frequency"));
            }
            seen.push((f, *line));
            let get = |name: &str| index(name).and_then(|i| values[i]);
            let (body_db, axle_db) = (get("body_db"), get("axle_db"));
            if body_db.is_none() && axle_db.is_none() {
                return Err(located(
                    file,
                    *line,
                    None,
                    "the row has neither a body_db nor an axle_db value",
                )
                .with_hint("fill one of them, or delete the row"));
            }
            points.push(FrequencyPoint {
                frequency_hz: f,
                body_db,
                axle_db,
            });
        }
        return Ok(Measured::Frequency(FrequencyData { points }));
    }
    let mut data = StepData {
        force_n: index("force").map(|_| Vec::with_capacity(rows.len())),
        ..StepData::default()
    };
    let ti = index("t").unwrap_or(0);
    for (k, (line, values)) in rows.iter().enumerate() {
        let t = needed(*line, values, "t")?;
        if k == 0 && t != 0.0 {
            return Err(located(
                file,
                *line,
                Some((ti + 1, "t")),
                &format!("the first sample is at {t} s: a step test starts at t = 0 (the release)"),
            ));
        }
        if let Some(&previous) = data.time_s.last() {
            if t <= previous {
                return Err(located(
                    file,
                    *line,
                    Some((ti + 1, "t")),
                    &format!("{t} s is not after the previous sample's {previous} s"),
                ));
            }
        }
        data.time_s.push(t);
        data.axle_m.push(needed(*line, values, "x1")?);
        data.body_m.push(needed(*line, values, "x2")?);
        if let Some(force) = data.force_n.as_mut() {
            force.push(needed(*line, values, "force")?);
        }
    }
    if data.time_s.len() < 2 {
        return Err(located(
            file,
            rows[0].0,
            None,
            "a step test needs at least two samples",
        ));
    }
    Ok(Measured::Step(data))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error(text: &str) -> String {
        parse("m.csv", text).unwrap_err().message
    }

    #[test]
    fn frequency_file_with_missing_cells_and_comments() {
        let m = parse(
            "m.csv",
            "# synthetic\nfreq_hz, body_db, axle_db\n1,0.5,\n2,,-1.5\n\n3,1,2\n",
        )
        .unwrap();
        let Measured::Frequency(f) = m else {
            panic!("not read as a frequency response")
        };
        assert_eq!(f.points.len(), 3);
        assert_eq!(f.points[0].axle_db, None);
        assert_eq!(f.points[1].body_db, None);
        assert_eq!(f.points[1].axle_db, Some(-1.5));
    }

    #[test]
    fn step_file_with_force() {
        let m = parse(
            "s.csv",
            "t,x1,x2,force\n0,0.0106,0,1\n0.001,0.0105,1e-5,2\n",
        )
        .unwrap();
        let Measured::Step(s) = m else {
            panic!("not read as a step test")
        };
        assert_eq!(s.time_s, vec![0.0, 0.001]);
        assert_eq!(s.force_n, Some(vec![1.0, 2.0]));
    }

    #[test]
    fn errors_name_file_line_and_column() {
        for (text, needle) in [
            ("", "m.csv: no header row"),
            ("# only a comment\n", "no header row"),
            (
                "freq_hz,body_db\n",
                "m.csv:1: the header is followed by no data rows",
            ),
            (
                "freq_hz,body_db\n1,abc\n",
                "m.csv:2: column 2 (body_db): 'abc' is not a finite number",
            ),
            ("freq_hz,body_db\n1,nan\n", "'nan' is not a finite number"),
            (
                "freq_hz,bdy_db\n1,2\n",
                "m.csv:1: column 2 (bdy_db): unknown column",
            ),
            ("freq_hz\n1\n", "needs a body_db or an axle_db column"),
            (
                "freq_hz,body_db\n1,2,3\n",
                "m.csv:2: 3 cells where the header has 2 columns",
            ),
            (
                "freq_hz,body_db\n1,2\n1,3\n",
                "m.csv:3: column 1 (freq_hz): 1 Hz is given twice (first on line 2)",
            ),
            ("freq_hz,body_db\n-1,2\n", "a frequency must be > 0 Hz"),
            (
                "freq_hz,body_db,axle_db\n1,,\n",
                "m.csv:2: the row has neither",
            ),
            (
                "freq_hz,body_db\n,2\n",
                "m.csv:2: column 1 (freq_hz): empty cell",
            ),
            ("t,x1\n0,1\n", "the step test's column x2 is missing"),
            (
                "t,x1,x2\n0.1,0,0\n0.2,0,0\n",
                "m.csv:2: column 1 (t): the first sample is at 0.1 s",
            ),
            (
                "t,x1,x2\n0,0,0\n0,0,0\n",
                "m.csv:3: column 1 (t): 0 s is not after",
            ),
            ("t,x1,x2\n0,0,\n", "m.csv:2: column 3 (x2): empty cell"),
            ("t,x1,x2\n0,0,0\n", "at least two samples"),
            ("t,freq_hz\n0,1\n", "both freq_hz and t"),
            ("a,b\n1,2\n", "neither freq_hz"),
            (
                "t,x1,x1\n0,0,0\n",
                "column 3 (x1): this column is given twice",
            ),
        ] {
            let message = error(text);
            assert!(message.contains(needle), "{text:?}: {message}");
        }
    }
}
