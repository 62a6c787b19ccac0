//! LU inverse and least squares that switch to faer's blocked, SIMD kernels for large matrices
//! (the inverse: an in-place Gauss–Jordan kernel below that size).
//!
//! nalgebra's LU is unblocked: fine below a few dozen rows, an order of magnitude
//! slower than a blocked code at n = 400 (the Hamiltonian of a 200-state CARE).

use faer::linalg::solvers::{DenseSolveCore, SolveLstsq};
use nalgebra::DMatrix;

/// Size from which faer is used (measured crossover on x86-64 with AVX2: about 48).
const BLOCKED_FROM: usize = 48;

/// Size up to which the in-place Gauss–Jordan kernel below is used: it avoids the
/// allocations and generic dispatch that dominate nalgebra's LU at these sizes (n = 28,
/// the Hamiltonian of the full car's 14-state CARE: 5.5 µs against nalgebra's 20 µs and
/// faer's 15 µs), and its column updates vectorise.
const SMALL_UP_TO: usize = BLOCKED_FROM - 1;

/// Gauss–Jordan inversion with partial pivoting, in place on a copy (column-major).
/// Same numerics as LU with partial pivoting followed by triangular inversion
/// (Higham 2002, §14.4): the row interchanges are undone on the columns at the end.
fn small_gauss_jordan_inverse(z: &DMatrix<f64>) -> Option<(DMatrix<f64>, f64)> {
    let n = z.nrows();
    let mut m = z.clone();
    let mut perm = [0usize; SMALL_UP_TO];
    // |det| as mantissa × 2^exponent, so that no logarithm is taken per pivot and
    // nothing overflows.
    let mut det_mantissa = 1.0_f64;
    let mut det_exponent = 0_i32;
    {
        // Column-major storage: entry (i, j) at i + j n.
        let a = m.as_mut_slice();
        for k in 0..n {
            let mut p = k;
            let mut best = a[k + k * n].abs();
            for i in k + 1..n {
                let v = a[i + k * n].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if !(best > 0.0 && best.is_finite()) {
                return None;
            }
            det_mantissa *= best;
            if !(1e-100..=1e100).contains(&det_mantissa) {
                let e = det_mantissa.log2().floor() as i32;
                det_mantissa /= 2f64.powi(e);
                det_exponent += e;
            }
            perm[k] = p;
            if p != k {
                for j in 0..n {
                    a.swap(k + j * n, p + j * n);
                }
            }
            let pivot_inv = 1.0 / a[k + k * n];
            a[k + k * n] = 1.0;
            for j in 0..n {
                a[k + j * n] *= pivot_inv;
            }
            // Column k holds the multipliers; eliminate column by column.
            // Multiplier of row k itself is zero, so the update leaves it alone.
            let mut multipliers = [0.0_f64; SMALL_UP_TO];
            let multipliers = &mut multipliers[..n];
            for (i, f) in multipliers.iter_mut().enumerate() {
                if i != k {
                    *f = a[i + k * n];
                    a[i + k * n] = 0.0;
                }
            }
            for j in 0..n {
                let akj = a[k + j * n];
                if akj != 0.0 {
                    let col = &mut a[j * n..(j + 1) * n];
                    for (e, f) in col.iter_mut().zip(multipliers.iter()) {
                        *e -= f * akj;
                    }
                }
            }
        }
    }
    for k in (0..n).rev() {
        if perm[k] != k {
            m.swap_columns(k, perm[k]);
        }
    }
    let log_det = det_mantissa.ln() + det_exponent as f64 * std::f64::consts::LN_2;
    Some((m, log_det))
}

/// Σ ln |p| over the pivots, or `None` if one is zero or not finite.
fn log_abs_product(pivots: impl Iterator<Item = f64>) -> Option<f64> {
    let mut sum = 0.0;
    for p in pivots {
        let p = p.abs();
        if !(p > 0.0 && p.is_finite()) {
            return None;
        }
        sum += p.ln();
    }
    Some(sum)
}

/// Inverse of a square matrix and log |det| (natural log), by LU with partial pivoting;
/// `None` when a pivot is zero or non-finite.
pub fn inverse_and_log_abs_det(z: &DMatrix<f64>) -> Option<(DMatrix<f64>, f64)> {
    let n = z.nrows();
    if n >= BLOCKED_FROM {
        let zf = faer::Mat::<f64>::from_fn(n, n, |i, j| z[(i, j)]);
        let lu = zf.partial_piv_lu();
        let u = lu.U();
        let log_det = log_abs_product((0..n).map(|i| u[(i, i)]))?;
        let inv = lu.inverse();
        Some((DMatrix::from_fn(n, n, |i, j| inv[(i, j)]), log_det))
    } else {
        small_gauss_jordan_inverse(z)
    }
}

/// Least-squares solution of the full-column-rank, overdetermined M X = R (Householder
/// QR); `None` when R of the QR factorisation has a zero or non-finite diagonal entry.
pub fn least_squares(m: &DMatrix<f64>, rhs: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let (rows, cols) = m.shape();
    if rows >= BLOCKED_FROM {
        let mf = faer::Mat::<f64>::from_fn(rows, cols, |i, j| m[(i, j)]);
        let rf = faer::Mat::<f64>::from_fn(rows, rhs.ncols(), |i, j| rhs[(i, j)]);
        let qr = mf.qr();
        let r = qr.R();
        if (0..cols).any(|i| !(r[(i, i)] != 0.0 && r[(i, i)].is_finite())) {
            return None;
        }
        let x = qr.solve_lstsq(&rf);
        Some(DMatrix::from_fn(cols, rhs.ncols(), |i, j| x[(i, j)]))
    } else {
        let qr = m.clone().qr();
        let mut b = rhs.clone();
        qr.q_tr_mul(&mut b);
        let top = b.rows(0, cols).into_owned();
        qr.r().solve_upper_triangular(&top)
    }
}
