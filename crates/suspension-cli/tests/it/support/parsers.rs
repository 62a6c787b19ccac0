//! The reliability properties of the command line's input parsers, shared by the fuzz
//! targets (`fuzz/fuzz_targets/`, which include this file and the library's
//! `tests/it/support/properties.rs` with `#[path]`) and the property tests
//! (`tests/it/parsers_properties.rs`). Whatever the bytes: the parser returns the value
//! or the error the command prints, an input error (exit 2) of one line that names the
//! file, never a panic; a value it returns keeps the documented invariants.

use suspension::riccati::{CareMethod, CareOptions};
use suspension_cli::parsers::{parse_gain, parse_input, parse_measured, Measured};
use suspension_cli::{CliError, EXIT_INPUT};

use super::properties::{check_care, Outcome};

/// The label the messages name the fuzzed document by.
pub const LABEL: &str = "fuzz-input";

/// Panic unless `e` is an input error (exit 2) with a one-line message that names
/// `label` and at most a one-line hint.
pub fn assert_input_error(e: &CliError, label: &str) {
    assert_eq!(e.exit_code(), EXIT_INPUT, "not an input error: {e}");
    assert!(
        !e.message.trim().is_empty() && !e.message.contains(['\n', '\r']),
        "message is not one line: {:?}",
        e.message
    );
    assert!(
        e.message.contains(label),
        "message does not name {label}: {:?}",
        e.message
    );
    if let Some(hint) = &e.hint {
        assert!(
            !hint.trim().is_empty() && !hint.contains(['\n', '\r']),
            "hint is not one line: {hint:?}"
        );
    }
}

/// `fit --measured`: a frequency response has points at distinct, finite, positive
/// frequencies with finite dB values, at least one measured per point; a step test has finite
/// samples at times strictly increasing from 0, every column as long as the times.
pub fn check_measured(bytes: &[u8]) -> Outcome {
    match parse_measured(LABEL, bytes) {
        Err(e) => {
            assert_input_error(&e, LABEL);
            Outcome::Refused(e.message)
        }
        Ok(Measured::Frequency(data)) => {
            assert!(
                !data.points.is_empty(),
                "a frequency response without points"
            );
            let mut frequencies = Vec::with_capacity(data.points.len());
            for p in &data.points {
                assert!(
                    p.frequency_hz.is_finite() && p.frequency_hz > 0.0,
                    "frequency {} Hz",
                    p.frequency_hz
                );
                assert!(
                    p.body_db.is_some() || p.axle_db.is_some(),
                    "a point without a value at {} Hz",
                    p.frequency_hz
                );
                for v in [p.body_db, p.axle_db].into_iter().flatten() {
                    assert!(v.is_finite(), "{v} dB at {} Hz", p.frequency_hz);
                }
                frequencies.push(p.frequency_hz);
            }
            frequencies.sort_by(f64::total_cmp);
            assert!(
                frequencies.windows(2).all(|w| w[0] < w[1]),
                "repeated frequency in {frequencies:?}"
            );
            Outcome::Computed
        }
        Ok(Measured::Step(data)) => {
            let t = &data.time_s;
            assert!(!t.is_empty(), "a step test without samples");
            assert_eq!(t[0], 0.0, "a step test starts at t = 0");
            assert!(t.windows(2).all(|w| w[0] < w[1]), "times not increasing");
            let mut columns = vec![&data.axle_m, &data.body_m];
            columns.extend(data.force_n.as_ref());
            for column in columns.into_iter().chain([t]) {
                assert_eq!(column.len(), t.len(), "column length");
                assert!(column.iter().all(|v| v.is_finite()), "non-finite sample");
            }
            Outcome::Computed
        }
    }
}

/// The largest CARE the fuzzed documents are solved at (the parser itself takes any
/// size; the solver's properties are checked on small matrices).
pub const MAX_SOLVED_STATES: usize = 4;

/// `riccati --input` (and `--initial-gain`, read from the same document's `"k"`): the
/// parser's error or four matrices, then, for n ≤ 4, the solver's properties
/// ([`check_care`]) directly and, with a parsed gain, by Kleinman's iteration from it.
pub fn check_care_json(text: &str) -> Outcome {
    let input = match parse_input(text, LABEL) {
        Ok(input) => input,
        Err(e) => {
            assert_input_error(&e, LABEL);
            return Outcome::Refused(e.message);
        }
    };
    for (name, m) in [
        ("a", &input.a),
        ("b", &input.b),
        ("q", &input.q),
        ("r", &input.r),
    ] {
        assert!(m.nrows() > 0 && m.ncols() > 0, "{name} parsed empty");
        assert!(m.iter().all(|v| v.is_finite()), "{name} parsed non-finite");
    }
    if input.a.nrows().max(input.b.ncols()) > MAX_SOLVED_STATES {
        return Outcome::Computed;
    }
    let outcome = check_care(
        &input.a,
        &input.b,
        &input.q,
        &input.r,
        &CareOptions::default(),
    );
    if text.contains("\"k\"") || text.contains("\"K\"") {
        match parse_gain(text, LABEL) {
            Ok(k) => {
                let options = CareOptions {
                    method: CareMethod::Kleinman,
                    initial_gain: Some(k),
                    ..CareOptions::default()
                };
                check_care(&input.a, &input.b, &input.q, &input.r, &options);
            }
            Err(e) => assert_input_error(&e, LABEL),
        }
    }
    outcome
}
