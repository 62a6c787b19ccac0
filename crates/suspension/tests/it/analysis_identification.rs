//! Identification of the rig from measured data (issue: fit): recovery of known
//! parameters from synthetic, seeded, noisy frequency responses and step tests, within
//! the reported confidence intervals; the identifiability warning for the product-only
//! case (spool inside its limit) and its absence when the spool saturates.

use suspension::analysis::actuator::desired_force;
use suspension::analysis::hydraulic_runs::RunSettings;
use suspension::analysis::identification::{
    synthetic_frequency_response, synthetic_step_test, MeasurementNoise, RigData, RigResiduals,
    SignalWeights,
};
use suspension::analysis::Controller;
use suspension::hydraulic::DesiredForce;
use suspension::identify::{fit, Fit, FitOptions, Identifiability, Parameter, ParameterScale};
use suspension::lqr::design;
use suspension::params::Study;

fn law(study: &Study) -> DesiredForce {
    desired_force(Controller::SubOptimal, study, &design(study).unwrap()).unwrap()
}

/// 15 points, 1–15 Hz (the thesis's sweep).
fn frequencies() -> Vec<f64> {
    (1..=15).map(f64::from).collect()
}

/// Csp, Kf, Xmax of a study.
fn with_valve(csp: f64, kf: f64, xmax: f64) -> Study {
    let mut s = Study::THESIS_RIG;
    s.actuator.flow_coefficient = csp;
    s.actuator.spool_gain = kf;
    s.actuator.spool_limit = xmax;
    s
}

fn parameter(name: &str, truth: f64, start: f64) -> Parameter {
    let (lower, upper) = (truth / 10.0, truth * 10.0);
    Parameter {
        name: name.to_string(),
        initial: start,
        lower,
        upper,
        scale: ParameterScale::auto(lower, upper),
    }
}

fn fit_valve(
    truth: &Study,
    data: &RigData,
    names: &[&str],
    start: &[f64],
    level: f64,
) -> (Fit, Vec<f64>) {
    let base = *truth;
    let apply = move |p: &[f64]| -> Result<Study, String> {
        let mut s = base;
        for (name, v) in names.iter().zip(p) {
            match *name {
                "csp" => s.actuator.flow_coefficient = *v,
                "kf" => s.actuator.spool_gain = *v,
                "xmax" => s.actuator.spool_limit = *v,
                other => return Err(format!("unknown {other}")),
            }
        }
        Ok(s)
    };
    let residuals = RigResiduals::new(&apply, law(truth), data, SignalWeights::DEFAULT).unwrap();
    let truth_values: Vec<f64> = names
        .iter()
        .map(|n| match *n {
            "csp" => truth.actuator.flow_coefficient,
            "kf" => truth.actuator.spool_gain,
            _ => truth.actuator.spool_limit,
        })
        .collect();
    let parameters: Vec<Parameter> = names
        .iter()
        .zip(&truth_values)
        .zip(start)
        .map(|((n, t), s)| parameter(n, *t, *s))
        .collect();
    let options = FitOptions {
        starts: 2,
        difference_step: 1e-3,
        confidence_level: level,
        ..FitOptions::DEFAULT
    };
    (
        fit(&residuals, &parameters, &options).unwrap(),
        truth_values,
    )
}

fn noise(seed: u64) -> MeasurementNoise {
    MeasurementNoise {
        db: 0.1,
        displacement_m: 5e-5,
        force_n: 2.0,
        seed,
    }
}

fn frequency_data(truth: &Study, seed: u64) -> RigData {
    RigData {
        frequency: Some(
            synthetic_frequency_response(
                truth,
                law(truth),
                &frequencies(),
                &noise(seed),
                &RunSettings::DEFAULT,
                2,
            )
            .unwrap(),
        ),
        step: None,
    }
}

/// The truth lies in every reported interval. The intervals are 99 % ones, so that a
/// correct fit fails this for a given seed with probability about 1 − 0.99^n; the seeds
/// are the first ones tried, not chosen.
fn assert_recovered(result: &Fit, truth: &[f64]) {
    assert!(result.converged, "{:?}", result.termination);
    for (i, t) in truth.iter().enumerate() {
        let (lo, hi) = result.confidence_intervals[i].unwrap_or_else(|| {
            panic!(
                "{}: no interval ({:?})",
                result.names[i], result.identifiability
            )
        });
        assert!(
            lo <= *t && *t <= hi,
            "{}: truth {t} outside [{lo}, {hi}] (estimate {})",
            result.names[i],
            result.estimates[i]
        );
        // And the interval is informative: narrower than ±20 % of the truth.
        assert!(hi - lo < 0.4 * t, "{}: [{lo}, {hi}]", result.names[i]);
    }
}

fn not_separately_identifiable(result: &Fit) -> bool {
    result.identifiability.iter().any(|i| {
        matches!(
            i,
            Identifiability::RankDeficient { .. } | Identifiability::StronglyCorrelated { .. }
        )
    })
}

#[test]
fn saturating_valve_gives_csp_and_kf_separately_from_a_frequency_response() {
    // The reading Kf = 3e−4, Csp = 1e−5 (same product 3e−9) clamps the spool around the
    // lock-up frequency (docs/model.md section 2.5), so the clamp separates the two.
    let truth = with_valve(1e-5, 3e-4, 1e-3);
    let data = frequency_data(&truth, 1);
    let (result, t) = fit_valve(&truth, &data, &["csp", "kf"], &[2e-5, 1.5e-4], 0.99);
    assert_recovered(&result, &t);
    assert!(
        !not_separately_identifiable(&result),
        "{:?}",
        result.identifiability
    );
}

#[test]
fn without_saturation_only_the_product_is_identifiable() {
    // The literal constants: the spool peaks at about 0.41 mm of its 1 mm, so the model
    // depends on Csp·Kf only (docs/model.md section 2.3), and the fit must say so.
    let truth = with_valve(3e-5, 1e-4, 1e-3);
    let data = frequency_data(&truth, 2);
    let (result, _) = fit_valve(&truth, &data, &["csp", "kf"], &[5e-5, 1.5e-4], 0.99);
    assert!(
        not_separately_identifiable(&result),
        "{:?}",
        result.identifiability
    );
    let sentence =
        result.identifiability[0].describe(&["hydraulic.flow_coefficient", "hydraulic.spool_gain"]);
    assert!(
        sentence.contains("hydraulic.flow_coefficient")
            && sentence.contains("hydraulic.spool_gain"),
        "{sentence}"
    );
    // The product is still determined: within 3 % of 3e−9 (the 0.1 dB noise on 30 values
    // moves the product by about 1 %).
    let product = result.estimates[0] * result.estimates[1];
    assert!((product / 3e-9 - 1.0).abs() < 0.03, "{product:e}");
}

#[test]
fn the_spool_limit_has_no_effect_when_the_spool_never_reaches_it() {
    let truth = with_valve(3e-5, 1e-4, 1e-3);
    let data = frequency_data(&truth, 3);
    let (result, _) = fit_valve(&truth, &data, &["csp", "xmax"], &[2e-5, 1.2e-3], 0.99);
    assert!(
        result
            .identifiability
            .iter()
            .any(|i| matches!(i, Identifiability::NoSensitivity { parameter: 1 })),
        "{:?}",
        result.identifiability
    );
}

#[test]
fn csp_is_recovered_from_a_step_test() {
    let truth = with_valve(3e-5, 1e-4, 1e-3);
    let data = RigData {
        frequency: None,
        step: Some(
            synthetic_step_test(
                &truth,
                law(&truth),
                0.0106,
                1.5,
                5e-3,
                &noise(4),
                &RunSettings::DEFAULT,
            )
            .unwrap(),
        ),
    };
    let (result, t) = fit_valve(&truth, &data, &["csp"], &[1.5e-5], 0.99);
    assert_recovered(&result, &t);
}

#[test]
fn key_parameters_follow_the_documented_policy() {
    use suspension::analysis::identification::{key_parameter, BoundsError, DEFAULT_RANGE_FACTOR};
    use suspension::config::find_key;
    use suspension::identify::ParameterScale;
    let (_, csp) = find_key("hydraulic.flow_coefficient").unwrap();
    let at = |v: f64| {
        Study::THESIS_RIG
            .with("hydraulic.flow_coefficient", v)
            .unwrap()
    };
    // Default: a decade either side, two decades in all, so searched in logarithms.
    let p = key_parameter(&at(3e-5), csp, None).unwrap();
    assert_eq!(p.name, "hydraulic.flow_coefficient");
    assert_eq!(
        (p.lower, p.initial, p.upper),
        (3e-5 / DEFAULT_RANGE_FACTOR, 3e-5, 3e-5 * 10.0)
    );
    assert_eq!(p.scale, ParameterScale::Logarithmic);
    // Bounds replace the range; a start outside is moved 1 % of the range inside. Csp is
    // positive only, so even a range of a factor 2 is searched in logarithms.
    let p = key_parameter(&at(3e-5), csp, Some((1e-4, 2e-4))).unwrap();
    assert_eq!(p.initial, 1e-4 + 0.01 * 1e-4);
    assert_eq!(p.scale, ParameterScale::Logarithmic);
    let p = key_parameter(&at(3e-5), csp, Some((1e-6, 2e-6))).unwrap();
    assert_eq!(p.initial, 2e-6 - 0.01 * 1e-6);
    // No default range for a value ≤ 0: the caller must give bounds. (A non-finite value
    // cannot be configured at all.)
    let (_, lap) = find_key("hydraulic.spool_lap").unwrap();
    let lapped = |v: f64| Study::THESIS_RIG.with("hydraulic.spool_lap", v).unwrap();
    assert!(matches!(
        key_parameter(&lapped(0.0), lap, None),
        Err(BoundsError::NoDefaultRange { value, .. }) if value == 0.0
    ));
    assert!(matches!(
        key_parameter(&lapped(-1e-5), lap, None),
        Err(BoundsError::NoDefaultRange { value, .. }) if value == -1e-5
    ));
    assert!(Study::THESIS_RIG
        .with("hydraulic.spool_lap", f64::NAN)
        .is_err());
    // The lap takes either sign, so its range may straddle zero and is searched linearly.
    let p = key_parameter(&lapped(0.0), lap, Some((-1e-5, 1e-5))).unwrap();
    assert_eq!(p.scale, ParameterScale::Linear);
    // The study a fit evaluates: every key set, the whole study checked.
    let keys = [csp, lap];
    let s = Study::THESIS_RIG.with_values(&keys, &[6e-5, 1e-5]).unwrap();
    assert_eq!(s.actuator.flow_coefficient, 6e-5);
    assert_eq!(s.hydraulic_options.spool_lap_m, 1e-5);
    // A lap beyond the spool limit is refused by the model's combined check.
    assert!(Study::THESIS_RIG.with_values(&keys, &[6e-5, 2e-3]).is_err());
}

#[test]
fn key_bounds_outside_the_accepted_values_or_too_wide_are_refused() {
    use suspension::analysis::identification::{
        is_positive_only, key_parameter, BoundsError, MAX_SEARCH_DECADES,
    };
    use suspension::config::find_key;
    use suspension::identify::ParameterScale;
    let study = Study::THESIS_RIG;
    let key = |k: &str| find_key(k).unwrap().1;
    let csp = key("hydraulic.flow_coefficient");
    // Positive-only keys refuse 0 and −v; the lap (either sign), the leakage (0 accepted)
    // and the position gain (any finite number) are not.
    for k in [
        "hydraulic.flow_coefficient",
        "vehicle.body_mass",
        "hydraulic.spool_limit",
        "hydraulic.bulk_modulus",
        "weights.r",
    ] {
        assert!(is_positive_only(&study, key(k)), "{k}");
    }
    for k in [
        "hydraulic.spool_lap",
        "hydraulic.leakage",
        "hydraulic.position_gain",
        "weights.q1",
        "hydraulic.valve_time_constant",
    ] {
        assert!(!is_positive_only(&study, key(k)), "{k}");
    }
    // The survey's -1:1 and 0:1e300: a bound the configuration refuses, named with its
    // value, unit and what the key takes.
    for (lower, upper) in [(-1.0, 1.0), (0.0, 1e300)] {
        let error = key_parameter(&study, csp, Some((lower, upper))).unwrap_err();
        assert!(
            matches!(&error, BoundsError::NotAccepted { which: "lower", bound, .. } if *bound == lower),
            "{error:?}"
        );
        let text = error.to_string();
        for needle in ["hydraulic.flow_coefficient", "m³/s/(m·√Pa)", "> 0"] {
            assert!(text.contains(needle), "{text}");
        }
    }
    // An upper bound above what a key accepts (the hybrid blend is at most 1).
    let blend = key("baseline.hybrid_blend");
    assert!(matches!(
        key_parameter(&study, blend, Some((0.2, 1.5))),
        Err(BoundsError::NotAccepted { which: "upper", .. })
    ));
    // A positive range over more than six decades is refused with its span; six exactly
    // are accepted and searched in logarithms.
    let error = key_parameter(&study, csp, Some((3e-6, 1e300))).unwrap_err();
    match error {
        BoundsError::TooWide { decades, .. } => {
            assert!((decades - (1e300f64 / 3e-6).log10()).abs() < 1e-9)
        }
        other => panic!("{other:?}"),
    }
    assert!(error_text(&study, csp, (1e-300, 1.0)).contains("300.0 decades"));
    let p = key_parameter(
        &study,
        csp,
        Some((3e-8, 3e-8 * 10f64.powf(MAX_SEARCH_DECADES))),
    )
    .unwrap();
    assert_eq!(p.scale, ParameterScale::Logarithmic);
    // Unordered or non-finite bounds.
    for b in [(2e-5, 1e-5), (f64::NAN, 1e-5), (1e-5, f64::INFINITY)] {
        assert!(matches!(
            key_parameter(&study, csp, Some(b)),
            Err(BoundsError::NotOrdered { .. })
        ));
    }
}

fn error_text(study: &Study, key: &'static suspension::config::Key, bounds: (f64, f64)) -> String {
    suspension::analysis::identification::key_parameter(study, key, Some(bounds))
        .unwrap_err()
        .to_string()
}
