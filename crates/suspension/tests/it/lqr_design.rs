//! The `design` entry point: the whole report for a study, and its error paths.

use crate::support::lqr::{assert_printed, assert_relative};
use suspension::lqr::{check_weight_positive_semidefinite, design, DesignError};
use suspension::params::Study;
use suspension::DMatrix;

#[test]
fn thesis_rig_report() {
    let report = design(&Study::THESIS_RIG).expect("thesis study");
    assert_eq!(report.vehicle, Study::THESIS_RIG.vehicle);
    // Every number the CLI prints is reachable as a plain field.
    assert_printed("lqr K1", report.standard.gain[0], 20_819.3, 1);
    assert_printed("lqr J", report.standard.performance_index, 0.34106, 5);
    assert!(report.standard.riccati.diagnostics.relative_residual < 1e-10);
    assert_eq!(report.standard.closed_loop_poles.len(), 4);
    let sub = &report.sub_optimal;
    assert_eq!(sub.coefficients.spring_stiffness, 17_480.0);
    assert_printed(
        "sub ka",
        sub.coefficients.body_acceleration_gain,
        -54.080,
        3,
    );
    assert_printed("sub J", sub.performance_index, 0.36597, 5);
    assert_printed("sub increase", sub.increase_percent, 7.3, 1);
    let five = &report.five_signal.optimal;
    assert_printed(
        "five kb",
        five.coefficients.axle_acceleration_gain,
        -7.145,
        3,
    );
    assert_relative(
        "five J",
        five.performance_index,
        report.standard.performance_index,
        1e-10,
    );
    let thesis_kb = report
        .five_signal
        .with_thesis_axle_acceleration_gain
        .as_ref()
        .expect("thesis-kb law");
    assert!((thesis_kb.performance_index - 0.34237).abs() < 1.5e-5);
    let fs = &report.frequency_shaped.optimal;
    assert_eq!(fs.gain.len(), 5);
    assert_eq!(fs.coefficients.len(), 5);
    assert_printed("fs K5", fs.gain[4], -126_491.1, 1);
    let printed = report
        .frequency_shaped
        .thesis_printed
        .as_ref()
        .expect("printed law");
    assert_printed("printed increase", printed.increase_percent, 71.0, 0);
    assert_eq!(
        report.thesis.standard_gain,
        [20_825.0, -10_000.0, 502.1, -1_396.0]
    );
    assert_eq!(report.thesis.five_signal_axle_acceleration_gain, -5.325);
    assert!(report.thesis.errata.len() >= 4);
}

fn expect_parameter_error(study: &Study, key: &str) {
    match design(study) {
        Err(DesignError::Parameter(e)) => {
            assert_eq!(e.key, key);
            let message = DesignError::Parameter(e).to_string();
            assert!(message.contains(key), "{message}");
        }
        other => panic!("expected a parameter error for {key}, got {other:?}"),
    }
}

#[test]
fn negative_mass_is_rejected() {
    let mut study = Study::THESIS_RIG;
    study.vehicle.axle_mass = -11.9;
    expect_parameter_error(&study, "vehicle.axle_mass");
    let mut study = Study::THESIS_RIG;
    study.vehicle.body_mass = 0.0;
    expect_parameter_error(&study, "vehicle.body_mass");
}

#[test]
fn non_positive_control_weight_is_rejected() {
    let mut study = Study::THESIS_RIG;
    study.weights.control = 0.0;
    expect_parameter_error(&study, "weights.r");
    let mut study = Study::THESIS_RIG;
    study.weights.control = -1e-8;
    expect_parameter_error(&study, "weights.r");
    let mut study = Study::THESIS_RIG;
    study.frequency_shaped.control = 0.0;
    expect_parameter_error(&study, "frequency_shaped.r");
}

#[test]
fn indefinite_weights_are_rejected() {
    // A negative q makes Q indefinite (e.g. q2 = −1: Q = [[9, 1], [1, −1]] block).
    let mut study = Study::THESIS_RIG;
    study.weights.suspension_travel = -1.0;
    expect_parameter_error(&study, "weights.q2");
    let mut study = Study::THESIS_RIG;
    study.frequency_shaped.filtered_travel = -1.0;
    expect_parameter_error(&study, "frequency_shaped.q3");
    // The matrix test itself: an indefinite Q is refused with its smallest eigenvalue ...
    let q = DMatrix::from_row_slice(2, 2, &[9.0, 1.0, 1.0, -1.0]);
    let err = check_weight_positive_semidefinite("test", &q).expect_err("indefinite");
    match err {
        DesignError::WeightsNotPositiveSemidefinite { min_eigenvalue, .. } => {
            assert!(min_eigenvalue < -1.0)
        }
        other => panic!("{other:?}"),
    }
    // ... while a rank-one weight c cᵀ with rounding-size negative eigenvalues passes.
    let c = DMatrix::from_row_slice(5, 1, &[-10.0, 10.0, -1.0, 1.0, 40.0]);
    let q = &c * c.transpose();
    check_weight_positive_semidefinite("test", &q).expect("PSD up to rounding");
    let mut q = DMatrix::<f64>::identity(3, 3) * 1e6;
    q[(2, 2)] = -1e-6; // −1e−12 relative: rounding
    check_weight_positive_semidefinite("test", &q).expect("rounding accepted");
    q[(2, 2)] = -1.0; // −1e−6 relative: a real negative weight
    assert!(check_weight_positive_semidefinite("test", &q).is_err());
}

#[test]
fn zero_weights_give_no_stabilising_solution() {
    // q1 = q2 = 0: Q = 0 sees no undamped mode; q2 = 0 alone leaves the body's rigid-body
    // motion out of the cost. Either way no stabilising solution exists, and the message
    // says to raise weights.q2.
    for &(q1, q2) in &[(0.0, 0.0), (10.0, 0.0)] {
        let mut study = Study::THESIS_RIG;
        study.weights.road_holding = q1;
        study.weights.suspension_travel = q2;
        let err = design(&study).expect_err("no stabilising solution");
        assert!(
            matches!(
                err,
                DesignError::Riccati { .. } | DesignError::NotStabilising { .. }
            ),
            "q1 = {q1}, q2 = {q2}: {err:?}"
        );
        assert!(err.to_string().contains("weights.q2"), "{err}");
    }
}

#[test]
fn other_spring_stiffness_flows_through() {
    let mut study = Study::THESIS_RIG;
    study.sub_optimal_spring_stiffness = 25_000.0;
    let report = design(&study).expect("design");
    assert_eq!(report.sub_optimal.coefficients.spring_stiffness, 25_000.0);
    assert_eq!(
        report.five_signal.optimal.coefficients.spring_stiffness,
        25_000.0
    );
    // The sub-optimal index does not depend on ks (K_sub = [−k2, k2, k3, k4]).
    assert_printed("sub J", report.sub_optimal.performance_index, 0.36597, 5);
}
