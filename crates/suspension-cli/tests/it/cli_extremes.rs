//! Extreme configuration values on every command (issue 12, scope items 3 and 5): a
//! representative subset of the survey of `--set KEY=VALUE` at 0, 1e-300, 1e300 and −1
//! for every numeric key on design, freq, step, sweep, force-loop, size-valve, simulate
//! and compare. Each run is a bounded, finite success or a configuration error (exit 2,
//! one line naming the quantity, hints naming real flags): never exit 1, a panic, or a
//! success that prints a non-finite number. And the fit's bounds: a bound a key does not
//! accept, or a logarithmic range over six decades, is refused before any run.

use crate::support::{assert_input_error, json, ok, run};

const EXAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/examples");

/// The JSON paths whose value is `null`, arrays as `[]`.
fn null_paths(v: &serde_json::Value, path: &str, out: &mut std::collections::BTreeSet<String>) {
    match v {
        serde_json::Value::Null => {
            out.insert(path.to_string());
        }
        serde_json::Value::Object(map) => {
            for (k, v) in map {
                null_paths(v, &format!("{path}.{k}"), out);
            }
        }
        serde_json::Value::Array(items) => {
            for v in items {
                null_paths(v, &format!("{path}[]"), out);
            }
        }
        _ => {}
    }
}

fn nulls(stdout: &str) -> std::collections::BTreeSet<String> {
    let mut out = std::collections::BTreeSet::new();
    null_paths(&json(stdout), "", &mut out);
    out
}

fn with_set(command: &[&str], set: &str) -> Vec<String> {
    let mut args: Vec<String> = command.iter().map(|s| s.to_string()).collect();
    args.extend(["--set".to_string(), set.to_string(), "--json".to_string()]);
    args
}

#[test]
fn extreme_keys_give_a_finite_success_or_a_configuration_error() {
    // Commands as the survey ran them (short runs), and values that reached the models
    // there: each is refused with exit 2 or succeeds without a null that the preset's
    // output does not have (the preset's nulls are documented absences: an undefined
    // settling time, no configuration file, …).
    let commands: [&[&str]; 7] = [
        &["design"],
        &["freq"],
        &["step", "--duration", "0.5"],
        &["force-loop"],
        &["size-valve", "--no-check"],
        &["simulate", "--duration", "0.05"],
        &["compare", "--duration", "20", "--warm-up", "1"],
    ];
    let sets = [
        "hydraulic.bulk_modulus=1e-300",
        "hydraulic.flow_coefficient=1e300",
        "vehicle.spring_stiffness=1e300",
        "baseline.passive_damping=0",
        "weights.r=1e300",
        "frequency_shaped.kd=-1",
        "hydraulic.piston_area_z=1e300",
    ];
    for command in commands {
        let preset = nulls(&ok(&with_set(command, "vehicle.axle_mass=11.9")
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>()));
        for set in sets {
            let args = with_set(command, set);
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let r = run(&args);
            assert!(!r.stderr.contains("panicked"), "{args:?}: {}", r.stderr);
            match r.code {
                0 => {
                    let v = json(&r.stdout);
                    let explained = |path: &str| match path {
                        // Documented absences with their reason beside them: the
                        // linearisation at rest (force-loop) or at the start (the
                        // integrator's plan) could not be formed.
                        ".rest_stability" => v["rest_stability_error"].is_string(),
                        // RK4's step exists only for RK4; the stiffness ratio is
                        // undefined when the slowest mode's |λ| is 0 or the ratio
                        // overflows (the text prints "—").
                        ".integrator.rk4_step_s" => v["integrator"]["kind"] != "rk4",
                        ".integrator.stiffness_ratio" => true,
                        ".integrator.fastest_eigenvalue_per_s"
                        | ".integrator.rk4_stability_limit_s" => v["integrator"]["reason"]
                            .as_str()
                            .is_some_and(|r| r.contains("not stable or not defined")),
                        _ => false,
                    };
                    let extra: Vec<String> = nulls(&r.stdout)
                        .difference(&preset)
                        .filter(|p| !explained(p))
                        .cloned()
                        .collect();
                    assert!(extra.is_empty(), "{args:?}: non-finite {extra:?}");
                }
                2 => {
                    assert_input_error(&r, &[]);
                }
                code => panic!("{args:?}: exit {code}: {}", r.stderr),
            }
        }
    }
}

#[test]
fn a_non_finite_sized_valve_is_a_configuration_error() {
    // bulk_modulus = 1e-300 Pa: the sized valve's rated flow is finite in m³/s (≈ 1e304)
    // but overflows in L/min; the survey's exit 0 printed "Rated flow at 70 bar: inf
    // L/min".
    for json_flag in [false, true] {
        let mut args = vec![
            "size-valve",
            "--no-check",
            "--set",
            "hydraulic.bulk_modulus=1e-300",
        ];
        if json_flag {
            args.push("--json");
        }
        assert_input_error(&run(&args), &["rated flow", "not finite"]);
    }
}

#[test]
fn non_finite_values_are_refused_when_parsed() {
    for value in ["inf", "-inf", "nan", "NaN"] {
        for key in [
            "hydraulic.flow_coefficient",
            "vehicle.axle_mass",
            "hydraulic.spool_lap",
        ] {
            let set = format!("{key}={value}");
            assert_input_error(&run(&["design", "--set", &set]), &[key]);
        }
    }
}

fn fit_step(bounds: &str) -> crate::support::Run {
    let data = format!("{EXAMPLES}/rig_step_synthetic.csv");
    run(&[
        "fit",
        "--measured",
        &data,
        "--params",
        "hydraulic.flow_coefficient",
        "--bounds",
        bounds,
        "--json",
    ])
}

#[test]
fn fit_bounds_a_key_does_not_accept_are_refused() {
    // The survey: -1:1 exited 0 with half the starts failing and an interval below zero;
    // 0:1e300 ran for minutes. Both name the key, the bound, its unit and what it takes.
    for (bounds, bound) in [
        ("hydraulic.flow_coefficient=-1:1", "lower bound -1 "),
        ("hydraulic.flow_coefficient=0:1e300", "lower bound 0 "),
    ] {
        assert_input_error(
            &fit_step(bounds),
            &["hydraulic.flow_coefficient", bound, "m³/s/(m·√Pa)", "> 0"],
        );
    }
    // A positive range over more than six decades: refused with its span.
    assert_input_error(
        &fit_step("hydraulic.flow_coefficient=3e-6:1e300"),
        &["hydraulic.flow_coefficient", "305.5 decades", "at most 6"],
    );
}

#[test]
fn a_positive_key_fitted_in_a_narrow_range_has_a_positive_log_interval() {
    // A factor 2 range (linear before): Csp is positive only, so it is searched in ln Csp
    // and its interval is p̂·exp(±t·se/p̂): lo·hi = p̂² to the rounding of exp (1e-12
    // relative), lo > 0.
    let r = fit_step("hydraulic.flow_coefficient=2e-5:4e-5");
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v = json(&r.stdout);
    let key = "hydraulic.flow_coefficient";
    let estimate = v["estimates"][key].as_f64().unwrap();
    let interval = &v["confidence_intervals"][key];
    let (lo, hi) = (interval[0].as_f64().unwrap(), interval[1].as_f64().unwrap());
    assert!(
        0.0 < lo && lo < estimate && estimate < hi,
        "{lo} {estimate} {hi}"
    );
    assert!(
        ((lo * hi) / (estimate * estimate) - 1.0).abs() < 1e-12,
        "{lo} {hi} {estimate}"
    );
    // The truth of the synthetic data, 3e-5, is inside.
    assert!(lo < 3e-5 && 3e-5 < hi, "{lo} {hi}");
}

#[test]
fn an_undefined_linearisation_is_said_in_words_not_nan() {
    // position_filter_gain = 1e300: the linearisation at the start is not defined, so the
    // integrator is the adaptive one; the survey printed "|λ| = nan 1/s".
    let out = ok(&[
        "simulate",
        "--duration",
        "0.05",
        "--set",
        "hydraulic.position_filter_gain=1e300",
    ]);
    assert!(
        out.contains("fastest eigenvalue |λ| = — (not defined) 1/s"),
        "{out}"
    );
    for word in ["nan", "NaN", "inf"] {
        assert!(!out.split_whitespace().any(|w| w == word), "{out}");
    }
}

#[test]
fn a_badly_scaled_vehicle_is_not_called_unstabilisable() {
    // A 1e-300 kg body or a 1e300 kg axle: in exact arithmetic the quarter car stays
    // controllable (the axle through −1/M1, the body through 1/M2, distinct modes), but
    // the entries span hundreds of decades. The survey said "(A, B) is not stabilisable";
    // the true diagnosis is data out of double precision's range.
    for set in [
        "vehicle.body_mass=1e-300",
        "vehicle.body_mass=1e300",
        "vehicle.axle_mass=1e-300",
        "vehicle.axle_mass=1e300",
        "vehicle.tyre_stiffness=1e-300",
    ] {
        let error = assert_input_error(&run(&["design", "--set", set]), &["design failed"]);
        assert!(!error.contains("not stabilisable"), "{set}: {error}");
        assert!(
            error.contains("badly scaled") || error.contains("out of range"),
            "{set}: {error}"
        );
    }
}
