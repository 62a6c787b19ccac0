//! `suspension compare`: one row per controller with every required value, exact and
//! simulated rows, the road description, the table and CSV headers, and the input errors.
//! Simulations are kept short (--duration 20) so that the tests stay fast.

use crate::support::{
    arg, assert_close, assert_input_error, csv, json, number, ok, run, temp_path,
};
use serde_json::Value;

const REQUIRED: [&str; 9] = [
    "body_acceleration_rms",
    "weighted_acceleration_rms",
    "suspension_travel_rms",
    "tyre_deflection_rms",
    "tyre_load_ratio_rms",
    "force_rms",
    "power_mean",
    "power_abs_mean",
    "controller",
];

fn compare_json(extra: &[&str]) -> Value {
    let mut args = vec!["compare", "--json", "--duration", "20"];
    args.extend_from_slice(extra);
    json(&ok(&args))
}

fn row<'a>(v: &'a Value, controller: &str) -> &'a Value {
    v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["controller"] == controller)
        .unwrap_or_else(|| panic!("no row for {controller}"))
}

#[test]
fn one_row_per_controller_with_every_value() {
    let v = compare_json(&[]);
    let rows = v["rows"].as_array().expect("rows");
    let names: Vec<&str> = rows
        .iter()
        .map(|r| r["controller"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "optimal",
            "sub-optimal",
            "five-signal",
            "frequency-shaped",
            "passive",
            "skyhook",
            "groundhook",
            "hybrid",
            "semi-active-skyhook",
            "semi-active-clipped"
        ]
    );
    for r in rows {
        let name = r["controller"].as_str().unwrap();
        for key in REQUIRED.iter().filter(|k| **k != "controller") {
            let x = r[*key].as_f64().unwrap_or_else(|| panic!("{name}: {key}"));
            assert!(x.is_finite(), "{name}: {key} = {x}");
        }
        assert!(!r["comfort"].as_str().unwrap().is_empty(), "{name}");
        for key in [
            "body_acceleration_rms",
            "weighted_acceleration_rms",
            "suspension_travel_rms",
            "tyre_deflection_rms",
            "tyre_load_ratio_rms",
        ] {
            assert!(r[key].as_f64().unwrap() > 0.0, "{name}: {key}");
        }
        let semi = name.starts_with("semi-active");
        assert_eq!(
            r["method"],
            if semi { "simulated" } else { "exact" },
            "{name}"
        );
        if semi {
            assert!(r["vibration_dose_value"].as_f64().unwrap() > 0.0);
            assert_eq!(r["simulation"]["seed"], 1);
            assert_eq!(number(r, "/simulation/duration_s"), 20.0);
            // A damper only dissipates.
            assert!(r["power_mean"].as_f64().unwrap() <= 0.0, "{name}");
        } else {
            assert!(r["vibration_dose_value"].is_null(), "{name}");
            assert!(r["simulation"].is_null());
        }
        assert!(
            r["power_abs_mean"].as_f64().unwrap()
                >= r["power_mean"].as_f64().unwrap().abs() - 1e-12
        );
    }
    // The passive law has no actuator.
    assert_eq!(number(row(&v, "passive"), "/force_rms"), 0.0);
    // The five-signal law realises the LQR exactly.
    assert_close(
        number(row(&v, "five-signal"), "/body_acceleration_rms"),
        number(row(&v, "optimal"), "/body_acceleration_rms"),
        1e-6,
        "five-signal = optimal",
    );
}

#[test]
fn road_is_described_in_si_units() {
    let v = compare_json(&["--controllers", "optimal", "--road", "d", "--speed", "25"]);
    assert_eq!(v["road"]["class"], "D");
    assert_eq!(
        number(&v, "/road/displacement_psd_at_reference_m3"),
        1024e-6
    );
    assert_eq!(number(&v, "/road/speed_m_per_s"), 25.0);
    // q = 2π² n0² Gd(n0) V (docs/model.md section 3.1), written out here.
    let q = 2.0 * std::f64::consts::PI.powi(2) * 0.01 * 1024e-6 * 25.0;
    assert_close(
        number(&v, "/road/velocity_intensity_m2_per_s"),
        q,
        1e-12,
        "q",
    );
    assert_eq!(v["rows"].as_array().unwrap().len(), 1);
    // The RMS values of a linear law grow as sqrt(q).
    let c = compare_json(&["--controllers", "optimal", "--road", "C", "--speed", "25"]);
    assert_close(
        number(&v, "/rows/0/suspension_travel_rms"),
        2.0 * number(&c, "/rows/0/suspension_travel_rms"),
        1e-9,
        "class D is 4× class C in Gd(n0)",
    );
}

#[test]
fn exact_rows_agree_with_a_simulation() {
    // Independent route: the simulated passive law on the same road, 200 s.
    let exact = json(&ok(&["compare", "--json", "--controllers", "passive"]));
    let simulated = json(&ok(&[
        "compare",
        "--json",
        "--controllers",
        "passive",
        "--simulate-linear",
        "--duration",
        "200",
    ]));
    assert_eq!(simulated["rows"][0]["method"], "simulated");
    for key in [
        "body_acceleration_rms",
        "weighted_acceleration_rms",
        "suspension_travel_rms",
        "tyre_deflection_rms",
    ] {
        let e = number(&exact, &format!("/rows/0/{key}"));
        let s = number(&simulated, &format!("/rows/0/{key}"));
        assert_close(s, e, 0.08, key);
    }
}

#[test]
fn table_and_csv_name_their_units() {
    let out = ok(&[
        "compare",
        "--duration",
        "20",
        "--controllers",
        "optimal,semi-active-skyhook",
    ]);
    for needle in [
        "m/s²",
        "m/s^1.75",
        " N ",
        " W ",
        "exact",
        "simulated",
        "class C",
        "20 m/s",
    ] {
        assert!(out.contains(needle), "{needle:?} not in:\n{out}");
    }
    let text = ok(&[
        "compare",
        "--duration",
        "20",
        "--controllers",
        "optimal,passive,semi-active-clipped",
        "--csv",
        "-",
    ]);
    let (header, rows) = csv(&text);
    assert_eq!(
        header,
        [
            "controller",
            "method",
            "body_acceleration_rms_m_per_s2",
            "weighted_acceleration_rms_m_per_s2",
            "suspension_travel_rms_m",
            "tyre_deflection_rms_m",
            "tyre_load_ratio_rms",
            "force_rms_n",
            "power_mean_w",
            "power_abs_mean_w",
            "vibration_dose_value_m_per_s1_75",
            "comfort"
        ]
    );
    assert_eq!(rows.len(), 3);
    assert_eq!(rows[2][1], "simulated");
    let path = temp_path("compare.csv");
    let out = ok(&[
        "compare",
        "--duration",
        "20",
        "--controllers",
        "optimal,passive,semi-active-clipped",
        "--csv",
        arg(&path),
    ]);
    assert!(out.contains("CSV written to"), "{out}");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), text);
    let help = ok(&["compare", "--help"]);
    assert!(
        help.contains("Examples:") && help.contains("[default: 20]"),
        "{help}"
    );
}

#[test]
fn seed_changes_only_the_simulated_rows() {
    let a = compare_json(&["--controllers", "optimal,semi-active-skyhook"]);
    let b = compare_json(&[
        "--controllers",
        "optimal,semi-active-skyhook",
        "--seed",
        "7",
    ]);
    assert_eq!(a["rows"][0], b["rows"][0]);
    assert_ne!(
        a["rows"][1]["body_acceleration_rms"],
        b["rows"][1]["body_acceleration_rms"]
    );
    let again = compare_json(&[
        "--controllers",
        "optimal,semi-active-skyhook",
        "--seed",
        "7",
    ]);
    assert_eq!(again, b, "the same seed gives the same numbers");
}

// ------------------------------------------------------------------------ error paths

#[test]
fn bad_values_are_input_errors() {
    assert_input_error(&run(&["compare", "--speed", "-20"]), &["--speed -20 m/s"]);
    assert_input_error(&run(&["compare", "--speed", "0"]), &["--speed 0 m/s"]);
    assert_input_error(&run(&["compare", "--road", "Q"]), &["road class \"Q\""]);
    assert_input_error(
        &run(&["compare", "--controllers", "optimal,nope"]),
        &["unknown controller 'nope'"],
    );
    assert_input_error(
        &run(&[
            "compare",
            "--duration",
            "3",
            "--controllers",
            "semi-active-skyhook",
        ]),
        &["--warm-up 5 s"],
    );
    assert_input_error(
        &run(&["compare", "--time-step", "-1"]),
        &["--time-step -1 s"],
    );
    assert_input_error(&run(&["compare", "--warm-up", "-1"]), &["--warm-up -1 s"]);
    assert_input_error(
        &run(&["compare", "--set", "baseline.hybrid_blend=2"]),
        &["baseline.hybrid_blend = 2 (dimensionless)", "[0, 1]"],
    );
}

#[test]
fn the_road_can_be_given_by_gd_or_by_the_thesis_theta() {
    // θ = n0² Gd(n0): θ = 2.56e−6 m is class C's Gd(n0) = 2.56e−4 m³, so the exact rows
    // are identical to those of --road C.
    let by_class = compare_json(&["--controllers", "optimal,passive", "--road", "C"]);
    let by_theta = compare_json(&["--controllers", "optimal,passive", "--theta", "2.56e-6"]);
    let by_psd = compare_json(&["--controllers", "optimal,passive", "--psd", "2.56e-4"]);
    for v in [&by_theta, &by_psd] {
        assert_eq!(v["road"]["class"], "C");
        assert_eq!(v["road"]["class_given"], false);
        for c in ["optimal", "passive"] {
            let a = number(row(&by_class, c), "/weighted_acceleration_rms");
            let b = number(row(v, c), "/weighted_acceleration_rms");
            assert!((a / b - 1.0).abs() < 1e-12, "{c}: {a} vs {b}");
        }
    }
    assert_input_error(&run(&["compare", "--theta", "-1"]), &["--theta"]);
    assert_input_error(&run(&["compare", "--psd", "0"]), &["--psd"]);
}

#[test]
fn compare_json_matches_its_schema() {
    // The preset: exact rows (simulation null, no vibration dose value).
    crate::support::schema::assert_valid("compare", &["compare", "--json"]);
    // Simulated rows beside exact ones, on a road given by its Gd(n0).
    crate::support::schema::assert_valid(
        "compare",
        &[
            "compare",
            "--json",
            "--psd",
            "3e-5",
            "--controllers",
            "passive,semi-active-clipped",
            "--duration",
            "20",
        ],
    );
    crate::support::schema::assert_valid(
        "compare",
        &[
            "compare",
            "--json",
            "--theta",
            "2.5e-6",
            "--controllers",
            "optimal",
            "--simulate-linear",
            "--duration",
            "20",
        ],
    );
}
