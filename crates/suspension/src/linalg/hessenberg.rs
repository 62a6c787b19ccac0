//! Frequency responses of a state-space model through its Hessenberg form (A. J. Laub,
//! "Efficient multivariable frequency response computations", IEEE Trans. Automatic
//! Control 26(2), 1981).
//!
//! A real model ẋ = A x + B u, y = C x + D u is brought once to upper Hessenberg form by
//! an orthogonal similarity, A = Q H Qᵀ (Householder reflections), with B̃ = Qᵀ B and
//! C̃ = C Q, so that
//!
//! ```text
//!     G(jω) = C (jωI − A)⁻¹ B + D = C̃ (jωI − H)⁻¹ B̃ + D.
//! ```
//!
//! At each frequency jωI − H is still upper Hessenberg: Gaussian elimination with partial
//! pivoting only ever compares and combines two adjacent rows, so the factorisation costs
//! O(n²) instead of the O(n³) of a dense LU, and each right-hand side another O(n²). The
//! reduction is backward stable (the computed H is similar to A + E with ‖E‖ of the order
//! of n ε ‖A‖), and elimination on a Hessenberg matrix has a growth factor of at most n, so
//! the response is as accurate as a dense LU solve of (jωI − A) X = B: both are exact for
//! a matrix within a few n ε ‖A‖ of jωI − A.

use nalgebra::{Complex, DMatrix};

/// A model (A, B, C, D) in Hessenberg coordinates, with the work space of one frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct HessenbergRealisation {
    n: usize,
    inputs: usize,
    outputs: usize,
    /// H, row-major n × n, zero below the first subdiagonal.
    h: Vec<f64>,
    /// B̃ = Qᵀ B, row-major n × inputs.
    b: Vec<f64>,
    /// C̃ = C Q, row-major outputs × n.
    c: Vec<f64>,
    /// D, row-major outputs × inputs.
    d: Vec<f64>,
    /// jωI − H during the elimination, row-major n × n.
    work: Vec<Complex<f64>>,
    /// The right-hand sides, then the solution X = (jωI − H)⁻¹ B̃, column-major n × inputs.
    rhs: Vec<Complex<f64>>,
    /// The reciprocals of the pivots (n).
    inverse_pivots: Vec<Complex<f64>>,
    /// X row-major with each entry as (re, im): n × 2 inputs.
    interleaved: Vec<f64>,
}

impl HessenbergRealisation {
    /// Reduce A (n × n) and transform B (n × inputs) and C (outputs × n); D is outputs ×
    /// inputs. `None` when the shapes disagree, n = 0, or an entry is not finite.
    pub fn new(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        c: &DMatrix<f64>,
        d: &DMatrix<f64>,
    ) -> Option<Self> {
        let n = a.nrows();
        let (inputs, outputs) = (b.ncols(), c.nrows());
        let shapes = n > 0
            && a.ncols() == n
            && b.nrows() == n
            && c.ncols() == n
            && d.nrows() == outputs
            && d.ncols() == inputs;
        let finite = [a, b, c, d].iter().all(|m| m.iter().all(|v| v.is_finite()));
        if !(shapes && finite) {
            return None;
        }
        let row_major = |m: &DMatrix<f64>| -> Vec<f64> {
            let mut out = Vec::with_capacity(m.len());
            for i in 0..m.nrows() {
                out.extend(m.row(i).iter().copied());
            }
            out
        };
        let mut h = row_major(a);
        let mut bt = row_major(b);
        let mut ct = row_major(c);
        // Each reflection P = I − v vᵀ acts on H from both sides (in `reduce_in_place`),
        // and here on B̃ ← P B̃ and C̃ ← C̃ P, so H = Qᵀ A Q with Q = P_0 P_1 ⋯, B̃ = Qᵀ B,
        // C̃ = C Q.
        reduce_in_place(&mut h, n, |k, v| {
            for j in 0..inputs {
                let s: f64 = (k + 1..n).map(|i| v[i] * bt[i * inputs + j]).sum();
                for i in k + 1..n {
                    bt[i * inputs + j] -= s * v[i];
                }
            }
            for row in ct.chunks_exact_mut(n) {
                let s: f64 = (k + 1..n).map(|j| row[j] * v[j]).sum();
                for j in k + 1..n {
                    row[j] -= s * v[j];
                }
            }
        });
        Some(Self {
            n,
            inputs,
            outputs,
            h,
            b: bt,
            c: ct,
            d: row_major(d),
            work: vec![Complex::new(0.0, 0.0); n * n],
            rhs: vec![Complex::new(0.0, 0.0); n * inputs],
            inverse_pivots: vec![Complex::new(0.0, 0.0); n],
            interleaved: vec![0.0; 2 * n * inputs],
        })
    }

    /// The number of states n.
    pub fn states(&self) -> usize {
        self.n
    }

    /// The number of inputs (columns of B).
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// The number of outputs (rows of C).
    pub fn outputs(&self) -> usize {
        self.outputs
    }

    /// H, the upper Hessenberg matrix Qᵀ A Q.
    pub fn hessenberg(&self) -> DMatrix<f64> {
        DMatrix::from_row_slice(self.n, self.n, &self.h)
    }

    /// G(jω) = C (jωI − A)⁻¹ B + D at `omega_rad_per_s`, into `out` (row-major outputs ×
    /// inputs). `false` when jωI − A is singular to working precision (a zero pivot) or a
    /// value is not finite; `out` is then unspecified.
    pub fn evaluate(&mut self, omega_rad_per_s: f64, out: &mut [Complex<f64>]) -> bool {
        let (n, q) = (self.n, self.inputs);
        if out.len() != self.outputs * q {
            return false;
        }
        if q == 0 {
            return true;
        }
        let (w, x) = (&mut self.work, &mut self.rhs);
        for (i, (wrow, hrow)) in w
            .chunks_exact_mut(n)
            .zip(self.h.chunks_exact(n))
            .enumerate()
        {
            // Row i of a Hessenberg matrix starts at column i − 1.
            let start = i.saturating_sub(1);
            for (wv, &hv) in wrow[start..].iter_mut().zip(&hrow[start..]) {
                *wv = Complex::new(-hv, 0.0);
            }
            wrow[i].im += omega_rad_per_s;
        }
        // The right-hand sides column by column (x[j n + i]: row i of column j).
        for (j, col) in x.chunks_exact_mut(n).enumerate() {
            for (i, xv) in col.iter_mut().enumerate() {
                *xv = Complex::new(self.b[i * q + j], 0.0);
            }
        }
        // Elimination of the subdiagonal, pivoting between the two rows it involves.
        for k in 0..n.saturating_sub(1) {
            let (upper, lower) = w[k * n..(k + 2) * n].split_at_mut(n);
            let swap = lower[k].norm_sqr() > upper[k].norm_sqr();
            if swap {
                upper[k..].swap_with_slice(&mut lower[k..]);
            }
            let pivot = upper[k];
            if pivot.norm_sqr() == 0.0 {
                return false;
            }
            let l = lower[k] / pivot;
            for (lv, &uv) in lower[k + 1..].iter_mut().zip(&upper[k + 1..]) {
                *lv -= l * uv;
            }
            for col in x.chunks_exact_mut(n) {
                if swap {
                    col.swap(k, k + 1);
                }
                let t = col[k];
                col[k + 1] -= l * t;
            }
        }
        // Back substitution on the upper triangle, column by column.
        let inv = &mut self.inverse_pivots;
        for (i, v) in inv.iter_mut().enumerate() {
            let pivot = w[i * n + i];
            if pivot.norm_sqr() == 0.0 {
                return false;
            }
            *v = Complex::new(1.0, 0.0) / pivot;
        }
        for col in x.chunks_exact_mut(n) {
            for i in (0..n).rev() {
                let row = &w[i * n + i + 1..(i + 1) * n];
                let mut s = col[i];
                for (&u, &xt) in row.iter().zip(&col[i + 1..]) {
                    s -= u * xt;
                }
                col[i] = s * inv[i];
            }
        }
        // Y = C̃ X + D as a real product on the interleaved parts of X (row i of X as
        // re, im of each column), with a fixed width for the usual input counts.
        let xr = &mut self.interleaved;
        for (j, col) in x.chunks_exact(n).enumerate() {
            for (i, xv) in col.iter().enumerate() {
                xr[i * 2 * q + 2 * j] = xv.re;
                xr[i * 2 * q + 2 * j + 1] = xv.im;
            }
        }
        match q {
            1 => output_product::<2>(&self.c, &self.d, xr, n, out),
            2 => output_product::<4>(&self.c, &self.d, xr, n, out),
            4 => output_product::<8>(&self.c, &self.d, xr, n, out),
            _ => {
                for ((orow, crow), drow) in out
                    .chunks_exact_mut(q)
                    .zip(self.c.chunks_exact(n))
                    .zip(self.d.chunks_exact(q))
                {
                    for (o, &dv) in orow.iter_mut().zip(drow) {
                        *o = Complex::new(dv, 0.0);
                    }
                    for (&ci, xrow) in crow.iter().zip(xr.chunks_exact(2 * q)) {
                        for (o, pair) in orow.iter_mut().zip(xrow.chunks_exact(2)) {
                            o.re += ci * pair[0];
                            o.im += ci * pair[1];
                        }
                    }
                }
            }
        }
        out.iter().all(|z| z.re.is_finite() && z.im.is_finite())
    }
}

/// `out = C X + D` for W = 2 × inputs: `xr` holds X's rows as (re, im) pairs, `c` is
/// row-major outputs × n and `d` outputs × inputs; a fixed width lets the compiler keep a
/// row of the result in registers.
fn output_product<const W: usize>(
    c: &[f64],
    d: &[f64],
    xr: &[f64],
    n: usize,
    out: &mut [Complex<f64>],
) {
    let q = W / 2;
    for ((orow, crow), drow) in out
        .chunks_exact_mut(q)
        .zip(c.chunks_exact(n))
        .zip(d.chunks_exact(q))
    {
        let mut acc = [0.0; W];
        for (j, &dv) in drow.iter().enumerate() {
            acc[2 * j] = dv;
        }
        for (&ci, xrow) in crow.iter().zip(xr.chunks_exact(W)) {
            for (a, &xv) in acc.iter_mut().zip(xrow) {
                *a += ci * xv;
            }
        }
        for (j, o) in orow.iter_mut().enumerate() {
            *o = Complex::new(acc[2 * j], acc[2 * j + 1]);
        }
    }
}

/// In place: the row-major n × n `h` becomes H = Pᵀ A P, upper Hessenberg, by n − 2
/// Householder reflections (Golub & Van Loan 2013, Algorithm 7.4.2). Reflection k is
/// P_k = I − v vᵀ with ‖v‖² = 2 and v zero outside rows k+1 … n−1; it maps column k below
/// the diagonal onto a multiple of e_{k+1}, which is stored exactly (the entries below it
/// are set to 0). `reflect(k, v)` is called after each one, so a caller can apply it to
/// other matrices (B̃ ← P B̃, C̃ ← C̃ P). The column is scaled by its 1-norm before the
/// norm is taken, so no square overflows or underflows. Backward stable: H is exactly
/// similar to A + E with ‖E‖ a small multiple of n ε ‖A‖.
pub(crate) fn reduce_in_place(h: &mut [f64], n: usize, mut reflect: impl FnMut(usize, &[f64])) {
    debug_assert_eq!(h.len(), n * n);
    let mut v = vec![0.0; n];
    for k in 0..n.saturating_sub(2) {
        let scale: f64 = (k + 1..n).map(|i| h[i * n + k].abs()).sum();
        if scale == 0.0 {
            continue;
        }
        let mut sigma = 0.0;
        for i in k + 1..n {
            v[i] = h[i * n + k] / scale;
            sigma += v[i] * v[i];
        }
        let alpha = sigma.sqrt().copysign(v[k + 1]);
        v[k + 1] += alpha;
        // vᵀv = 2 α (α + x₁) = 2 α v[k+1] in scaled units: v/sqrt(α v[k+1]) has ‖v‖² = 2.
        let half_norm = alpha * v[k + 1];
        if !(half_norm > 0.0) {
            continue;
        }
        let r = half_norm.sqrt().recip();
        for vi in &mut v[k + 1..n] {
            *vi *= r;
        }
        // From the left, on rows k+1.. (columns k..; the columns before k are already
        // zero there): h ← h − v (vᵀ h).
        for j in k..n {
            let dot: f64 = (k + 1..n).map(|i| v[i] * h[i * n + j]).sum();
            for i in k + 1..n {
                h[i * n + j] -= dot * v[i];
            }
        }
        // From the right, on columns k+1.. (every row): h ← h − (h v) vᵀ.
        for row in h.chunks_exact_mut(n) {
            let dot: f64 = (k + 1..n).map(|j| row[j] * v[j]).sum();
            for j in k + 1..n {
                row[j] -= dot * v[j];
            }
        }
        // P x = −α e₁ (scaled): store it exactly, and the zeros below it.
        h[(k + 1) * n + k] = -alpha * scale;
        for i in k + 2..n {
            h[i * n + k] = 0.0;
        }
        reflect(k, &v);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A = Q H Qᵀ is checked through G: on a random-looking dense model the Hessenberg
    /// route and a dense LU solve agree, and H is Hessenberg.
    #[test]
    fn hessenberg_route_equals_the_dense_solve() {
        let n = 7;
        let a = DMatrix::from_fn(n, n, |i, j| {
            ((i * 7 + j * 3) as f64).sin() - if i == j { 3.0 } else { 0.0 }
        });
        let b = DMatrix::from_fn(n, 2, |i, j| ((i + 5 * j) as f64).cos());
        let c = DMatrix::from_fn(3, n, |i, j| ((2 * i + j) as f64 * 0.7).sin());
        let d = DMatrix::from_fn(3, 2, |i, j| (i as f64) - (j as f64));
        let mut r = HessenbergRealisation::new(&a, &b, &c, &d).unwrap();
        let h = r.hessenberg();
        for i in 0..n {
            for j in 0..i.saturating_sub(1) {
                assert_eq!(h[(i, j)], 0.0);
            }
        }
        let mut out = vec![Complex::new(0.0, 0.0); 6];
        for omega in [0.0, 0.3, 2.0, 40.0] {
            assert!(r.evaluate(omega, &mut out));
            let mut m = a.map(|v| Complex::new(-v, 0.0));
            for k in 0..n {
                m[(k, k)] += Complex::new(0.0, omega);
            }
            let x = m.lu().solve(&b.map(|v| Complex::new(v, 0.0))).unwrap();
            let g = c.map(|v| Complex::new(v, 0.0)) * x + d.map(|v| Complex::new(v, 0.0));
            for k in 0..3 {
                for j in 0..2 {
                    // A well-conditioned 7-state model: both routes within ~1e3 ε.
                    assert!(
                        (g[(k, j)] - out[k * 2 + j]).norm() <= 1e-12 * (1.0 + g[(k, j)].norm()),
                        "ω = {omega}: {} vs {}",
                        g[(k, j)],
                        out[k * 2 + j]
                    );
                }
            }
        }
        // A singular jωI − A (an eigenvalue at 0) is reported, not divided by.
        let z = DMatrix::zeros(2, 2);
        let mut s = HessenbergRealisation::new(
            &z,
            &DMatrix::identity(2, 1),
            &DMatrix::identity(1, 2),
            &DMatrix::zeros(1, 1),
        )
        .unwrap();
        assert!(!s.evaluate(0.0, &mut [Complex::new(0.0, 0.0)]));
        assert!(HessenbergRealisation::new(&z, &DMatrix::zeros(3, 1), &z, &z).is_none());
    }
}
