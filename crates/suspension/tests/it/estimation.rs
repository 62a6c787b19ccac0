//! The sensors, the steady-state Kalman filter and the LQG law (estimation module).

use suspension::analysis::frequency::frequency_response;
use suspension::analysis::stochastic::stochastic_metrics;
use suspension::estimation::{
    design_lqg, design_lqg_with, steady_state_kalman, EstimationError, MeasurementModel, SensorSet,
};
use suspension::lqr::design;
use suspension::{linear_closed_loop, Controller, DMatrix, Output, Study};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

/// The filter gain L of the thesis rig with the default sensors (travel and body
/// acceleration), cross-checked during development with scipy 1.17.1:
/// `solve_continuous_are(A.T, C.T, G W G.T, V, s=N)`, L = (P Cᵀ + N) V⁻¹ with the data of
/// the kalman module's (K.1). scipy's solution has a relative residual of 5.7e-8 (checked
/// in 40-digit arithmetic with mpmath), ours 4e-15, so the comparison is at 1e-6.
#[test]
fn kalman_gain_matches_scipy() {
    let study = Study::THESIS_RIG;
    let report = design(&study).unwrap();
    let lqg = design_lqg(&study, &report).unwrap();
    let scipy = [
        [-1.2706213798619978e5, 0.0],
        [-1.2845556471112862e5, 0.0],
        [9.701_901_738_290_378e5, -6.075_568_767_141_747],
        [-6.285_683_114_461_67e2, 9.999_898_800_689_74e-1],
    ];
    let l = &lqg.filter.gain;
    for i in 0..4 {
        for j in 0..2 {
            let want = scipy[i][j];
            if want == 0.0 {
                assert!(l[(i, j)].abs() < 1e-9, "L[{i}][{j}] = {}", l[(i, j)]);
            } else {
                assert!(
                    rel(l[(i, j)], want) < 1e-6,
                    "L[{i}][{j}] = {} vs {want}",
                    l[(i, j)]
                );
            }
        }
    }
}

/// The residual of the correlated-noise filter Riccati equation (K.3) in the original
/// coordinates, A P + P Aᵀ − (P Cᵀ + N) V⁻¹ (C P + Nᵀ) + G W Gᵀ = 0, relative to the
/// size of its terms.
#[test]
fn filter_riccati_residual_in_original_coordinates() {
    for set in [
        SensorSet::TravelBody,
        SensorSet::Travel,
        SensorSet::TravelBodyAxle,
    ] {
        let mut study = Study::THESIS_RIG;
        study.sensors.set = set;
        let model =
            MeasurementModel::quarter_car(&study.vehicle, &study.sensors, &study.estimation)
                .unwrap();
        let a = study.vehicle.state_matrix();
        let b = study.vehicle.input_matrix();
        let f = steady_state_kalman(&a, &b, &model, 0.0).unwrap();
        let (w, n, v) = model.noise_intensities();
        let p = &f.error_covariance;
        let c = &model.output_matrix;
        let vinv = v.clone().try_inverse().unwrap();
        let quad = (p * c.transpose() + &n) * &vinv * (c * p + n.transpose());
        let r = &a * p + p * a.transpose() - &quad + &w;
        let scale = 2.0 * (&a * p).norm() + quad.norm() + w.norm();
        let sv = v.clone().singular_values();
        let cond = sv.max() / sv.min();
        // The residual's own evaluation forms V⁻¹: with both accelerometers V is nearly
        // singular (both see the force error; cond(V) = 1.5e12) and its evaluation error
        // grows with cond(V); 1e−10 there is 10 × the value measured (1.2e−11). The other
        // sets (cond(V) ≤ 4e10) are at the rounding level, 4e−15 and 7e−15 measured.
        let tol = if cond > 1e11 { 1e-10 } else { 1e-13 };
        assert!(r.norm() < tol * scale, "{set:?}: {:e}", r.norm() / scale);
        // L = (P Cᵀ + N) V⁻¹, (K.4), by its definition.
        let l = (p * c.transpose() + &n) * &vinv;
        assert!((&l - &f.gain).norm() < 1e-10 * l.norm(), "{set:?}");
        // P is symmetric positive semidefinite (a covariance).
        assert!((p - p.transpose()).norm() <= 1e-14 * p.norm());
        let ev = p.clone().symmetric_eigenvalues();
        assert!(ev.iter().all(|&e| e > -1e-12 * p.norm()), "{ev}");
    }
}

/// The error dynamics are eig(A − L C), and the LQG closed loop has exactly the poles of
/// A + B K and of A − L C (the separation principle), to rounding.
#[test]
fn separation_principle() {
    let study = Study::THESIS_RIG;
    let report = design(&study).unwrap();
    let lqg = design_lqg(&study, &report).unwrap();
    let a = study.vehicle.state_matrix();
    let error = &a - &lqg.filter.gain * &lqg.measurement.output_matrix;
    let mut want: Vec<_> = suspension::linalg::eigenvalues(&error).unwrap();
    for (p, e) in lqg.filter.error_poles.iter().zip(sorted(want.clone())) {
        assert!(
            (p.as_complex() - e).norm() < 1e-9 * e.norm().max(1.0),
            "{p:?} {e}"
        );
    }
    want.extend(
        report
            .standard
            .closed_loop_poles
            .iter()
            .map(|p| p.as_complex()),
    );
    let want = sorted(want);
    assert_eq!(lqg.closed_loop_poles.len(), 8);
    for (p, e) in lqg.closed_loop_poles.iter().zip(&want) {
        // The 8 × 8 eigenproblem spans poles from 5e−3 to 7e2 rad/s: 1e−7 of the largest.
        assert!((p.as_complex() - e).norm() < 1e-7 * 700.0, "{p:?} vs {e}");
    }
}

fn sorted(mut v: Vec<suspension::Complex<f64>>) -> Vec<suspension::Complex<f64>> {
    v.sort_by(|a, b| a.re.total_cmp(&b.re).then(b.im.total_cmp(&a.im)));
    v
}

/// Observability of the quarter car from each sensor set: the travel sensor alone
/// observes it; the accelerometers alone never observe the body's absolute motion (a
/// double pole at 0), a typed error naming the mode and the sensors.
#[test]
fn observability_of_each_sensor_set() {
    let report = design(&Study::THESIS_RIG).unwrap();
    for set in SensorSet::ALL {
        let mut study = Study::THESIS_RIG;
        study.sensors.set = set;
        let r = design_lqg(&study, &report);
        match set {
            SensorSet::BodyAxle => match r {
                Err(EstimationError::Undetectable {
                    re,
                    im,
                    sensors,
                    pbh_ratio,
                }) => {
                    assert!(re.abs() < 1e-9 && im.abs() < 1e-9, "{re} {im}");
                    assert!(pbh_ratio < 1e-8);
                    assert_eq!(sensors, "body_acceleration, axle_acceleration");
                }
                other => panic!("{other:?}"),
            },
            _ => {
                let lqg = r.unwrap();
                assert!(lqg.closed_loop_poles.iter().all(|p| p.re < 0.0));
            }
        }
    }
}

/// The LQG loop is a LinearClosedLoop of order 8 that every linear analysis takes, and
/// the estimator does not see the road.
#[test]
fn lqg_closed_loop_works_with_the_analyses() {
    let study = Study::THESIS_RIG;
    let report = design(&study).unwrap();
    let cl = linear_closed_loop(Controller::Lqg, &study, &report).unwrap();
    assert_eq!(cl.order(), 8);
    assert!(cl.is_stable());
    assert!(cl.road_velocity_input.iter().skip(4).all(|&g| g == 0.0));
    let fr = frequency_response(&cl, &[0.5, 1.0, 5.0, 10.0], &Output::ALL).unwrap();
    assert!(fr
        .values
        .iter()
        .flatten()
        .all(|v| v.re.is_finite() && v.im.is_finite()));
    let m = stochastic_metrics(&cl, 1e-3).unwrap();
    assert!(m.body_acceleration_rms > 0.0 && m.body_acceleration_rms.is_finite());
    assert!("lqg".parse::<Controller>().unwrap() == Controller::Lqg);
    assert!(!Controller::ALL.contains(&Controller::Lqg));
    assert!(Controller::NAMED.contains(&Controller::Lqg));
}

/// With every sensor fitted (travel, body and axle acceleration) and their noise → 0 the
/// estimator becomes fast and the LQG loop's response to the road approaches the LQR's
/// (full state feedback): the largest relative difference of the body acceleration,
/// travel and tyre responses over 0.1–30 Hz falls about tenfold with every tenfold cut of
/// the noise, and is below 1e−3 at 1e−1 of the default noise. (With the travel sensor
/// alone it does not: the road and the force error, two unmeasured inputs, keep the
/// estimation error finite whatever the sensor noise.)
#[test]
fn lqg_approaches_the_lqr_as_the_sensor_noise_vanishes() {
    let report = design(&Study::THESIS_RIG).unwrap();
    let lqr = linear_closed_loop(Controller::Optimal, &Study::THESIS_RIG, &report).unwrap();
    let grid: Vec<f64> = (0..200)
        .map(|i| 0.1 * 300f64.powf(i as f64 / 199.0))
        .collect();
    let outputs = [
        Output::BodyAcceleration,
        Output::SuspensionTravel,
        Output::TyreDeflection,
    ];
    let reference = frequency_response(&lqr, &grid, &outputs).unwrap();
    let mut last = f64::INFINITY;
    for scale in [1e2, 1e1, 1.0, 1e-1] {
        let mut study = Study::THESIS_RIG;
        study.sensors.set = SensorSet::TravelBodyAxle;
        study.sensors.travel_noise *= scale;
        study.sensors.body_acceleration_noise *= scale;
        study.sensors.axle_acceleration_noise *= scale;
        let cl = linear_closed_loop(Controller::Lqg, &study, &report).unwrap();
        let fr = frequency_response(&cl, &grid, &outputs).unwrap();
        let mut worst: f64 = 0.0;
        for (a, b) in fr.values.iter().zip(&reference.values) {
            for (x, y) in a.iter().zip(b) {
                worst = worst.max((x - y).norm() / y.norm());
            }
        }
        // First order in the noise density: about tenfold per decade (0.49, 0.058,
        // 0.0058, 6.1e−4 measured); at least fivefold asserted.
        assert!(worst < last / 5.0, "scale {scale}: {worst} vs {last}");
        last = worst;
    }
    assert!(last < 1e-3, "{last}");
}

/// Below about 1e−2 of the default noise the filter's slowest error pole (the body's
/// absolute velocity, integrated from the accelerometer) nears 0 to working accuracy: the
/// Riccati solver refuses it with a typed error rather than returning a marginal filter.
#[test]
fn a_vanishing_noise_is_a_typed_error_not_a_marginal_filter() {
    let report = design(&Study::THESIS_RIG).unwrap();
    let mut study = Study::THESIS_RIG;
    study.sensors.set = SensorSet::TravelBodyAxle;
    study.sensors.travel_noise *= 1e-2;
    study.sensors.body_acceleration_noise *= 1e-2;
    study.sensors.axle_acceleration_noise *= 1e-2;
    match design_lqg(&study, &report) {
        Err(EstimationError::Care(e)) => assert!(e.to_string().contains("imaginary axis"), "{e}"),
        other => panic!("{other:?}"),
    }
}

/// Loop-transfer recovery adds q² B Bᵀ to the process intensity: the filter designed with
/// it equals the one designed by hand with that W (the same route, checked for the data).
#[test]
fn ltr_adds_the_fictitious_force_noise() {
    let mut study = Study::THESIS_RIG;
    study.sensors.set = SensorSet::Travel;
    study.estimation.ltr_force_noise = 100.0;
    let report = design(&study).unwrap();
    let lqg = design_lqg(&study, &report).unwrap();
    assert_eq!(lqg.filter.recovery_intensity, 5000.0);
    let by_hand = design_lqg_with(&study, &report.standard.gain, 5000.0).unwrap();
    assert_eq!(lqg.filter.gain, by_hand.filter.gain);
    let plain = design_lqg_with(&study, &report.standard.gain, 0.0).unwrap();
    // A larger process noise makes the estimator faster.
    let fastest = |d: &suspension::estimation::LqgDesign| d.fastest_estimator_pole_hz;
    assert!(fastest(&lqg) > fastest(&plain));
}

/// A bad sensor or estimation value is a ParameterError naming the key, its value and
/// unit; the study is left unchanged.
#[test]
fn sensor_keys_are_validated() {
    let mut study = Study::THESIS_RIG;
    for (key, value, unit) in [
        ("sensors.travel_noise", -1.0, "m/√Hz"),
        ("sensors.body_accel_noise", 0.0, "m/s²/√Hz"),
        ("sensors.travel_bandwidth", 600.0, "Hz"),
        ("sensors.sample_rate", f64::NAN, "Hz"),
        ("estimation.force_noise", 0.0, "N/√Hz"),
        ("estimation.ltr_force_noise", -1.0, "N/√Hz"),
        ("estimation.speed", 0.0, "m/s"),
    ] {
        let before = study;
        let e = study.set(key, value).unwrap_err();
        let text = e.to_string();
        assert!(text.contains(key), "{key}: {text}");
        assert!(text.contains(unit), "{key}: {text}");
        assert_eq!(study, before);
    }
    let e = Study::THESIS_RIG
        .with("sensors.travel_bandwidth", 600.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("Nyquist"), "{e}");
    let _ = DMatrix::<f64>::zeros(1, 1);
}
