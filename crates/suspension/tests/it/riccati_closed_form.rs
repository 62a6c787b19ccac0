//! CARE solver against closed forms, the defining equation's residual, a second
//! algorithm (Kleinman vs direct) on seeded random systems, and every error path.

use crate::support::{care_relative_residual, Rng};
use suspension::riccati::{solve_care, CareError, CareMethod, CareOptions};
use suspension::DMatrix;

fn m(rows: usize, cols: usize, v: &[f64]) -> DMatrix<f64> {
    DMatrix::from_row_slice(rows, cols, v)
}

fn kleinman() -> CareOptions {
    CareOptions {
        method: CareMethod::Kleinman,
        ..CareOptions::default()
    }
}

#[test]
fn scalar_closed_form() {
    // 2 a x − x² b²/r + q = 0 → x = r (a + sqrt(a² + b² q / r)) / b².
    for &(a, b, q, r) in &[
        (1.0_f64, 1.0_f64, 1.0_f64, 1.0_f64),
        (1.0, 1.0, 1.0, 1.0),
        (-2.0, 0.5, 3.0, 0.1),
        (5.0, 2.0, 0.0, 1.0),
        (0.0, 1.0, 1e-6, 1e6),
    ] {
        let exact = r * (a + (a * a + b * b * q / r).sqrt()) / (b * b);
        for opts in [CareOptions::default(), kleinman()] {
            let sol = solve_care(
                &m(1, 1, &[a]),
                &m(1, 1, &[b]),
                &m(1, 1, &[q]),
                &m(1, 1, &[r]),
                &opts,
            )
            .unwrap();
            // Scalar problem: a few ulps of the largest term.
            assert!(
                (sol.x[(0, 0)] - exact).abs() <= 1e-13 * exact.abs().max(1e-300),
                "a={a} b={b} q={q} r={r}: {} vs {exact}",
                sol.x[(0, 0)]
            );
            assert!(sol.diagnostics.closed_loop_poles[0].re < 0.0);
        }
    }
    let sol = solve_care(
        &m(1, 1, &[1.0]),
        &m(1, 1, &[1.0]),
        &m(1, 1, &[1.0]),
        &m(1, 1, &[1.0]),
        &CareOptions::default(),
    )
    .unwrap();
    assert!((sol.x[(0, 0)] - (1.0 + 2f64.sqrt())).abs() < 4.0 * f64::EPSILON);
    assert!((sol.gain[(0, 0)] - (1.0 + 2f64.sqrt())).abs() < 4.0 * f64::EPSILON);
}

#[test]
fn laub_1979_examples_exact() {
    // Laub (1979) example 1 (CAREX 1.1): X = [2 1; 1 2].
    let a = m(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = m(2, 1, &[0.0, 1.0]);
    let q = m(2, 2, &[1.0, 0.0, 0.0, 2.0]);
    let r = m(1, 1, &[1.0]);
    let exact = m(2, 2, &[2.0, 1.0, 1.0, 2.0]);
    for opts in [CareOptions::default(), kleinman()] {
        let sol = solve_care(&a, &b, &q, &r, &opts).unwrap();
        assert!((&sol.x - &exact).norm() <= 1e-14 * exact.norm());
    }
    // Laub (1979) example 2 (CAREX 1.2): X = (1 + √2) [9 6; 6 4].
    let a = m(2, 2, &[4.0, 3.0, -4.5, -3.5]);
    let b = m(2, 1, &[1.0, -1.0]);
    let q = m(2, 2, &[9.0, 6.0, 6.0, 4.0]);
    let exact = m(2, 2, &[9.0, 6.0, 6.0, 4.0]) * (1.0 + 2f64.sqrt());
    for opts in [CareOptions::default(), kleinman()] {
        let sol = solve_care(&a, &b, &q, &r, &opts).unwrap();
        // cond of this X is modest; 1e-13 allows the unit roundoff times a small factor.
        assert!(
            (&sol.x - &exact).norm() <= 1e-13 * exact.norm(),
            "{}",
            sol.x
        );
    }
}

/// A random stabilisable system: random A, B of full rank.
fn random_problem(rng: &mut Rng, n: usize, m_in: usize) -> [DMatrix<f64>; 4] {
    let a = rng.matrix(n, n) * 2.0;
    let b = rng.matrix(n, m_in);
    let c = rng.matrix(n, n);
    let q = &c * c.transpose() + DMatrix::identity(n, n) * 0.1;
    let d = rng.matrix(m_in, m_in);
    let r = &d * d.transpose() + DMatrix::identity(m_in, m_in);
    [a, b, q, r]
}

#[test]
fn random_systems_direct_and_kleinman_agree() {
    let mut rng = Rng::new(2026);
    for case in 0..40 {
        let n = 1 + case % 12;
        let m_in = 1 + case % 3;
        let [a, b, q, r] = random_problem(&mut rng, n, m_in);
        let direct = solve_care(&a, &b, &q, &r, &CareOptions::default()).unwrap();
        let klein = solve_care(&a, &b, &q, &r, &kleinman()).unwrap();
        let res = care_relative_residual(&a, &b, &q, &r, &direct.x);
        // The residual cannot be evaluated below the rounding level of its terms:
        // ε (2‖A‖‖X‖ + ‖X‖²‖G‖ + ‖Q‖) / ‖X‖. Random (A, B) with one input are often weakly
        // controllable (‖X‖ up to 1e5 here), so the bound is relative to that level, with
        // a factor 10 n for the accumulation over n-term inner products.
        let g = &b * r.clone().try_inverse().unwrap() * b.transpose();
        let xn = direct.x.norm();
        let level = f64::EPSILON * (2.0 * a.norm() * xn + xn * xn * g.norm() + q.norm()) / xn;
        let bound = 10.0 * n as f64 * level;
        assert!(res <= bound, "case {case}: residual {res:e} > {bound:e}");
        assert!(direct.diagnostics.relative_residual <= bound);
        assert!(direct
            .diagnostics
            .closed_loop_poles
            .iter()
            .all(|p| p.re < 0.0));
        // Two algorithms, one answer: they differ by the conditioning times ε.
        let diff = (&direct.x - &klein.x).norm() / direct.x.norm();
        eprintln!(
            "case {case}: n = {n}, residual {res:e} (level {level:e}), direct vs Kleinman {diff:e}"
        );
        // ‖ΔX‖/‖X‖ ≲ cond(CARE) × residual; cond stays below 1e6 for these seeds.
        assert!(
            diff <= 1e6 * bound,
            "case {case}: direct vs Kleinman {diff:e}"
        );
        // Kleinman iterates are all stabilising and recorded.
        assert!(!klein.diagnostics.kleinman_iterates.is_empty());
        for it in &klein.diagnostics.kleinman_iterates {
            assert!(it.closed_loop_poles.iter().all(|p| p.re < 0.0));
        }
    }
}

#[test]
fn kleinman_from_user_gain_and_bad_gain() {
    let a = m(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = m(2, 1, &[0.0, 1.0]);
    let q = m(2, 2, &[1.0, 0.0, 0.0, 2.0]);
    let r = m(1, 1, &[1.0]);
    let good = CareOptions {
        initial_gain: Some(m(1, 2, &[1.0, 1.0])),
        ..kleinman()
    };
    let sol = solve_care(&a, &b, &q, &r, &good).unwrap();
    assert!((sol.x - m(2, 2, &[2.0, 1.0, 1.0, 2.0])).norm() < 1e-12);
    let bad = CareOptions {
        initial_gain: Some(m(1, 2, &[-1.0, 1.0])),
        ..kleinman()
    };
    assert!(matches!(
        solve_care(&a, &b, &q, &r, &bad),
        Err(CareError::InitialGainNotStabilising { .. })
    ));
    let wrong_shape = CareOptions {
        initial_gain: Some(m(2, 2, &[1.0, 1.0, 1.0, 1.0])),
        ..kleinman()
    };
    assert!(matches!(
        solve_care(&a, &b, &q, &r, &wrong_shape),
        Err(CareError::DimensionMismatch { .. })
    ));
}

#[test]
fn error_paths() {
    let a = m(2, 2, &[1.0, 0.0, 0.0, -1.0]);
    let q = DMatrix::identity(2, 2);
    let r = m(1, 1, &[1.0]);
    // Unstable mode 1 not reachable from B: not stabilisable.
    let b = m(2, 1, &[0.0, 1.0]);
    assert!(matches!(
        solve_care(&a, &b, &q, &r, &CareOptions::default()),
        Err(CareError::NotStabilisable { .. })
    ));
    let b = m(2, 1, &[1.0, 1.0]);
    // R indefinite, R not symmetric, Q not symmetric.
    assert!(matches!(
        solve_care(&a, &b, &q, &m(1, 1, &[-1.0]), &CareOptions::default()),
        Err(CareError::RNotPositiveDefinite { .. })
    ));
    let b2 = m(2, 2, &[1.0, 0.0, 0.0, 1.0]);
    assert!(matches!(
        solve_care(
            &a,
            &b2,
            &q,
            &m(2, 2, &[1.0, 0.5, 0.0, 1.0]),
            &CareOptions::default()
        ),
        Err(CareError::RNotSymmetric { .. })
    ));
    assert!(matches!(
        solve_care(
            &a,
            &b,
            &m(2, 2, &[1.0, 0.5, 0.0, 1.0]),
            &r,
            &CareOptions::default()
        ),
        Err(CareError::QNotSymmetric { .. })
    ));
    // Dimensions and non-finite entries.
    assert!(matches!(
        solve_care(
            &a,
            &m(3, 1, &[1.0, 1.0, 1.0]),
            &q,
            &r,
            &CareOptions::default()
        ),
        Err(CareError::DimensionMismatch { matrix: "B", .. })
    ));
    assert!(matches!(
        solve_care(
            &a,
            &b,
            &q,
            &m(2, 2, &[1.0, 0.0, 0.0, 1.0]),
            &CareOptions::default()
        ),
        Err(CareError::DimensionMismatch { matrix: "R", .. })
    ));
    let mut bad = a.clone();
    bad[(1, 0)] = f64::INFINITY;
    assert!(matches!(
        solve_care(&bad, &b, &q, &r, &CareOptions::default()),
        Err(CareError::NonFinite {
            matrix: "A",
            row: 1,
            col: 0,
            ..
        })
    ));
    assert!(matches!(
        solve_care(
            &DMatrix::zeros(0, 0),
            &DMatrix::zeros(0, 1),
            &DMatrix::zeros(0, 0),
            &r,
            &CareOptions::default()
        ),
        Err(CareError::Empty { .. })
    ));
    // Undetectable imaginary-axis mode: A = [0 1; −1 0] (oscillator), Q = 0:
    // the Hamiltonian has eigenvalues ±j, no stabilising solution.
    let osc = m(2, 2, &[0.0, 1.0, -1.0, 0.0]);
    assert!(matches!(
        solve_care(
            &osc,
            &m(2, 1, &[0.0, 1.0]),
            &DMatrix::zeros(2, 2),
            &r,
            &CareOptions::default()
        ),
        Err(CareError::ImaginaryAxisEigenvalues { .. })
    ));
}

#[test]
fn indefinite_q_with_stabilising_solution() {
    // Q need not be semidefinite: scalar a = −1, b = 1, r = 1, q = −0.5:
    // x = −1 + sqrt(1 − 0.5) is the stabilising root (closed loop −sqrt(0.5)).
    let sol = solve_care(
        &m(1, 1, &[-1.0]),
        &m(1, 1, &[1.0]),
        &m(1, 1, &[-0.5]),
        &m(1, 1, &[1.0]),
        &CareOptions::default(),
    )
    .unwrap();
    let exact = -1.0 + 0.5f64.sqrt();
    assert!((sol.x[(0, 0)] - exact).abs() <= 1e-15);
    assert!((sol.diagnostics.closed_loop_poles[0].re + 0.5f64.sqrt()).abs() <= 1e-15);
}
