//! Frequency-shaped LQR (docs/model.md section 1.5; thesis eq 2.26–2.43, 4.8–4.10).

// Index loops walk several parallel arrays (expected vs computed) at once.
#![allow(clippy::needless_range_loop)]

use crate::support::lqr::{assert_printed, assert_relative, cost_by_rk4, riccati_residual};
use suspension::lqr::{
    design_frequency_shaped, evaluate_state_feedback, filter_output_vector,
    frequency_shaped_input_matrix, frequency_shaped_state_matrix, frequency_shaped_state_weight,
    gain_from_physical_coefficients, physical_coefficients_from_gain, thesis, DesignError,
    FrequencyShapedDesign,
};
use suspension::params::{FrequencyShapedSettings, PidFilter};
use suspension::quarter_car::QuarterCar;

const RIG: QuarterCar = QuarterCar::THESIS_RIG;

fn thesis_design() -> FrequencyShapedDesign {
    design_frequency_shaped(&RIG, &FrequencyShapedSettings::THESIS).expect("frequency-shaped")
}

#[test]
fn augmented_matrices() {
    let fa = frequency_shaped_state_matrix(&RIG);
    let ga = frequency_shaped_input_matrix(&RIG);
    assert_eq!(fa.view((0, 0), (4, 4)).clone_owned(), RIG.state_matrix());
    assert_eq!(
        fa.row(4).iter().copied().collect::<Vec<_>>(),
        vec![-1.0, 1.0, 0.0, 0.0, 0.0]
    );
    assert_eq!(
        fa.column(4).iter().copied().collect::<Vec<_>>(),
        vec![0.0; 5]
    );
    assert_eq!(ga.view((0, 0), (4, 1)).clone_owned(), RIG.input_matrix());
    assert_eq!(ga[(4, 0)], 0.0);
}

#[test]
fn state_weight_matches_eq_4_9() {
    let q = frequency_shaped_state_weight(&FrequencyShapedSettings::THESIS);
    let row: Vec<f64> = q.row(0).iter().copied().collect();
    assert_eq!(row, vec![111.0, -101.0, 10.0, -10.0, -400.0]);
    assert_eq!(q[(4, 4)], 1600.0);
    assert_eq!(q, q.transpose());
    let c = filter_output_vector(&FrequencyShapedSettings::THESIS.filter);
    assert_eq!(c, [-10.0, 10.0, -1.0, 1.0, 40.0]);
}

#[test]
fn gain_coefficients_and_poles_match_spec() {
    let design = thesis_design();
    let fs = &design.optimal;
    let k = &fs.gain;
    assert_eq!(k.len(), 5);
    assert_printed("K1", k[0], 32_709.7, 1);
    assert_printed("K2", k[1], -34_552.2, 1);
    assert_printed("K3", k[2], 3_164.71, 2);
    assert_printed("K4", k[3], -3_889.04, 2);
    assert_printed("K5", k[4], -126_491.1, 1);
    let c = &fs.coefficients;
    assert_printed("C1", c[0], 0.7393, 4);
    assert_printed("C2", c[1], -36_698.8, 1);
    assert_printed("C3", c[2], -769.33, 2);
    assert_printed("C4", c[3], -4_130.6, 1);
    assert_printed("C5", c[4], -134_349.0, 0);
    assert_relative("φ", fs.phi, RIG.tyre_stiffness + k[0] + k[1], 1e-15);
    assert_printed(
        "C2 + ks",
        fs.actuator_relative_displacement_coefficient,
        -19_218.8,
        1,
    );
    let p = &fs.closed_loop_poles;
    assert_eq!(p.len(), 5);
    assert_printed("p1", p[0].re, -301.93, 2);
    assert_eq!(p[0].im, 0.0);
    assert_printed("Re p2", p[1].re, -5.026, 3);
    assert_printed("Im p2", p[1].im.abs(), 3.877, 3);
    assert_printed("Re p4", p[3].re, -3.875, 3);
    assert_printed("Im p4", p[3].im.abs(), 19.12, 2);
    assert_eq!(fs.initial_state, vec![-1.0, -1.0, 0.0, 0.0, 0.0]);
}

#[test]
fn riccati_residual_and_integral_of_cost() {
    let fs = thesis_design().optimal;
    // Independent residual relative to the largest term (see lqr_standard): 1e−11.
    let res = riccati_residual(
        &fs.state_matrix,
        &fs.input_matrix,
        &fs.state_weight,
        fs.control_weight,
        &fs.riccati.x,
    );
    assert!(res < 1e-11, "residual {res:e}");
    assert!(fs.riccati_relative_residual() < 1e-10);
    // RK4 with h = 2e−5 s: h·|λ|max = 0.006 for the −302 rad/s pole; the slowest decay
    // 2·3.87 1/s over 12 s leaves e^−93 out. Tolerance 1e−8 relative.
    let j = cost_by_rk4(
        (
            &fs.state_matrix,
            &fs.input_matrix,
            &fs.state_weight,
            fs.control_weight,
        ),
        &fs.gain,
        &fs.initial_state,
        12.0,
        2e-5,
    );
    assert_relative("J by quadrature", fs.performance_index, j, 1e-8);
    // And the Lyapunov route of evaluate_state_feedback agrees with x̂a(0)ᵀ P x̂a(0).
    let eval = evaluate_state_feedback(
        &fs.state_matrix,
        &fs.input_matrix,
        &fs.state_weight,
        fs.control_weight,
        &fs.gain,
        &fs.initial_state,
    )
    .expect("evaluation");
    assert_relative(
        "J by Lyapunov",
        eval.performance_index,
        fs.performance_index,
        1e-9,
    );
}

#[test]
fn physical_form_round_trip() {
    // C from Ka and back must return Ka: the loop solve 1 + C1/M1 = λ/φ is exact algebra,
    // so 1e−12 relative is rounding.
    let fs = thesis_design().optimal;
    let k = gain_from_physical_coefficients(&RIG, &fs.coefficients).expect("gain");
    for i in 0..5 {
        assert_relative("round trip", k[i], fs.gain[i], 1e-12);
    }
}

#[test]
fn thesis_printed_law() {
    let design = thesis_design();
    let printed = design
        .thesis_printed
        .as_ref()
        .expect("printed law is stable");
    assert_eq!(
        printed.coefficients,
        thesis::FREQUENCY_SHAPED_COEFFICIENTS.to_vec()
    );
    // Equivalent state feedback of the printed C (loop factor 1 + 11.90/11.9 = 2): exact
    // decimal arithmetic, so 1e−12 relative.
    let expected = [-7_075.0, -8_675.0, 943.1, -763.0, -37_350.0];
    for i in 0..5 {
        assert_relative(
            "printed-law K",
            printed.equivalent_gain[i],
            expected[i],
            1e-12,
        );
    }
    assert_relative("loop factor", printed.loop_factor, 2.0, 1e-15);
    let p = &printed.closed_loop_poles;
    assert_printed("p1", p[0].re, -61.60, 2);
    assert_printed("p2", p[1].re, -13.04, 2);
    assert_printed("p3", p[2].re, -9.316, 3);
    assert_printed("Re p4", p[3].re, -2.925, 3);
    assert_printed("Im p4", p[3].im, 13.20, 2);
    assert_printed("Im p5", p[4].im, -13.20, 2);
    assert_printed("increase %", printed.increase_percent, 71.0, 0);
    // Independent route for the printed law's index: quadrature (fastest pole −61.6).
    let fs = &design.optimal;
    let j = cost_by_rk4(
        (
            &fs.state_matrix,
            &fs.input_matrix,
            &fs.state_weight,
            fs.control_weight,
        ),
        &printed.equivalent_gain,
        &fs.initial_state,
        16.0,
        5e-5,
    );
    assert_relative(
        "printed J by quadrature",
        printed.performance_index,
        j,
        1e-8,
    );
}

#[test]
fn printed_gain_is_not_stabilising() {
    // Erratum: the printed K1..K5 of eq 4.10 leave the axle pair in the right half plane.
    let fs = thesis_design().optimal;
    let err = evaluate_state_feedback(
        &fs.state_matrix,
        &fs.input_matrix,
        &fs.state_weight,
        fs.control_weight,
        &thesis::FREQUENCY_SHAPED_GAIN,
        &fs.initial_state,
    )
    .expect_err("printed gain must be unstable");
    assert!(
        matches!(err, DesignError::UnstableClosedLoop { .. }),
        "{err}"
    );
    // The printed C are the printed K with φ* = −(K1 + K2) in place of λ + K1 + K2 and
    // λ = 31 450 in the numerators: 0.03 % (docs/model.md section 1.5).
    let [k1, k2, k3, k4, k5] = thesis::FREQUENCY_SHAPED_GAIN;
    let phi_star = -(k1 + k2);
    let lambda = 31_450.0;
    let c = [
        -(k1 + k2) * RIG.axle_mass / phi_star,
        lambda * k2 / phi_star,
        lambda * (k3 + k4) / phi_star,
        lambda * k4 / phi_star,
        lambda * k5 / phi_star,
    ];
    for i in 0..5 {
        assert_relative(
            "printed C",
            c[i],
            thesis::FREQUENCY_SHAPED_COEFFICIENTS[i],
            3e-4,
        );
    }
}

#[test]
fn other_filter_settings() {
    // Settings other than the thesis's: the design still returns a stabilising law whose
    // physical form round-trips, and whose index is that of its Riccati solution.
    let settings = FrequencyShapedSettings {
        filter: PidFilter {
            proportional: 4.0,
            integral: 10.0,
            derivative: 0.5,
        },
        road_holding: 5.0,
        suspension_travel: 2.0,
        filtered_travel: 3.0,
        control: 1e-6,
    };
    let fs = design_frequency_shaped(&RIG, &settings)
        .expect("design")
        .optimal;
    assert!(fs.closed_loop_poles.iter().all(|p| p.re < 0.0));
    let c = physical_coefficients_from_gain(&RIG, &fs.gain).expect("C");
    let k = gain_from_physical_coefficients(&RIG, &c).expect("K");
    for i in 0..5 {
        assert_relative("round trip", k[i], fs.gain[i], 1e-12);
    }
}

#[test]
fn unobservable_integrator_is_an_error() {
    // q2 = q3 = 0 leaves the body and the integral state out of the cost: no stabilising
    // solution; the message says which weight to raise.
    let settings = FrequencyShapedSettings {
        suspension_travel: 0.0,
        filtered_travel: 0.0,
        ..FrequencyShapedSettings::THESIS
    };
    let err = design_frequency_shaped(&RIG, &settings).expect_err("no stabilising solution");
    assert!(
        matches!(
            err,
            DesignError::Riccati { .. } | DesignError::NotStabilising { .. }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("frequency_shaped.q2"), "{err}");
}
