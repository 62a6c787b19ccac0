//! Helpers shared by the `lqr_*` integration tests: tolerance assertions against printed
//! digits and an independent route to the performance index (RK4 quadrature of the cost
//! along the closed-loop free response).

use suspension::DMatrix;

/// Assert that `value` rounds to `printed` at `decimals` decimal places: |value − printed|
/// ≤ ½·10^−decimals (the rounding interval of the printed number), widened by 1e−12
/// relative for the binary representation of `printed`.
pub fn assert_printed(what: &str, value: f64, printed: f64, decimals: i32) {
    let half_unit = 0.5 * 10f64.powi(-decimals);
    let slack = 1e-12 * printed.abs();
    assert!(
        (value - printed).abs() <= half_unit + slack,
        "{what}: computed {value} does not round to the printed {printed} \
         ({decimals} decimals, |diff| = {:e})",
        (value - printed).abs()
    );
}

/// Assert |value − expected| ≤ tolerance · max(|expected|, tiny).
pub fn assert_relative(what: &str, value: f64, expected: f64, tolerance: f64) {
    let scale = expected.abs().max(f64::MIN_POSITIVE);
    let rel = (value - expected).abs() / scale;
    assert!(
        rel <= tolerance,
        "{what}: {value} vs {expected}: relative difference {rel:e} > {tolerance:e}"
    );
}

/// ∫0^T ( xᵀ Q x + r (K x)² ) dt along x' = (A + b K) x from x(0), by the classical RK4
/// method with step `step_s`, integrating the cost as an extra state. The integrand of the
/// cost is smooth, so the quadrature error is that of RK4, O((h |λ|max)⁴) relative.
/// `system` is (A, b, Q, r).
pub fn cost_by_rk4(
    system: (&DMatrix<f64>, &DMatrix<f64>, &DMatrix<f64>, f64),
    k: &[f64],
    x0: &[f64],
    horizon_s: f64,
    step_s: f64,
) -> f64 {
    let (a, b, q, r) = system;
    let n = a.nrows();
    let kr = DMatrix::from_row_slice(1, n, k);
    let acl = a + b * &kr;
    let w = q + kr.transpose() * &kr * r;
    // z = [x; J]; z' = [Acl x; xᵀ W x].
    let deriv = |z: &[f64]| -> Vec<f64> {
        let mut out = vec![0.0; n + 1];
        for i in 0..n {
            out[i] = (0..n).map(|j| acl[(i, j)] * z[j]).sum();
        }
        let mut cost = 0.0;
        for i in 0..n {
            for j in 0..n {
                cost += z[i] * w[(i, j)] * z[j];
            }
        }
        out[n] = cost;
        out
    };
    let mut z: Vec<f64> = x0.iter().copied().chain(std::iter::once(0.0)).collect();
    let steps = (horizon_s / step_s).ceil() as usize;
    let h = horizon_s / steps as f64;
    let axpy = |z: &[f64], d: &[f64], c: f64| -> Vec<f64> {
        z.iter().zip(d).map(|(a, b)| a + c * b).collect()
    };
    for _ in 0..steps {
        let k1 = deriv(&z);
        let k2 = deriv(&axpy(&z, &k1, h / 2.0));
        let k3 = deriv(&axpy(&z, &k2, h / 2.0));
        let k4 = deriv(&axpy(&z, &k3, h));
        for i in 0..=n {
            z[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    z[n]
}

/// Relative Riccati residual ‖P A + Aᵀ P − P b r⁻¹ bᵀ P + Q‖_F divided by the size of its
/// largest term, computed here independently of the solver.
pub fn riccati_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: f64,
    p: &DMatrix<f64>,
) -> f64 {
    let pa = p * a;
    let quad = p * b * b.transpose() * p / r;
    let res = &pa + pa.transpose() - &quad + q;
    let scale = pa.norm().max(quad.norm()).max(q.norm());
    res.norm() / scale
}

/// [`cost_by_rk4`] for a law on the standard LQR problem of `lqr` (its A, b, Q, r and
/// x̂(0)), with the law's equivalent gain `k`.
pub fn standard_cost_by_rk4(
    lqr: &suspension::lqr::standard::StandardLqr,
    k: &[f64],
    horizon_s: f64,
    step_s: f64,
) -> f64 {
    cost_by_rk4(
        (
            &lqr.state_matrix,
            &lqr.input_matrix,
            &lqr.state_weight,
            lqr.control_weight,
        ),
        k,
        &lqr.initial_state,
        horizon_s,
        step_s,
    )
}
