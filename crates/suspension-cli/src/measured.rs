//! Measured data files for `fit`: CSV with a header row, read with the `csv` crate
//! (RFC 4180) into the library's [`FrequencyData`] or [`StepData`]. Every error names
//! the file, the line and the column.
//!
//! * Frequency response: columns `freq_hz` (Hz) and at least one of `body_db`,
//!   `axle_db` (dB); a cell of these two may be empty (not measured at that frequency).
//! * Step test: columns `t` (s), `x1`, `x2` (m) and optionally `force` (N); every cell
//!   filled, `t` from 0 strictly increasing. The names `suspension simulate --csv`
//!   writes are read too: `time_s`, `axle_m`, `body_m`, `force_n`; its `road_m` must be
//!   0 (the step test is on a flat road) and its other columns are ignored, so a
//!   simulated step test (`--input step:thesis`) feeds `fit` as it is.
//!
//! Column names are matched without regard to case; the unit suffix may be left out
//! where the name stays unambiguous (`t` or `t_s`, `x1` or `x1_m`, `force` or
//! `force_n`; not `body` for `body_db`, which would read as the body displacement).
//!
//! The separator is the one of `,`, `;` and tab that the header line has most often
//! (outside quotes); fields may be quoted (`"t_s";"x1_m"`), a UTF-8 byte-order mark is
//! skipped, cells are trimmed, lines starting with `#` (after any indentation) are
//! comments, and blank lines and rows of empty cells (as spreadsheets save them) are
//! skipped; line ends may be `\n`, `\r\n` or `\r`. Numbers are Rust floats
//! (`1e-3`, `-2.5`). In a `;`- or tab-separated file a number may have a decimal comma
//! (`0,0106`), as spreadsheets write it where `;` is the list separator; one file uses
//! one decimal mark, and thousands separators are not read. In a `,`-separated file the
//! decimal mark is the point.

use std::collections::HashMap;
use std::path::Path;

use suspension::analysis::hydraulic_runs::COLUMNS as SIMULATE_COLUMNS;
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

/// The two kinds of file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Frequency,
    Step,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Frequency => "frequency response",
            Kind::Step => "step test",
        }
    }
}

/// What a column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Quantity {
    /// Frequency (Hz).
    Frequency,
    /// Body response (dB).
    BodyDb,
    /// Axle response (dB).
    AxleDb,
    /// Time (s).
    Time,
    /// Axle displacement x1 (m).
    Axle,
    /// Body displacement x2 (m).
    Body,
    /// Actuator force (N).
    Force,
    /// Road displacement x0 (m): must be 0, the step test is on a flat road.
    Road,
    /// Another column of `simulate --csv`: read past.
    Ignored,
}

/// A quantity, its kind of file and the names it is accepted under (lower case, the
/// name `fit` prints first).
struct Column {
    quantity: Quantity,
    kind: Kind,
    names: &'static [&'static str],
}

const COLUMNS: [Column; 8] = [
    Column {
        quantity: Quantity::Frequency,
        kind: Kind::Frequency,
        names: &["freq_hz", "freq", "frequency_hz", "frequency"],
    },
    Column {
        quantity: Quantity::BodyDb,
        kind: Kind::Frequency,
        names: &["body_db"],
    },
    Column {
        quantity: Quantity::AxleDb,
        kind: Kind::Frequency,
        names: &["axle_db"],
    },
    Column {
        quantity: Quantity::Time,
        kind: Kind::Step,
        names: &["t", "t_s", "time", "time_s"],
    },
    Column {
        quantity: Quantity::Axle,
        kind: Kind::Step,
        names: &["x1", "x1_m", "axle", "axle_m"],
    },
    Column {
        quantity: Quantity::Body,
        kind: Kind::Step,
        names: &["x2", "x2_m", "body", "body_m"],
    },
    Column {
        quantity: Quantity::Force,
        kind: Kind::Step,
        names: &["force", "force_n"],
    },
    Column {
        quantity: Quantity::Road,
        kind: Kind::Step,
        names: &["road_m", "road", "x0", "x0_m"],
    },
];

/// The quantity and kind of the (lower-case) column name, if it is one `fit` reads.
fn classify(name: &str) -> Option<(Quantity, Kind)> {
    if let Some(c) = COLUMNS.iter().find(|c| c.names.contains(&name)) {
        return Some((c.quantity, c.kind));
    }
    SIMULATE_COLUMNS
        .contains(&name)
        .then_some((Quantity::Ignored, Kind::Step))
}

fn column_of(quantity: Quantity) -> &'static Column {
    COLUMNS
        .iter()
        .find(|c| c.quantity == quantity)
        .unwrap_or(&COLUMNS[0])
}

/// `x2 (or x2_m, body, body_m)`.
fn names_text(quantity: Quantity) -> String {
    let names = column_of(quantity).names;
    match names {
        [only] => (*only).to_string(),
        [first, rest @ ..] => format!("{first} (or {})", rest.join(", ")),
        [] => String::new(),
    }
}

/// The columns a file of `kind` may have, in words.
fn accepted_text(kind: Kind) -> String {
    let listed: Vec<String> = COLUMNS
        .iter()
        .filter(|c| c.kind == kind)
        .map(|c| names_text(c.quantity))
        .collect();
    match kind {
        Kind::Frequency => listed.join(", "),
        Kind::Step => format!(
            "{}, and the other columns of `suspension simulate --csv` (read past)",
            listed.join(", ")
        ),
    }
}

fn located(file: &str, line: u64, column: Option<(usize, &str)>, what: &str) -> CliError {
    let place = match column {
        Some((index, name)) => format!("{file}:{line}: column {index} ({name})"),
        None => format!("{file}:{line}"),
    };
    CliError::input(format!("{place}: {what}"))
}

fn hint() -> String {
    "a frequency response has the header freq_hz,body_db,axle_db (either dB column may be \
     left out, cells may be empty); a step test has t,x1,x2[,force] in s, m, m, N, or the \
     time_s,axle_m,body_m,force_n of `suspension simulate --csv`; columns separated by , ; \
     or tab"
        .to_string()
}

/// A cell as quoted in a message: at most 40 characters.
fn shown(cell: &str) -> String {
    const MAX: usize = 40;
    if cell.chars().count() <= MAX {
        cell.to_string()
    } else {
        format!("{}…", cell.chars().take(MAX).collect::<String>())
    }
}

/// Read and parse `path`.
pub fn read(path: &Path) -> Result<Measured, CliError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| {
        CliError::input(format!("cannot read the measured data file {name}: {e}"))
            .with_hint("give an existing CSV file to --measured")
    })?;
    parse_bytes(&name, &bytes)
}

/// Parse the bytes of a measured data file named `file` (for the messages): UTF-8, with
/// or without a byte-order mark.
pub fn parse_bytes(file: &str, bytes: &[u8]) -> Result<Measured, CliError> {
    if bytes.starts_with(&[0xFF, 0xFE]) || bytes.starts_with(&[0xFE, 0xFF]) {
        return Err(CliError::input(format!(
            "{file}: the file is UTF-16 text (a spreadsheet's \"Unicode text\"), not UTF-8"
        ))
        .with_hint("save it as \"CSV UTF-8\" (comma delimited)"));
    }
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let at = e.valid_up_to();
        let line = bytes[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        CliError::input(format!(
            "{file}:{line}: the file is not UTF-8 text (byte 0x{:02X})",
            bytes[at]
        ))
        .with_hint("save it as \"CSV UTF-8\"")
    })?;
    parse(file, text)
}

/// The separator of the header line `line`: the one of `,` `;` tab it has most often
/// outside double quotes (`,` when it has none: a one-column header).
fn sniff_delimiter(file: &str, number: u64, line: &str) -> Result<u8, CliError> {
    let mut counts = [(b',', 0usize), (b';', 0), (b'\t', 0)];
    let mut quoted = false;
    for b in line.bytes() {
        if b == b'"' {
            quoted = !quoted;
        } else if !quoted {
            for (d, n) in &mut counts {
                if b == *d {
                    *n += 1;
                }
            }
        }
    }
    let most = counts.iter().map(|(_, n)| *n).max().unwrap_or(0);
    let tied: Vec<u8> = counts
        .iter()
        .filter(|(_, n)| *n == most)
        .map(|(d, _)| *d)
        .collect();
    if most == 0 {
        return Ok(b',');
    }
    if let [only] = tied.as_slice() {
        return Ok(*only);
    }
    let name = |d: &u8| match d {
        b'\t' => "tabs".to_string(),
        d => format!("'{}'", *d as char),
    };
    Err(located(
        file,
        number,
        None,
        &format!(
            "the header has as many {} ({most} each): the separator of the columns is unclear",
            tied.iter().map(name).collect::<Vec<_>>().join(" as ")
        ),
    )
    .with_hint(
        "separate the columns with one of , ; or tab, and quote a name that contains another",
    ))
}

/// The decimal mark of a file: always the point in a `,`-separated file; the point or
/// the comma, whichever comes first, in a `;`- or tab-separated one.
struct DecimalMark {
    comma_allowed: bool,
    /// The mark seen first (`.` or `,`) and its line.
    seen: Option<(char, u64)>,
}

impl DecimalMark {
    /// The number in `cell` (trimmed, not empty), or what is wrong with it.
    fn number(&mut self, cell: &str, line: u64) -> Result<f64, String> {
        let not_a_number = || format!("'{}' is not a finite number", shown(cell));
        let (point, commas) = (cell.contains('.'), cell.matches(',').count());
        let text = if commas == 0 {
            if point && self.comma_allowed {
                if let Some((',', first)) = self.seen {
                    return Err(format!(
                        "'{}' has a decimal point, but line {first} has a decimal comma: a file uses one decimal mark",
                        shown(cell)
                    ));
                }
                self.seen.get_or_insert(('.', line));
            }
            std::borrow::Cow::Borrowed(cell)
        } else if !self.comma_allowed {
            return Err(format!(
                "{}: a decimal comma is read only in a ';'- or tab-separated file",
                not_a_number()
            ));
        } else if point || commas > 1 {
            return Err(format!(
                "{}: thousands separators are not read",
                not_a_number()
            ));
        } else {
            if let Some(('.', first)) = self.seen {
                return Err(format!(
                    "'{}' has a decimal comma, but line {first} has a decimal point: a file uses one decimal mark",
                    shown(cell)
                ));
            }
            self.seen.get_or_insert((',', line));
            std::borrow::Cow::Owned(cell.replace(',', "."))
        };
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(not_a_number()),
        }
    }
}

/// The lines the CSV reader is given, and the line of the file each came from.
///
/// Comment lines (`#` after any indentation) and blank lines are taken out here rather
/// than left to the reader, which would date the next record from the end of the
/// previous one and so miscount its line; every line end is made `\n` (`\r\n` and a
/// lone `\r` too), since the reader counts lines by `\n`.
struct Lines {
    text: String,
    /// `origin[k]`: the line of the file (1-based) of line k + 1 of `text`.
    origin: Vec<u64>,
}

impl Lines {
    fn new(text: &str) -> Self {
        let text = text.replace("\r\n", "\n").replace('\r', "\n");
        let mut out = Lines {
            text: String::with_capacity(text.len()),
            origin: Vec::new(),
        };
        for (k, line) in text.split('\n').enumerate() {
            let body = line.trim();
            if body.is_empty() || body.starts_with('#') {
                continue;
            }
            out.text.push_str(line);
            out.text.push('\n');
            out.origin.push(k as u64 + 1);
        }
        out
    }

    /// The line of the file of the reader's `position`.
    fn line(&self, position: Option<&csv::Position>) -> u64 {
        let at = position.map_or(1, csv::Position::line).max(1);
        let last = self.origin.last().copied().unwrap_or(0);
        usize::try_from(at - 1)
            .ok()
            .and_then(|k| self.origin.get(k).copied())
            .unwrap_or(last + 1)
    }
}

/// Parse the text of a measured data file named `file` (for the messages).
pub fn parse(file: &str, text: &str) -> Result<Measured, CliError> {
    let lines = Lines::new(text.strip_prefix('\u{FEFF}').unwrap_or(text));
    let no_header = || {
        CliError::input(format!(
            "{file}: no header row and no data (the file is empty or only comments)"
        ))
        .with_hint(hint())
    };
    let (Some(header_text), Some(&header_line)) = (lines.text.lines().next(), lines.origin.first())
    else {
        return Err(no_header());
    };
    let delimiter = sniff_delimiter(file, header_line, header_text)?;
    let mut reader = csv::ReaderBuilder::new()
        .delimiter(delimiter)
        .has_headers(false)
        .flexible(false)
        .trim(csv::Trim::All)
        .from_reader(lines.text.as_bytes());
    let read_error = |e: csv::Error| -> CliError {
        let line = lines.line(e.position());
        match e.kind() {
            csv::ErrorKind::UnequalLengths {
                expected_len, len, ..
            } => located(
                file,
                line,
                None,
                &format!("{len} cells where the header has {expected_len} columns"),
            )
            .with_hint(hint()),
            _ => located(file, line, None, &format!("cannot read the CSV: {e}")).with_hint(hint()),
        }
    };
    let mut records = reader.records();
    let header = match records.next() {
        None => return Err(no_header()),
        Some(r) => r.map_err(read_error)?,
    };
    let names: Vec<String> = header.iter().map(str::to_string).collect();
    let found = names.join(", ");
    let classes: Vec<Option<(Quantity, Kind)>> = names
        .iter()
        .map(|n| classify(&n.to_ascii_lowercase()))
        .collect();
    for (i, name) in names.iter().enumerate() {
        let lower = name.to_ascii_lowercase();
        let same = |j: usize| {
            names[j].eq_ignore_ascii_case(&lower)
                || matches!((classes[j], classes[i]), (Some((a, _)), Some((b, _))) if a == b && a != Quantity::Ignored)
        };
        if let Some(j) = (0..i).find(|&j| same(j)) {
            let also = if names[j].eq_ignore_ascii_case(name) {
                format!("column {}", j + 1)
            } else {
                format!("as {} in column {}", names[j], j + 1)
            };
            return Err(located(
                file,
                header_line,
                Some((i + 1, name)),
                &format!("this column is given twice ({also})"),
            )
            .with_hint(hint()));
        }
    }
    let has = |q: Quantity| classes.iter().any(|c| c.is_some_and(|(x, _)| x == q));
    let kind = match (has(Quantity::Frequency), has(Quantity::Time)) {
        (true, true) => {
            return Err(located(
                file,
                header_line,
                None,
                "the header has both freq_hz and t: a file holds a frequency response or a step test, not both",
            )
            .with_hint("put the two in separate files and give --measured twice"))
        }
        (true, false) => Kind::Frequency,
        (false, true) => Kind::Step,
        (false, false) => {
            return Err(located(
                file,
                header_line,
                None,
                &format!(
                    "the header '{}' has neither {} (frequency response) nor {} (step test)",
                    shown(&names.join(&(delimiter as char).to_string())),
                    names_text(Quantity::Frequency),
                    names_text(Quantity::Time)
                ),
            )
            .with_hint(hint()))
        }
    };
    for (i, (name, class)) in names.iter().zip(&classes).enumerate() {
        if !class.is_some_and(|(_, k)| k == kind) {
            return Err(located(
                file,
                header_line,
                Some((i + 1, name)),
                &format!(
                    "unknown column; the columns of a {} are {}; the header has {found}",
                    kind.name(),
                    accepted_text(kind)
                ),
            )
            .with_hint(hint()));
        }
    }
    let index = |q: Quantity| classes.iter().position(|c| c.is_some_and(|(x, _)| x == q));
    let required: &[Quantity] = match kind {
        Kind::Frequency => &[],
        Kind::Step => &[Quantity::Axle, Quantity::Body],
    };
    for &q in required {
        if index(q).is_none() {
            return Err(located(
                file,
                header_line,
                None,
                &format!(
                    "the step test's column {} is missing (also accepted as {}); the header has {found}",
                    column_of(q).names[0],
                    column_of(q).names[1..].join(", ")
                ),
            )
            .with_hint(hint()));
        }
    }
    if kind == Kind::Frequency
        && index(Quantity::BodyDb).is_none()
        && index(Quantity::AxleDb).is_none()
    {
        return Err(located(
            file,
            header_line,
            None,
            &format!(
                "a frequency response needs a body_db or an axle_db column; the header has {found}"
            ),
        )
        .with_hint(hint()));
    }
    // Rows: one optional number per column read (None for an empty cell and for the
    // columns read past).
    let mut mark = DecimalMark {
        comma_allowed: delimiter != b',',
        seen: None,
    };
    let mut rows: Vec<(u64, Vec<Option<f64>>)> = Vec::new();
    for record in records {
        let record = record.map_err(read_error)?;
        if record.iter().all(str::is_empty) {
            continue;
        }
        let line = lines.line(record.position());
        let mut values = Vec::with_capacity(record.len());
        for (i, cell) in record.iter().enumerate() {
            if cell.is_empty() || classes[i].is_some_and(|(q, _)| q == Quantity::Ignored) {
                values.push(None);
                continue;
            }
            let v = mark.number(cell, line).map_err(|what| {
                located(file, line, Some((i + 1, &names[i])), &what).with_hint(hint())
            })?;
            values.push(Some(v));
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
    let needed = |line: u64, values: &[Option<f64>], q: Quantity| -> Result<f64, CliError> {
        let i = index(q).unwrap_or(usize::MAX);
        values.get(i).copied().flatten().ok_or_else(|| {
            let name = names.get(i).map_or(column_of(q).names[0], String::as_str);
            located(
                file,
                line,
                Some((i.saturating_add(1), name)),
                "empty cell: every row of this column needs a value",
            )
            .with_hint(hint())
        })
    };
    let place = |q: Quantity| {
        let i = index(q).unwrap_or(0);
        (i + 1, names[i].as_str())
    };
    if kind == Kind::Frequency {
        let mut points = Vec::with_capacity(rows.len());
        // The first line of each frequency, keyed by its bits (finite and > 0 here, so
        // equal values have equal bits): linear in the rows.
        let mut seen: HashMap<u64, u64> = HashMap::with_capacity(rows.len());
        for (line, values) in &rows {
            let f = needed(*line, values, Quantity::Frequency)?;
            if f <= 0.0 {
                return Err(located(
                    file,
                    *line,
                    Some(place(Quantity::Frequency)),
                    &format!("{f} Hz: a frequency must be > 0 Hz"),
                ));
            }
            if let Some(first) = seen.insert(f.to_bits(), *line) {
                return Err(located(
                    file,
                    *line,
                    Some(place(Quantity::Frequency)),
                    &format!("{f} Hz is given twice (first on line {first})"),
                )
                .with_hint("average repeated measurements into one row per frequency"));
            }
            let get = |q: Quantity| index(q).and_then(|i| values[i]);
            let (body_db, axle_db) = (get(Quantity::BodyDb), get(Quantity::AxleDb));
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
        force_n: index(Quantity::Force).map(|_| Vec::with_capacity(rows.len())),
        ..StepData::default()
    };
    for (k, (line, values)) in rows.iter().enumerate() {
        let t = needed(*line, values, Quantity::Time)?;
        if k == 0 && t != 0.0 {
            return Err(located(
                file,
                *line,
                Some(place(Quantity::Time)),
                &format!("the first sample is at {t} s: a step test starts at t = 0 (the release)"),
            ));
        }
        if let Some(&previous) = data.time_s.last() {
            if t <= previous {
                return Err(located(
                    file,
                    *line,
                    Some(place(Quantity::Time)),
                    &format!("{t} s is not after the previous sample's {previous} s"),
                ));
            }
        }
        if let Some(road) = index(Quantity::Road).and_then(|i| values[i]) {
            if road != 0.0 {
                return Err(located(
                    file,
                    *line,
                    Some(place(Quantity::Road)),
                    &format!(
                        "the road is at {road} m: fit models the thesis's step test, the axle released on a flat road (0 m)"
                    ),
                )
                .with_hint("simulate the step test with `suspension simulate --input step:thesis`, or drop the road column if the rig's road was flat"));
            }
        }
        data.time_s.push(t);
        data.axle_m.push(needed(*line, values, Quantity::Axle)?);
        data.body_m.push(needed(*line, values, Quantity::Body)?);
        if let Some(force) = data.force_n.as_mut() {
            force.push(needed(*line, values, Quantity::Force)?);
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

    fn step(text: &str) -> StepData {
        match parse("s.csv", text) {
            Ok(Measured::Step(s)) => s,
            other => panic!("{text:?} not read as a step test: {other:?}"),
        }
    }

    /// The same samples as `t,x1,x2,force\n0,0.0106,0,1\n0.001,0.0105,1e-5,2.5\n`.
    fn assert_reference(s: &StepData, text: &str) {
        assert_eq!(s.time_s, vec![0.0, 0.001], "{text:?}");
        assert_eq!(s.axle_m, vec![0.0106, 0.0105], "{text:?}");
        assert_eq!(s.body_m, vec![0.0, 1e-5], "{text:?}");
        assert_eq!(s.force_n, Some(vec![1.0, 2.5]), "{text:?}");
    }

    #[test]
    fn spreadsheet_forms_read_the_same_samples() {
        for text in [
            "t,x1,x2,force\n0,0.0106,0,1\n0.001,0.0105,1e-5,2.5\n",
            // A UTF-8 byte-order mark and CRLF line ends.
            "\u{FEFF}t,x1,x2,force\r\n0,0.0106,0,1\r\n0.001,0.0105,1e-5,2.5\r\n",
            // `;` with decimal points, and with decimal commas; quoted names and cells.
            "t;x1;x2;force\n0;0.0106;0;1\n0.001;0.0105;1e-5;2.5\n",
            "\u{FEFF}\"t_s\";\"x1_m\";\"x2_m\";\"force_n\"\r\n0;0,0106;0;1\r\n0,001;\"0,0105\";1e-5;2,5\r\n",
            // Tabs, padded cells, a lone CR as the line end.
            "t\tx1\tx2\tforce\r 0 \t 0.0106\t0\t1\r0.001\t0.0105\t1e-5\t2.5\r",
            // Quoted fields in a `,` file, names in any case.
            "\"Time_S\",\"AXLE_M\",\"Body_m\",\"Force\"\n\"0\",\"0.0106\",\"0\",\"1\"\n\"0.001\",\"0.0105\",\"1e-5\",\"2.5\"\n",
            // Comments (indented too), whitespace-only lines, a row of empty cells.
            "# rig run 4\n  # indented\nt,x1,x2,force\n   \n0,0.0106,0,1\n,,,\n\t\n0.001,0.0105,1e-5,2.5\n",
            // The columns `simulate --csv` writes, road 0 and the others read past.
            "time_s,road_m,axle_m,body_m,axle_velocity_m_per_s,force_n,spool_m\n0,0,0.0106,0,0,1,\n0.001,0,0.0105,1e-5,-0.03,2.5,7e-5\n",
        ] {
            assert_reference(&step(text), text);
        }
    }

    #[test]
    fn spreadsheet_errors_name_line_and_column() {
        for (text, needle) in [
            // Line numbers count comments, blank lines and CRLF line ends.
            (
                "# c\r\n\r\nt;x1;x2\r\n# c\r\n0;0;0\r\n\r\n0,1;abc;0\r\n",
                "m.csv:7: column 2 (x1): 'abc' is not a finite number",
            ),
            (
                "t,x1,x2\n# c\n\n  # d\nabc,0,0\n",
                "m.csv:5: column 1 (t): 'abc' is not a finite number",
            ),
            // A quoted cell that spans two lines is counted from its first line.
            (
                "t,x1,x2\n0,0,0\n\"0.1\n\",1,2,3\n",
                "m.csv:3: 4 cells where the header has 3 columns",
            ),
            ("t;x1;x2\n0;0;0\n0.1;0\n", "m.csv:3: 2 cells where the header has 3 columns"),
            (
                "t\tx1\tx2\n0\t0\t0\n0.1\t1.5\t0\n0.2\t1,5\t0\n",
                "m.csv:4: column 2 (x1): '1,5' has a decimal comma, but line 3 has a decimal point",
            ),
            (
                "t;x1;x2\n0;0;0\n0,1;1,5;0\n0,2;1.5;0\n",
                "m.csv:4: column 2 (x1): '1.5' has a decimal point, but line 3 has a decimal comma",
            ),
            (
                "t,x1,x2\n0,0,0\n0.1,\"0,5\",0\n",
                "m.csv:3: column 2 (x1): '0,5' is not a finite number: a decimal comma is read only",
            ),
            (
                "t;x1;x2\n0;0;0\n0,1;1,000.5;0\n",
                "column 2 (x1): '1,000.5' is not a finite number: thousands separators",
            ),
            ("t,x1;x2\n0,0,0\n", "m.csv:1: the header has as many ',' as ';'"),
            (
                "t,x1,axle_m,x2\n0,0,0,0\n",
                "m.csv:1: column 3 (axle_m): this column is given twice (as x1 in column 2)",
            ),
            (
                "time_s,x1_mm,x2\n0,0,0\n",
                "m.csv:1: column 2 (x1_mm): unknown column; the columns of a step test are t (or t_s",
            ),
            ("time_s,x1_mm,x2\n0,0,0\n", "the header has time_s, x1_mm, x2"),
            (
                "time_s,axle_m\n0,0\n",
                "the step test's column x2 is missing (also accepted as x2_m, body, body_m); the header has time_s, axle_m",
            ),
            (
                "freq_hz,body_m\n1,0\n",
                "m.csv:1: column 2 (body_m): unknown column; the columns of a frequency response are freq_hz",
            ),
            (
                "time_s,road_m,axle_m,body_m\n0,0,0.01,0\n0.1,0.002,0.01,0\n",
                "m.csv:3: column 2 (road_m): the road is at 0.002 m",
            ),
            ("\u{FEFF}", "m.csv: no header row"),
        ] {
            let message = error(text);
            assert!(message.contains(needle), "{text:?}: {message}");
        }
    }

    #[test]
    fn bytes_that_are_not_utf8_are_refused_with_their_line() {
        let e = parse_bytes("m.csv", b"t,x1,x2\n0,0,0\n0.1,\xE9,0\n").unwrap_err();
        assert!(
            e.message
                .contains("m.csv:3: the file is not UTF-8 text (byte 0xE9)"),
            "{}",
            e.message
        );
        let e = parse_bytes("m.csv", b"\xFF\xFEt\x00").unwrap_err();
        assert!(e.message.contains("UTF-16"), "{}", e.message);
        // A byte-order mark as bytes.
        let Measured::Step(s) =
            parse_bytes("m.csv", b"\xEF\xBB\xBFt,x1,x2\n0,1,2\n1,3,4\n").unwrap()
        else {
            panic!("not a step test")
        };
        assert_eq!(s.axle_m, vec![1.0, 3.0]);
    }

    /// 200 000 rows: the duplicate-frequency check is linear (a hash of the values), so a
    /// long file is read in well under a second either way; the quadratic scan it
    /// replaces made 2e10 comparisons here.
    #[test]
    fn long_files_are_read_in_linear_time() {
        let n = 200_000;
        let mut freq = String::from("freq_hz,body_db\n");
        let mut steps = String::from("t,x1,x2\n");
        for i in 0..n {
            freq.push_str(&format!("{},0.5\n", 1.0 + i as f64 * 1e-3));
            steps.push_str(&format!("{},0.01,0\n", i as f64 * 1e-3));
        }
        let Measured::Frequency(f) = parse("m.csv", &freq).unwrap() else {
            panic!("not a frequency response")
        };
        assert_eq!(f.points.len(), n);
        assert_eq!(step(&steps).time_s.len(), n);
        freq.push_str("1.5,0.5\n");
        assert!(error(&freq).contains(&format!(
            "m.csv:{}: column 1 (freq_hz): 1.5 Hz is given twice (first on line 502)",
            n + 2
        )));
        steps.push_str("199.999,0.01,0\n");
        assert!(error(&steps).contains(&format!(
            "m.csv:{}: column 1 (t): 199.999 s is not after",
            n + 2
        )));
    }
}
