//! `suspension force-loop`: the linearised force loop of the rig against the numbers of
//! docs/model.md section 3.6 and thesis section 5.4, the gain factor, the report, and errors.

use crate::support::{assert_close, assert_input_error, json, number, ok, run};

#[test]
fn the_rig_locks_up() {
    let v = json(&ok(&["force-loop", "--json"]));
    assert_eq!(v["controller"], "sub-optimal");
    // γ = 1 − ka/M2 with ka = −54.08 kg (sub-optimal law), M2 = 72.3 kg.
    assert_close(number(&v, "/loop_factor_gamma"), 1.748, 1e-3, "γ");
    assert_close(number(&v, "/piston_area_m2"), 0.285e-3, 1e-12, "A");
    assert_close(number(&v, "/valve_drop_root_sqrt_pa"), 2217.0, 1e-3, "d");
    assert_close(
        number(&v, "/servo_gain_csp_kf_m3_per_s_per_v_per_sqrt_pa"),
        3e-9,
        1e-12,
        "Csp·Kf",
    );
    // k_h = 4 β A² / Vt for the symmetric actuator.
    assert_close(
        number(&v, "/hydraulic_stiffness_n_per_m"),
        4.0 * 1.5e9 * 0.285e-3 * 0.285e-3 / 1e-4,
        1e-12,
        "k_h",
    );
    assert_close(
        number(&v, "/hydraulic_natural_frequency_body_hz"),
        41.3,
        2e-3,
        "body",
    );
    assert_close(
        number(&v, "/hydraulic_natural_frequency_axle_hz"),
        101.9,
        2e-3,
        "axle",
    );
    assert_close(
        number(&v, "/hydraulic_natural_frequency_relative_hz"),
        109.9,
        2e-3,
        "relative",
    );
    // The lock-up: c_eq ≈ 2.45 kN·s/m, 1.09 × the body's critical 2 sqrt(ks M2).
    assert_close(
        number(&v, "/equivalent_damping_n_s_per_m"),
        2451.0,
        1e-3,
        "c_eq",
    );
    assert_close(
        number(&v, "/body_critical_damping_n_s_per_m"),
        2.0 * (17_480.0_f64 * 72.3).sqrt(),
        1e-12,
        "c_crit",
    );
    assert_close(
        number(&v, "/damping_ratio_to_critical"),
        1.09,
        2e-3,
        "ratio",
    );
    assert!(number(&v, "/force_bandwidth_hz") > 0.0);
    // The default fraction 0.1 needs about an 11-fold gain.
    assert_eq!(number(&v, "/fraction_of_critical"), 0.1);
    let factor = number(&v, "/gain_factor");
    assert_close(factor, 1.0903 / 0.1, 1e-3, "gain factor");
    assert_close(
        number(&v, "/required_servo_gain_csp_kf_m3_per_s_per_v_per_sqrt_pa"),
        factor * 3e-9,
        1e-12,
        "required gain",
    );
    // The thesis's 50-fold increase (Csp·Kf 3e-9 → 150e-9): c_eq ≈ 49 N·s/m.
    assert_close(
        number(&v, "/equivalent_damping_at_thesis_gain_factor_n_s_per_m"),
        49.03,
        1e-3,
        "c_eq at 50×",
    );
    let ratio_at_50 = number(&v, "/damping_ratio_at_thesis_gain_factor");
    let fraction = format!("{ratio_at_50}");
    let w = json(&ok(&["force-loop", "--json", "--fraction", &fraction]));
    assert_close(
        number(&w, "/gain_factor"),
        50.0,
        1e-9,
        "the thesis's 50-fold",
    );
}

#[test]
fn the_fast_valve_is_the_thesis_s_cure() {
    let v = json(&ok(&[
        "force-loop",
        "--json",
        "--set",
        "hydraulic.flow_coefficient=1.5e-3",
    ]));
    assert_close(
        number(&v, "/equivalent_damping_n_s_per_m"),
        49.03,
        1e-3,
        "c_eq",
    );
    assert!(number(&v, "/damping_ratio_to_critical") < 0.03);
}

#[test]
fn the_report_has_units_and_the_verdict() {
    let out = ok(&["force-loop"]);
    for needle in [
        "γ",
        "c_eq",
        "N·s/m",
        "k_h",
        "N/m",
        "Kq",
        "m²/s",
        "Hz",
        "lock-up",
        "multiply the loop gain Csp·Kf by",
        "50-fold",
    ] {
        assert!(out.contains(needle), "{needle:?} not in:\n{out}");
    }
    let five = json(&ok(&[
        "force-loop",
        "--json",
        "--controller",
        "five-signal",
    ]));
    assert_eq!(five["controller"], "five-signal");
    let passive = json(&ok(&["force-loop", "--json", "--controller", "passive"]));
    assert_eq!(
        number(&passive, "/loop_factor_gamma"),
        1.0,
        "no acceleration feedback"
    );
}

#[test]
fn bad_inputs_are_input_errors() {
    assert_input_error(&run(&["force-loop", "--fraction", "0"]), &["--fraction 0"]);
    assert_input_error(
        &run(&["force-loop", "--fraction", "nan"]),
        &["--fraction nan"],
    );
    assert_input_error(
        &run(&["force-loop", "--controller", "semi-active-skyhook"]),
        &["damper"],
    );
    assert_input_error(
        &run(&["force-loop", "--set", "hydraulic.chamber_volume_z=0"]),
        &["hydraulic.chamber_volume_z = 0 m³"],
    );
    assert_input_error(
        &run(&["force-loop", "--set", "hydraulic.return_pressure=1e7"]),
        &[
            "hydraulic.return_pressure = 1e7 Pa",
            "hydraulic.supply_pressure",
        ],
    );
    assert_input_error(
        &run(&["force-loop", "--set", "hydraulic.bulk_modulus=-1"]),
        &["hydraulic.bulk_modulus = -1 Pa"],
    );
}

#[test]
fn the_whole_loop_at_rest_is_listed_mode_by_mode() {
    // The preset: stable but for the neutral mean-pressure mode; the least damped mode is
    // the lock-up pair −4.01 ± 20.97 /s (docs/model.md section 3.6 gives −4.00 ± 20.96 at
    // λ = 31 450 N/m; the preset designs at 31 500 N/m).
    let v = json(&ok(&["force-loop", "--json"]));
    let rest = &v["rest_stability"];
    assert_eq!(rest["verdict"], "neutral");
    let modes = rest["modes"].as_array().unwrap();
    assert_eq!(modes[0]["neutral"], true);
    assert_close(
        number(&modes[1], "/eigenvalue_re_per_s"),
        -4.01,
        2e-3,
        "Re λ",
    );
    assert_close(
        number(&modes[1], "/eigenvalue_im_per_s"),
        20.97,
        1e-3,
        "Im λ",
    );
    assert!(modes[1]["doubling_time_s"].is_null());
    // Every mode is either neutral or decays.
    for m in modes {
        assert!(
            m["neutral"] == true || number(m, "/growth_rate_per_s") < 0.0,
            "{m}"
        );
    }
    let text = ok(&["force-loop"]);
    assert!(text.contains("Stable at rest: no mode grows."), "{text}");
    assert!(text.contains("-4.010 ± 20.97i"), "{text}");
}

#[test]
fn a_drive_filter_that_destabilises_the_hydraulic_mode_is_reported() {
    // A 30 Hz third-order Butterworth in the drive, no leakage: the hydraulic mode near
    // the relative frequency sqrt(k_h (1/M1 + 1/M2))/2π grows (library test:
    // hydraulic_stability.rs, where a simulation confirms the growth rate).
    let set = ["--set", "hydraulic.drive_filter_cutoff=30"];
    let mut args = vec!["force-loop", "--json"];
    args.extend(set);
    let v = json(&ok(&args));
    let rest = &v["rest_stability"];
    assert_eq!(rest["verdict"], "unstable");
    let first = &rest["modes"][0];
    let relative = number(&v, "/hydraulic_natural_frequency_relative_hz");
    assert_close(
        number(first, "/natural_frequency_hz"),
        relative,
        0.05,
        "mode",
    );
    let rate = number(first, "/growth_rate_per_s");
    assert!(rate > 0.0);
    assert_close(
        number(first, "/doubling_time_s"),
        std::f64::consts::LN_2 / rate,
        1e-12,
        "doubling",
    );
    let mut args = vec!["force-loop"];
    args.extend(set);
    let text = ok(&args);
    assert!(
        text.contains("The closed loop is unstable at rest"),
        "{text}"
    );
    assert!(text.contains("GROWS"), "{text}");

    // The runs warn on standard error (once), and still run; without the filter, no
    // warning.
    let mut args = vec!["simulate", "--actuator", "hydraulic", "--input", "sine:3"];
    args.extend(set);
    let r = run(&args);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(
        r.stderr
            .matches("the closed loop is unstable at rest")
            .count(),
        1,
        "{}",
        r.stderr
    );
    let r = run(&["simulate", "--actuator", "hydraulic", "--input", "sine:3"]);
    assert!(!r.stderr.contains("unstable at rest"), "{}", r.stderr);
    let r = run(&[
        "sweep",
        "--vary",
        "hydraulic.drive_filter_cutoff=30",
        "--input",
        "step:0.001",
    ]);
    assert!(
        r.stderr
            .contains("hydraulic.drive_filter_cutoff = 30 Hz: the closed loop is unstable at rest"),
        "{}",
        r.stderr
    );
}

#[test]
fn undamped_modes_are_named_and_a_run_that_keeps_changing_stops_early() {
    // A drive filter with a cut-off of 1e-308 Hz disconnects the valve: the masses ring
    // on the oil column and the body spring with nothing to damp them (the rig model has
    // no passive damper). force-loop names the undamped modes, and freq warns; freq still
    // finds the periodic solution, since it starts on the linearised one.
    let set = ["--set", "hydraulic.drive_filter_cutoff=1e-308"];
    let mut args = vec!["force-loop"];
    args.extend(set);
    let text = ok(&args);
    assert!(
        text.contains("No mode grows, but the closed loop has undamped oscillations at rest"),
        "{text}"
    );
    let grid = ["--from", "1", "--to", "2", "--points", "2"];
    let mut args = vec!["freq", "--actuator", "hydraulic"];
    args.extend(grid);
    args.extend(set);
    let r = run(&args);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stderr.contains("undamped oscillations at rest"),
        "{}",
        r.stderr
    );
    // The accumulator's 7.3 s supply cycle is not a multiple of the road's period, so the
    // response never repeats: the settling check stops after 2 × 250 periods instead of
    // running to 5000 (40 s before, under a second now).
    let mut args = vec!["freq", "--actuator", "hydraulic"];
    args.extend(grid);
    args.extend(["--set", "hydraulic.supply=accumulator"]);
    let r = run(&args);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(
        r.stderr
            .contains("is not settling to a periodic one: after 501 periods"),
        "{}",
        r.stderr
    );
    assert!(
        r.stderr.contains("hint: the accumulator's supply cycle"),
        "{}",
        r.stderr
    );
}

#[test]
fn force_loop_json_matches_its_schema() {
    crate::support::schema::assert_valid("force-loop", &["force-loop", "--json"]);
    // Another law and fraction, and a drive filter that makes a mode grow (a doubling
    // time, the `unstable` verdict).
    crate::support::schema::assert_valid(
        "force-loop",
        &[
            "force-loop",
            "--json",
            "--controller",
            "frequency-shaped",
            "--fraction",
            "0.3",
        ],
    );
    crate::support::schema::assert_valid(
        "force-loop",
        &[
            "force-loop",
            "--json",
            "--set",
            "hydraulic.drive_filter_cutoff=100",
        ],
    );
}
