//! Scaling of the CARE before the direct method.
//!
//! Two exact (power-of-two) transformations, so that no rounding is introduced:
//!
//! * symplectic balancing (Benner 2000, "Symplectic balancing of Hamiltonian matrices",
//!   SIAM J. Sci. Comput. 22(5)): a diagonal similarity diag(D, D⁻¹) of the Hamiltonian
//!   H = [A, −G; −Q, −Aᵀ] keeps it Hamiltonian; in CARE terms A → D⁻¹AD, G → D⁻¹GD⁻¹,
//!   Q → DQD and X → DXD. D is chosen like LAPACK's xGEBAL (Parlett & Reinsch 1969) so
//!   that row and column norms of H pair up;
//! * norm scaling (as in SLICOT SB02MD, Petkov, Christov & Konstantinov 1991): X = σ X̃
//!   turns G into σG and Q into Q/σ; σ ≈ sqrt(‖Q‖/‖G‖) equalises the two.
//!
//! When the whole problem was first brought to unit scale by
//! [`super::prescale::ProblemScaling`] (an extreme scaling of A, B, Q or R), the level
//! of X is already chosen there: the balancing is then *centred* (D is divided by the
//! power of two nearest the geometric mean of its entries, and the diagonals of Q and G,
//! which D scales quadratically, take no part in choosing it), and σ is 1. Otherwise the
//! two steps are as above, unchanged.

use nalgebra::{DMatrix, DVector};

/// The state scaling D (diagonal, powers of two) and the solution scale σ (power of two).
#[derive(Debug, Clone)]
pub(crate) struct Scaling {
    pub(crate) d: DVector<f64>,
    pub(crate) sigma: f64,
}

fn nearest_power_of_two(v: f64) -> f64 {
    if !(v.is_finite() && v > 0.0) {
        return 1.0;
    }
    2f64.powi(v.log2().round() as i32)
}

impl Scaling {
    /// No scaling.
    pub(crate) fn identity(n: usize) -> Self {
        Self {
            d: DVector::from_element(n, 1.0),
            sigma: 1.0,
        }
    }

    /// Balance the Hamiltonian of (A, G, Q) and equalise ‖G‖ and ‖Q‖; with `centred`,
    /// only redistribute the scale between the states (see the module doc).
    pub(crate) fn compute(
        a: &DMatrix<f64>,
        g: &DMatrix<f64>,
        q: &DMatrix<f64>,
        centred: bool,
    ) -> Self {
        let n = a.nrows();
        let mut d = DVector::from_element(n, 1.0);
        // Work on absolute values, updated in place as factors are applied.
        let mut aa = a.map(f64::abs);
        let mut ga = g.map(f64::abs);
        let mut qa = q.map(f64::abs);
        for _sweep in 0..64 {
            let mut changed = false;
            for i in 0..n {
                // Entries that grow with the factor f: column i of A, row/column i of Q.
                // Entries that shrink: row i of A, row/column i of G. (Diagonal of A is
                // invariant.)
                let mut grow = 0.0;
                let mut shrink = 0.0;
                for k in 0..n {
                    if k != i {
                        grow += aa[(k, i)];
                        shrink += aa[(i, k)];
                    }
                    if !(centred && k == i) {
                        grow += qa[(k, i)];
                        shrink += ga[(k, i)];
                    }
                }
                if grow == 0.0 || shrink == 0.0 {
                    continue;
                }
                let f = nearest_power_of_two((shrink / grow).sqrt());
                if f == 1.0 {
                    continue;
                }
                // Apply only if it reduces the combined norm noticeably (as xGEBAL).
                if grow * f + shrink / f >= 0.95 * (grow + shrink) {
                    continue;
                }
                changed = true;
                d[i] *= f;
                for k in 0..n {
                    aa[(k, i)] *= f;
                    aa[(i, k)] /= f;
                    qa[(k, i)] *= f;
                    qa[(i, k)] *= f;
                    ga[(k, i)] /= f;
                    ga[(i, k)] /= f;
                }
            }
            if !changed {
                break;
            }
        }
        if centred {
            // Keep the level of X chosen by the problem scaling: divide D by the power of
            // two nearest the geometric mean of its entries (exact), and take σ = 1.
            let mean_log2 = d.iter().map(|v| v.log2()).sum::<f64>() / n.max(1) as f64;
            let c = 2f64.powi(mean_log2.round() as i32);
            return Self {
                d: d.map(|v| v / c),
                sigma: 1.0,
            };
        }
        let qn = qa.norm();
        let gn = ga.norm();
        let sigma = if qn > 0.0 && gn > 0.0 {
            nearest_power_of_two((qn / gn).sqrt())
        } else {
            1.0
        };
        Self { d, sigma }
    }

    /// (D⁻¹AD, σ D⁻¹GD⁻¹, DQD/σ).
    pub(crate) fn apply(
        &self,
        a: &DMatrix<f64>,
        g: &DMatrix<f64>,
        q: &DMatrix<f64>,
    ) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let n = a.nrows();
        let d = &self.d;
        let a_s = DMatrix::from_fn(n, n, |i, j| a[(i, j)] * d[j] / d[i]);
        let g_s = DMatrix::from_fn(n, n, |i, j| g[(i, j)] * self.sigma / (d[i] * d[j]));
        let q_s = DMatrix::from_fn(n, n, |i, j| q[(i, j)] * d[i] * d[j] / self.sigma);
        (a_s, g_s, q_s)
    }

    /// X = σ D⁻¹ X̃ D⁻¹ from the solution X̃ of the scaled equation.
    pub(crate) fn unscale_solution(&self, x_scaled: &DMatrix<f64>) -> DMatrix<f64> {
        let n = x_scaled.nrows();
        let d = &self.d;
        DMatrix::from_fn(n, n, |i, j| x_scaled[(i, j)] * self.sigma / (d[i] * d[j]))
    }
}
