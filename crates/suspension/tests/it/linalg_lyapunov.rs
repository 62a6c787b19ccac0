//! Lyapunov solver: closed forms, the residual of the defining equation, and errors.

use crate::support::Rng;
use suspension::linalg::lyapunov::{solve_lyapunov, LyapunovError};
use suspension::DMatrix;

#[test]
fn scalar_closed_form() {
    // a x + x a + q = 0 → x = −q / (2a).
    let x = solve_lyapunov(
        &DMatrix::from_element(1, 1, -3.0),
        &DMatrix::from_element(1, 1, 2.0),
    )
    .unwrap();
    assert!((x[(0, 0)] - 1.0 / 3.0).abs() <= 4.0 * f64::EPSILON);
}

#[test]
fn diagonal_closed_form() {
    // A = diag(a_i): x_ij = −q_ij / (a_i + a_j).
    let a = DMatrix::from_diagonal(&suspension::DVector::from_vec(vec![-1.0, -2.0, -0.5]));
    let q = DMatrix::from_row_slice(3, 3, &[1.0, 0.5, 0.2, 0.5, 2.0, 0.1, 0.2, 0.1, 3.0]);
    let x = solve_lyapunov(&a, &q).unwrap();
    for i in 0..3 {
        for j in 0..3 {
            let exact = -q[(i, j)] / (a[(i, i)] + a[(j, j)]);
            // A is diagonal: the Schur form is exact, errors are a few ulps.
            assert!((x[(i, j)] - exact).abs() <= 1e-14 * exact.abs().max(1.0));
        }
    }
}

#[test]
fn complex_eigenvalues_residual() {
    // Damped oscillators give 2×2 Schur blocks; check the defining equation.
    let mut rng = Rng::new(7);
    for n in [2usize, 3, 5, 8, 13, 30] {
        let mut a = rng.matrix(n, n);
        // Shift to make A stable with complex eigenvalues kept.
        for i in 0..n {
            a[(i, i)] -= n as f64;
        }
        let c = rng.matrix(n, n);
        let q = &c * c.transpose();
        let x = solve_lyapunov(&a, &q).unwrap();
        let res = (a.transpose() * &x + &x * &a + &q).norm();
        // Backward-stable method: residual ≈ n ε ‖A‖ ‖X‖.
        let bound = 10.0 * n as f64 * f64::EPSILON * a.norm() * x.norm();
        assert!(res <= bound, "n = {n}: residual {res:e} > {bound:e}");
        // Stable A and Q ⪰ 0 give X ⪰ 0.
        assert!(x
            .symmetric_eigenvalues()
            .iter()
            .all(|&v| v > -1e-12 * x.norm()));
    }
}

#[test]
fn singular_operator_is_reported() {
    // Eigenvalues ±1 sum to zero: Aᵀ X + X A is singular.
    let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
    let q = DMatrix::identity(2, 2);
    assert!(matches!(
        solve_lyapunov(&a, &q),
        Err(LyapunovError::Singular { .. })
    ));
}

#[test]
fn shape_and_finiteness_errors() {
    let a = DMatrix::<f64>::zeros(2, 3);
    assert!(matches!(
        solve_lyapunov(&a, &DMatrix::zeros(2, 2)),
        Err(LyapunovError::DimensionMismatch { .. })
    ));
    let mut a = -DMatrix::<f64>::identity(2, 2);
    a[(0, 1)] = f64::NAN;
    assert_eq!(
        solve_lyapunov(&a, &DMatrix::identity(2, 2)),
        Err(LyapunovError::NonFinite)
    );
}

#[test]
fn badly_scaled_stable_matrix_is_not_declared_singular() {
    // A closed loop with a large gain: rows of size 1 and 1e10. Its eigenvalues
    // (−5e4 ± 8.7e4 j) are far from summing to zero; the operator is regular. Both the
    // Kronecker route (n ≤ 6) and Bartels–Stewart (embedded in a larger block-diagonal
    // A) must solve it, to a residual at the rounding level of its terms.
    let small = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1e10, -1e5]);
    let q = DMatrix::identity(2, 2);
    let x = solve_lyapunov(&small, &q).unwrap();
    let res = (small.transpose() * &x + &x * &small + &q).norm();
    let level = 2.0 * small.norm() * x.norm() + q.norm();
    assert!(
        res <= 1e-12 * level,
        "Kronecker: {res:e} vs level {level:e}"
    );

    let n = 8;
    let mut big = -DMatrix::<f64>::identity(n, n);
    big.view_mut((0, 0), (2, 2)).copy_from(&small);
    let q = DMatrix::identity(n, n);
    let x = solve_lyapunov(&big, &q).unwrap();
    let res = (big.transpose() * &x + &x * &big + &q).norm();
    let level = 2.0 * big.norm() * x.norm() + q.norm();
    assert!(
        res <= 1e-12 * level,
        "Bartels–Stewart: {res:e} vs level {level:e}"
    );
}

/// The Sylvester solver against the defining equation and against a second algorithm,
/// the dense Kronecker system (I ⊗ A + Bᵀ ⊗ I) vec X = −vec C solved by LU.
#[test]
fn sylvester_residual_and_kronecker_solve() {
    use suspension::linalg::lyapunov::solve_sylvester;
    let mut rng = Rng::new(11);
    for (m, n) in [(1usize, 1usize), (2, 3), (8, 4), (8, 12), (5, 9), (13, 6)] {
        // Shifted random matrices: complex eigenvalue pairs (2×2 Schur blocks) kept, every
        // λ(A) + λ(B) well away from zero.
        let mut a = rng.matrix(m, m);
        let mut b = rng.matrix(n, n);
        for i in 0..m {
            a[(i, i)] -= m as f64 + 1.0;
        }
        for i in 0..n {
            b[(i, i)] -= n as f64 + 1.0;
        }
        let c = rng.matrix(m, n);
        let x = solve_sylvester(&a, &b, &c).unwrap();
        let res = (&a * &x + &x * &b + &c).norm();
        // Backward stable: residual ≈ (m + n) ε (‖A‖ + ‖B‖) ‖X‖.
        let bound = 10.0 * (m + n) as f64 * f64::EPSILON * (a.norm() + b.norm()) * x.norm();
        assert!(res <= bound, "{m}×{n}: residual {res:e} > {bound:e}");
        let mut k = DMatrix::<f64>::zeros(m * n, m * n);
        for j in 0..n {
            for i in 0..m {
                let row = j * m + i;
                for l in 0..m {
                    k[(row, j * m + l)] += a[(i, l)];
                }
                for l in 0..n {
                    k[(row, l * m + i)] += b[(l, j)];
                }
            }
        }
        let rhs = suspension::DVector::from_iterator(m * n, c.iter().map(|v| -v));
        let vec_x = k.lu().solve(&rhs).unwrap();
        let kron = DMatrix::from_column_slice(m, n, vec_x.as_slice());
        // Both routes are backward stable on a well-conditioned operator (separation ≥ 2):
        // agreement to a few hundred ε relative.
        let diff = (&x - &kron).norm();
        assert!(
            diff <= 1e-12 * x.norm(),
            "{m}×{n}: routes differ by {diff:e}"
        );
    }
}

#[test]
fn sylvester_errors() {
    use suspension::linalg::lyapunov::solve_sylvester;
    // λ(A) + λ(B) = 1 − 1 = 0: singular.
    let a = DMatrix::from_element(1, 1, 1.0);
    let b = DMatrix::from_element(1, 1, -1.0);
    assert!(matches!(
        solve_sylvester(&a, &b, &DMatrix::from_element(1, 1, 1.0)),
        Err(LyapunovError::Singular { .. })
    ));
    assert!(matches!(
        solve_sylvester(&a, &b, &DMatrix::zeros(2, 1)),
        Err(LyapunovError::DimensionMismatch { .. })
    ));
    let mut c = DMatrix::from_element(1, 1, 1.0);
    c[(0, 0)] = f64::INFINITY;
    assert_eq!(
        solve_sylvester(&-&a, &-&b, &c),
        Err(LyapunovError::NonFinite)
    );
}
