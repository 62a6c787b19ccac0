//! The generalised CARE with a descriptor matrix E and a cross term S, the equation of
//! SLICOT `SG02AD` and of scipy's `solve_continuous_are(a, b, q, r, e, s)`:
//!
//! ```text
//!     Aᵀ X E + Eᵀ X A − (Eᵀ X B + S) R⁻¹ (Bᵀ X E + Sᵀ) + Q = 0,
//!     K = R⁻¹ (Bᵀ X E + Sᵀ),   u = −K x   (E x' = A x + B u)
//! ```
//!
//! solved by reduction to the standard CARE of [`solve_care`] (Arnold & Laub 1984,
//! section II; Mehrmann 1991, ch. 3):
//!
//! 1. **Descriptor.** For E nonsingular let Y = Eᵀ X E, Â = E⁻¹ A and B̂ = E⁻¹ B. Then
//!    Aᵀ X E = Âᵀ Y, Eᵀ X A = Y Â and Eᵀ X B = Y B̂, so the equation is
//!    Âᵀ Y + Y Â − (Y B̂ + S) R⁻¹ (B̂ᵀ Y + Sᵀ) + Q = 0, and X = E⁻ᵀ Y E⁻¹. The reduction
//!    multiplies the relative error by up to κ₁(E) = ‖E‖₁ ‖E⁻¹‖₁, so an E with
//!    κ₁(E) > [`MAX_DESCRIPTOR_CONDITION`] (or a zero pivot) is refused
//!    ([`GeneralCareError::SingularDescriptor`]) rather than solved to few digits.
//! 2. **Cross term.** Expanding (Y B̂ + S) R⁻¹ (B̂ᵀ Y + Sᵀ) gives the standard CARE
//!    Āᵀ Y + Y Ā − Y B̂ R⁻¹ B̂ᵀ Y + Q̄ = 0 with Ā = Â − B̂ R⁻¹ Sᵀ and Q̄ = Q − S R⁻¹ Sᵀ
//!    (Q̄ may be indefinite; the Hamiltonian method does not need it semidefinite).
//!    Its gain K̄ = R⁻¹ B̂ᵀ Y gives K = K̄ + R⁻¹ Sᵀ, and Ā − B̂ K̄ = E⁻¹ (A − B K), so the
//!    reduced closed-loop poles are the generalised eigenvalues of (A − B K, E).
//!
//! The reduced solution is stabilising by [`solve_care`]'s invariant, hence so is X. The
//! returned residual is that of the generalised equation in the caller's data, not of
//! the reduced one, so it shows what the reduction cost.

use nalgebra::DMatrix;

use super::checks::{check_finite, check_shape};
use super::{solve_care, validate, CareError, CareOptions, CareSolution};
use crate::linalg::dense::inverse_and_log_abs_det;
use crate::linalg::frobenius_norm;

/// The largest κ₁(E) accepted: the reduction by E⁻¹ then keeps at least about four of a
/// double's sixteen significant digits in Â, B̂ and X.
pub const MAX_DESCRIPTOR_CONDITION: f64 = 1e12;

/// Why a generalised CARE cannot be solved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeneralCareError {
    /// The data of the reduced (or the given) standard CARE are unusable or it has no
    /// stabilising solution; a shape or non-finite entry of E or S is reported here too,
    /// as `DimensionMismatch`/`NonFinite` naming `E` or `S`.
    #[error(transparent)]
    Care(#[from] CareError),
    /// E is singular or too ill-conditioned for the reduction by E⁻¹.
    #[error(
        "E is {}: κ₁(E) = ‖E‖₁‖E⁻¹‖₁ = {condition:e} (accepted ≤ {limit:e}); the reduction by E⁻¹ would lose the solution's accuracy",
        if condition.is_finite() { "too ill-conditioned" } else { "singular" }
    )]
    SingularDescriptor {
        /// κ₁(E) (dimensionless; ∞ for a zero pivot).
        condition: f64,
        /// [`MAX_DESCRIPTOR_CONDITION`].
        limit: f64,
    },
}

/// The solution of the generalised CARE.
#[derive(Debug, Clone)]
pub struct GeneralCareSolution {
    /// The stabilising solution X (n × n, symmetric), in the caller's units.
    pub x: DMatrix<f64>,
    /// K = R⁻¹ (Bᵀ X E + Sᵀ) (m × n), for u = −K x.
    pub gain: DMatrix<f64>,
    /// ‖res‖_F / ‖X‖_F of the generalised equation at the returned X (the residual of the
    /// caller's data; ‖res‖_F when X = 0).
    pub relative_residual: f64,
    /// κ₁(E) when E was given (dimensionless).
    pub descriptor_condition: Option<f64>,
    /// The reduced standard CARE's solution: Y = Eᵀ X E, K̄, and its diagnostics (its
    /// closed-loop poles are the generalised eigenvalues of (A − B K, E)).
    pub reduced: CareSolution,
}

fn one_norm(m: &DMatrix<f64>) -> f64 {
    m.column_iter()
        .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Solve Aᵀ X E + Eᵀ X A − (Eᵀ X B + S) R⁻¹ (Bᵀ X E + Sᵀ) + Q = 0 for the stabilising X
/// (module doc). `e = None` is E = I and `s = None` is S = 0; with both `None` this is
/// [`solve_care`] exactly (bit for bit).
///
/// ```
/// use suspension::riccati::general::solve_care_general;
/// use suspension::riccati::CareOptions;
/// use suspension::DMatrix;
/// // Scalar: 2·a·x·e − (e·x·b + s)²/r + q = 0 with a = 1, b = 1, q = 3, r = 1, e = 2, s = 1.
/// let m = |v: f64| DMatrix::from_element(1, 1, v);
/// let sol = solve_care_general(&m(1.0), &m(1.0), &m(3.0), &m(1.0), Some(&m(2.0)), Some(&m(1.0)),
///     &CareOptions::default()).unwrap();
/// // 4x − (2x + 1)² + 3 = 0 → x² = 1/2; the stabilising root is x = √½ (the closed loop
/// // (a − b·K)/e = −x is stable), and K = 2x + 1.
/// assert!((sol.x[(0, 0)] - 0.5f64.sqrt()).abs() < 1e-14);
/// assert!((sol.gain[(0, 0)] - (2.0 * 0.5f64.sqrt() + 1.0)).abs() < 1e-14);
/// ```
pub fn solve_care_general(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    e: Option<&DMatrix<f64>>,
    s: Option<&DMatrix<f64>>,
    options: &CareOptions,
) -> Result<GeneralCareSolution, GeneralCareError> {
    validate(a, b, q, r)?;
    let (n, m) = (a.nrows(), b.ncols());
    if let Some(e) = e {
        check_shape("E", e, n, n)?;
        check_finite("E", e)?;
    }
    if let Some(s) = s {
        check_shape("S", s, n, m)?;
        check_finite("S", s)?;
    }
    // 1. The descriptor: Â = E⁻¹A, B̂ = E⁻¹B.
    let (e_inv, condition) = match e {
        None => (None, None),
        Some(e) => {
            let inverse = inverse_and_log_abs_det(e).map(|(inv, _)| inv);
            let condition = inverse
                .as_ref()
                .map_or(f64::INFINITY, |inv| one_norm(e) * one_norm(inv));
            if !(condition <= MAX_DESCRIPTOR_CONDITION) {
                return Err(GeneralCareError::SingularDescriptor {
                    condition: if condition.is_finite() {
                        condition
                    } else {
                        f64::INFINITY
                    },
                    limit: MAX_DESCRIPTOR_CONDITION,
                });
            }
            (inverse, Some(condition))
        }
    };
    let (a_hat, b_hat) = match &e_inv {
        None => (a.clone(), b.clone()),
        Some(inv) => (inv * a, inv * b),
    };
    // 2. The cross term: Ā = Â − B̂R⁻¹Sᵀ, Q̄ = Q − SR⁻¹Sᵀ (R is SPD: `validate` checked
    // its Cholesky factor).
    let r_chol = r
        .clone()
        .cholesky()
        .ok_or(CareError::RNotPositiveDefinite {
            min_eigenvalue: crate::linalg::min_symmetric_eigenvalue(r),
        })?;
    let r_inv_st = s.map(|s| r_chol.solve(&s.transpose()));
    let (a_bar, q_bar) = match (s, &r_inv_st) {
        (Some(s), Some(r_inv_st)) => {
            let q_bar = q - s * r_inv_st;
            let q_bar = (&q_bar + q_bar.transpose()) * 0.5;
            (&a_hat - &b_hat * r_inv_st, q_bar)
        }
        _ => (a_hat, q.clone()),
    };
    let reduced = solve_care(&a_bar, &b_hat, &q_bar, r, options)?;
    let x = match &e_inv {
        None => reduced.x.clone(),
        Some(inv) => {
            let x = inv.transpose() * &reduced.x * inv;
            (&x + x.transpose()) * 0.5
        }
    };
    let gain = match &r_inv_st {
        None => reduced.gain.clone(),
        Some(r_inv_st) => &reduced.gain + r_inv_st,
    };
    let relative_residual = generalised_relative_residual(a, b, q, &r_chol, e, s, &x);
    Ok(GeneralCareSolution {
        x,
        gain,
        relative_residual,
        descriptor_condition: condition,
        reduced,
    })
}

/// ‖Aᵀ X E + Eᵀ X A − (Eᵀ X B + S) R⁻¹ (Bᵀ X E + Sᵀ) + Q‖_F / ‖X‖_F (‖·‖_F alone when
/// X = 0), the quadratic term as WᵀW with W = L⁻¹ (Bᵀ X E + Sᵀ), R = L Lᵀ.
pub fn generalised_relative_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r_chol: &nalgebra::Cholesky<f64, nalgebra::Dyn>,
    e: Option<&DMatrix<f64>>,
    s: Option<&DMatrix<f64>>,
    x: &DMatrix<f64>,
) -> f64 {
    let xe = match e {
        None => x.clone(),
        Some(e) => x * e,
    };
    let mut v = b.transpose() * &xe;
    if let Some(s) = s {
        v += s.transpose();
    }
    let w = r_chol
        .l()
        .solve_lower_triangular(&v)
        .unwrap_or_else(|| DMatrix::from_element(v.nrows(), v.ncols(), f64::NAN));
    let at_xe = a.transpose() * &xe;
    let res = &at_xe + at_xe.transpose() - w.transpose() * w + q;
    let (rn, xn) = (frobenius_norm(&res), frobenius_norm(x));
    if xn > 0.0 {
        rn / xn
    } else {
        rn
    }
}
