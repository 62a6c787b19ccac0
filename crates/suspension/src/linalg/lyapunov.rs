//! Continuous Lyapunov equation `Aᵀ X + X A + Q = 0` by the Bartels–Stewart method
//! (Bartels & Stewart 1972, Comm. ACM 15(9)): real Schur form of A, then back
//! substitution over the 1×1 and 2×2 diagonal blocks.
//!
//! The Sylvester equation `A X + X B + C = 0` (A m × m, B n × n) by the same method
//! ([`solve_sylvester`]; Golub, Nash & Van Loan 1979, IEEE TAC 24(6), use a Hessenberg
//! form for one factor, here both are real Schur forms): with A = V S Vᵀ and
//! B = U T Uᵀ, Y = Vᵀ X U solves `S Y + Y T + Vᵀ C U = 0`, whose 1×1 and 2×2 blocks
//! Y_ij are found from the last block row up and the first block column on,
//! `S_ii Y_ij + Y_ij T_jj = −C̃_ij − Σ_{k>i} S_ik Y_kj − Σ_{l<j} Y_il T_lj`. It is
//! uniquely solvable when no λ(A) + λ(B) is zero; a block whose pivot falls below
//! ε·max(|S|, |T|) is `Singular`.

use nalgebra::DMatrix;

/// Why a Lyapunov equation could not be solved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LyapunovError {
    /// A is not square or Q does not match it.
    #[error("Lyapunov dimension mismatch: A is {a_rows}×{a_cols}, Q is {q_rows}×{q_cols}")]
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
    #[error("Lyapunov data contain a non-finite entry")]
    NonFinite,
    /// λi + λj ≈ 0 for two eigenvalues of A: the equation is singular.
    #[error("A has eigenvalues λi + λj ≈ 0 (|λi + λj| = {min_separation:e}): the Lyapunov operator is singular")]
    Singular {
        /// Smallest |λi + λj| found.
        min_separation: f64,
    },
    /// The Schur decomposition did not converge.
    #[error("the real Schur decomposition of A did not converge")]
    SchurFailed,
}

/// Solve `Aᵀ X + X A + Q = 0` for X (n × n).
///
/// Q is taken as symmetric (its symmetric part (Q + Qᵀ)/2 is used), so X is symmetric.
/// The equation is uniquely solvable iff λi + λj ≠ 0 for all eigenvalues of A; when A is
/// stable and Q ⪰ 0, X ⪰ 0 is the observability-type Gramian ∫ e^{Aᵀt} Q e^{At} dt.
///
/// Method: A = U T Uᵀ (real Schur), Tᵀ Y + Y T = −Uᵀ Q U solved block by block over the
/// upper triangle (Bartels & Stewart 1972), X = U Y Uᵀ. Cost about 25 n³ flops (Schur)
/// plus 3 n³. To solve several equations with the same A, use [`LyapunovSolver`].
pub fn solve_lyapunov(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>, LyapunovError> {
    LyapunovSolver::new(a)?.solve(q)
}

/// Largest n solved through the symmetric Kronecker form: n(n+1)/2 = 21 unknowns, an
/// LU of at most 21 × 21, cheaper than a Schur decomposition at these sizes.
const KRONECKER_UP_TO: usize = 6;

/// A factorisation of the Lyapunov operator X ↦ AᵀX + XA, computed once, for solving
/// `Aᵀ X + X A + Q = 0` with many Q (as the Newton refinement of the CARE does).
///
/// * n ≤ 6: the operator on symmetric matrices written as an n(n+1)/2 square matrix
///   (the symmetric Kronecker form I ⊗ Aᵀ + Aᵀ ⊗ I restricted to vech X), LU with partial
///   pivoting (backward stable for the linear system, Higham 2002 §9);
/// * larger n: the real Schur form A = U T Uᵀ and Bartels–Stewart back substitution,
///   about 3 n³ flops per solve instead of 28 n³.
#[derive(Debug, Clone)]
pub struct LyapunovSolver {
    kind: SolverKind,
}

#[derive(Debug, Clone)]
enum SolverKind {
    Empty,
    Kronecker {
        n: usize,
        lu: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
        row_scale: nalgebra::DVector<f64>,
    },
    Schur {
        u: DMatrix<f64>,
        t: DMatrix<f64>,
    },
}

/// Index of X(i, j), i ≤ j, in vech order (row-wise upper triangle).
fn vech_index(n: usize, i: usize, j: usize) -> usize {
    let (i, j) = if i <= j { (i, j) } else { (j, i) };
    i * n - i * (i + 1) / 2 + j
}

impl LyapunovSolver {
    /// Factorise the operator for A (n × n, finite).
    pub fn new(a: &DMatrix<f64>) -> Result<Self, LyapunovError> {
        let n = a.nrows();
        if a.ncols() != n {
            return Err(LyapunovError::DimensionMismatch {
                a_rows: a.nrows(),
                a_cols: a.ncols(),
                q_rows: n,
                q_cols: n,
            });
        }
        if a.iter().any(|v| !v.is_finite()) {
            return Err(LyapunovError::NonFinite);
        }
        let kind = if n == 0 {
            SolverKind::Empty
        } else if n <= KRONECKER_UP_TO {
            let p = n * (n + 1) / 2;
            let mut m = DMatrix::<f64>::zeros(p, p);
            // Row (i, j), i ≤ j: Σ_k A(k,i) X(k,j) + X(i,k) A(k,j).
            for i in 0..n {
                for j in i..n {
                    let row = vech_index(n, i, j);
                    for k in 0..n {
                        m[(row, vech_index(n, k, j))] += a[(k, i)];
                        m[(row, vech_index(n, i, k))] += a[(k, j)];
                    }
                }
            }
            // Row equilibration by powers of two (exact): a badly scaled A (a closed loop
            // with a large gain) gives rows of very different size, and the pivot test
            // below is only meaningful relative to each row's own scale.
            let mut row_scale = nalgebra::DVector::<f64>::from_element(p, 1.0);
            for r in 0..p {
                let big = m.row(r).iter().fold(0.0_f64, |acc, v| acc.max(v.abs()));
                if big > 0.0 && big.is_finite() {
                    let f = 2f64.powi(-(big.log2().round() as i32));
                    row_scale[r] = f;
                    m.row_mut(r).scale_mut(f);
                }
            }
            let lu = m.lu();
            let u = lu.u();
            let min_pivot = (0..p)
                .map(|i| u[(i, i)].abs())
                .fold(f64::INFINITY, f64::min);
            // Rows now have entries of size about 1: a pivot at the rounding level of the
            // elimination means λi + λj ≈ 0 to working accuracy.
            if !(min_pivot > 4.0 * p as f64 * f64::EPSILON) {
                return Err(LyapunovError::Singular {
                    min_separation: min_pivot,
                });
            }
            SolverKind::Kronecker { n, lu, row_scale }
        } else {
            let (u, t) = super::real_schur(a).ok_or(LyapunovError::SchurFailed)?;
            SolverKind::Schur { u, t }
        };
        Ok(Self { kind })
    }

    /// X with Aᵀ X + X A + Q = 0 (Q n × n, its symmetric part is used).
    pub fn solve(&self, q: &DMatrix<f64>) -> Result<DMatrix<f64>, LyapunovError> {
        let n = match &self.kind {
            SolverKind::Empty => 0,
            SolverKind::Kronecker { n, .. } => *n,
            SolverKind::Schur { t, .. } => t.nrows(),
        };
        if q.nrows() != n || q.ncols() != n {
            return Err(LyapunovError::DimensionMismatch {
                a_rows: n,
                a_cols: n,
                q_rows: q.nrows(),
                q_cols: q.ncols(),
            });
        }
        if q.iter().any(|v| !v.is_finite()) {
            return Err(LyapunovError::NonFinite);
        }
        match &self.kind {
            SolverKind::Empty => Ok(DMatrix::zeros(0, 0)),
            SolverKind::Kronecker { n, lu, row_scale } => {
                let n = *n;
                let p = n * (n + 1) / 2;
                let mut rhs = nalgebra::DVector::<f64>::zeros(p);
                for i in 0..n {
                    for j in i..n {
                        let r = vech_index(n, i, j);
                        rhs[r] = -0.5 * (q[(i, j)] + q[(j, i)]) * row_scale[r];
                    }
                }
                if !lu.solve_mut(&mut rhs) {
                    return Err(LyapunovError::Singular {
                        min_separation: 0.0,
                    });
                }
                Ok(DMatrix::from_fn(n, n, |i, j| rhs[vech_index(n, i, j)]))
            }
            SolverKind::Schur { u, t } => {
                let q_sym = super::symmetric_part(q);
                let q_tilde = u.tr_mul(&q_sym) * u;
                let y = solve_quasi_triangular(t, &q_tilde)?;
                let x = u * y * u.transpose();
                Ok(super::symmetric_part(&x))
            }
        }
    }
}

/// Diagonal blocks (start, size) of a quasi upper-triangular matrix.
pub(crate) fn diagonal_blocks(t: &DMatrix<f64>) -> Vec<(usize, usize)> {
    let n = t.nrows();
    let mut blocks = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        if i + 1 < n && t[(i + 1, i)] != 0.0 {
            blocks.push((i, 2));
            i += 2;
        } else {
            blocks.push((i, 1));
            i += 1;
        }
    }
    blocks
}

/// Solve Tᵀ Y + Y T = −C for symmetric Y, T quasi upper triangular, C symmetric.
pub(crate) fn solve_quasi_triangular(
    t: &DMatrix<f64>,
    c: &DMatrix<f64>,
) -> Result<DMatrix<f64>, LyapunovError> {
    let n = t.nrows();
    let blocks = diagonal_blocks(t);
    let scale = t
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    let mut y = DMatrix::<f64>::zeros(n, n);
    for (bi, &(r0, p)) in blocks.iter().enumerate() {
        for &(c0, qn) in &blocks[bi..] {
            // Right-hand side of the small Sylvester equation
            // T_iiᵀ Y_ij + Y_ij T_jj = rhs, rhs = −C_ij − Σ_{k<r0} T_kiᵀ Y_kj − Σ_{l<c0} Y_il T_lj.
            let mut rhs = [[0.0_f64; 2]; 2];
            for (a, rhs_row) in rhs.iter_mut().enumerate().take(p) {
                let row = r0 + a;
                for (b, rhs_ab) in rhs_row.iter_mut().enumerate().take(qn) {
                    let col = c0 + b;
                    let mut s = -c[(row, col)];
                    for k in 0..r0 {
                        s -= t[(k, row)] * y[(k, col)];
                    }
                    // Y is kept symmetric, so Y(row, l) = Y(l, row): read it down a column.
                    for l in 0..c0 {
                        s -= y[(l, row)] * t[(l, col)];
                    }
                    *rhs_ab = s;
                }
            }
            let tii = [
                [t[(r0, r0)], if p == 2 { t[(r0, r0 + 1)] } else { 0.0 }],
                [
                    if p == 2 { t[(r0 + 1, r0)] } else { 0.0 },
                    if p == 2 { t[(r0 + 1, r0 + 1)] } else { 0.0 },
                ],
            ];
            let tjj = [
                [t[(c0, c0)], if qn == 2 { t[(c0, c0 + 1)] } else { 0.0 }],
                [
                    if qn == 2 { t[(c0 + 1, c0)] } else { 0.0 },
                    if qn == 2 { t[(c0 + 1, c0 + 1)] } else { 0.0 },
                ],
            ];
            let sol = solve_small_sylvester(&tii, p, &tjj, qn, &rhs, scale)?;
            for a in 0..p {
                for b in 0..qn {
                    y[(r0 + a, c0 + b)] = sol[a][b];
                    y[(c0 + b, r0 + a)] = sol[a][b];
                }
            }
        }
    }
    Ok(y)
}

/// X with `A X + X B + C = 0` (A m × m, B n × n, C m × n, all finite) by Bartels–Stewart
/// (module documentation).
///
/// # Errors
/// `DimensionMismatch` (A or B not square, C not m × n), `NonFinite`, `SchurFailed`, or
/// `Singular` when λ(A) + λ(B) ≈ 0 for some pair of eigenvalues.
pub fn solve_sylvester(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    c: &DMatrix<f64>,
) -> Result<DMatrix<f64>, LyapunovError> {
    let (m, n) = (a.nrows(), b.nrows());
    if a.ncols() != m || b.ncols() != n || c.nrows() != m || c.ncols() != n {
        return Err(LyapunovError::DimensionMismatch {
            a_rows: a.nrows(),
            a_cols: a.ncols(),
            q_rows: c.nrows(),
            q_cols: c.ncols(),
        });
    }
    if a.iter()
        .chain(b.iter())
        .chain(c.iter())
        .any(|v| !v.is_finite())
    {
        return Err(LyapunovError::NonFinite);
    }
    let (v, s) = super::real_schur(a).ok_or(LyapunovError::SchurFailed)?;
    let (u, t) = super::real_schur(b).ok_or(LyapunovError::SchurFailed)?;
    let c_tilde = v.tr_mul(c) * &u;
    let y = solve_quasi_triangular_sylvester(&s, &t, &c_tilde)?;
    Ok(v * y * u.transpose())
}

/// Y with `S Y + Y T + C = 0` for S (m × m) and T (n × n) quasi upper triangular (real
/// Schur forms) and C m × n: the block back substitution of the module documentation.
pub(crate) fn solve_quasi_triangular_sylvester(
    s: &DMatrix<f64>,
    t: &DMatrix<f64>,
    c: &DMatrix<f64>,
) -> Result<DMatrix<f64>, LyapunovError> {
    let (m, n) = (s.nrows(), t.nrows());
    let row_blocks = diagonal_blocks(s);
    let col_blocks = diagonal_blocks(t);
    let scale = s
        .iter()
        .chain(t.iter())
        .fold(0.0_f64, |acc, v| acc.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    let mut y = DMatrix::<f64>::zeros(m, n);
    let block = |x: &DMatrix<f64>, r0: usize, p: usize| {
        let at = |i: usize, j: usize| {
            if i < p && j < p {
                x[(r0 + i, r0 + j)]
            } else {
                0.0
            }
        };
        [[at(0, 0), at(0, 1)], [at(1, 0), at(1, 1)]]
    };
    for &(r0, p) in row_blocks.iter().rev() {
        // solve_small_sylvester solves T1ᵀ Y + Y T2 = rhs: T1 = S_iiᵀ.
        let sii = block(s, r0, p);
        let sii_t = [[sii[0][0], sii[1][0]], [sii[0][1], sii[1][1]]];
        for &(c0, q) in &col_blocks {
            let mut rhs = [[0.0_f64; 2]; 2];
            for (a, rhs_row) in rhs.iter_mut().enumerate().take(p) {
                let row = r0 + a;
                for (b, rhs_ab) in rhs_row.iter_mut().enumerate().take(q) {
                    let col = c0 + b;
                    let mut acc = -c[(row, col)];
                    for k in r0 + p..m {
                        acc -= s[(row, k)] * y[(k, col)];
                    }
                    for l in 0..c0 {
                        acc -= y[(row, l)] * t[(l, col)];
                    }
                    *rhs_ab = acc;
                }
            }
            let sol = solve_small_sylvester(&sii_t, p, &block(t, c0, q), q, &rhs, scale)?;
            for (a, sol_row) in sol.iter().enumerate().take(p) {
                for (b, &v) in sol_row.iter().enumerate().take(q) {
                    y[(r0 + a, c0 + b)] = v;
                }
            }
        }
    }
    Ok(y)
}

/// Solve T1ᵀ Y + Y T2 = rhs for Y (p × q, p, q ∈ {1, 2}) by Gaussian elimination with
/// complete pivoting on the Kronecker form (I ⊗ T1ᵀ + T2ᵀ ⊗ I) vec Y = vec rhs.
/// A pivot below ε·max|T| means λi + λj ≈ 0 to working accuracy: `Singular`.
fn solve_small_sylvester(
    t1: &[[f64; 2]; 2],
    p: usize,
    t2: &[[f64; 2]; 2],
    q: usize,
    rhs: &[[f64; 2]; 2],
    scale: f64,
) -> Result<[[f64; 2]; 2], LyapunovError> {
    let dim = p * q;
    let idx = |a: usize, b: usize| a * q + b;
    let mut m = [[0.0_f64; 4]; 4];
    let mut v = [0.0_f64; 4];
    for a in 0..p {
        for b in 0..q {
            let r = idx(a, b);
            v[r] = rhs[a][b];
            for s in 0..p {
                m[r][idx(s, b)] += t1[s][a];
            }
            for tt in 0..q {
                m[r][idx(a, tt)] += t2[tt][b];
            }
        }
    }
    solve_kronecker_block(m, v, dim, q, f64::EPSILON * scale).map_err(|best| {
        LyapunovError::Singular {
            min_separation: best,
        }
    })
}

/// Solve the (p q) × (p q) system `m z = v` (dim = p q ≤ 4) by Gaussian elimination with
/// complete pivoting and return z as the p × q block Y with vec Y = z (row-major,
/// Y[a][b] = z[a q + b]): the small Kronecker systems of the Lyapunov and Stein
/// solvers' 1 × 1 and 2 × 2 diagonal blocks. A pivot not above `threshold` is
/// `Err(pivot)`: the block's operator is singular to working accuracy.
pub(crate) fn solve_kronecker_block(
    mut m: [[f64; 4]; 4],
    mut v: [f64; 4],
    dim: usize,
    q: usize,
    threshold: f64,
) -> Result<[[f64; 2]; 2], f64> {
    let mut col_perm = [0usize, 1, 2, 3];
    for k in 0..dim {
        // complete pivoting
        let (mut pr, mut pc, mut best) = (k, k, -1.0);
        for (i, row) in m.iter().enumerate().take(dim).skip(k) {
            for (j, &e) in row.iter().enumerate().take(dim).skip(k) {
                if e.abs() > best {
                    best = e.abs();
                    pr = i;
                    pc = j;
                }
            }
        }
        if !(best > threshold) {
            return Err(best);
        }
        m.swap(k, pr);
        v.swap(k, pr);
        if pc != k {
            for row in m.iter_mut() {
                row.swap(k, pc);
            }
            col_perm.swap(k, pc);
        }
        for i in k + 1..dim {
            let f = m[i][k] / m[k][k];
            if f != 0.0 {
                let pivot_row = m[k];
                for (e, p) in m[i].iter_mut().zip(pivot_row.iter()).take(dim).skip(k) {
                    *e -= f * p;
                }
                v[i] -= f * v[k];
            }
        }
    }
    let mut z = [0.0_f64; 4];
    for k in (0..dim).rev() {
        let mut s = v[k];
        for j in k + 1..dim {
            s -= m[k][j] * z[j];
        }
        z[k] = s / m[k][k];
    }
    let mut sol = [[0.0_f64; 2]; 2];
    for k in 0..dim {
        let var = col_perm[k];
        sol[var / q][var % q] = z[k];
    }
    Ok(sol)
}
