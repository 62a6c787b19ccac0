//! Optimal five-signal law (docs/model.md section 1.4; thesis eq 2.22–2.25, 4.6, 4.7).

use crate::support::lqr::{assert_printed, assert_relative, standard_cost_by_rk4};
use suspension::lqr::{
    design_five_signal, design_standard, design_sub_optimal, five_signal_coefficients,
    five_signal_equivalent_gain, thesis, DesignError, FiveSignalCoefficients, StandardLqr,
};
use suspension::params::LqrWeights;
use suspension::quarter_car::QuarterCar;

const RIG: QuarterCar = QuarterCar::THESIS_RIG;
const KS: f64 = 17_480.0;

fn lqr() -> StandardLqr {
    design_standard(&RIG, &LqrWeights::THESIS).expect("thesis LQR")
}

#[test]
fn coefficients_match_spec() {
    let lqr = lqr();
    let design = design_five_signal(&RIG, &lqr, KS).expect("five-signal");
    let c = design.optimal.coefficients;
    assert_eq!(c.spring_stiffness, KS);
    assert_printed("ka", c.body_acceleration_gain, -97.49, 2);
    assert_printed("kb (corrected)", c.axle_acceleration_gain, -7.145, 3);
    // kd = k4 ks/k2 and kv = −(k3 + k4) ks/k2 with the exact-matrix K.
    assert_printed("kd", c.relative_velocity_gain, 2_436.35, 2);
    assert_printed("kv", c.axle_velocity_gain, -1_559.19, 2);
    assert_printed("loop factor", design.optimal.loop_factor, 1.748, 3);
}

#[test]
fn coefficients_from_thesis_gain_match_eq_4_7() {
    let c = five_signal_coefficients(&RIG, &thesis::STANDARD_GAIN, KS).expect("coefficients");
    assert_printed(
        "kd",
        c.relative_velocity_gain,
        thesis::FIVE_SIGNAL_RELATIVE_VELOCITY_GAIN,
        -1,
    );
    assert_printed(
        "kv",
        c.axle_velocity_gain,
        thesis::FIVE_SIGNAL_AXLE_VELOCITY_GAIN,
        0,
    );
    assert_printed("ka", c.body_acceleration_gain, -97.51, 2);
    assert_printed("kb (corrected)", c.axle_acceleration_gain, -7.148, 3);
    // Erratum: the printed kb is (k1 + k2) M1 ks / (k2 φ); with the thesis K that is
    // −5.320, within 0.1 % of the printed −5.325 (the thesis's own K was unrounded).
    let [k1, k2, _, _] = thesis::STANDARD_GAIN;
    let phi = RIG.tyre_stiffness + k1 + k2;
    let wrong = (k1 + k2) * RIG.axle_mass * KS / (k2 * phi);
    assert_relative(
        "printed kb",
        wrong,
        thesis::FIVE_SIGNAL_AXLE_ACCELERATION_GAIN,
        2e-3,
    );
}

#[test]
fn loop_factor_identity() {
    // 1 − ka/M2 + kb/M1 = −ks/k2, for any ks.
    let lqr = lqr();
    for &ks in &[3_000.0, KS, 60_000.0] {
        let c = five_signal_coefficients(&RIG, &lqr.gain, ks).expect("coefficients");
        let factor = 1.0 - c.body_acceleration_gain / RIG.body_mass
            + c.axle_acceleration_gain / RIG.axle_mass;
        assert_relative("loop factor", factor, -ks / lqr.gain[1], 1e-12);
    }
}

#[test]
fn equivalent_gain_and_poles_equal_the_lqr() {
    // Algebraically identical: agreement to 1e−9 relative is rounding in the loop solve and
    // the eigenvalue computation (the poles are well conditioned).
    let lqr = lqr();
    let design = design_five_signal(&RIG, &lqr, KS).expect("five-signal");
    let law = &design.optimal;
    for i in 0..4 {
        assert_relative("K", law.equivalent_gain[i], lqr.gain[i], 1e-12);
    }
    assert_eq!(law.closed_loop_poles.len(), 4);
    for (p, q) in law.closed_loop_poles.iter().zip(&lqr.closed_loop_poles) {
        assert_relative("Re", p.re, q.re, 1e-9);
        assert_relative("Im", p.im, q.im, 1e-9);
    }
    assert_printed("Re p1", law.closed_loop_poles[0].re, -24.70, 2);
    assert_printed("Im p1", law.closed_loop_poles[0].im, 56.87, 2);
    assert_printed("Re p3", law.closed_loop_poles[2].re, -6.025, 3);
    assert_printed("Im p3", law.closed_loop_poles[2].im, 7.677, 3);
    assert_relative("J", law.performance_index, lqr.performance_index, 1e-10);
    assert!(law.increase_percent.abs() < 1e-8);
}

#[test]
fn printed_kb_is_not_optimal() {
    let lqr = lqr();
    let design = design_five_signal(&RIG, &lqr, KS).expect("five-signal");
    let law = design
        .with_thesis_axle_acceleration_gain
        .as_ref()
        .expect("thesis-kb law is stable");
    assert_eq!(law.coefficients.axle_acceleration_gain, -5.325);
    // docs/model.md chapter 1 prints 0.34237; the computed value is 0.342382 (the last printed digit is
    // truncated, not rounded), so the tolerance is 1.5e−5 — still 100 × smaller than the
    // 1.3e−3 gap to the optimum 0.34106, so an optimal law cannot pass.
    assert!(
        (law.performance_index - 0.34237).abs() < 1.5e-5,
        "J with printed kb = {}",
        law.performance_index
    );
    assert!(law.performance_index - lqr.performance_index > 1e-3);
    // Independent route: quadrature of the cost, 1e−8 relative (see lqr_standard).
    let j = standard_cost_by_rk4(&lqr, &law.equivalent_gain, 8.0, 1e-4);
    assert_relative("J by quadrature", law.performance_index, j, 1e-8);
}

#[test]
fn actuator_velocity_gains_equal_sub_optimal() {
    // With the springs supplying ks, both acceleration-feedback laws have the same
    // velocity gains (docs/model.md section 1.4).
    let lqr = lqr();
    let five = design_five_signal(&RIG, &lqr, KS)
        .expect("five-signal")
        .optimal;
    let sub = design_sub_optimal(&RIG, &lqr, KS).expect("sub-optimal");
    assert_relative(
        "x3 gain",
        five.actuator.axle_velocity_gain,
        sub.actuator.axle_velocity_gain,
        1e-12,
    );
    assert_relative(
        "x4 gain",
        five.actuator.body_velocity_gain,
        sub.actuator.body_velocity_gain,
        1e-12,
    );
    assert_relative("loop factor", five.loop_factor, sub.loop_factor, 1e-12);
    assert_eq!(
        five.actuator.axle_acceleration_gain,
        five.coefficients.axle_acceleration_gain
    );
}

#[test]
fn singular_loop_and_zero_gain_are_errors() {
    let err = five_signal_coefficients(&RIG, &[1.0, 0.0, 1.0, 1.0], KS).expect_err("k2 = 0");
    assert!(matches!(err, DesignError::ZeroBodyGain { .. }), "{err}");
    // ka = M2 and kb = 0 make 1 − ka/M2 + kb/M1 = 0.
    let c = FiveSignalCoefficients {
        spring_stiffness: KS,
        body_acceleration_gain: RIG.body_mass,
        axle_acceleration_gain: 0.0,
        relative_velocity_gain: 1.0,
        axle_velocity_gain: 1.0,
    };
    let err = five_signal_equivalent_gain(&RIG, &c).expect_err("singular loop");
    assert!(
        matches!(err, DesignError::SingularAlgebraicLoop { .. }),
        "{err}"
    );
}
