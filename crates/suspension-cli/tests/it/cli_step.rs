//! `suspension step`: step characteristics, linearity, the time series and its identities,
//! the semi-active simulation, the plot, and the input errors.

use crate::support::{
    arg, assert_close, assert_input_error, assert_well_formed_svg, csv, json, number, ok, run,
    temp_path, OUTPUT_KEYS,
};
use serde_json::Value;

fn step_json(extra: &[&str]) -> Value {
    let mut args = vec!["step", "--json"];
    args.extend_from_slice(extra);
    json(&ok(&args))
}

fn metric<'a>(v: &'a Value, output: &str) -> &'a Value {
    v["metrics"]
        .as_array()
        .expect("metrics")
        .iter()
        .find(|m| m["output"] == output)
        .unwrap_or_else(|| panic!("no metrics for {output}"))
}

#[test]
fn metrics_of_the_optimal_law() {
    let v = step_json(&[]);
    assert_eq!(v["controller"], "optimal");
    assert_eq!(v["method"], "exact");
    assert_eq!(number(&v, "/amplitude_m"), 0.01, "default step 10 mm");
    assert_eq!(number(&v, "/duration_s"), 3.0);
    assert_eq!(v["samples"], 3001);
    let metrics = v["metrics"].as_array().unwrap();
    let outputs: Vec<&str> = metrics
        .iter()
        .map(|m| m["output"].as_str().unwrap())
        .collect();
    assert_eq!(outputs, OUTPUT_KEYS);
    for m in metrics {
        let name = m["output"].as_str().unwrap();
        let settling = m["settling_time_s"].as_f64().expect("settles within 3 s");
        assert!((0.0..3.0).contains(&settling), "{name}: {settling}");
        let peak_time = m["peak_time_s"].as_f64().unwrap();
        assert!((0.0..=3.0).contains(&peak_time));
    }
    // The displacements end at the step height; the rest at 0.
    for key in ["body", "axle"] {
        let m = metric(&v, key);
        assert_eq!(m["final_value"].as_f64(), Some(0.01));
        let overshoot = m["overshoot_percent"].as_f64().unwrap();
        let peak = m["peak_value"].as_f64().unwrap();
        assert_close(overshoot, 100.0 * (peak - 0.01) / 0.01, 1e-12, key);
        assert!(m["rise_time_s"].as_f64().unwrap() > 0.0);
    }
    for key in ["travel", "tyre", "force", "body_acceleration"] {
        let m = metric(&v, key);
        assert_eq!(m["final_value"].as_f64(), Some(0.0), "{key}");
        assert!(m["overshoot_percent"].is_null() && m["rise_time_s"].is_null());
    }
    // The tyre deflection starts at −step: the road jumps under the wheel.
    assert_eq!(metric(&v, "tyre")["peak_value"].as_f64(), Some(-0.01));
    assert_eq!(metric(&v, "tyre")["peak_time_s"].as_f64(), Some(0.0));
}

#[test]
fn responses_scale_with_the_step_height() {
    let a = step_json(&["--controller", "sub-optimal"]);
    let b = step_json(&["--controller", "sub-optimal", "--amplitude", "-0.03"]);
    for key in OUTPUT_KEYS {
        let pa = metric(&a, key)["peak_value"].as_f64().unwrap();
        let pb = metric(&b, key)["peak_value"].as_f64().unwrap();
        assert_close(pb, -3.0 * pa, 1e-9, key);
        assert_eq!(
            metric(&a, key)["peak_time_s"],
            metric(&b, key)["peak_time_s"]
        );
    }
}

#[test]
fn csv_series_has_every_output_and_its_identities() {
    let text = ok(&["step", "--controller", "passive", "--csv", "-"]);
    let (header, rows) = csv(&text);
    assert_eq!(
        header,
        [
            "time_s",
            "road_m",
            "body_m",
            "axle_m",
            "body_acceleration_m_per_s2",
            "travel_m",
            "tyre_m",
            "tyre_load_ratio",
            "force_n",
            "relative_velocity_m_per_s"
        ]
    );
    assert_eq!(rows.len(), 3001, "3 s / 1 ms + 1");
    let value = |row: &[String], col: &str| -> f64 {
        let i = header.iter().position(|h| h == col).unwrap();
        row[i].parse().unwrap()
    };
    assert_eq!(value(&rows[0], "time_s"), 0.0);
    assert_eq!(value(&rows[3000], "time_s"), 3.0);
    let g = 9.806_65;
    let load = 31_500.0 / (g * (11.9 + 72.3));
    for row in rows.iter().step_by(97) {
        let (road, body, axle) = (
            value(row, "road_m"),
            value(row, "body_m"),
            value(row, "axle_m"),
        );
        assert_eq!(road, 0.01);
        let tol = 1e-15;
        assert!((value(row, "travel_m") - (axle - body)).abs() < tol);
        assert!((value(row, "tyre_m") - (axle - road)).abs() < tol);
        assert!((value(row, "tyre_load_ratio") + load * (axle - road)).abs() < 1e-12);
        // The passive law has no actuator force.
        assert!(value(row, "force_n").abs() < 1e-9);
    }
    // From rest: the body has not moved at t = 0.
    assert_eq!(value(&rows[0], "body_m"), 0.0);

    let path = temp_path("step.csv");
    let out = ok(&["step", "--controller", "passive", "--csv", arg(&path)]);
    assert_eq!(std::fs::read_to_string(&path).unwrap(), text);
    assert!(
        out.contains("3001 rows") && out.contains("settling"),
        "{out}"
    );
}

#[test]
fn time_step_and_duration_set_the_samples() {
    let (_, rows) = csv(&ok(&[
        "step",
        "--duration",
        "0.5",
        "--time-step",
        "0.01",
        "--csv",
        "-",
    ]));
    assert_eq!(rows.len(), 51);
}

#[test]
fn semi_active_laws_are_simulated() {
    for law in ["semi-active-skyhook", "semi-active-clipped"] {
        let v = step_json(&["--controller", law]);
        assert_eq!(v["method"], "simulated", "{law}");
        assert_eq!(metric(&v, "body")["final_value"].as_f64(), Some(0.01));
        assert!(metric(&v, "body")["settling_time_s"].as_f64().is_some());
        // The damper only dissipates: at rest it carries no force.
        let peak = metric(&v, "force")["peak_value"].as_f64().unwrap();
        assert!(peak.abs() > 1.0, "{law}: the damper works");
    }
    let (header, rows) = csv(&ok(&[
        "step",
        "--controller",
        "semi-active-skyhook",
        "--csv",
        "-",
    ]));
    let body = header.iter().position(|h| h == "body_m").unwrap();
    let last: f64 = rows[3000][body].parse().unwrap();
    assert!(
        (last - 0.01).abs() < 2e-4,
        "settled at the step height: {last}"
    );
}

#[test]
fn several_controllers_and_the_plot() {
    let v = step_json(&["--controller", "optimal,passive,semi-active-skyhook"]);
    let responses = v["responses"].as_array().expect("responses");
    assert_eq!(responses.len(), 3);
    assert_eq!(responses[2]["method"], "simulated");

    let path = temp_path("step.svg");
    let out = ok(&[
        "step",
        "--controller",
        "optimal,passive,semi-active-skyhook",
        "--plot",
        arg(&path),
    ]);
    assert!(out.contains("Plot written to"), "{out}");
    let svg = std::fs::read_to_string(&path).unwrap();
    assert_well_formed_svg(&svg);
    for needle in [
        "time (s)",
        "body displacement x2 (m)",
        "axle displacement x1 (m)",
        "travel x1 − x2 (m)",
        "actuator force (N)",
        "road step 0.01 m",
        "semi-active-skyhook",
    ] {
        assert!(svg.contains(needle), "{needle:?} not in the plot");
    }
    let (header, rows) = csv(&ok(&[
        "step",
        "--controller",
        "optimal,passive",
        "--duration",
        "0.1",
        "--csv",
        "-",
    ]));
    assert_eq!(header[0], "controller");
    assert_eq!(rows.len(), 2 * 101);
}

#[test]
fn a_panel_with_nothing_to_show_is_left_out_and_said_so() {
    // The passive law has no actuator: its force panel would be a flat zero line.
    let panel_titles = |svg: &str| -> Vec<String> {
        svg.split("class=\"panel-title\">")
            .skip(1)
            .map(|t| t.split('<').next().unwrap().to_string())
            .collect()
    };
    let path = temp_path("step-passive.svg");
    let out = ok(&["step", "--controller", "passive", "--plot", arg(&path)]);
    let note = "Left out of the plot, nothing to show: actuator force (constant 0 N).";
    assert!(out.contains(note), "{out}");
    let svg = std::fs::read_to_string(&path).unwrap();
    assert_well_formed_svg(&svg);
    assert_eq!(
        panel_titles(&svg),
        [
            "body displacement x2",
            "axle displacement x1",
            "suspension travel x1 − x2"
        ]
    );
    assert!(svg.contains("Left out, nothing to show: actuator force (constant 0 N)."));
    // With a law that uses its actuator the panel is drawn, and nothing is said.
    let path = temp_path("step-both.svg");
    let out = ok(&[
        "step",
        "--controller",
        "passive,optimal",
        "--plot",
        arg(&path),
    ]);
    assert!(!out.contains("Left out"), "{out}");
    let svg = std::fs::read_to_string(&path).unwrap();
    assert_eq!(panel_titles(&svg).len(), 4);
    assert!(!svg.contains("class=\"note\""));
    // A plot on standard output tells its note on standard error.
    let r = run(&["step", "--controller", "passive", "--plot", "-"]);
    assert_eq!(r.code, 0);
    assert!(r.stdout.starts_with("<?xml"));
    assert!(r.stderr.contains(note), "{}", r.stderr);
}

#[test]
fn table_names_units() {
    let out = ok(&["step"]);
    for needle in [
        "m/s²",
        "dimensionless",
        "overshoot",
        "settling time",
        "0.01 m road step",
    ] {
        assert!(out.contains(needle), "{needle:?} not in:\n{out}");
    }
    let help = ok(&["step", "--help"]);
    for needle in [
        "Examples:",
        "--amplitude <M>",
        "[default: 0.01]",
        "--time-step <S>",
    ] {
        assert!(help.contains(needle), "{needle:?} not in:\n{help}");
    }
}

// ------------------------------------------------------------------------ error paths

#[test]
fn bad_values_are_input_errors() {
    assert_input_error(
        &run(&["step", "--controller", "nope"]),
        &["unknown controller 'nope'"],
    );
    assert_input_error(&run(&["step", "--amplitude", "0"]), &["--amplitude 0 m"]);
    assert_input_error(&run(&["step", "--amplitude", "nan"]), &["--amplitude"]);
    assert_input_error(&run(&["step", "--duration", "-1"]), &["--duration -1 s"]);
    assert_input_error(&run(&["step", "--time-step", "0"]), &["--time-step 0 s"]);
    assert_input_error(
        &run(&["step", "--duration", "1e9", "--time-step", "1e-3"]),
        &["samples"],
    );
    assert_input_error(
        &run(&[
            "step",
            "--controller",
            "semi-active-skyhook",
            "--duration",
            "1e9",
        ]),
        &["samples"],
    );
}

#[test]
fn step_json_matches_its_schema() {
    crate::support::schema::assert_valid("step", &["step", "--json"]);
    // Several controllers (the `responses` form), exact and simulated, and a response
    // too short to settle (settling times null).
    crate::support::schema::assert_valid(
        "step",
        &[
            "step",
            "--json",
            "--controller",
            "optimal,passive,semi-active-skyhook",
            "--duration",
            "0.05",
        ],
    );
}
