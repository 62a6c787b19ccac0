//! Sub-optimal four-signal law (docs/model.md section 1.3; thesis eq 2.13–2.21, 4.4, 4.5).

// Index loops walk several parallel arrays (expected vs computed) at once.
#![allow(clippy::needless_range_loop)]

use crate::support::lqr::{assert_printed, assert_relative, standard_cost_by_rk4};
use suspension::lqr::{
    design_standard, design_sub_optimal, sub_optimal_coefficients, sub_optimal_equivalent_gain,
    thesis, DesignError, StandardLqr, SubOptimalCoefficients,
};
use suspension::params::LqrWeights;
use suspension::quarter_car::QuarterCar;

const RIG: QuarterCar = QuarterCar::THESIS_RIG;

fn lqr() -> StandardLqr {
    design_standard(&RIG, &LqrWeights::THESIS).expect("thesis LQR")
}

#[test]
fn coefficients_match_spec() {
    let lqr = lqr();
    let law = design_sub_optimal(&RIG, &lqr, 17_480.0).expect("sub-optimal");
    let c = law.coefficients;
    assert_eq!(c.spring_stiffness, 17_480.0);
    // docs/model.md section 1.3, from the exact-matrix K: ka −54.080, kd 877.16, kv −1559.19.
    assert_printed("ka", c.body_acceleration_gain, -54.080, 3);
    assert_printed("kd", c.relative_velocity_gain, 877.16, 2);
    assert_printed("kv", c.body_velocity_gain, -1_559.19, 2);
    // The loop factor 1 − ka/M2 equals −ks/k2 = 1.748 (k2 = −10000 exactly).
    assert_relative(
        "loop factor",
        law.loop_factor,
        -17_480.0 / lqr.gain[1],
        1e-12,
    );
    assert_printed("loop factor", law.loop_factor, 1.748, 3);
}

#[test]
fn coefficients_from_thesis_gain_match_eq_4_4() {
    // With the thesis's own K (eq 4.3) the formulas give the printed eq 4.4/4.5 values.
    let c = sub_optimal_coefficients(RIG.body_mass, &thesis::STANDARD_GAIN, 17_480.0)
        .expect("coefficients");
    assert_printed(
        "ka",
        c.body_acceleration_gain,
        thesis::SUB_OPTIMAL_BODY_ACCELERATION_GAIN,
        2,
    );
    assert_printed(
        "kd",
        c.relative_velocity_gain,
        thesis::SUB_OPTIMAL_RELATIVE_VELOCITY_GAIN,
        1,
    );
    assert_printed(
        "kv",
        c.body_velocity_gain,
        thesis::SUB_OPTIMAL_BODY_VELOCITY_GAIN,
        1,
    );
    assert_printed(
        "kv − kd",
        c.body_velocity_gain - c.relative_velocity_gain,
        thesis::SUB_OPTIMAL_ACTUATOR_BODY_VELOCITY_GAIN,
        -1,
    );
    // Figure 4.1 b scales by the load-cell gain 0.01 V/N. Its kd = 8.79 is not 0.01 × 877.7
    // rounded (8.78): 0.2 % is the accuracy the thesis's constants carry.
    assert_relative("scaled kd", 0.01 * c.relative_velocity_gain, 8.79, 2e-3);
    assert_printed("scaled kv", 0.01 * c.body_velocity_gain, -15.625, 3);
    assert_printed("scaled ka", 0.01 * c.body_acceleration_gain, -0.5408, 4);
}

#[test]
fn performance_index_and_increase() {
    let lqr = lqr();
    let law = design_sub_optimal(&RIG, &lqr, 17_480.0).expect("sub-optimal");
    assert_printed("J_sub", law.performance_index, 0.36597, 5);
    assert_printed("J_opt", law.optimal_performance_index, 0.34106, 5);
    assert_printed("increase %", law.increase_percent, 7.3, 1);
    assert!(law.closed_loop_poles.iter().all(|p| p.re < 0.0));
    // Independent route: RK4 quadrature of the cost (h·|λ|max ≈ 0.005, slowest decay
    // 2·8.17 1/s over 8 s): 1e−8 relative.
    let j = standard_cost_by_rk4(&lqr, &law.equivalent_gain, 8.0, 1e-4);
    assert_relative("J_sub by quadrature", law.performance_index, j, 1e-8);
}

#[test]
fn equivalent_gain_is_independent_of_spring() {
    // Whatever ks, solving the algebraic loop gives K_sub = [−k2, k2, k3, k4]; the loop
    // solve divides by 1 − ka/M2, so agreement to 1e−12 relative is rounding only.
    let lqr = lqr();
    let k = &lqr.gain;
    let expected = [-k[1], k[1], k[2], k[3]];
    let mut indices = Vec::new();
    for &ks in &[2_000.0, 17_480.0, 45_000.0] {
        let law = design_sub_optimal(&RIG, &lqr, ks).expect("sub-optimal");
        for i in 0..4 {
            assert_relative("K_sub", law.equivalent_gain[i], expected[i], 1e-12);
        }
        assert_relative("loop factor", law.loop_factor, -ks / k[1], 1e-12);
        indices.push(law.performance_index);
    }
    assert_relative("index independent of ks", indices[0], indices[2], 1e-10);
}

#[test]
fn actuator_law_with_springs() {
    let lqr = lqr();
    let law = design_sub_optimal(&RIG, &lqr, 17_480.0).expect("sub-optimal");
    let c = law.coefficients;
    assert_eq!(law.actuator.axle_velocity_gain, c.relative_velocity_gain);
    assert_eq!(
        law.actuator.body_velocity_gain,
        c.body_velocity_gain - c.relative_velocity_gain
    );
    assert_eq!(
        law.actuator.body_acceleration_gain,
        c.body_acceleration_gain
    );
    assert_eq!(law.actuator.axle_acceleration_gain, 0.0);
    // Exact-matrix values: 877.16 x3 − 2436.35 x4 − 54.080 x2''.
    assert_printed(
        "actuator x4 gain",
        law.actuator.body_velocity_gain,
        -2_436.35,
        2,
    );
}

#[test]
fn zero_body_gain_is_an_error() {
    let err = sub_optimal_coefficients(RIG.body_mass, &[1.0, 0.0, 1.0, 1.0], 17_480.0)
        .expect_err("k2 = 0 must be rejected");
    assert!(matches!(err, DesignError::ZeroBodyGain { .. }), "{err}");
    assert!(
        err.to_string().contains("q2"),
        "message says how to fix: {err}"
    );
}

#[test]
fn singular_loop_is_an_error() {
    // ka = M2 makes 1 − ka/M2 = 0: the acceleration feedback cannot be solved for u.
    let c = SubOptimalCoefficients {
        spring_stiffness: 17_480.0,
        body_acceleration_gain: RIG.body_mass,
        relative_velocity_gain: 100.0,
        body_velocity_gain: 100.0,
    };
    let err = sub_optimal_equivalent_gain(RIG.body_mass, &c).expect_err("singular loop");
    assert!(
        matches!(err, DesignError::SingularAlgebraicLoop { .. }),
        "{err}"
    );
}

#[test]
fn bad_inputs_are_errors() {
    assert!(matches!(
        sub_optimal_coefficients(RIG.body_mass, &[1.0, -1.0, 1.0], 17_480.0),
        Err(DesignError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        sub_optimal_coefficients(RIG.body_mass, &thesis::STANDARD_GAIN, -1.0),
        Err(DesignError::Parameter(_))
    ));
}
