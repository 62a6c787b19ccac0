//! `simulate --vehicle half|full`: the hydraulic actuator at every corner, through the
//! binary.

use crate::support::{
    arg, assert_input_error, assert_well_formed_svg, ok, run, temp_file, temp_path,
};
use serde_json::Value;

#[test]
fn a_full_car_step_has_no_roll_and_equal_mirror_corners() {
    let text = ok(&[
        "simulate",
        "--preset",
        "passenger-car",
        "--controller",
        "centralised",
        "--input",
        "step:0.01:20",
        "--duration",
        "0.5",
        "--json",
    ]);
    let v: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["schema_version"], 1);
    assert_eq!(v["vehicle"], "full");
    let s = &v["summary"];
    assert_eq!(s["samples"], 501);
    assert!(s["peak_heave_m"].as_f64().unwrap() > 1e-3);
    // A symmetric car in phase: rounding-level roll, mirror corners alike.
    assert!(s["peak_roll_rad"].as_f64().unwrap() < 1e-12);
    let c = s["corners"].as_array().unwrap();
    assert_eq!(c.len(), 4);
    let travel = |i: usize| c[i]["peak_travel_m"].as_f64().unwrap();
    assert!((travel(0) - travel(1)).abs() <= 1e-12 * travel(0));
}

#[test]
fn a_two_track_csv_road_streams_one_row_per_sample() {
    let mut csv = String::from("time_s,left_m,right_m\n");
    for k in 0..201 {
        let t = k as f64 * 1e-3;
        csv.push_str(&format!(
            "{t},{},{}\n",
            0.01 * (20.0 * t).sin(),
            -0.01 * (20.0 * t).sin()
        ));
    }
    let road = temp_file("two_track.csv", &csv);
    let out = ok(&[
        "simulate",
        "--preset",
        "passenger-car",
        "--vehicle",
        "half",
        "--controller",
        "skyhook",
        "--road-csv",
        arg(&road),
        "--speed",
        "15",
        "--csv",
        "-",
    ]);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 1 + 201);
    assert!(lines[0].starts_with("time_s,heave_m,pitch_rad,seat_acceleration_m_per_s2,road_f_m"));
}

#[test]
fn bad_whole_vehicle_inputs_exit_2_with_a_hint() {
    let r = run(&[
        "simulate",
        "--preset",
        "passenger-car",
        "--controller",
        "optimal",
    ]);
    assert_input_error(&r, &["unknown controller 'optimal'"]);
    let r = run(&[
        "simulate",
        "--preset",
        "passenger-car",
        "--controller",
        "passive",
        "--input",
        "step:thesis",
    ]);
    assert_input_error(&r, &["quarter-car rig"]);
    let r = run(&["simulate", "--vehicle", "quarter", "--road-csv", "x.csv"]);
    assert_input_error(&r, &["--road-csv"]);
    let r = run(&[
        "simulate",
        "--preset",
        "passenger-car",
        "--controller",
        "passive",
        "--input",
        "bump:0.01:0:10",
    ]);
    assert_input_error(&r, &["bump length"]);
}

/// `simulate --plot` on the car: one panel per body motion and per corner quantity, the
/// corners in the legend; a symmetric bump leaves the roll (rounding noise) out and says
/// so, an anti-phase two-track road draws it; the text run says where the plot went, and
/// `--plot -` with `--csv -` is refused.
#[test]
fn the_car_run_plots_every_corner() {
    let path = temp_path("car-bump.svg");
    let out = ok(&[
        "simulate",
        "--preset",
        "passenger-car",
        "--input",
        "bump:0.03:1:10",
        "--duration",
        "1",
        "--plot",
        arg(&path),
    ]);
    assert!(
        out.contains(&format!("Plot written to {}.", path.display())),
        "{out}"
    );
    let svg = std::fs::read_to_string(&path).unwrap();
    assert_well_formed_svg(&svg);
    for panel in [
        "body heave at the CG",
        "body pitch (front up)",
        "vertical acceleration at the seat",
        "suspension travel",
        "actuator force F",
        "force error u − F",
    ] {
        assert!(svg.contains(panel), "{panel}");
    }
    assert!(svg.contains("roll zero to rounding: not drawn"));
    assert!(!svg.contains("body roll (left up)"));
    for corner in ["fl", "fr", "rl", "rr"] {
        assert!(
            svg.contains(&format!(">{corner}</text>")),
            "legend {corner}"
        );
    }

    let mut csv = String::from("time_s,left_m,right_m\n");
    for k in 0..201 {
        let t = k as f64 * 1e-3;
        let z = 0.01 * (20.0 * t).sin();
        csv.push_str(&format!("{t},{z},{}\n", -z));
    }
    let road = temp_file("anti_phase_plot.csv", &csv);
    let svg = ok(&[
        "simulate",
        "--preset",
        "passenger-car",
        "--road-csv",
        arg(&road),
        "--speed",
        "15",
        "--plot",
        "-",
    ]);
    assert_well_formed_svg(&svg);
    assert!(svg.contains("body roll (left up)"));
    assert!(!svg.contains("not drawn"));

    let r = run(&[
        "simulate",
        "--preset",
        "passenger-car",
        "--input",
        "bump:0.03:1:10",
        "--plot",
        "-",
        "--csv",
        "-",
    ]);
    assert_input_error(&r, &["--plot - and --csv -"]);
}
