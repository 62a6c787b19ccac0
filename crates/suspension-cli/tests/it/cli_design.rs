//! `suspension design`: the table, the JSON object and its keys, overrides reaching the
//! design, and the design's own input errors. Values are checked against docs/model.md chapter 1.

use std::process::{Command, Stdio};

use crate::support::schema::assert_valid;
use crate::support::{arg, assert_close, assert_input_error, json, number, ok, run, temp_file};
use serde_json::Value;

fn design_json(extra: &[&str]) -> Value {
    let mut args = vec!["design", "--json"];
    args.extend_from_slice(extra);
    json(&ok(&args))
}

fn array_len(v: &Value, pointer: &str) -> usize {
    v.pointer(pointer)
        .and_then(Value::as_array)
        .unwrap_or_else(|| panic!("no array at {pointer}"))
        .len()
}

#[test]
fn json_has_every_documented_key() {
    let v = design_json(&[]);
    for pointer in [
        "/vehicle/axle_mass",
        "/vehicle/body_mass",
        "/vehicle/tyre_stiffness",
        "/vehicle/spring_stiffness",
        "/lqr/performance_index",
        "/lqr/riccati/relative_residual",
        "/sub_optimal/ks",
        "/sub_optimal/ka",
        "/sub_optimal/kd",
        "/sub_optimal/kv",
        "/sub_optimal/performance_index",
        "/sub_optimal/increase_percent",
        "/five_signal/ks",
        "/five_signal/ka",
        "/five_signal/kb",
        "/five_signal/kd",
        "/five_signal/kv",
        "/five_signal/performance_index",
        "/frequency_shaped/performance_index",
    ] {
        number(&v, pointer);
    }
    assert_eq!(array_len(&v, "/lqr/k"), 4);
    assert_eq!(array_len(&v, "/lqr/poles"), 4);
    assert_eq!(array_len(&v, "/frequency_shaped/k"), 5);
    assert_eq!(array_len(&v, "/frequency_shaped/c"), 5);
    assert_eq!(array_len(&v, "/frequency_shaped/poles"), 5);
    for law in ["lqr", "sub_optimal", "five_signal", "frequency_shaped"] {
        let poles = v
            .pointer(&format!("/{law}/poles"))
            .and_then(Value::as_array)
            .unwrap();
        for p in poles {
            let re = p["re"].as_f64().expect("re");
            p["im"].as_f64().expect("im");
            assert!(re < 0.0, "{law} pole {p} is not stable");
        }
    }
    assert!(array_len(&v, "/errata") >= 1);
    assert_eq!(v["configuration"]["is_thesis_rig"], Value::Bool(true));
}

#[test]
fn thesis_rig_values_match_the_spec() {
    let v = design_json(&[]);
    assert_eq!(number(&v, "/vehicle/axle_mass"), 11.9);
    assert_eq!(number(&v, "/vehicle/tyre_stiffness"), 31_500.0);
    // docs/model.md section 1.2: exact matrices.
    let k = [20_819.3, -10_000.0, 501.81, -1_393.79];
    for (i, expected) in k.iter().enumerate() {
        assert_close(number(&v, &format!("/lqr/k/{i}")), *expected, 2e-5, "lqr.k");
    }
    assert_close(number(&v, "/lqr/k/1"), -10_000.0, 1e-10, "k2 = −sqrt(q2/r)");
    assert_close(number(&v, "/lqr/performance_index"), 0.34106, 2e-5, "J");
    assert!(number(&v, "/lqr/riccati/relative_residual") < 1e-10);
    // Section 1.3.
    assert_close(number(&v, "/sub_optimal/ks"), 17_480.0, 0.0, "ks");
    assert_close(number(&v, "/sub_optimal/ka"), -54.080, 1e-4, "ka");
    assert_close(number(&v, "/sub_optimal/kd"), 877.16, 1e-4, "kd");
    assert_close(number(&v, "/sub_optimal/kv"), -1559.19, 1e-4, "kv");
    assert_close(
        number(&v, "/sub_optimal/performance_index"),
        0.36597,
        2e-5,
        "J_sub",
    );
    assert_close(
        number(&v, "/sub_optimal/increase_percent"),
        7.3,
        0.01,
        "increase",
    );
    // Section 1.4.
    assert_close(number(&v, "/five_signal/ka"), -97.49, 1e-3, "ka");
    assert_close(number(&v, "/five_signal/kb"), -7.145, 1e-3, "kb");
    assert_close(
        number(&v, "/five_signal/performance_index"),
        0.34106,
        2e-5,
        "J5",
    );
    // Section 1.5.
    let ka = [32_709.7, -34_552.2, 3_164.71, -3_889.04, -126_491.1];
    for (i, expected) in ka.iter().enumerate() {
        assert_close(
            number(&v, &format!("/frequency_shaped/k/{i}")),
            *expected,
            2e-5,
            "frequency_shaped.k",
        );
    }
    let c = [0.7393, -36_698.8, -769.33, -4_130.6, -134_349.0];
    for (i, expected) in c.iter().enumerate() {
        assert_close(
            number(&v, &format!("/frequency_shaped/c/{i}")),
            *expected,
            1e-4,
            "frequency_shaped.c",
        );
    }
    // The thesis's printed values travel with the computed ones.
    assert_eq!(number(&v, "/lqr/thesis/k/0"), 20_825.0);
    assert_eq!(number(&v, "/five_signal/thesis/kb"), -5.325);
}

#[test]
fn set_and_config_reach_the_design() {
    let v = design_json(&["--set", "vehicle.axle_mass=12", "--set", "weights.r=4e-8"]);
    assert_eq!(number(&v, "/vehicle/axle_mass"), 12.0);
    // k2 = −sqrt(q2/r) exactly.
    assert_close(number(&v, "/lqr/k/1"), -5_000.0, 1e-10, "k2");
    assert_eq!(v["configuration"]["is_thesis_rig"], Value::Bool(false));

    let file = temp_file("design.toml", "[sub_optimal]\nspring_stiffness = 20000\n");
    let v = design_json(&["--config", arg(&file)]);
    assert_eq!(number(&v, "/sub_optimal/ks"), 20_000.0);
    assert_eq!(number(&v, "/vehicle/spring_stiffness"), 17_480.0);
    let v = design_json(&[
        "--config",
        arg(&file),
        "--set",
        "sub_optimal.spring_stiffness=15000",
    ]);
    assert_eq!(number(&v, "/sub_optimal/ks"), 15_000.0);
}

#[test]
fn table_shows_units_and_thesis_values() {
    let out = ok(&["design"]);
    for needle in [
        "Standard LQR",
        "Sub-optimal",
        "Five-signal",
        "Frequency-shaped",
        "N/m",
        "N·s/m",
        "20819.3",
        "20825",
        "-7.14461",
        "-5.325",
        "erratum five-signal-kb",
        "Errata",
        "closed-loop poles (rad/s)",
    ] {
        assert!(
            out.contains(needle),
            "{needle:?} missing from the table:\n{out}"
        );
    }
    assert!(!out.contains('\u{1b}'), "no terminal escape codes");
}

#[test]
fn a_closed_pipe_is_not_a_failure() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_suspension"))
        .args(["design"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(output.status.code(), Some(0), "{stderr}");
}

#[test]
fn undetectable_body_mode_is_an_input_error() {
    // q2 = 0 leaves the body's rigid-body motion unseen by the cost: no stabilising
    // solution. One line, exit status 2.
    let r = run(&["design", "--set", "weights.q2=0"]);
    assert_input_error(&r, &["standard LQR", "stabilising"]);
}

#[test]
fn design_validates_before_computing() {
    let r = run(&["design", "--json", "--set", "vehicle.body_mass=0"]);
    assert_input_error(&r, &["vehicle.body_mass = 0 kg", "> 0"]);
    let r = run(&["design", "--set", "sub_optimal.spring_stiffness=-5"]);
    assert_input_error(&r, &["sub_optimal.spring_stiffness = -5 N/m"]);
}

#[test]
fn design_json_matches_its_schema() {
    assert_valid("design", &["design", "--json"]);
    // Both laws evaluated beside the optimum fail here (an unstable closed loop), so
    // `with_thesis_kb` and `thesis_printed` are `{ "error": .. }` objects.
    let out = design_json(&[
        "--set",
        "vehicle.tyre_stiffness=3000",
        "--set",
        "sub_optimal.spring_stiffness=500",
    ]);
    assert!(out["five_signal"]["with_thesis_kb"]["error"].is_string());
    assert!(out["frequency_shaped"]["thesis_printed"]["error"].is_string());
    assert_valid(
        "design",
        &[
            "design",
            "--json",
            "--set",
            "vehicle.tyre_stiffness=3000",
            "--set",
            "sub_optimal.spring_stiffness=500",
        ],
    );
    // A configuration file: `configuration.file` is a string instead of null.
    let file = temp_file("schema-design.toml", "[weights]\nq2 = 3\n");
    assert_valid("design", &["design", "--json", "--config", arg(&file)]);
}
