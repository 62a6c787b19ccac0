//! The Stein equation AᵀXA − X + Q = 0 against closed forms, its own residual, and an
//! independent solve of the n² × n² Kronecker system.

use suspension::linalg::stein::{solve_stein, SteinError};
use suspension::DMatrix;

/// X from (Aᵀ ⊗ Aᵀ − I) vec X = −vec Q by LU: a second algorithm (no Schur form).
fn kronecker_solve(a: &DMatrix<f64>, q: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let at = a.transpose();
    let mut m = at.kronecker(&at);
    for i in 0..n * n {
        m[(i, i)] -= 1.0;
    }
    // Column-major vec: vec(AᵀXA) = (Aᵀ ⊗ Aᵀ) vec X.
    let rhs = -DMatrix::from_column_slice(n * n, 1, q.as_slice());
    let v = m.lu().solve(&rhs).unwrap();
    DMatrix::from_column_slice(n, n, v.as_slice())
}

fn residual(a: &DMatrix<f64>, q: &DMatrix<f64>, x: &DMatrix<f64>) -> f64 {
    (a.transpose() * x * a - x + q).norm()
}

#[test]
fn scalar_and_diagonal_closed_forms() {
    // x = q / (1 − a²), and for diagonal A, X_ij = Q_ij / (1 − a_i a_j).
    for a in [0.0, 0.5, -0.9, 0.999, 3.0] {
        let x = solve_stein(
            &DMatrix::from_element(1, 1, a),
            &DMatrix::from_element(1, 1, 2.0),
        )
        .unwrap();
        let exact = 2.0 / (1.0 - a * a);
        // The error is about ε/|1 − a²| relative (the conditioning of the equation).
        assert!(
            (x[(0, 0)] - exact).abs()
                <= 8.0 * f64::EPSILON * exact.abs() / (1.0 - a * a).abs().min(1.0),
            "{a}"
        );
    }
    let d = [0.3, -0.7, 0.95];
    let a = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&d));
    let q = DMatrix::from_row_slice(3, 3, &[2.0, 0.5, -1.0, 0.5, 1.0, 0.2, -1.0, 0.2, 3.0]);
    let x = solve_stein(&a, &q).unwrap();
    for i in 0..3 {
        for j in 0..3 {
            let e = q[(i, j)] / (1.0 - d[i] * d[j]);
            assert!((x[(i, j)] - e).abs() < 1e-14 * e.abs().max(1.0), "{i} {j}");
        }
    }
}

#[test]
fn complex_pairs_and_larger_orders_match_the_kronecker_solve() {
    // A rotation-and-scaling block pair (2 × 2 Schur blocks) and a dense 7 × 7 with both
    // kinds of block; Schur stable and not. The two algorithms share no step.
    let mut cases = vec![DMatrix::from_row_slice(
        4,
        4,
        &[
            0.9, 0.3, 0.1, 0.0, -0.3, 0.9, 0.0, 0.2, 0.0, 0.0, -0.5, 0.8, 0.0, 0.0, -0.8, -0.5,
        ],
    )];
    let mut seed = 12345_u64;
    let mut next = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    for (n, scale) in [(7, 0.4), (9, 0.9)] {
        cases.push(DMatrix::from_fn(n, n, |_, _| scale * next()));
    }
    for a in cases {
        let n = a.nrows();
        let c = DMatrix::from_fn(n, n, |_, _| next());
        let q = &c * c.transpose();
        let x = solve_stein(&a, &q).unwrap();
        let xk = kronecker_solve(&a, &q);
        let sym = (&xk + xk.transpose()) / 2.0;
        // Both are backward stable; their difference is the condition (≤ 1e3 here) times ε.
        assert!((&x - &sym).norm() <= 1e-12 * sym.norm(), "n = {n}");
        assert!(residual(&a, &q, &x) <= 1e-13 * (q.norm() + x.norm() * (1.0 + a.norm().powi(2))));
        assert_eq!(x, x.transpose());
    }
}

#[test]
fn a_reciprocal_pair_is_singular_and_bad_data_are_errors() {
    // λ1 λ2 = 2 · 0.5 = 1: X ↦ AᵀXA − X is singular.
    let a = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 0.0, 0.5]);
    let e = solve_stein(&a, &DMatrix::identity(2, 2)).unwrap_err();
    assert!(matches!(e, SteinError::Singular { .. }), "{e}");
    let e = solve_stein(
        &DMatrix::from_element(1, 1, f64::NAN),
        &DMatrix::identity(1, 1),
    );
    assert_eq!(e.unwrap_err(), SteinError::NonFinite);
    let e = solve_stein(&DMatrix::identity(2, 2), &DMatrix::identity(3, 3));
    assert!(matches!(
        e.unwrap_err(),
        SteinError::DimensionMismatch { .. }
    ));
}
