//! Performance index of any law given as an equivalent state feedback.

use crate::support::lqr::{assert_relative, standard_cost_by_rk4};
use suspension::lqr::{
    closed_loop_state_matrix, design_standard, evaluate_state_feedback, increase_percent,
    DesignError,
};
use suspension::params::LqrWeights;
use suspension::quarter_car::QuarterCar;
use suspension::DMatrix;

#[test]
fn optimal_gain_reproduces_riccati_index() {
    let lqr = design_standard(&QuarterCar::THESIS_RIG, &LqrWeights::THESIS).expect("LQR");
    let eval = evaluate_state_feedback(
        &lqr.state_matrix,
        &lqr.input_matrix,
        &lqr.state_weight,
        lqr.control_weight,
        &lqr.gain,
        &lqr.initial_state,
    )
    .expect("evaluation");
    // For the optimal gain the Lyapunov solution S equals the Riccati solution P; the
    // two solvers agree to ~1e−12 (Lyapunov conditioning ~1e3 × ε); 1e−9 relative.
    assert_relative("J", eval.performance_index, lqr.performance_index, 1e-9);
    let diff = (&eval.cost_matrix - &lqr.riccati.x).norm() / lqr.riccati.x.norm();
    assert!(diff < 1e-9, "S vs P: {diff:e}");
    assert_eq!(eval.gain, lqr.gain);
}

#[test]
fn passive_suspension_index_by_quadrature() {
    // A non-optimal law: the passive suspension u = ks (x1 − x2) + c (x3 − x4). Its index
    // must exceed the optimum and equal the integral of its cost (RK4, h = 1e−4 s,
    // 40 s horizon for its slow body mode; 1e−8 relative).
    let lqr = design_standard(&QuarterCar::THESIS_RIG, &LqrWeights::THESIS).expect("LQR");
    let k = [17_480.0, -17_480.0, 1_000.0, -1_000.0];
    let eval = evaluate_state_feedback(
        &lqr.state_matrix,
        &lqr.input_matrix,
        &lqr.state_weight,
        lqr.control_weight,
        &k,
        &lqr.initial_state,
    )
    .expect("evaluation");
    assert!(eval.performance_index > lqr.performance_index);
    let slowest = eval
        .closed_loop_poles
        .iter()
        .map(|p| -p.re)
        .fold(f64::INFINITY, f64::min);
    let horizon = 100.0 / (2.0 * slowest);
    let j = standard_cost_by_rk4(&lqr, &k, horizon, 1e-4);
    assert_relative("passive J", eval.performance_index, j, 1e-8);
    assert!(increase_percent(eval.performance_index, lqr.performance_index) > 0.0);
}

#[test]
fn unstable_law_is_an_error() {
    let lqr = design_standard(&QuarterCar::THESIS_RIG, &LqrWeights::THESIS).expect("LQR");
    // No feedback: the body is a free double integrator (poles at 0) — not stable.
    let err = evaluate_state_feedback(
        &lqr.state_matrix,
        &lqr.input_matrix,
        &lqr.state_weight,
        lqr.control_weight,
        &[0.0; 4],
        &lqr.initial_state,
    )
    .expect_err("open loop is not asymptotically stable");
    assert!(
        matches!(err, DesignError::UnstableClosedLoop { .. }),
        "{err}"
    );
    // Negative damping destabilises.
    let err = evaluate_state_feedback(
        &lqr.state_matrix,
        &lqr.input_matrix,
        &lqr.state_weight,
        lqr.control_weight,
        &[17_480.0, -17_480.0, -500.0, 500.0],
        &lqr.initial_state,
    )
    .expect_err("negative damping");
    assert!(
        matches!(err, DesignError::UnstableClosedLoop { re, .. } if re > 0.0),
        "{err}"
    );
}

#[test]
fn dimension_errors() {
    let a = DMatrix::zeros(4, 4);
    let b = DMatrix::zeros(4, 1);
    let q = DMatrix::zeros(4, 4);
    assert!(matches!(
        closed_loop_state_matrix(&a, &b, &[1.0; 3]),
        Err(DesignError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        evaluate_state_feedback(&a, &b, &q, 1.0, &[1.0; 4], &[1.0; 5]),
        Err(DesignError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        closed_loop_state_matrix(&a, &b, &[1.0, f64::NAN, 0.0, 0.0]),
        Err(DesignError::NonFinite { .. })
    ));
}
