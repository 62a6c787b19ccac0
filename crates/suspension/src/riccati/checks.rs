//! Input validation and the typed errors of the Riccati solver.

use nalgebra::DMatrix;

/// Why a CARE has no (computable) stabilising solution, or why its data are unusable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CareError {
    /// A matrix has the wrong shape.
    #[error(
        "dimension mismatch: {matrix} is {rows}×{cols}, expected {expected_rows}×{expected_cols}"
    )]
    DimensionMismatch {
        /// Which matrix (`A`, `B`, `Q`, `R`, `initial gain`).
        matrix: &'static str,
        /// Its rows.
        rows: usize,
        /// Its columns.
        cols: usize,
        /// Expected rows.
        expected_rows: usize,
        /// Expected columns.
        expected_cols: usize,
    },
    /// A matrix is empty (n = 0 or m = 0).
    #[error("{matrix} is empty: the CARE needs n ≥ 1 states and m ≥ 1 inputs")]
    Empty {
        /// Which matrix.
        matrix: &'static str,
    },
    /// A NaN or infinite entry.
    #[error("{matrix}[{row}][{col}] = {value} is not finite")]
    NonFinite {
        /// Which matrix.
        matrix: &'static str,
        /// Row (0-based).
        row: usize,
        /// Column (0-based).
        col: usize,
        /// The entry.
        value: f64,
    },
    /// Q is not symmetric.
    #[error(
        "Q is not symmetric: ‖Q − Qᵀ‖_F / ‖Q‖_F = {relative_asymmetry:e} (tolerance {tolerance:e})"
    )]
    QNotSymmetric {
        /// ‖Q − Qᵀ‖_F / ‖Q‖_F.
        relative_asymmetry: f64,
        /// Accepted asymmetry.
        tolerance: f64,
    },
    /// R is not symmetric.
    #[error(
        "R is not symmetric: ‖R − Rᵀ‖_F / ‖R‖_F = {relative_asymmetry:e} (tolerance {tolerance:e})"
    )]
    RNotSymmetric {
        /// ‖R − Rᵀ‖_F / ‖R‖_F.
        relative_asymmetry: f64,
        /// Accepted asymmetry.
        tolerance: f64,
    },
    /// R is not positive definite (its Cholesky factorisation fails).
    #[error("R is not positive definite (smallest eigenvalue {min_eigenvalue:e}): the control weight must be symmetric positive definite")]
    RNotPositiveDefinite {
        /// Smallest eigenvalue of R.
        min_eigenvalue: f64,
    },
    /// (A, B) is not stabilisable: an eigenvalue of A with Re ≥ 0 is uncontrollable.
    #[error("(A, B) is not stabilisable: the mode at {re:e} {im:+e}j (Re ≥ 0) is not controllable (PBH test on the balanced pair with B scaled to ‖A‖: σ_min[A − λI, B] / ‖A‖_F = {pbh_ratio:e}); no feedback can stabilise it")]
    NotStabilisable {
        /// Real part of the uncontrollable eigenvalue (rad/s).
        re: f64,
        /// Imaginary part (rad/s).
        im: f64,
        /// Smallest singular value of [A − λI, B] relative to ‖A‖_F, after a diagonal
        /// balancing of the states and with B scaled to the norm of A (so the ratio does
        /// not depend on the units of the states, the inputs or time).
        pbh_ratio: f64,
    },
    /// The stabilising solution exists, but X or K (or a pole) lies outside the range of
    /// double precision.
    #[error("the stabilising solution is beyond double precision: {quantity} ≈ 1e{log10_norm:.0}, outside the range 2.2e-308 to 1.8e308 of a double; {advice}")]
    NotRepresentable {
        /// Which quantity (`‖X‖_F`, `‖K‖_F`, …).
        quantity: &'static str,
        /// log10 of its size, from the solution of the scaled problem.
        log10_norm: f64,
        /// What change of units brings it into range.
        advice: &'static str,
    },
    /// Data whose scales differ by so much that, even after exact rescaling, the solver
    /// fails on them; the inner failure is not proof that no solution exists.
    #[error("the data are too badly scaled to solve in double precision: ‖A‖_F = {a_norm:e}, ‖B R⁻¹ Bᵀ‖_F = {g_norm:e}, ‖Q‖_F = {q_norm:e}, and after exact power-of-two rescaling of time, states, inputs and X the solver still failed ({reason})")]
    BadlyScaled {
        /// ‖A‖_F (1/s).
        a_norm: f64,
        /// ‖B R⁻¹ Bᵀ‖_F, or its estimate beyond the double range (∞).
        g_norm: f64,
        /// ‖Q‖_F.
        q_norm: f64,
        /// What the solver reported on the rescaled data.
        reason: String,
    },
    /// A diagnostic of the computed solution is not finite.
    #[error("the {quantity} of the computed solution is {value}: the data are too badly scaled for double precision")]
    NonFiniteDiagnostic {
        /// Which diagnostic.
        quantity: &'static str,
        /// Its value (∞ or NaN).
        value: f64,
    },
    /// The initial gain is so large that the stability of A − B K0 is below rounding.
    #[error("the initial gain is too large to judge its closed loop: A − B K0 has the eigenvalue {re:e} {im:+e}j, within the rounding level {rounding_level:e} of ‖A − B K0‖_F = {closed_loop_norm:e} (‖B K0‖_F is more than 1e8 ‖A‖_F), so whether it is stable cannot be decided in double precision")]
    InitialGainTooLarge {
        /// Real part of the undecided eigenvalue (rad/s).
        re: f64,
        /// Imaginary part (rad/s).
        im: f64,
        /// ‖A − B K0‖_F (rad/s).
        closed_loop_norm: f64,
        /// The eigenvalue error of rounding, 1e3·n·ε·‖A − B K0‖_F (rad/s).
        rounding_level: f64,
    },
    /// The Hamiltonian has eigenvalues on (or numerically at) the imaginary axis, so no
    /// stabilising solution exists (typically an undetectable imaginary-axis mode of (Q, A)).
    #[error("the Hamiltonian matrix has an eigenvalue at {re:e} {im:+e}j, on the imaginary axis to working accuracy (|Re λ| ≤ {tolerance:e}·‖H‖): no stabilising solution exists; check that every imaginary-axis mode of A is seen by Q{}", near_zero_note(*.near_zero, *.h_norm))]
    ImaginaryAxisEigenvalues {
        /// Real part of the closest eigenvalue.
        re: f64,
        /// Imaginary part.
        im: f64,
        /// Relative tolerance used.
        tolerance: f64,
        /// |λ| ≤ tolerance·‖H‖: the eigenvalue is at zero to working accuracy, where a
        /// badly scaled problem and an undetectable mode look alike.
        near_zero: bool,
        /// ‖H‖_F of the balanced Hamiltonian.
        h_norm: f64,
    },
    /// The initial gain given to Kleinman's iteration does not stabilise A − B K0.
    #[error("the initial gain does not stabilise A − B K0: closed-loop eigenvalue {re:e} {im:+e}j has Re ≥ 0; Kleinman's iteration needs a stabilising start")]
    InitialGainNotStabilising {
        /// Real part of the offending eigenvalue.
        re: f64,
        /// Imaginary part.
        im: f64,
    },
    /// An iteration did not converge or produced a non-stabilising or non-finite result.
    #[error("{method} did not converge: {detail}")]
    NoConvergence {
        /// Which algorithm.
        method: &'static str,
        /// What happened.
        detail: String,
    },
    /// A Lyapunov equation inside the solver was singular.
    #[error("singular Lyapunov equation: {0}")]
    Lyapunov(#[from] crate::linalg::lyapunov::LyapunovError),
}

/// The note of [`CareError::ImaginaryAxisEigenvalues`] for an eigenvalue at zero.
fn near_zero_note(near_zero: bool, h_norm: f64) -> String {
    if near_zero {
        format!(" (|λ| itself is below that level, so the data may instead be too badly scaled to tell: ‖H‖_F = {h_norm:e}; bring A, B, Q and R closer to unit size)")
    } else {
        String::new()
    }
}

/// Relative tolerance on the asymmetry of Q and R: data typed or read from a file with
/// 16 digits is symmetric to a few ulps; anything larger is a modelling error.
pub(crate) const SYMMETRY_TOLERANCE: f64 = 1e-12;

/// The first entry of `m` (column by column) that is not finite: (row, column, value).
/// Shared by the CARE's and the DARE's input checks, each with its own error type.
pub(crate) fn first_non_finite(m: &DMatrix<f64>) -> Option<(usize, usize, f64)> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            let v = m[(i, j)];
            if !v.is_finite() {
                return Some((i, j, v));
            }
        }
    }
    None
}

pub(crate) fn check_finite(name: &'static str, m: &DMatrix<f64>) -> Result<(), CareError> {
    match first_non_finite(m) {
        Some((row, col, value)) => Err(CareError::NonFinite {
            matrix: name,
            row,
            col,
            value,
        }),
        None => Ok(()),
    }
}

pub(crate) fn check_shape(
    name: &'static str,
    m: &DMatrix<f64>,
    rows: usize,
    cols: usize,
) -> Result<(), CareError> {
    if m.shape() != (rows, cols) {
        return Err(CareError::DimensionMismatch {
            matrix: name,
            rows: m.nrows(),
            cols: m.ncols(),
            expected_rows: rows,
            expected_cols: cols,
        });
    }
    Ok(())
}

/// ‖M − Mᵀ‖_F / ‖M‖_F (0 for the zero matrix).
pub(crate) fn relative_asymmetry(m: &DMatrix<f64>) -> f64 {
    let norm = m.norm();
    if norm == 0.0 {
        return 0.0;
    }
    (m - m.transpose()).norm() / norm
}

/// PBH test on the eigenvalues of A with Re λ ≥ −tol·‖A‖: (A, B) is stabilisable iff
/// rank [A − λI, B] = n for each of them (Hautus 1969). The test is made scale-invariant
/// first: the states are balanced by a diagonal similarity of [A, B; 0, 0] (powers of
/// two: D⁻¹AD, D⁻¹B, which changes no rank), and each column of B is scaled to ‖A‖_F
/// (the unit of an input changes no rank either). A mode is uncontrollable when
/// σ_min[A − λI, B] ≤ 1e3·n·ε·‖A‖_F. So `{a: 1e200, b: 1}` or `{a: 1, b: 1e-200}` are
/// stabilisable (the unscaled ratio σ_min/‖[A, B]‖ called them not).
pub(crate) fn stabilisability_error(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Option<CareError> {
    uncontrollable_mode(a, b, |lambda, scale, tol| lambda.re >= -tol * scale).map(
        |(lambda, ratio)| CareError::NotStabilisable {
            re: lambda.re,
            im: lambda.im,
            pbh_ratio: ratio,
        },
    )
}

/// The first eigenvalue λ of A selected by `unstable(λ, ‖A‖_F, tol)` (‖A‖_F of the
/// balanced pair) whose PBH matrix [A − λI, B] is rank deficient,
/// with σ_min[A − λI, B] / ‖A‖_F; the balancing, scaling and decidability rules are those
/// of [`stabilisability_error`]. The continuous test selects Re λ ≥ −tol·‖A‖; the
/// discrete one (`riccati::discrete`) |λ| ≥ 1 − tol.
pub(crate) fn uncontrollable_mode(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    unstable: impl Fn(nalgebra::Complex<f64>, f64, f64) -> bool,
) -> Option<(nalgebra::Complex<f64>, f64)> {
    use nalgebra::Complex;
    let n = a.nrows();
    let m = b.ncols();
    // Balance the states of the pair: the square matrix [A, B; 0, 0].
    let mut pair = DMatrix::<f64>::zeros(n + m, n + m);
    pair.view_mut((0, 0), (n, n)).copy_from(a);
    pair.view_mut((0, n), (n, m)).copy_from(b);
    let (balanced, _) = crate::linalg::balance(&pair);
    let a = balanced.view((0, 0), (n, n)).into_owned();
    let mut b = balanced.view((0, n), (n, m)).into_owned();
    let a_norm = crate::linalg::frobenius_norm(&a);
    let scale = if a_norm > 0.0 { a_norm } else { 1.0 };
    for mut col in b.column_iter_mut() {
        let c = crate::linalg::norm_of_entries(col.iter().copied());
        if c > 0.0 {
            col *= scale / c;
        }
    }
    let tol = 1e3 * (n as f64) * f64::EPSILON;
    // The verdict "not controllable" is a proof only when every nonzero entry of the
    // balanced, scaled pair is above the test's own rounding level tol·‖A‖_F: an entry
    // below it is invisible to σ_min, so a mode it alone reaches would be called
    // uncontrollable although it is not. Balancing cannot always remove such a spread
    // (a state no other state depends on has a zero column and is left unscaled): a
    // quarter car with a 1e-300 kg body reaches the axle through 1/M1 ≈ 0.08 beside
    // 1/M2 = 1e300, which the balancing takes only to 1e150. There the pair is not
    // declared unstabilisable; the solver tries, and reports the data as badly scaled
    // if it fails.
    let smallest = a
        .iter()
        .chain(b.iter())
        .map(|v| v.abs())
        .filter(|&v| v > 0.0)
        .fold(f64::INFINITY, f64::min);
    let decidable = smallest >= tol * scale;
    let ev = crate::linalg::eigenvalues(&a)?;
    for lambda in ev {
        if !unstable(lambda, scale, tol) {
            continue;
        }
        // Divided by the scale, so that the singular values are of order one.
        let pbh = DMatrix::<Complex<f64>>::from_fn(n, n + m, |i, j| {
            let v = if j < n {
                let v = Complex::new(a[(i, j)], 0.0);
                if i == j {
                    v - lambda
                } else {
                    v
                }
            } else {
                Complex::new(b[(i, j - n)], 0.0)
            };
            v / scale
        });
        let sv = pbh.singular_values();
        let ratio = sv.iter().copied().fold(f64::INFINITY, f64::min);
        if ratio <= tol && decidable {
            return Some((lambda, ratio));
        }
    }
    None
}

/// Relative distance below which a Hamiltonian eigenvalue counts as on the imaginary
/// axis: |Re λ| ≤ tol·‖H‖_F. Eigenvalues of a Hamiltonian with a Jordan block on the
/// axis are perturbed by about sqrt(ε)·‖H‖ by rounding, hence the tolerance near √ε.
pub(crate) const IMAGINARY_AXIS_TOLERANCE: f64 = 1e-7;

/// Eigenvalues of H = [A, −G; −Q, −Aᵀ] on the imaginary axis to working accuracy.
pub(crate) fn imaginary_axis_error(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
) -> Option<CareError> {
    let n = a.nrows();
    let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-g));
    h.view_mut((n, 0), (n, n)).copy_from(&(-q));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let scale = crate::linalg::frobenius_norm(&h);
    let ev = crate::linalg::eigenvalues(&h)?;
    let closest = ev
        .iter()
        .min_by(|x, y| x.re.abs().total_cmp(&y.re.abs()))
        .copied()?;
    if closest.re.abs() <= IMAGINARY_AXIS_TOLERANCE * scale {
        Some(CareError::ImaginaryAxisEigenvalues {
            re: closest.re,
            im: closest.im,
            tolerance: IMAGINARY_AXIS_TOLERANCE,
            near_zero: closest.norm() <= IMAGINARY_AXIS_TOLERANCE * scale,
            h_norm: scale,
        })
    } else {
        None
    }
}
