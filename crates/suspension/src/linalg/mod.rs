//! Dense linear-algebra kernels the solvers share: eigenvalues, symmetric parts,
//! positive-semidefiniteness tests, and the Lyapunov solver.

pub mod dense;
pub mod expm;
pub mod lyapunov;

use nalgebra::{Complex, DMatrix};

/// Relative convergence tolerance handed to nalgebra's Francis QR iteration.
const SCHUR_EPS: f64 = f64::EPSILON;
/// Iteration cap of the Francis QR iteration (per matrix; nalgebra counts sweeps).
const SCHUR_MAX_ITERATIONS: usize = 10_000;

/// Real Schur decomposition A = U T Uᵀ (U orthogonal, T quasi upper triangular), or
/// `None` when the QR iteration does not converge or A is not finite.
pub fn real_schur(a: &DMatrix<f64>) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
    if a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    // nalgebra deflates when |h(i+1,i)| ≤ eps·(|h(i,i)| + |h(i+1,i+1)|); on badly scaled
    // matrices that test at eps = ε can stall, so retry with a looser deflation (the
    // discarded subdiagonal then perturbs A by at most 64 ε relative to its entries).
    nalgebra::linalg::Schur::try_new(a.clone(), SCHUR_EPS, SCHUR_MAX_ITERATIONS)
        .or_else(|| {
            nalgebra::linalg::Schur::try_new(a.clone(), 64.0 * SCHUR_EPS, SCHUR_MAX_ITERATIONS)
        })
        .map(|s| s.unpack())
}

/// Eigenvalues of a quasi upper-triangular T (the 1×1 and 2×2 diagonal blocks).
pub fn quasi_triangular_eigenvalues(t: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let n = t.nrows();
    let mut out = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        if i + 1 < n && t[(i + 1, i)] != 0.0 {
            let (a, b, c, d) = (t[(i, i)], t[(i, i + 1)], t[(i + 1, i)], t[(i + 1, i + 1)]);
            let half_trace = 0.5 * (a + d);
            let disc = 0.25 * (a - d) * (a - d) + b * c;
            if disc >= 0.0 {
                let s = disc.sqrt();
                // Avoid cancellation: larger-magnitude root first, the other from the determinant.
                let r1 = if half_trace >= 0.0 {
                    half_trace + s
                } else {
                    half_trace - s
                };
                let det = a * d - b * c;
                let r2 = if r1 != 0.0 { det / r1 } else { half_trace - s };
                out.push(Complex::new(r1, 0.0));
                out.push(Complex::new(r2, 0.0));
            } else {
                let s = (-disc).sqrt();
                out.push(Complex::new(half_trace, s));
                out.push(Complex::new(half_trace, -s));
            }
            i += 2;
        } else {
            out.push(Complex::new(t[(i, i)], 0.0));
            i += 1;
        }
    }
    out
}

/// Eigenvalues of a real square matrix, sorted by real part then imaginary part;
/// `None` if the Schur iteration fails.
///
/// Uses faer's Hessenberg QR (LAPACK-style deflation and exceptional shifts), which
/// converges on the badly scaled closed loops of the CAREX set where nalgebra's
/// Francis iteration can stall.
pub fn eigenvalues(a: &DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    let n = a.nrows();
    if a.ncols() != n || a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    if n == 0 {
        return Some(Vec::new());
    }
    if n <= 8 {
        // Tiny matrices: nalgebra's Francis step has less overhead; faer is the fallback.
        if let Some((_, t)) = real_schur(a) {
            let mut ev = quasi_triangular_eigenvalues(&t);
            if ev.iter().all(|z| z.re.is_finite() && z.im.is_finite()) {
                sort_eigenvalues(&mut ev);
                return Some(ev);
            }
        }
    }
    let af = faer::Mat::<f64>::from_fn(n, n, |i, j| a[(i, j)]);
    let ev = af.eigenvalues().ok()?;
    let mut ev: Vec<Complex<f64>> = ev.iter().map(|z| Complex::new(z.re, z.im)).collect();
    if ev.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
        return None;
    }
    sort_eigenvalues(&mut ev);
    Some(ev)
}

/// Sort by real part, then by imaginary part (deterministic output for reports).
pub fn sort_eigenvalues(ev: &mut [Complex<f64>]) {
    ev.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
}

/// (M + Mᵀ)/2.
pub fn symmetric_part(m: &DMatrix<f64>) -> DMatrix<f64> {
    (m + m.transpose()) * 0.5
}

/// Smallest eigenvalue of the symmetric part of M (symmetric QR).
pub fn min_symmetric_eigenvalue(m: &DMatrix<f64>) -> f64 {
    let s = symmetric_part(m);
    if s.nrows() == 0 {
        return 0.0;
    }
    s.symmetric_eigenvalues()
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
}
