//! `suspension simulate`: the CSV and JSON shapes, the ideal and hydraulic actuators
//! against each other, the inputs, the integrator choice and the stability-limit check,
//! the plot, and the input errors. Every run is short (well under a second of work).

use crate::support::{
    arg, assert_close, assert_input_error, assert_well_formed_svg, csv, json, number, ok, run,
    temp_path,
};
use serde_json::Value;

/// The columns every run has, in order after `time_s`.
const COMMON_COLUMNS: [&str; 7] = [
    "time_s",
    "road_m",
    "axle_m",
    "body_m",
    "axle_velocity_m_per_s",
    "body_velocity_m_per_s",
    "force_n",
];

/// The columns of the hydraulic actuator only.
const HYDRAULIC_COLUMNS: [&str; 3] = ["pressure_y_pa", "pressure_z_pa", "spool_m"];

const SUMMARY_KEYS: [&str; 9] = [
    "body_settling_time_s",
    "max_pressure_pa",
    "min_pressure_pa",
    "peak_axle_m",
    "peak_body_m",
    "peak_force_n",
    "peak_spool_command_m",
    "peak_spool_m",
    "time_at_spool_limit_s",
];

fn simulate_json(extra: &[&str]) -> Value {
    let mut args = vec!["simulate", "--json"];
    args.extend_from_slice(extra);
    json(&ok(&args))
}

fn column(header: &[String], rows: &[Vec<String>], name: &str) -> Vec<f64> {
    let i = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    rows.iter().map(|r| r[i].parse::<f64>().unwrap()).collect()
}

#[test]
fn hydraulic_csv_has_the_columns_and_one_row_per_sample() {
    let text = ok(&["simulate", "--duration", "0.2", "--csv", "-"]);
    let (header, rows) = csv(&text);
    assert_eq!(&header[..COMMON_COLUMNS.len()], COMMON_COLUMNS);
    for c in HYDRAULIC_COLUMNS {
        assert!(header.iter().any(|h| h == c), "{c} missing from {header:?}");
    }
    assert_eq!(rows.len(), 201, "0.2 s every 1 ms, both ends");
    let t = column(&header, &rows, "time_s");
    assert_eq!(t[0], 0.0);
    assert_close(t[200], 0.2, 1e-12, "last time");
    // The thesis's step test: the axle starts 10.6 mm up, the body and road at 0.
    assert_eq!(column(&header, &rows, "axle_m")[0], 0.0106);
    assert_eq!(column(&header, &rows, "body_m")[0], 0.0);
    assert!(column(&header, &rows, "road_m").iter().all(|&x| x == 0.0));
    let py = column(&header, &rows, "pressure_y_pa");
    assert!(py.iter().all(|p| p.is_finite() && *p > 0.0));
}

#[test]
fn ideal_csv_has_the_same_columns_without_the_hydraulic_ones() {
    let text = ok(&[
        "simulate",
        "--actuator",
        "ideal",
        "--duration",
        "0.3",
        "--csv",
        "-",
    ]);
    let (header, rows) = csv(&text);
    assert_eq!(&header[..COMMON_COLUMNS.len()], COMMON_COLUMNS);
    for c in HYDRAULIC_COLUMNS {
        assert!(!header.iter().any(|h| h == c), "{c} in the ideal run");
    }
    assert_eq!(rows.len(), 301);
    assert_eq!(column(&header, &rows, "axle_m")[0], 0.0106);
    // The velocities are the derivatives of the displacements (central differences,
    // O(h²) with h = 1 ms).
    for (x, v) in [
        ("axle_m", "axle_velocity_m_per_s"),
        ("body_m", "body_velocity_m_per_s"),
    ] {
        let x = column(&header, &rows, x);
        let v = column(&header, &rows, v);
        let scale = v.iter().fold(0.0_f64, |m, a| m.max(a.abs()));
        for k in 1..x.len() - 1 {
            let difference = (x[k + 1] - x[k - 1]) / 2e-3;
            assert!(
                (difference - v[k]).abs() < 2e-2 * scale,
                "{k}: {difference} vs {}",
                v[k]
            );
        }
    }
}

#[test]
fn json_has_the_series_the_summary_and_the_plan() {
    let v = simulate_json(&["--duration", "0.25"]);
    assert_eq!(v["actuator"], "hydraulic");
    assert_eq!(v["controller"], "sub-optimal");
    assert_eq!(v["input"]["kind"], "thesis-step");
    assert_eq!(v["input"]["balanced"], false);
    assert_eq!(v["samples"], 251);
    let summary = v["summary"].as_object().unwrap();
    let mut keys: Vec<&str> = summary.keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(keys, SUMMARY_KEYS);
    assert_eq!(number(&v, "/summary/peak_axle_m"), 0.0106);
    assert!(number(&v, "/summary/peak_body_m") > 0.0);
    let spool = number(&v, "/summary/peak_spool_m");
    assert!(
        spool > 0.0 && spool <= 1e-3,
        "within the spool limit: {spool}"
    );
    let at_limit = number(&v, "/summary/time_at_spool_limit_s");
    assert!((0.0..=0.25).contains(&at_limit));
    assert!(number(&v, "/summary/min_pressure_pa") <= number(&v, "/summary/max_pressure_pa"));
    let plan = &v["integrator"];
    for key in ["kind", "reason"] {
        assert!(plan[key].is_string(), "{key}");
    }
    assert!(["rk4", "adaptive", "stiff"].contains(&plan["kind"].as_str().unwrap()));
    assert!(number(&v, "/integrator/rk4_stability_limit_s") > 0.0);
    assert!(number(&v, "/integrator/fastest_eigenvalue_per_s") > 0.0);
    let series = v["series"].as_object().unwrap();
    for c in COMMON_COLUMNS.iter().chain(&HYDRAULIC_COLUMNS) {
        let values = series[*c].as_array().unwrap_or_else(|| panic!("{c}"));
        assert_eq!(values.len(), 251, "{c}");
    }
    // The text report names the integrator and its stability limit.
    let text = ok(&["simulate", "--duration", "0.1"]);
    assert!(
        text.contains("Integrator:") && text.contains("stability limit"),
        "{text}"
    );
    assert!(text.contains("peak body displacement"), "{text}");
}

#[test]
fn ideal_and_hydraulic_agree_at_a_high_servo_gain_and_not_at_the_rig_s() {
    // Csp·Kf = 150e-9 (50 × the rig's): the force loop no longer locks up, so the
    // actuator follows the law (thesis Figure 5.13).
    let fast = [
        "--input",
        "step:0.01",
        "--duration",
        "0.5",
        "--set",
        "hydraulic.flow_coefficient=1.5e-3",
    ];
    let mut hydraulic = fast.to_vec();
    hydraulic.extend(["--actuator", "hydraulic"]);
    let mut ideal = fast.to_vec();
    ideal.extend(["--actuator", "ideal"]);
    let h = simulate_json(&hydraulic);
    let i = simulate_json(&ideal);
    assert_eq!(i["integrator"]["kind"], "exact");
    assert_eq!(i["summary"]["peak_spool_m"], Value::Null);
    assert_close(
        number(&h, "/summary/peak_body_m"),
        number(&i, "/summary/peak_body_m"),
        0.03,
        "body step peak",
    );
    assert_close(
        number(&h, "/summary/peak_axle_m"),
        number(&i, "/summary/peak_axle_m"),
        0.03,
        "axle step peak",
    );
    // The fast valve makes the model stiff: the linearised limit is far below 1 ms.
    assert!(number(&h, "/integrator/rk4_stability_limit_s") < 1e-4);
    // At the rig's Csp·Kf = 3e-9 the axle locks to the body: the body's excursion in
    // the thesis's step test is several times the ideal actuator's.
    let rig = simulate_json(&["--duration", "0.5"]);
    let rig_ideal = simulate_json(&["--duration", "0.5", "--actuator", "ideal"]);
    assert!(
        number(&rig, "/summary/peak_body_m") > 2.0 * number(&rig_ideal, "/summary/peak_body_m")
    );
}

#[test]
fn sine_road_and_balanced_inputs() {
    let v = simulate_json(&["--input", "sine:5", "--duration", "0.4"]);
    assert_eq!(v["input"]["kind"], "sine");
    assert_eq!(number(&v, "/input/amplitude_m"), 0.0041);
    assert_eq!(v["samples"], 401);
    let road: Vec<f64> = v["series"]["road_m"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let peak = road.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    assert_close(peak, 0.0041, 1e-3, "sine amplitude");
    // The default duration of a sine is five periods.
    let v = simulate_json(&["--input", "sine:10", "--actuator", "ideal"]);
    assert_close(number(&v, "/duration_s"), 0.5, 1e-9, "five periods");

    let args = [
        "simulate",
        "--input",
        "road:C:20",
        "--duration",
        "0.3",
        "--csv",
        "-",
    ];
    let first = ok(&args);
    assert_eq!(first, ok(&args), "the same seed gives the same run");
    let mut other = args.to_vec();
    other.extend(["--seed", "2"]);
    assert_ne!(first, ok(&other), "another seed, another road");
    let (header, rows) = csv(&first);
    assert_eq!(rows.len(), 301);
    assert!(column(&header, &rows, "road_m").iter().any(|x| *x != 0.0));

    let v = simulate_json(&["--balanced", "--duration", "0.1"]);
    assert_eq!(v["input"]["balanced"], true);
}

#[test]
fn the_integrator_is_chosen_or_given() {
    for kind in ["rk4", "adaptive", "stiff"] {
        let v = simulate_json(&["--duration", "0.05", "--integrator", kind]);
        assert_eq!(v["integrator"]["kind"], kind);
    }
    let v = simulate_json(&["--duration", "0.05", "--step", "1e-4"]);
    assert_eq!(v["integrator"]["kind"], "rk4", "--step implies rk4");
    assert_eq!(number(&v, "/integrator/rk4_step_s"), 1e-4);
    assert_eq!(v["integrator"]["warning"], Value::Null);
}

#[test]
fn a_step_beyond_the_stability_limit_needs_force() {
    let r = run(&[
        "simulate",
        "--duration",
        "0.05",
        "--integrator",
        "rk4",
        "--step",
        "0.01",
    ]);
    assert_input_error(&r, &["RK4 step 0.01 s", "stability limit"]);
    assert!(r.stderr.contains("--force"), "{}", r.stderr);
    let r = run(&[
        "simulate",
        "--duration",
        "0.05",
        "--step",
        "0.002",
        "--force",
        "--json",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stderr.starts_with("warning: "), "{}", r.stderr);
    assert!(r.stderr.contains("stability limit"), "{}", r.stderr);
    let v = json(&r.stdout);
    assert!(v["integrator"]["warning"].is_string());
}

#[test]
fn plots_are_well_formed() {
    for actuator in ["hydraulic", "ideal"] {
        let path = temp_path(&format!("simulate-{actuator}.svg"));
        let out = ok(&[
            "simulate",
            "--actuator",
            actuator,
            "--duration",
            "0.2",
            "--plot",
            arg(&path),
        ]);
        assert!(out.contains("Plot written to"), "{out}");
        let svg = std::fs::read_to_string(&path).unwrap();
        assert_well_formed_svg(&svg);
        assert!(svg.contains("body x2"));
        assert_eq!(svg.contains("spool Xsp"), actuator == "hydraulic");
    }
}

#[test]
fn the_frequency_shaped_start_up_and_its_soft_start() {
    // Thesis section 5.2: a drifted integrator (30 V) at connection asks for Kf·30 V =
    // 3 mm of spool, three times its travel; the soft start asks for none at t = 0 and
    // never reaches the stop.
    let base = [
        "--controller",
        "frequency-shaped",
        "--input",
        "startup:30",
        "--duration",
        "2",
    ];
    let bare = simulate_json(&base);
    assert_eq!(bare["input"]["kind"], "startup");
    assert_close(
        number(&bare, "/summary/peak_spool_command_m"),
        3e-3,
        1e-12,
        "drive asked at connection",
    );
    assert!(number(&bare, "/summary/time_at_spool_limit_s") > 0.05);
    let mut soft = base.to_vec();
    soft.extend(["--set", "hydraulic.integrator_soft_start=2"]);
    let soft = simulate_json(&soft);
    assert_eq!(number(&soft, "/summary/time_at_spool_limit_s"), 0.0);
    assert!(number(&soft, "/summary/peak_spool_command_m") < 0.5e-3);
    assert!(soft["series"]["spool_command_m"].is_array());
}

#[test]
fn bad_inputs_are_input_errors() {
    for (args, needles) in [
        (
            vec!["--input", "ramp:3"],
            vec!["--input ramp:3", "unknown form"],
        ),
        (vec!["--input", "step:tall"], vec!["'tall'"]),
        (vec!["--input", "sine:0"], vec!["frequency in Hz > 0"]),
        (vec!["--input", "startup:x"], vec!["integrator output in V"]),
        (
            vec!["--input", "startup:30"],
            vec!["integral state", "frequency-shaped"],
        ),
        (
            vec![
                "--input",
                "startup:30",
                "--controller",
                "frequency-shaped",
                "--actuator",
                "ideal",
            ],
            vec!["--actuator hydraulic"],
        ),
        (
            vec!["--set", "hydraulic.integrator_soft_start=-1"],
            vec!["hydraulic.integrator_soft_start = -1 s"],
        ),
        (vec!["--input", "road:Q:20"], vec!["\"Q\""]),
        (vec!["--input", "road:C:-5"], vec!["speed in m/s > 0"]),
        (vec!["--duration", "-1"], vec!["--duration -1 s"]),
        (vec!["--output-step", "0"], vec!["--output-step 0 s"]),
        (
            vec!["--set", "hydraulic.chamber_volume_y=0"],
            vec!["hydraulic.chamber_volume_y = 0 m³", "> 0"],
        ),
        (
            vec!["--set", "hydraulic.return_pressure=2e7"],
            vec![
                "hydraulic.return_pressure = 2e7 Pa",
                "hydraulic.supply_pressure",
            ],
        ),
        (
            vec!["--set", "hydraulic.bulk_modulus=-1e9"],
            vec!["hydraulic.bulk_modulus = -1e9 Pa", "> 0"],
        ),
        (
            vec!["--controller", "semi-active-skyhook"],
            vec!["semi-active-skyhook", "damper"],
        ),
        (
            vec!["--controller", "optimal,passive"],
            vec!["one controller"],
        ),
        (
            vec!["--balanced", "--input", "step:0.01"],
            vec!["--balanced", "step:thesis"],
        ),
        (
            vec!["--actuator", "ideal", "--step", "1e-4"],
            vec!["hydraulic actuator only"],
        ),
        (
            vec!["--actuator", "ideal", "--balanced"],
            vec!["--balanced", "ideal"],
        ),
        (
            vec!["--integrator", "stiff", "--step", "1e-4"],
            vec!["--step is the fixed RK4 step"],
        ),
        (vec!["--tolerance", "2"], vec!["--tolerance 2"]),
        (
            vec!["--balanced", "--controller", "optimal"],
            vec!["position feedback"],
        ),
    ] {
        let mut all = vec!["simulate", "--duration", "0.05"];
        if args.contains(&"--duration") {
            all.truncate(1);
        }
        all.extend(args.iter().copied());
        assert_input_error(&run(&all), &needles);
    }
}

#[test]
fn help_documents_the_hydraulic_commands() {
    for (command, needles) in [
        (
            "simulate",
            vec![
                "step:thesis",
                "road:CLASS:SPEED",
                "--integrator",
                "--force",
                "pressure_y_pa",
            ],
        ),
        ("sweep", vec!["--vary", "Figures 5.12/5.13", "--input"]),
        ("force-loop", vec!["c_eq", "--fraction", "50-fold"]),
        (
            "freq",
            vec!["--actuator", "spool_saturated_fraction", "--threads"],
        ),
    ] {
        let out = ok(&[command, "--help"]);
        assert!(
            out.contains("Examples:") && out.contains("Usage:"),
            "{command}"
        );
        for needle in needles {
            assert!(out.contains(needle), "{command}: {needle:?} not in:\n{out}");
        }
    }
    let top = ok(&["--help"]);
    for command in ["simulate", "sweep", "force-loop"] {
        assert!(top.contains(&format!("suspension {command}")), "{command}");
    }
}

#[test]
fn simulate_json_matches_its_schema() {
    // The golden run (hydraulic, sine), an ideal run with its exact plan and a road
    // input, and the balanced thesis step at the adaptive integrator.
    let short = ["--duration", "0.1", "--output-step", "0.005"];
    let with = |extra: &[&'static str]| {
        let mut args = vec!["simulate", "--json"];
        args.extend_from_slice(&short);
        args.extend_from_slice(extra);
        args
    };
    crate::support::schema::assert_valid("simulate", &with(&["--input", "sine:3.3"]));
    crate::support::schema::assert_valid(
        "simulate",
        &[
            "simulate",
            "--json",
            "--actuator",
            "ideal",
            "--input",
            "road:A:10",
            "--duration",
            "0.2",
            "--output-step",
            "0.002",
        ],
    );
    crate::support::schema::assert_valid(
        "simulate",
        &with(&[
            "--input",
            "step:thesis",
            "--balanced",
            "--integrator",
            "adaptive",
            "--controller",
            "five-signal",
        ]),
    );
}
