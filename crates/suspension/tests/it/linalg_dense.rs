//! Dense kernels: the small in-place inverse and faer's blocked LU must
//! agree with the definition of the inverse, and both least-squares routes with the
//! normal equations.

use crate::support::Rng;
use suspension::linalg::dense::{inverse_and_log_abs_det, least_squares};
use suspension::DMatrix;

#[test]
fn small_and_blocked_inverses_agree_with_the_definition() {
    // The in-place Gauss–Jordan kernel (n ≤ 47, e.g. 28 for the full car) and faer (≥ 48)
    // must all give Z Z⁻¹ = I to a backward-error level and the same log|det|.
    let mut rng = Rng::new(99);
    for n in [1usize, 2, 5, 8, 16, 17, 28, 30, 47, 48, 64] {
        let z = rng.matrix(n, n) + DMatrix::identity(n, n) * 0.5;
        let (inv, log_det) = inverse_and_log_abs_det(&z).unwrap();
        let err = (&z * &inv - DMatrix::identity(n, n)).norm();
        let bound = 100.0 * n as f64 * f64::EPSILON * z.norm() * inv.norm();
        assert!(err <= bound, "n = {n}: ‖Z Z⁻¹ − I‖ = {err:e} > {bound:e}");
        let det = z.clone().lu().determinant();
        assert!(
            (log_det - det.abs().ln()).abs() <= 1e-10 * log_det.abs().max(1.0),
            "n = {n}"
        );
    }
    assert!(inverse_and_log_abs_det(&DMatrix::zeros(3, 3)).is_none());
}

#[test]
fn least_squares_matches_normal_equations() {
    // For a well-conditioned full-rank M, the LS solution satisfies Mᵀ (M X − R) = 0.
    let mut rng = Rng::new(5);
    for (rows, cols) in [(4usize, 2usize), (8, 4), (30, 15), (60, 30), (96, 48)] {
        let m = rng.matrix(rows, cols);
        let r = rng.matrix(rows, 3);
        let x = least_squares(&m, &r).unwrap();
        let normal = m.transpose() * (&m * &x - &r);
        // Backward-stable QR: ‖Mᵀ(MX − R)‖ ≈ ε cond(M) ‖M‖² ‖X‖; cond(M) < 100 here.
        let bound = 1e-12 * m.norm() * m.norm() * x.norm().max(1.0);
        assert!(normal.norm() <= bound, "{rows}×{cols}: {:e}", normal.norm());
    }
    assert!(least_squares(&DMatrix::zeros(6, 3), &DMatrix::zeros(6, 1)).is_none());
}
