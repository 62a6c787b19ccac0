//! Formatting shared by the commands: numbers for people (fixed significant digits),
//! numbers for files (shortest round-trip), matrices, complex poles and JSON values.
//!
//! No colours and no terminal control codes: every output pipes as it is.

use serde_json::{json, Value};
use suspension::{Complex, DMatrix};

/// Shortest decimal that reads back as the same `f64`, in plain notation for moderate
/// magnitudes and in exponent notation otherwise (`11.9`, `-1`, `1e-8`, `1.5e9`); `nan`,
/// `inf`, `-inf` for non-finite values. The library's, so that the configuration's own
/// messages and the commands write a number the same way.
pub use suspension::config::format_number as fmt_shortest;

/// A TOML float literal that reads back as the same `f64` (always with a `.` or an
/// exponent, so that it is a float and not an integer): the library's.
pub use suspension::config::toml_float;

/// Longest plain-notation number a message keeps as it is (characters, sign excluded).
/// Rust writes an `f64` without an exponent, so 1e300 would be 301 digits and 1e−300 a
/// `0.` and 300 more; a `u64` is at most 20 digits, so counts are never rewritten.
const LONGEST_PLAIN_NUMBER: usize = 21;

/// `text` with every plain-notation number longer than [`LONGEST_PLAIN_NUMBER`]
/// characters rewritten by [`fmt_shortest`] (`1e300`, `3.5714285714285714e297`,
/// `1e-300`): the same value, read back exactly, in a length a person can read. Numbers
/// inside words (`x2`, `v1.2.3`) and shorter numbers are left alone.
pub fn readable_numbers(text: &str) -> String {
    let bytes = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut copied = 0;
    let mut i = 0;
    while i < bytes.len() {
        let starts_number = bytes[i].is_ascii_digit()
            && (i == 0
                || !(bytes[i - 1].is_ascii_alphanumeric() || matches!(bytes[i - 1], b'_' | b'.')));
        if !starts_number {
            i += 1;
            continue;
        }
        let start = i;
        while i < bytes.len() && bytes[i].is_ascii_digit() {
            i += 1;
        }
        if i + 1 < bytes.len() && bytes[i] == b'.' && bytes[i + 1].is_ascii_digit() {
            i += 1;
            while i < bytes.len() && bytes[i].is_ascii_digit() {
                i += 1;
            }
        }
        let inside_word = i < bytes.len()
            && (bytes[i].is_ascii_alphanumeric()
                || bytes[i] == b'_'
                || (bytes[i] == b'.' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit)));
        let token = &text[start..i];
        if inside_word || token.len() <= LONGEST_PLAIN_NUMBER {
            continue;
        }
        if let Ok(value) = token.parse::<f64>() {
            if value.is_finite() {
                out.push_str(&text[copied..start]);
                out.push_str(&fmt_shortest(value));
                copied = i;
            }
        }
    }
    out.push_str(&text[copied..]);
    out
}

/// `v` with `digits` significant digits, plain notation between 1e−3 and 1e7, exponent
/// notation outside.
pub fn fmt_sig(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return fmt_shortest(v);
    }
    let digits = digits.max(1);
    let a = v.abs();
    if a == 0.0 {
        return "0".to_string();
    }
    if !(1e-3..1e7).contains(&a) {
        return format!("{:.*e}", digits - 1, v);
    }
    let magnitude = a.log10().floor() as i64;
    let decimals = (digits as i64 - 1 - magnitude).max(0) as usize;
    format!("{v:.decimals$}")
}

/// A complex number as `re ± im j` with `digits` significant digits per part.
pub fn fmt_complex(c: Complex<f64>, digits: usize) -> String {
    if c.im == 0.0 {
        fmt_sig(c.re, digits)
    } else {
        let sign = if c.im < 0.0 { '-' } else { '+' };
        format!(
            "{} {} {}j",
            fmt_sig(c.re, digits),
            sign,
            fmt_sig(c.im.abs(), digits)
        )
    }
}

/// Poles, comma separated, conjugate pairs kept as the library orders them.
pub fn fmt_poles(poles: &[Complex<f64>], digits: usize) -> String {
    poles
        .iter()
        .map(|p| fmt_complex(*p, digits))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A matrix, one row per line, columns right-aligned, each line indented by `indent`.
pub fn fmt_matrix(m: &DMatrix<f64>, digits: usize, indent: &str) -> String {
    let cells: Vec<Vec<String>> = (0..m.nrows())
        .map(|i| {
            (0..m.ncols())
                .map(|j| format!("{:.*e}", digits.max(1) - 1, m[(i, j)]))
                .collect()
        })
        .collect();
    let width = cells
        .iter()
        .flatten()
        .map(|c| c.chars().count())
        .max()
        .unwrap_or(0);
    let mut out = String::new();
    for row in &cells {
        out.push_str(indent);
        let padded: Vec<String> = row.iter().map(|c| format!("{c:>width$}")).collect();
        out.push_str(&padded.join("  "));
        out.push('\n');
    }
    out
}

/// A finite number as JSON, `null` for NaN or ±∞ (JSON has no such numbers).
pub fn num(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

/// A matrix as nested arrays, row-major.
pub fn matrix_json(m: &DMatrix<f64>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|i| Value::Array((0..m.ncols()).map(|j| num(m[(i, j)])).collect()))
            .collect(),
    )
}

/// A vector of numbers as a JSON array.
pub fn vector_json(values: &[f64]) -> Value {
    Value::Array(values.iter().map(|v| num(*v)).collect())
}

/// Poles as `[{"re": .., "im": ..}, ..]` (rad/s).
pub fn poles_json(poles: &[Complex<f64>]) -> Value {
    Value::Array(
        poles
            .iter()
            .map(|p| json!({ "re": num(p.re), "im": num(p.im) }))
            .collect(),
    )
}

/// The version of the JSON documents the commands print: every document (a top-level
/// object) has the key `schema_version`. It changes when a key is renamed or removed or
/// its meaning changes; adding a key keeps it.
pub const SCHEMA_VERSION: u32 = 1;

/// `value` with `"schema_version": SCHEMA_VERSION` added: to an object, or to every object
/// of a document that is an array (`sweep --json` prints one object per value).
pub fn versioned(value: &Value) -> Value {
    match value {
        Value::Object(map) => {
            let mut map = map.clone();
            map.insert("schema_version".into(), Value::from(SCHEMA_VERSION));
            Value::Object(map)
        }
        Value::Array(items) => Value::Array(items.iter().map(versioned).collect()),
        other => other.clone(),
    }
}

/// A JSON document as the commands print it: [`versioned`], pretty, with a final newline.
/// Floats are written as the shortest decimal that reads back as the same `f64`.
pub fn json_text(value: &Value) -> String {
    let value = &versioned(value);
    let mut s = serde_json::to_string_pretty(value).unwrap_or_else(|_| value.to_string());
    s.push('\n');
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shortest_round_trips() {
        for v in [
            11.9, -1.0, 1e-8, 1500e6, 0.285e-3, 31_500.0, 0.1932, 1e300, -5e-324, 0.0,
        ] {
            let s = fmt_shortest(v);
            assert_eq!(s.parse::<f64>().unwrap(), v, "{s}");
            let t = toml_float(v);
            let table: toml::Table = format!("v = {t}").parse().unwrap();
            assert_eq!(table["v"].as_float(), Some(v), "{t}");
        }
        assert_eq!(fmt_shortest(-1.0), "-1");
        assert_eq!(fmt_shortest(1e-8), "1e-8");
        assert_eq!(fmt_shortest(f64::NAN), "nan");
        assert_eq!(fmt_shortest(f64::NEG_INFINITY), "-inf");
        assert_eq!(toml_float(17_480.0), "17480.0");
    }

    #[test]
    fn significant_digits() {
        assert_eq!(fmt_sig(20819.3, 6), "20819.3");
        assert_eq!(fmt_sig(-54.0801, 4), "-54.08");
        assert_eq!(fmt_sig(0.34106, 5), "0.34106");
        assert_eq!(fmt_sig(1.5e-9, 3), "1.50e-9");
        assert_eq!(fmt_sig(0.0, 3), "0");
        assert_eq!(
            fmt_complex(Complex::new(-24.7, -56.87), 4),
            "-24.70 - 56.87j"
        );
    }

    #[test]
    fn json_helpers() {
        let m = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 3.0, f64::NAN]);
        assert_eq!(matrix_json(&m), json!([[1.0, 2.0], [3.0, null]]));
        assert_eq!(
            poles_json(&[Complex::new(-1.0, 2.0)]),
            json!([{ "re": -1.0, "im": 2.0 }])
        );
    }

    #[test]
    fn long_plain_numbers_are_rewritten_exactly() {
        let huge = format!("{}", 1e300_f64);
        let tiny = format!("{}", -1e-300_f64);
        let pole = format!("{}", 3.5714285714285714e297_f64);
        let text = format!(
            "at {huge} Hz, {tiny} m and {pole}; counts 18446744073709551615 and 50000000 stay"
        );
        assert_eq!(
            readable_numbers(&text),
            "at 1e300 Hz, -1e-300 m and 3.5714285714285714e297; counts 18446744073709551615 and 50000000 stay"
        );
        // Each rewritten number reads back as the value it replaced.
        assert_eq!(
            "3.5714285714285714e297".parse::<f64>().unwrap(),
            pole.parse::<f64>().unwrap()
        );
        // Numbers inside words or versions are left alone, as is text without numbers.
        let word = format!("x{huge} v1.2.3 {huge}b");
        assert_eq!(readable_numbers(&word), word);
        assert_eq!(readable_numbers("no numbers: é ü"), "no numbers: é ü");
    }
}
