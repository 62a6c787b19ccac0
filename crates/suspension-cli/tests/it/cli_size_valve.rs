//! `suspension size-valve`: the servo valve the rig needs (docs/model.md section 3.6, thesis
//! section 5.4) through the binary: the JSON keys and the rig's figures, the report with
//! its governing criterion and the simulated check's statement, the help, and errors.

use crate::support::schema::assert_valid;
use crate::support::{assert_close, assert_input_error, json, number, ok, run};

/// c_eq/c_crit of the rig (force-loop: 2451.4/2248.4 = 1.0903), the closed form of the
/// gain factor's numerator (Kce = 0: m = ratio/F).
const RIG_RATIO_TO_CRITICAL: f64 = 1.0903;

#[test]
fn the_rig_needs_about_fifty_five_fold_by_default() {
    let v = json(&ok(&["size-valve", "--json", "--no-check"]));
    assert_eq!(v["controller"], "sub-optimal");
    assert_eq!(v["governing_criterion"], "lock_up_damping");
    // Csp·Kf = 3e−5 · 1e−4 configured.
    assert_close(number(&v, "/current_flow_gain"), 3e-9, 1e-12, "current");
    // F = 0.02: m = (c_eq/c_crit)/F ≈ 54.5; 1e−4 covers the 5 digits of the ratio.
    assert_eq!(number(&v, "/target_fraction_of_critical"), 0.02);
    let factor = number(&v, "/gain_factor");
    assert_close(factor, RIG_RATIO_TO_CRITICAL / 0.02, 1e-4, "gain factor");
    assert!((factor - 55.0).abs() < 1.0, "{factor}");
    assert_eq!(number(&v, "/damping_gain_factor"), factor);
    // The ratio of the flow gains is the gain factor (JSON floats round-trip; the
    // product and the ratio differ by rounding only).
    assert_close(
        number(&v, "/required_flow_gain") / number(&v, "/current_flow_gain"),
        factor,
        1e-14,
        "required/current",
    );
    // Rated flows at 35 bar per edge: 3e−5 · 1e−3 · sqrt(35e5) m³/s = 3.367 L/min; the
    // recommended valve's is the factor times it; the catalogue's 3.8 L/min.
    let current = 3e-5 * 1e-3 * 35e5_f64.sqrt() * 60_000.0;
    assert_close(
        number(&v, "/current_rated_flow_lpm"),
        current,
        1e-12,
        "rated",
    );
    assert_close(
        number(&v, "/required_rated_flow_lpm"),
        factor * current,
        1e-12,
        "required rated",
    );
    assert_eq!(number(&v, "/catalogue_rated_flow_lpm"), 3.8);
    // The bandwidth (15 Hz against the rig's 316 Hz) is not binding.
    assert_close(
        number(&v, "/bandwidth_gain_factor"),
        15.0 / 316.403,
        1e-4,
        "bandwidth factor",
    );
    assert_eq!(v["bandwidth_binding"], false);
    // The flow capacity asks about 1.09 times the configured Csp (4.2 L/min at 8.25 Hz).
    assert_close(
        number(&v, "/flow_capacity_gain_factor"),
        1.089,
        1e-3,
        "flow factor",
    );
    assert_close(
        number(
            &v,
            "/flow_capacity_flow_coefficient_m3_per_s_per_m_per_sqrt_pa",
        ) / 3e-5,
        number(&v, "/flow_capacity_gain_factor"),
        1e-14,
        "flow Csp",
    );
    assert_eq!(number(&v, "/flow_capacity/freq_hz"), 8.25);
    assert!(v.get("check").is_none(), "--no-check: no check key");
    for key in [
        "required_flow_coefficient_m3_per_s_per_m_per_sqrt_pa",
        "current_flow_coefficient_m3_per_s_per_m_per_sqrt_pa",
        "required_equivalent_damping_n_s_per_m",
        "required_damping_ratio_to_critical",
        "required_force_bandwidth_hz",
        "loop_factor_gamma",
        "spool_gain_m_per_v",
        "spool_limit_m",
    ] {
        assert!(v[key].is_number(), "{key}");
    }
    assert_close(
        number(&v, "/required_damping_ratio_to_critical"),
        0.02,
        1e-12,
        "c_eq/c_crit",
    );
}

#[test]
fn the_thesis_fraction_gives_fifty_fold() {
    // Thesis section 5.4: about 50-fold (3e−9 → 150e−9) is c_eq ≈ 0.022 of critical.
    let v = json(&ok(&[
        "size-valve",
        "--json",
        "--no-check",
        "--target-fraction",
        "0.022",
    ]));
    let factor = number(&v, "/gain_factor");
    assert_close(factor, RIG_RATIO_TO_CRITICAL / 0.022, 1e-4, "factor");
    assert!((factor - 50.0).abs() < 1.0, "{factor}");
    assert!((number(&v, "/required_flow_gain") - 150e-9).abs() < 3e-9);
}

#[test]
fn a_high_bandwidth_governs() {
    // 30 kHz asks 30000/316.4 ≈ 94.8-fold, more than the lock-up's 54.5.
    let v = json(&ok(&[
        "size-valve",
        "--json",
        "--no-check",
        "--bandwidth",
        "30000",
    ]));
    assert_eq!(v["governing_criterion"], "force_bandwidth");
    assert_eq!(v["bandwidth_binding"], true);
    assert_close(
        number(&v, "/gain_factor"),
        30_000.0 / 316.403,
        1e-4,
        "factor",
    );
    assert_close(
        number(&v, "/required_force_bandwidth_hz"),
        30_000.0,
        1e-9,
        "bandwidth",
    );
}

#[test]
fn the_check_confirms_the_recommendation() {
    let v = json(&ok(&["size-valve", "--json", "--threads", "2"]));
    let check = &v["check"];
    assert_eq!(number(check, "/tolerance_db"), 1.0);
    let good = &check["recommended"];
    let bad = &check["configured"];
    assert_eq!(good["rows"].as_array().map(Vec::len), Some(15));
    assert_eq!(good["within_tolerance"], true);
    assert!(number(good, "/max_abs_difference_db") < 1.0);
    assert_eq!(bad["within_tolerance"], false);
    // The lock-up: more than 10 dB off the ideal law, the body peak near 3 Hz.
    assert!(number(bad, "/max_abs_difference_db") > 10.0);
    let peak = number(bad, "/peak_body_freq_hz");
    assert!((2.5..=4.5).contains(&peak), "{peak}");
    assert_close(
        number(good, "/flow_gain"),
        number(&v, "/required_flow_gain"),
        1e-15,
        "simulated gain",
    );
    assert_close(number(bad, "/flow_gain"), 3e-9, 1e-12, "configured gain");
    // Each row: the difference is hydraulic − ideal, and within the maximum.
    let max = number(good, "/max_abs_difference_db");
    for row in good["rows"].as_array().unwrap() {
        for (out, ideal, diff) in [
            ("/body_db", "/ideal_body_db", "/body_difference_db"),
            ("/axle_db", "/ideal_axle_db", "/axle_difference_db"),
        ] {
            let d = number(row, diff);
            assert_eq!(d, number(row, out) - number(row, ideal));
            assert!(d.abs() <= max);
        }
        assert_eq!(number(row, "/spool_saturated_fraction"), 0.0);
        assert_eq!(row["integrator"], "stiff");
    }
    let freqs: Vec<f64> = good["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| number(r, "/freq_hz"))
        .collect();
    assert_eq!(freqs.first(), Some(&1.0));
    assert_eq!(freqs.last(), Some(&15.0));
    // --points sets the check's grid.
    let w = json(&ok(&["size-valve", "--json", "--points", "3"]));
    assert_eq!(
        w["check"]["recommended"]["rows"].as_array().map(Vec::len),
        Some(3)
    );
}

#[test]
fn the_report_names_the_governing_criterion_and_the_verdict() {
    let out = ok(&["size-valve"]);
    for needle in [
        "Governing criterion: lock-up damping",
        "governs",
        "c_eq",
        "N·s/m",
        "Csp·Kf",
        "L/min",
        "3.8 L/min",
        "3.367 L/min",
        "54.52",
        "50-fold",
        "Recommended valve",
        "Configured valve",
        "The recommended valve tracks the ideal law within 1 dB",
        "the configured valve does not",
        "configuration: preset thesis-rig",
    ] {
        assert!(out.contains(needle), "{needle:?} not in:\n{out}");
    }
    let skipped = ok(&["size-valve", "--no-check"]);
    assert!(skipped.contains("Simulated check skipped (--no-check)"));
    assert!(!skipped.contains("tracks the ideal law"));
}

#[test]
fn no_check_runs_no_simulation() {
    // With --no-check the JSON carries the sizing only; the simulated check (the slow
    // part, measured by the benchmarks rather than by a timed test) is absent.
    let skipped = json(&ok(&["size-valve", "--no-check", "--json"]));
    assert!(skipped.get("check").is_none(), "{skipped}");
    assert!(skipped["gain_factor"].as_f64().unwrap() > 1.0);
}

#[test]
fn configuration_and_controller_apply() {
    // A valve already 60 × larger meets every criterion: factor 1, nothing governs.
    let v = json(&ok(&[
        "size-valve",
        "--json",
        "--no-check",
        "--set",
        "hydraulic.flow_coefficient=1.8e-3",
    ]));
    assert_eq!(v["governing_criterion"], "configured_valve");
    assert_eq!(number(&v, "/gain_factor"), 1.0);
    // Another law: the optimal state feedback has no acceleration feedback (γ = 1).
    let o = json(&ok(&[
        "size-valve",
        "--json",
        "--no-check",
        "--controller",
        "optimal",
    ]));
    assert_eq!(o["controller"], "optimal");
    assert_eq!(number(&o, "/loop_factor_gamma"), 1.0);
}

#[test]
fn help_documents_the_command() {
    let out = ok(&["size-valve", "--help"]);
    for needle in [
        "Usage:",
        "Examples:",
        "--target-fraction",
        "--bandwidth",
        "--points",
        "--threads",
        "--no-check",
        "--json",
        "--preset",
        "--set",
        "0.022",
        "50-fold",
        "70 bar",
        "required_rated_flow_lpm",
        "[default: 0.02]",
        "[default: 15]",
    ] {
        assert!(out.contains(needle), "{needle:?} not in:\n{out}");
    }
    let top = ok(&["--help"]);
    assert!(top.contains("size-valve"));
    assert!(top.contains("suspension size-valve"));
}

#[test]
fn bad_values_are_input_errors() {
    for (args, needles) in [
        (vec!["--target-fraction", "0"], vec!["--target-fraction 0"]),
        (vec!["--target-fraction", "-0.1"], vec!["--target-fraction"]),
        (
            vec!["--target-fraction", "nan"],
            vec!["--target-fraction nan"],
        ),
        (
            vec!["--target-fraction", "inf"],
            vec!["--target-fraction inf"],
        ),
        (vec!["--bandwidth", "0"], vec!["--bandwidth 0 Hz"]),
        (vec!["--bandwidth", "-15"], vec!["--bandwidth -15 Hz"]),
        (vec!["--bandwidth", "nan"], vec!["--bandwidth nan Hz"]),
        (vec!["--points", "1"], vec!["--points 1"]),
        (vec!["--points", "100000"], vec!["--points 100000"]),
        (vec!["--controller", "nonsense"], vec!["nonsense"]),
        (vec!["--controller", "semi-active-skyhook"], vec!["damper"]),
        (vec!["--set", "hydraulic.spool_gain=-1"], vec!["spool_gain"]),
        (vec!["--set", "road.amplitude=1"], vec!["road.amplitude"]),
        (
            vec!["--set", "hydraulic.leakage=1e-8"],
            vec!["leakage alone"],
        ),
    ] {
        let mut all = vec!["size-valve", "--no-check"];
        all.extend(args.iter().copied());
        let r = run(&all);
        assert_input_error(&r, &needles);
        assert!(
            r.stderr.contains("\nhint: "),
            "{args:?}: no hint: {}",
            r.stderr
        );
    }
    // The hint names this command's flag.
    let r = run(&["size-valve", "--set", "hydraulic.leakage=1e-8"]);
    assert!(r.stderr.contains("--target-fraction"), "{}", r.stderr);
}

#[test]
fn size_valve_json_matches_its_schema() {
    // The preset without the check, the check (both valves' rows), and another
    // controller with the bandwidth criterion governing.
    assert_valid("size-valve", &["size-valve", "--json", "--no-check"]);
    assert_valid("size-valve", &["size-valve", "--json", "--points", "3"]);
    assert_valid(
        "size-valve",
        &[
            "size-valve",
            "--json",
            "--points",
            "2",
            "--controller",
            "optimal",
            "--bandwidth",
            "40",
        ],
    );
}

/// The passenger car is sized by `size-valve --preset passenger-car`: the command gives
/// the preset's actuator (the preset holds it rounded up to 4 digits, within one unit of
/// the 4th digit: < 4.3e−4 relative for mantissas ≥ 2.3), and the preset passes its own
/// nonlinear check.
#[test]
fn the_passenger_car_preset_is_sized_by_size_valve() {
    let out = ok(&["size-valve", "--preset", "passenger-car"]);
    let line = out
        .lines()
        .find(|l| l.starts_with("Sized actuator: "))
        .unwrap_or_else(|| panic!("no sized actuator line:\n{out}"));
    let preset = [
        ("hydraulic.piston_area_y", 2.360e-4),
        ("hydraulic.piston_area_z", 2.360e-4),
        ("hydraulic.chamber_volume_y", 4.140e-5),
        ("hydraulic.chamber_volume_z", 4.140e-5),
        ("hydraulic.flow_coefficient", 2.260e-3),
    ];
    for (key, value) in preset {
        let sized: f64 = line
            .split(&format!("--set {key}="))
            .nth(1)
            .and_then(|r| r.split_whitespace().next())
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("{key} missing in: {line}"));
        assert!(
            value >= sized && value / sized - 1.0 < 4.3e-4,
            "{key}: {sized} vs {value}"
        );
        // The preset's value, as `config` prints it.
        let config = ok(&["config", "--preset", "passenger-car", "--list"]);
        assert!(
            config.lines().any(|l| l.starts_with(key)
                && l.contains("sized by `suspension size-valve --preset passenger-car`")),
            "{key}: source"
        );
    }
    assert!(out.contains("tracking criterion"), "{out}");
    assert!(
        out.contains("The sized actuator tracks the law; the configured one does too."),
        "{out}"
    );
    // The half car: the same demand on its pitch-plane half.
    let half = ok(&[
        "size-valve",
        "--preset",
        "passenger-car",
        "--set",
        "vehicle.model=half",
        "--no-check",
    ]);
    assert!(half.contains(line), "{half}");
}

#[test]
fn car_sizing_flags_and_errors() {
    // The quarter car refuses the design-road flags; the car refuses a bad speed.
    assert_input_error(
        &run(&["size-valve", "--speed", "20", "--no-check"]),
        &["--road-class and --speed"],
    );
    assert_input_error(
        &run(&["size-valve", "--preset", "passenger-car", "--speed", "-1"]),
        &["--speed -1 m/s"],
    );
    assert_input_error(
        &run(&[
            "size-valve",
            "--preset",
            "passenger-car",
            "--controller",
            "passive",
        ]),
        &["nothing to size"],
    );
}

/// `size-valve --json` on the car carries the numbers the text prints (the sized actuator's
/// `--set` line, each corner's RMS force, each check's verdict), matches the schema, and
/// has `checks: null` with `--no-check`. The half car keeps the nonlinear check short.
#[test]
fn car_sizing_json_matches_the_text_and_the_schema() {
    let args = [
        "size-valve",
        "--preset",
        "passenger-car",
        "--set",
        "vehicle.model=half",
    ];
    let text = ok(&args);
    let with_json: Vec<&str> = args.iter().copied().chain(["--json"]).collect();
    let v = json(&ok(&with_json));
    assert_eq!(v["model"], "half");
    assert_eq!(v["controller"], "sub-optimal");
    assert_eq!(v["road_class"], "C");
    let sized = &v["sizing"]["sized"];
    // The text prints 6 significant digits of the same f64.
    for (key, field) in [
        ("hydraulic.piston_area_y", "piston_area_y"),
        ("hydraulic.flow_coefficient", "flow_coefficient"),
    ] {
        let printed: f64 = text
            .split(&format!("--set {key}="))
            .nth(1)
            .and_then(|r| r.split_whitespace().next())
            .and_then(|x| x.parse().ok())
            .unwrap_or_else(|| panic!("{key} missing:\n{text}"));
        let value = sized[field].as_f64().expect(field);
        assert!(
            (printed / value - 1.0).abs() < 5e-6,
            "{key}: {printed} vs {value}"
        );
    }
    let corners = v["sizing"]["corners"].as_array().expect("corners");
    assert_eq!(corners.len(), 2, "half car: front and rear");
    for c in corners {
        let name = c["corner"].as_str().expect("corner");
        let rms = c["rms_force_n"].as_f64().expect("rms force");
        assert!(rms > 0.0 && rms.is_finite(), "{name}: {rms}");
    }
    let checks = &v["checks"];
    assert_eq!(checks["seed"], 1);
    assert_eq!(checks["duration_s"], 10.0);
    for (which, line) in [
        ("sized", "The sized actuator tracks"),
        ("configured", "the configured one does too"),
    ] {
        let tracks = checks[which]["tracks"].as_bool().expect("tracks");
        assert_eq!(tracks, text.contains(line), "{which}: {text}");
        assert_eq!(checks[which]["corners"].as_array().map(Vec::len), Some(2));
    }
    let mut no_check: Vec<&str> = with_json.clone();
    no_check.push("--no-check");
    assert!(json(&ok(&no_check))["checks"].is_null());
    assert_valid("size-valve", &no_check);
    assert_valid("size-valve", &with_json);
}
