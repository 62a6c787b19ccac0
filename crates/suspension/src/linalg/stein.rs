//! Discrete Lyapunov (Stein) equation `Aᵀ X A − X + Q = 0`
//!
//! solved by the Schur method of Barraud ("A numerical algorithm to solve AᵀXA − X = Q",
//! IEEE Trans. Autom. Control 22(5), 1977), the discrete counterpart of Bartels & Stewart
//! (1972): with the real Schur form A = U T Uᵀ and Y = Uᵀ X U, C = Uᵀ Q U,
//!
//! ```text
//!     Tᵀ Y T − Y + C = 0,
//!     T_IIᵀ Y_IJ T_JJ − Y_IJ = −C_IJ − Σ_{k<I} T_kIᵀ (Y T)_kJ − T_IIᵀ Σ_{l<J} Y_Il T_lJ
//! ```
//!
//! block by block over the 1×1 and 2×2 diagonal blocks (I ≤ J, Y symmetric), each small
//! equation by its Kronecker form (T_JJᵀ ⊗ T_IIᵀ − I) vec Y_IJ = vec rhs. The rows of
//! Y T are formed once per block row, so the cost is about 25 n³ (Schur) + 4 n³ flops.
//! The equation is uniquely solvable iff λi λj ≠ 1 for every pair of eigenvalues of A;
//! when A is Schur stable (|λ| < 1) and Q ⪰ 0, X = Σ_k (Aᵀ)^k Q A^k ⪰ 0.

use nalgebra::DMatrix;

/// Why a Stein equation could not be solved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SteinError {
    /// A is not square or Q does not match it.
    #[error("Stein equation dimension mismatch: A is {a_rows}×{a_cols}, Q is {q_rows}×{q_cols}")]
    DimensionMismatch {
        /// Rows of A.
        a_rows: usize,
        /// Columns of A.
        a_cols: usize,
        /// Rows of Q.
        q_rows: usize,
        /// Columns of Q.
        q_cols: usize,
    },
    /// A non-finite entry in A or Q.
    #[error("Stein equation data contain a non-finite entry")]
    NonFinite,
    /// λi λj ≈ 1 for two eigenvalues of A: the operator X ↦ AᵀXA − X is singular.
    #[error("A has eigenvalues with λi·λj ≈ 1 (smallest pivot {min_separation:e}): the Stein operator X ↦ AᵀXA − X is singular")]
    Singular {
        /// Smallest pivot of the small systems (≈ min |1 − λiλj|).
        min_separation: f64,
    },
    /// The Schur decomposition did not converge.
    #[error("the real Schur decomposition of A did not converge")]
    SchurFailed,
}

/// Solve `Aᵀ X A − X + Q = 0` for X (n × n, symmetric; Q's symmetric part is used).
///
/// ```
/// use suspension::linalg::stein::solve_stein;
/// use suspension::DMatrix;
/// // Scalar: a² x − x + q = 0, x = q / (1 − a²).
/// let x = solve_stein(&DMatrix::from_element(1, 1, 0.5), &DMatrix::from_element(1, 1, 3.0)).unwrap();
/// assert!((x[(0, 0)] - 4.0).abs() < 1e-15);
/// ```
pub fn solve_stein(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>, SteinError> {
    SteinSolver::new(a)?.solve(q)
}

/// The Schur form of A computed once, for solving `Aᵀ X A − X + Q = 0` with many Q.
#[derive(Debug, Clone)]
pub struct SteinSolver {
    u: DMatrix<f64>,
    t: DMatrix<f64>,
    blocks: Vec<(usize, usize)>,
}

impl SteinSolver {
    /// Factorise A (n × n, finite).
    pub fn new(a: &DMatrix<f64>) -> Result<Self, SteinError> {
        let n = a.nrows();
        if a.ncols() != n {
            return Err(SteinError::DimensionMismatch {
                a_rows: a.nrows(),
                a_cols: a.ncols(),
                q_rows: n,
                q_cols: n,
            });
        }
        if a.iter().any(|v| !v.is_finite()) {
            return Err(SteinError::NonFinite);
        }
        if n == 0 {
            return Ok(Self {
                u: DMatrix::zeros(0, 0),
                t: DMatrix::zeros(0, 0),
                blocks: Vec::new(),
            });
        }
        let (u, t) = super::real_schur(a).ok_or(SteinError::SchurFailed)?;
        let blocks = super::lyapunov::diagonal_blocks(&t);
        Ok(Self { u, t, blocks })
    }

    /// X with Aᵀ X A − X + Q = 0 (Q n × n, its symmetric part is used).
    pub fn solve(&self, q: &DMatrix<f64>) -> Result<DMatrix<f64>, SteinError> {
        let n = self.t.nrows();
        if q.nrows() != n || q.ncols() != n {
            return Err(SteinError::DimensionMismatch {
                a_rows: n,
                a_cols: n,
                q_rows: q.nrows(),
                q_cols: q.ncols(),
            });
        }
        if q.iter().any(|v| !v.is_finite()) {
            return Err(SteinError::NonFinite);
        }
        if n == 0 {
            return Ok(DMatrix::zeros(0, 0));
        }
        let c = self.u.tr_mul(&super::symmetric_part(q)) * &self.u;
        let y = self.solve_quasi_triangular(&c)?;
        let x = &self.u * y * self.u.transpose();
        let x = super::symmetric_part(&x);
        if x.iter().any(|v| !v.is_finite()) {
            return Err(SteinError::NonFinite);
        }
        Ok(x)
    }

    /// Tᵀ Y T − Y + C = 0 for symmetric Y (C symmetric), block row by block row.
    fn solve_quasi_triangular(&self, c: &DMatrix<f64>) -> Result<DMatrix<f64>, SteinError> {
        let t = &self.t;
        let n = t.nrows();
        // The small systems have entries T_II·T_JJ − 1 from the diagonal blocks only: their
        // scale is max(1, (max entry of a diagonal block)²), whatever the entries above.
        let block_max = self
            .blocks
            .iter()
            .map(|&(r0, p)| {
                block(t, r0, p)
                    .iter()
                    .flatten()
                    .fold(0.0_f64, |m, v| m.max(v.abs()))
            })
            .fold(0.0_f64, f64::max);
        let scale = (block_max * block_max).max(1.0);
        let mut y = DMatrix::<f64>::zeros(n, n);
        // Rows of G = Y T, filled once their block row of Y is complete.
        let mut g = DMatrix::<f64>::zeros(n, n);
        for (bi, &(r0, p)) in self.blocks.iter().enumerate() {
            for &(c0, qn) in &self.blocks[bi..] {
                // w = Σ_{l<c0} Y[r0.., l] T[l, c0..]: Y's row block r0 is known left of c0
                // (columns below r0 by symmetry, r0..c0 from this sweep).
                let mut w = [[0.0_f64; 2]; 2];
                for (a, w_row) in w.iter_mut().enumerate().take(p) {
                    for (b, w_ab) in w_row.iter_mut().enumerate().take(qn) {
                        let mut s = 0.0;
                        for l in 0..c0 {
                            s += y[(r0 + a, l)] * t[(l, c0 + b)];
                        }
                        *w_ab = s;
                    }
                }
                let mut rhs = [[0.0_f64; 2]; 2];
                for (a, rhs_row) in rhs.iter_mut().enumerate().take(p) {
                    for (b, rhs_ab) in rhs_row.iter_mut().enumerate().take(qn) {
                        let mut s = -c[(r0 + a, c0 + b)];
                        for k in 0..r0 {
                            s -= t[(k, r0 + a)] * g[(k, c0 + b)];
                        }
                        for (a2, w_row) in w.iter().enumerate().take(p) {
                            s -= t[(r0 + a2, r0 + a)] * w_row[b];
                        }
                        *rhs_ab = s;
                    }
                }
                let tii = block(t, r0, p);
                let tjj = block(t, c0, qn);
                let sol = solve_small_stein(&tii, p, &tjj, qn, &rhs, scale)?;
                for a in 0..p {
                    for b in 0..qn {
                        y[(r0 + a, c0 + b)] = sol[a][b];
                        y[(c0 + b, r0 + a)] = sol[a][b];
                    }
                }
            }
            // Block row r0 of Y is complete: its rows of G = Y T.
            for a in 0..p {
                let row = r0 + a;
                for j in 0..n {
                    let mut s = 0.0;
                    // T is quasi upper triangular: T[l, j] = 0 for l > j + 1.
                    for l in 0..n.min(j + 2) {
                        s += y[(row, l)] * t[(l, j)];
                    }
                    g[(row, j)] = s;
                }
            }
        }
        Ok(y)
    }
}

/// The p × p diagonal block of T at `start` (zero-padded to 2 × 2).
fn block(t: &DMatrix<f64>, start: usize, p: usize) -> [[f64; 2]; 2] {
    let mut out = [[0.0; 2]; 2];
    for (a, row) in out.iter_mut().enumerate().take(p) {
        for (b, e) in row.iter_mut().enumerate().take(p) {
            *e = t[(start + a, start + b)];
        }
    }
    out
}

/// Solve T1ᵀ Y T2 − Y = rhs (Y p × q, p, q ∈ {1, 2}) by Gaussian elimination with complete
/// pivoting on (T2ᵀ ⊗ T1ᵀ − I) vec Y = vec rhs. A pivot below 16ε·`scale` means
/// λi λj ≈ 1 to working accuracy: `Singular`.
fn solve_small_stein(
    t1: &[[f64; 2]; 2],
    p: usize,
    t2: &[[f64; 2]; 2],
    q: usize,
    rhs: &[[f64; 2]; 2],
    scale: f64,
) -> Result<[[f64; 2]; 2], SteinError> {
    let dim = p * q;
    let idx = |a: usize, b: usize| a * q + b;
    let mut m = [[0.0_f64; 4]; 4];
    let mut v = [0.0_f64; 4];
    for a in 0..p {
        for b in 0..q {
            let r = idx(a, b);
            v[r] = rhs[a][b];
            // (T1ᵀ Y T2)[a][b] = Σ_{s,u} T1[s][a] Y[s][u] T2[u][b].
            for s in 0..p {
                for u in 0..q {
                    m[r][idx(s, u)] += t1[s][a] * t2[u][b];
                }
            }
            m[r][r] -= 1.0;
        }
    }
    super::lyapunov::solve_kronecker_block(m, v, dim, q, 16.0 * f64::EPSILON * scale).map_err(
        |best| SteinError::Singular {
            min_separation: best.max(0.0),
        },
    )
}
