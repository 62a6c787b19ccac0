//! Every command's JSON at the preset against outputs recorded before the architecture
//! change (`tests/data/golden`, see its README): the restructuring moved code, it was not
//! to change any printed number. New keys (such as `schema_version`) may be added; a key
//! that disappears, a value that changes or a list that changes length fails.

use serde_json::Value;

use crate::support::{json, ok};

const GOLDEN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/golden");
const EXAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/examples");

/// Keys whose values are wall-clock timings, different on every run.
fn is_timing(key: &str) -> bool {
    key.contains("elapsed") || key.contains("seconds")
}

/// Compare `actual` with the recorded `expected`, collecting differences. Numbers agree
/// when |a − e| ≤ 1e−12·max(|a|, |e|): the change reorganises code without changing the
/// arithmetic, so results are expected bit for bit; the bound leaves room for a
/// reassociated sum of up to ~1000 terms (n·u ≈ 2e−13) should one be reordered.
fn compare(expected: &Value, actual: &Value, path: &str, out: &mut Vec<String>) {
    match (expected, actual) {
        (Value::Object(e), Value::Object(a)) => {
            for (k, ev) in e {
                if is_timing(k) {
                    continue;
                }
                match a.get(k) {
                    Some(av) => compare(ev, av, &format!("{path}.{k}"), out),
                    None => out.push(format!("{path}.{k}: missing")),
                }
            }
        }
        (Value::Array(e), Value::Array(a)) => {
            if e.len() != a.len() {
                out.push(format!("{path}: {} items, recorded {}", a.len(), e.len()));
                return;
            }
            for (i, (ev, av)) in e.iter().zip(a).enumerate() {
                compare(ev, av, &format!("{path}[{i}]"), out);
            }
        }
        (Value::Number(e), Value::Number(a)) => {
            let (e, a) = (
                e.as_f64().unwrap_or(f64::NAN),
                a.as_f64().unwrap_or(f64::NAN),
            );
            if !((a - e).abs() <= 1e-12 * a.abs().max(e.abs())) {
                out.push(format!("{path}: {a}, recorded {e}"));
            }
        }
        (Value::String(e), Value::String(a)) if e.contains('/') || a.contains('/') => {
            // A file's path depends on where the repository is checked out: its name
            // must agree.
            let name = |p: &str| p.rsplit('/').next().unwrap_or(p).to_string();
            if name(e) != name(a) {
                out.push(format!("{path}: {a}, recorded {e}"));
            }
        }
        (e, a) => {
            if e != a {
                out.push(format!("{path}: {a}, recorded {e}"));
            }
        }
    }
}

fn check(name: &str, args: &[&str]) {
    let path = format!("{GOLDEN}/{name}.json");
    let recorded = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let expected = json(&recorded);
    let actual = json(&ok(args));
    // Every document carries its schema version (an array document: every item).
    let documents: Vec<&Value> = match &actual {
        Value::Array(items) => items.iter().collect(),
        other => vec![other],
    };
    for d in documents {
        assert_eq!(d["schema_version"], 1, "{name}: schema_version");
    }
    let mut out = Vec::new();
    compare(&expected, &actual, name, &mut out);
    assert!(
        out.is_empty(),
        "{name}: {} differences from the recorded output, first: {:#?}",
        out.len(),
        &out[..out.len().min(10)]
    );
}

#[test]
fn design_is_as_recorded() {
    check("design", &["design", "--json"]);
}

#[test]
fn riccati_is_as_recorded() {
    let input = format!("{GOLDEN}/care.json");
    check("riccati", &["riccati", "--input", &input, "--json"]);
}

#[test]
fn linear_analyses_are_as_recorded() {
    check(
        "freq",
        &[
            "freq", "--from", "1", "--to", "15", "--points", "29", "--json",
        ],
    );
    check("step", &["step", "--json"]);
    check("compare", &["compare", "--json"]);
}

#[test]
fn hydraulic_runs_are_as_recorded() {
    check(
        "freq_hydraulic",
        &[
            "freq",
            "--actuator",
            "hydraulic",
            "--from",
            "1",
            "--to",
            "15",
            "--points",
            "8",
            "--json",
        ],
    );
    check(
        "simulate",
        &[
            "simulate",
            "--input",
            "sine:3.3",
            "--duration",
            "0.3",
            "--output-step",
            "0.005",
            "--json",
        ],
    );
    check(
        "sweep",
        &[
            "sweep",
            "--vary",
            "hydraulic.spool_gain=1e-4,5e-4",
            "--from",
            "1",
            "--to",
            "10",
            "--points",
            "4",
            "--json",
        ],
    );
    check("force_loop", &["force-loop", "--json"]);
    check("size_valve", &["size-valve", "--json", "--no-check"]);
}

#[test]
fn fits_are_as_recorded() {
    let freq = format!("{EXAMPLES}/rig_frequency_response_synthetic.csv");
    let step = format!("{EXAMPLES}/rig_step_synthetic.csv");
    for (name, file) in [("fit_freq", &freq), ("fit_step", &step)] {
        check(
            name,
            &[
                "fit",
                "--measured",
                file,
                "--params",
                "hydraulic.flow_coefficient",
                "--json",
            ],
        );
    }
}
