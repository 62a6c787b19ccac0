//! Matrix exponential and exact discretisation of linear time-invariant systems.
//!
//! The exponential is nalgebra's scaling-and-squaring Padé algorithm (Higham, "The scaling
//! and squaring method for the matrix exponential revisited", SIAM J. Matrix Anal. Appl.
//! 26(4), 2005). The discretisations use the block-matrix identity of Van Loan ("Computing
//! integrals involving the matrix exponential", IEEE Trans. Autom. Control 23(3), 1978):
//!
//! ```text
//!     exp( [A B 0; 0 0 I; 0 0 0] h ) = [Φ Γ0 Γ1/h·h; 0 I hI; 0 0 I]
//! ```
//!
//! so that for `x' = A x + B u` the step over `h` is exact when u is held constant
//! (zero-order hold) or varies linearly (first-order hold) between samples.

use nalgebra::DMatrix;

/// Why a discretisation could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DiscretisationError {
    /// The time step is not a finite positive number of seconds.
    #[error("time step {value} s is not accepted: a finite number > 0 s")]
    TimeStep {
        /// The offending step (s).
        value: f64,
    },
    /// A or B is not finite, or their sizes do not match.
    #[error("the state-space matrices are not finite or their sizes do not match ({detail})")]
    Matrices {
        /// What is wrong.
        detail: String,
    },
    /// The exponential overflowed (‖A‖·h far too large or A unstable over h).
    #[error("the matrix exponential over h = {time_step} s is not finite; reduce the time step")]
    NotFinite {
        /// The step (s).
        time_step: f64,
    },
}

/// `exp(A)` for a square matrix, by scaling and squaring with Padé approximants
/// (Higham 2005). Returns `None` when A is not finite, not square, or the result overflows.
pub fn expm(a: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    if !a.is_square() || a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let e = a.exp();
    e.iter().all(|v| v.is_finite()).then_some(e)
}

/// The exact discrete-time form of `x' = A x + B u` over a step `h` (s).
///
/// * Zero-order hold (u constant on the step): `x[k+1] = Φ x[k] + Γ0 u[k]`.
/// * First-order hold (u linear on the step):
///   `x[k+1] = Φ x[k] + (Γ0 − Γ1) u[k] + Γ1 u[k+1]`.
///
/// with `Φ = e^{Ah}`, `Γ0 = ∫0^h e^{As} ds B` and `Γ1 = (1/h) ∫0^h e^{A(h−s)} s ds B`.
#[derive(Debug, Clone, PartialEq)]
pub struct Discretisation {
    /// Time step h (s).
    pub time_step: f64,
    /// State transition matrix Φ = e^{Ah}.
    pub transition: DMatrix<f64>,
    /// Zero-order-hold input matrix Γ0.
    pub hold_input: DMatrix<f64>,
    /// First-order-hold correction Γ1 (multiplies `u[k+1] − u[k]`).
    pub ramp_input: DMatrix<f64>,
}

impl Discretisation {
    /// Discretise `x' = A x + B u` exactly over `h` seconds (Van Loan 1978).
    pub fn new(a: &DMatrix<f64>, b: &DMatrix<f64>, h: f64) -> Result<Self, DiscretisationError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(DiscretisationError::TimeStep { value: h });
        }
        let n = a.nrows();
        if !a.is_square() || b.nrows() != n {
            return Err(DiscretisationError::Matrices {
                detail: format!(
                    "A is {}×{}, B is {}×{}",
                    a.nrows(),
                    a.ncols(),
                    b.nrows(),
                    b.ncols()
                ),
            });
        }
        if a.iter().chain(b.iter()).any(|v| !v.is_finite()) {
            return Err(DiscretisationError::Matrices {
                detail: "an entry is NaN or infinite".into(),
            });
        }
        let m = b.ncols();
        let size = n + 2 * m;
        let mut block = DMatrix::<f64>::zeros(size, size);
        block.view_mut((0, 0), (n, n)).copy_from(&(a * h));
        block.view_mut((0, n), (n, m)).copy_from(&(b * h));
        for i in 0..m {
            block[(n + i, n + m + i)] = 1.0;
        }
        let e = expm(&block).ok_or(DiscretisationError::NotFinite { time_step: h })?;
        // With the identity block scaled by 1 (not h), the (1,3) block of the exponential
        // is ∫0^1 e^{Ah(1−σ)} Bh σ dσ = (1/h)∫0^h e^{A(h−s)} s ds B = Γ1.
        Ok(Self {
            time_step: h,
            transition: e.view((0, 0), (n, n)).into_owned(),
            hold_input: e.view((0, n), (n, m)).into_owned(),
            ramp_input: e.view((0, n + m), (n, m)).into_owned(),
        })
    }
}
