//! Property tests (proptest) of the input parsers, on stable: the checks of the fuzz
//! targets `measured_csv` and `riccati_json` (`support::parsers`), on documents drawn
//! here, called in process through the crate's library target (no binary runs). Each
//! test uses proptest's deterministic ChaCha generator (fixed seed) and writes no
//! regression files; the case counts keep the module well under a second in the release
//! test profile (a parse is microseconds, a CARE of n ≤ 4 well under a millisecond).

use std::cell::Cell;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

use crate::support::parsers::{check_care_json, check_measured};
use crate::support::properties::Outcome;

/// A runner with a fixed seed, no failure files and `cases` cases.
fn runner(cases: u32) -> TestRunner {
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha))
}

/// A cell as files have them: numbers (point or comma decimal, exponents, signs), empty,
/// quoted, text, non-finite words.
fn cell() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => (-1e3..1e3f64).prop_map(|v| format!("{v}")),
        2 => (0u32..200).prop_map(|v| format!("{v}")),
        1 => (-1e3..1e3f64).prop_map(|v| format!("{v}").replace('.', ",")),
        1 => (-1e3..1e3f64).prop_map(|v| format!("\"{v:e}\"")),
        1 => prop::sample::select(vec![
            "", " ", "nan", "inf", "-inf", "1e400", "x", "\"", "\"\"", "1.2.3", "#", "0x1",
        ])
        .prop_map(str::to_string),
    ]
}

/// A measured-data file: a header (a frequency-response or a step-test layout, or
/// random known and unknown names), rows of cells (as many as the header in most draws),
/// a separator, optional BOM, comment and blank lines, one of three line ends, and the
/// first column an increasing axis in most draws (so that a good share of files parse).
fn measured_file() -> impl Strategy<Value = Vec<u8>> {
    let layouts = prop_oneof![
        2 => Just(vec!["freq_hz", "body_db", "axle_db"]),
        2 => Just(vec!["t", "x1", "x2", "force"]),
        1 => Just(vec!["time_s", "axle_m", "body_m", "road_m"]),
        2 => prop::collection::vec(
            prop::sample::select(vec![
                "freq_hz", "body_db", "axle_db", "t", "time_s", "x1", "x2", "axle_m",
                "body_m", "force", "force_n", "road_m", "spool_m", "Freq_Hz", "body", "",
                "\"t_s\"",
            ]),
            1..6,
        ),
    ];
    (
        layouts,
        prop::collection::vec((prop::collection::vec(cell(), 0..7), any::<bool>()), 0..12),
        prop::sample::select(vec![",", ";", "\t"]),
        prop::sample::select(vec!["\n", "\r\n", "\r"]),
        any::<bool>(),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(names, rows, sep, end, bom, comments, increasing)| {
            let mut text = String::new();
            if bom {
                text.push('\u{feff}');
            }
            if comments {
                text.push_str("# synthetic data");
                text.push_str(end);
            }
            text.push_str(&names.join(sep));
            text.push_str(end);
            let time_axis = matches!(names[0], "t" | "time_s");
            for (i, (row, exact_width)) in rows.iter().enumerate() {
                let mut cells = row.clone();
                if *exact_width {
                    cells.resize(names.len(), "0".to_string());
                }
                if increasing && !cells.is_empty() {
                    // 0, 0.5, 1, … for a time axis, 1, 1.5, 2, … for frequencies.
                    let first = i as f64 * 0.5 + if time_axis { 0.0 } else { 1.0 };
                    cells[0] = format!("{first}");
                }
                if sep != "," {
                    for c in &mut cells {
                        *c = c.replace('.', ",");
                    }
                }
                text.push_str(&cells.join(sep));
                text.push_str(end);
                if comments && i == 2 {
                    text.push_str(end);
                }
            }
            text.into_bytes()
        })
}

#[test]
fn measured_files_parse_or_give_a_located_input_error() {
    // 2000 drawn files (~0.05 s).
    let parsed = Cell::new(0);
    runner(2000)
        .run(&measured_file(), |bytes| {
            if check_measured(&bytes) == Outcome::Computed {
                parsed.set(parsed.get() + 1);
            }
            Ok(())
        })
        .unwrap();
    assert!(
        parsed.get() >= 20,
        "only {} of 2000 files parsed",
        parsed.get()
    );
}

#[test]
fn measured_arbitrary_bytes_never_panic() {
    // 2000 byte strings (~0.02 s): invalid UTF-8, UTF-16 marks, control bytes.
    runner(2000)
        .run(&prop::collection::vec(any::<u8>(), 0..256), |bytes| {
            check_measured(&bytes);
            Ok(())
        })
        .unwrap();
}

#[test]
fn measured_example_files_parse() {
    // The fuzz corpus seeds: the committed example and test files all parse.
    for path in [
        "../../data/examples/rig_frequency_response_synthetic.csv",
        "../../data/examples/rig_step_synthetic.csv",
    ] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(
            check_measured(&bytes),
            Outcome::Computed,
            "{}",
            path.display()
        );
    }
}

/// A JSON number: ordinary, tiny or huge, or an integer.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        60 => (-10.0..10.0f64).prop_map(|v| format!("{v}")),
        20 => (-3i32..4).prop_map(|v| format!("{v}")),
        // Exponents to ±30: beyond ~1e77 the solver's reported residual overflows (see
        // `riccati_overflowing_scaling_is_not_an_inf_success`); the parser alone is checked
        // on such numbers by `1e400` and by the fuzz target.
        5 => (-30i32..30).prop_map(|e| format!("1e{e}")),
        1 => prop::sample::select(vec!["1e400", "-0", "\"1\"", "null", "true", "[]", "{}"])
            .prop_map(str::to_string),
    ]
}

/// A JSON matrix: rows × columns numbers, ragged in some draws, or a bare number.
fn json_matrix(rows: usize, cols: usize) -> impl Strategy<Value = String> {
    let row = move |extra: usize| {
        prop::collection::vec(number(), cols + extra).prop_map(|v| format!("[{}]", v.join(", ")))
    };
    prop_oneof![
        30 => prop::collection::vec(row(0), rows).prop_map(|r| format!("[{}]", r.join(", "))),
        1 => prop::collection::vec((0..2usize).prop_flat_map(row), rows)
            .prop_map(|r| format!("[{}]", r.join(", "))),
        1 => number(),
    ]
}

/// A CARE document with n ≤ 5 states and m ≤ 3 inputs (5 is past the solved size, so
/// the parser alone is checked there), sometimes with an initial gain, a missing matrix,
/// upper-case names or trailing junk.
fn care_document() -> impl Strategy<Value = String> {
    (1..=5usize, 1..=3usize).prop_flat_map(|(n, m)| {
        (
            json_matrix(n, n),
            json_matrix(n, m),
            json_matrix(n, n),
            json_matrix(m, m),
            prop::option::of(json_matrix(m, n)),
            0..8u8,
        )
            .prop_map(|(a, b, q, r, k, variant)| {
                let (na, nq) = if variant == 1 { ("A", "Q") } else { ("a", "q") };
                let mut members = vec![
                    format!("\"{na}\": {a}"),
                    format!("\"b\": {b}"),
                    format!("\"{nq}\": {q}"),
                    format!("\"r\": {r}"),
                ];
                if let Some(k) = k {
                    members.push(format!("\"k\": {k}"));
                }
                if variant == 2 {
                    members.remove(1);
                }
                let mut text = format!("{{{}}}", members.join(", "));
                if variant == 3 {
                    text.push_str(" x");
                }
                text
            })
    })
}

#[test]
fn riccati_documents_parse_and_solve_or_give_an_input_error() {
    // 1000 documents, each parsed and (n ≤ 4) solved directly and, with a gain, by
    // Kleinman's iteration (~0.2 s).
    let solved = Cell::new(0);
    runner(1000)
        .run(&care_document(), |text| {
            if check_care_json(&text) == Outcome::Computed {
                solved.set(solved.get() + 1);
            }
            Ok(())
        })
        .unwrap();
    assert!(
        solved.get() >= 50,
        "only {} of 1000 documents solved",
        solved.get()
    );
}

#[test]
fn riccati_example_documents_solve() {
    for text in [
        r#"{"a": [[0, 1], [0, 0]], "b": [[0], [1]], "q": [[1, 0], [0, 1]], "r": [[1]]}"#,
        r#"{"a": 1, "b": 1, "q": 1, "r": 1}"#,
        r#"{"a": [[0, 1], [0, 0]], "b": [[0], [1]], "q": [[1, 0], [0, 1]], "r": [[1]], "k": [[1, 2]]}"#,
    ] {
        assert_eq!(check_care_json(text), Outcome::Computed, "{text}");
    }
}

#[test]
fn riccati_overflowing_scaling_is_not_an_inf_success() {
    // Found by this module's property: X = 1e92 is finite, but the reported relative
    // residual overflows (the Frobenius norm squares entries of XBR⁻¹BᵀX ~ 1e185). A
    // success must carry a finite residual, or the solve must be a typed error.
    let text =
        r#"{"a": [[0]], "b": [[1.559858997444156]], "q": [[1e185]], "r": 2.6733670060773282}"#;
    check_care_json(text);
}
