//! Standard-form LQR (docs/model.md section 1.2; thesis eq 2.5–2.12, 4.1–4.3).

use crate::support::lqr::{
    assert_printed, assert_relative, riccati_residual, standard_cost_by_rk4,
};
use suspension::linalg::lyapunov::solve_lyapunov;
use suspension::lqr::{
    design_standard, design_standard_with_matrices, standard_state_weight, thesis,
};
use suspension::nalgebra::Complex;
use suspension::params::LqrWeights;
use suspension::quarter_car::QuarterCar;
use suspension::DMatrix;

fn thesis_design() -> suspension::lqr::StandardLqr {
    design_standard(&QuarterCar::THESIS_RIG, &LqrWeights::THESIS).expect("thesis LQR")
}

#[test]
fn state_weight_matches_eq_2_12() {
    let q = standard_state_weight(&LqrWeights::THESIS);
    let expected = DMatrix::from_row_slice(
        4,
        4,
        &[
            11.0, -1.0, 0.0, 0.0, -1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ],
    );
    assert_eq!(q, expected);
}

#[test]
fn gain_matches_spec_with_exact_matrices() {
    let lqr = thesis_design();
    // docs/model.md section 1.2 prints [20819.3, −10000, 501.81, −1393.79]: each entry must round to it.
    assert_eq!(lqr.gain.len(), 4);
    assert_printed("K1", lqr.gain[0], 20_819.3, 1);
    assert_printed("K2", lqr.gain[1], -10_000.0, 0);
    assert_printed("K3", lqr.gain[2], 501.81, 2);
    assert_printed("K4", lqr.gain[3], -1_393.79, 2);
    // And within 0.2 % of the thesis's eq 4.3 (the difference is the thesis's rounding).
    for (i, (&k, &t)) in lqr.gain.iter().zip(&thesis::STANDARD_GAIN).enumerate() {
        assert_relative(&format!("K{} vs thesis", i + 1), k, t, 2e-3);
    }
}

#[test]
fn body_gain_is_closed_form() {
    // The second column of A is zero, so K2 = −sqrt(q2/r) exactly; 1e−12 relative allows
    // for the rounding of a converged Riccati solution (residual ~1e−15 relative).
    for &(q1, q2, r) in &[(10.0, 1.0, 1e-8), (3.0, 7.0, 1e-6), (0.0, 2.5, 1e-4)] {
        let weights = LqrWeights {
            road_holding: q1,
            suspension_travel: q2,
            control: r,
        };
        let lqr = design_standard(&QuarterCar::THESIS_RIG, &weights).expect("LQR");
        assert_relative("K2", lqr.gain[1], -(q2 / r).sqrt(), 1e-12);
    }
}

#[test]
fn gain_with_thesis_rounded_matrices() {
    let lqr = design_standard_with_matrices(
        &thesis::rounded_state_matrix(),
        &thesis::rounded_input_matrix(),
        &LqrWeights::THESIS,
    )
    .expect("LQR with rounded matrices");
    assert_printed("K1", lqr.gain[0], 20_835.5, 1);
    assert_printed("K2", lqr.gain[1], -10_000.0, 0);
    assert_printed("K3", lqr.gain[2], 502.22, 2);
    assert_printed("K4", lqr.gain[3], -1_396.04, 2);
}

#[test]
fn performance_index_and_half_factor() {
    let lqr = thesis_design();
    assert_eq!(lqr.initial_state, vec![-1.0, -1.0, 0.0, 0.0]);
    assert_printed("J", lqr.performance_index, 0.34106, 5);
    // The thesis's eq 2.6a has a ½: the toolkit omits it (0.17053 with it).
    assert_printed("J/2", lqr.performance_index / 2.0, 0.17053, 5);
    // J = x̂(0)ᵀ P x̂(0) = P11 + 2 P12 + P22 for x̂(0) = [−1, −1, 0, 0].
    let p = lqr.riccati_solution();
    assert_relative(
        "J from P",
        lqr.performance_index,
        p[(0, 0)] + 2.0 * p[(0, 1)] + p[(1, 1)],
        1e-14,
    );
}

#[test]
fn closed_loop_poles_match_spec() {
    let lqr = thesis_design();
    let poles = &lqr.closed_loop_poles;
    assert_eq!(poles.len(), 4);
    // Sorted most negative real part first, positive imaginary part first.
    assert_printed("Re p1", poles[0].re, -24.70, 2);
    assert_printed("Im p1", poles[0].im, 56.87, 2);
    assert_printed("Im p2", poles[1].im, -56.87, 2);
    assert_printed("Re p3", poles[2].re, -6.025, 3);
    assert_printed("Im p3", poles[2].im, 7.677, 3);
    assert_printed("Im p4", poles[3].im, -7.677, 3);
    for p in poles {
        assert_relative(
            "ωn",
            p.natural_frequency_rad_per_s,
            (p.re * p.re + p.im * p.im).sqrt(),
            1e-15,
        );
        assert_relative(
            "ζ",
            p.damping_ratio,
            -p.re / p.natural_frequency_rad_per_s,
            1e-15,
        );
    }
}

#[test]
fn riccati_residual_is_small() {
    let lqr = thesis_design();
    // Independent residual, relative to the largest term of the equation: a backward-stable
    // solver with Newton refinement reaches ~1e−15; 1e−11 leaves room for the
    // conditioning of this problem (r = 1e−8 scales P b bᵀ P / r by 1e8).
    let res = riccati_residual(
        &lqr.state_matrix,
        &lqr.input_matrix,
        &lqr.state_weight,
        lqr.control_weight,
        &lqr.riccati.x,
    );
    assert!(res < 1e-11, "independent residual {res:e}");
    assert!(
        lqr.riccati_relative_residual() < 1e-10,
        "solver's residual {:e}",
        lqr.riccati_relative_residual()
    );
    // The gain is K = −r⁻¹ bᵀ P and the solver's gain (u = −K x) has the opposite sign.
    let kp = -(lqr.input_matrix.transpose() * &lqr.riccati.x) / lqr.control_weight;
    for i in 0..4 {
        assert_relative("K = −bᵀP/r", lqr.gain[i], kp[(0, i)], 1e-14);
        assert_relative("solver sign", lqr.gain[i], -lqr.riccati.gain[(0, i)], 1e-9);
    }
}

#[test]
fn kleinman_iteration_by_lyapunov_reaches_the_same_gain() {
    // Independent route (thesis Appendix 3): Kleinman's iteration with this crate's
    // Lyapunov solver only, from the stabilising passive suspension
    // u = ks (x1 − x2) + c (x3 − x4) (ks = 17 480 N/m, c = 1000 N·s/m).
    let lqr = thesis_design();
    let (a, b, q, r) = (
        &lqr.state_matrix,
        &lqr.input_matrix,
        &lqr.state_weight,
        lqr.control_weight,
    );
    let mut k = DMatrix::from_row_slice(1, 4, &[17_480.0, -17_480.0, 1000.0, -1000.0]);
    for _ in 0..40 {
        let acl = a + b * &k;
        let w = q + k.transpose() * &k * r;
        let s = solve_lyapunov(&acl, &w).expect("Lyapunov");
        k = -(b.transpose() * &s) / r;
    }
    // Quadratic convergence from a stabilising start: 40 steps are far more than needed;
    // 1e−9 relative is the accuracy of a Lyapunov solve at this conditioning.
    for i in 0..4 {
        assert_relative("Kleinman K", k[(0, i)], lqr.gain[i], 1e-9);
    }
}

#[test]
fn return_difference_identity_holds() {
    // Kalman's frequency-domain identity for the optimal gain (u = +K x, loop −K(sI−A)⁻¹b):
    // r |1 − K (jωI − A)⁻¹ b|² = r + |Q½ (jωI − A)⁻¹ b|², an independent characterisation of
    // the LQR gain. ω avoids the open-loop poles (0 and ±51.45 rad/s).
    let lqr = thesis_design();
    let n = 4;
    let a = lqr.state_matrix.map(|v| Complex::new(v, 0.0));
    let b = lqr.input_matrix.map(|v| Complex::new(v, 0.0));
    let q = lqr.state_weight.map(|v| Complex::new(v, 0.0));
    let k = DMatrix::from_row_slice(1, n, &lqr.gain).map(|v| Complex::new(v, 0.0));
    for &omega in &[0.5, 3.0, 20.0, 80.0, 400.0] {
        let m = DMatrix::<Complex<f64>>::identity(n, n) * Complex::new(0.0, omega) - &a;
        let g = m.lu().solve(&b).expect("resolvent");
        let loop_value = Complex::new(1.0, 0.0) - (&k * &g)[(0, 0)];
        let lhs = lqr.control_weight * loop_value.norm_sqr();
        let rhs = lqr.control_weight + (g.adjoint() * &q * &g)[(0, 0)].re;
        assert_relative(&format!("identity at {omega} rad/s"), lhs, rhs, 1e-8);
    }
}

#[test]
fn performance_index_equals_integral_of_cost() {
    let lqr = thesis_design();
    // RK4 with h = 1e−4 s: h·|λ|max = 0.006, so the relative error is ~1e−10; the slowest
    // decay rate 2·6.03 1/s over 8 s leaves e^−96 of the integral out. Tolerance 1e−8.
    let j = standard_cost_by_rk4(&lqr, &lqr.gain, 8.0, 1e-4);
    assert_relative("J by quadrature", lqr.performance_index, j, 1e-8);
}
