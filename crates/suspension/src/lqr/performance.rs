//! Step performance index of any control law written as an equivalent state feedback.
//!
//! For `u = K x̂` (thesis sign) the closed loop is `x̂' = (A + b K) x̂` and the cost
//! `J = ∫0^∞ ( x̂ᵀ Q x̂ + r u² ) dt` of the free response from x̂(0) is
//! `J = x̂(0)ᵀ S x̂(0)`, with S the solution of the Lyapunov equation (thesis Appendix 3,
//! the step of Kleinman's iteration)
//!
//! ```text
//!     (A + b K)ᵀ S + S (A + b K) + Q + Kᵀ r K = 0.
//! ```
//!
//! No ½ factor (docs/model.md section 1.2).

use nalgebra::DMatrix;

use super::poles::{eigenvalue_poles, ClosedLoopPole};
use super::DesignError;
use crate::linalg::lyapunov::solve_lyapunov;

/// A state feedback evaluated under a quadratic cost.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct FeedbackEvaluation {
    /// The gain K (thesis sign, u = +K x̂; N/m for displacements, N·s/m for velocities).
    pub gain: Vec<f64>,
    /// Poles of A + b K (rad/s), sorted by real part.
    #[cfg_attr(feature = "serde", serde(rename = "poles"))]
    pub closed_loop_poles: Vec<ClosedLoopPole>,
    /// S of `(A + bK)ᵀ S + S (A + bK) + Q + Kᵀ r K = 0` (symmetric, n × n).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub cost_matrix: DMatrix<f64>,
    /// J = x̂(0)ᵀ S x̂(0) (units of the cost; m² times the weights' 1/m²).
    pub performance_index: f64,
}

/// `found == expected`, or a `DimensionMismatch` naming `what`.
fn require_size(what: &'static str, expected: usize, found: usize) -> Result<(), DesignError> {
    if found == expected {
        Ok(())
    } else {
        Err(DesignError::DimensionMismatch {
            what,
            expected,
            found,
        })
    }
}

/// The closed-loop state matrix A + b K for the single-input law u = +K x̂.
pub fn closed_loop_state_matrix(
    state_matrix: &DMatrix<f64>,
    input_matrix: &DMatrix<f64>,
    gain: &[f64],
) -> Result<DMatrix<f64>, DesignError> {
    let n = state_matrix.nrows();
    require_size("state matrix (columns)", n, state_matrix.ncols())?;
    require_size(
        "input matrix (columns, must be one)",
        1,
        input_matrix.ncols(),
    )?;
    require_size("input matrix (rows)", n, input_matrix.nrows())?;
    require_size("gain", n, gain.len())?;
    if let Some(&value) = gain.iter().find(|v| !v.is_finite()) {
        return Err(DesignError::NonFinite {
            what: "gain",
            value,
        });
    }
    let k = DMatrix::from_row_slice(1, n, gain);
    Ok(state_matrix + input_matrix * k)
}

/// Percentage by which `performance_index` exceeds `optimal_performance_index`:
/// `100 (J / J_opt − 1)`.
pub fn increase_percent(performance_index: f64, optimal_performance_index: f64) -> f64 {
    100.0 * (performance_index / optimal_performance_index - 1.0)
}

/// Evaluate the law `u = K x̂` (thesis sign): closed-loop poles and the step performance
/// index `J = x̂(0)ᵀ S x̂(0)` with `(A + bK)ᵀ S + S (A + bK) + Q + Kᵀ r K = 0`
/// (thesis eq 2.6 without the ½, solved by a Lyapunov equation, not by simulation).
///
/// `control_weight` is r (1/N²). Errors if the closed loop is unstable (the index would be
/// infinite) or the data have the wrong sizes.
pub fn evaluate_state_feedback(
    state_matrix: &DMatrix<f64>,
    input_matrix: &DMatrix<f64>,
    state_weight: &DMatrix<f64>,
    control_weight: f64,
    gain: &[f64],
    initial_state: &[f64],
) -> Result<FeedbackEvaluation, DesignError> {
    evaluate_named(
        state_matrix,
        input_matrix,
        state_weight,
        control_weight,
        gain,
        initial_state,
        "given state feedback",
    )
}

/// [`evaluate_state_feedback`] with the law's name for the errors.
pub(crate) fn evaluate_named(
    state_matrix: &DMatrix<f64>,
    input_matrix: &DMatrix<f64>,
    state_weight: &DMatrix<f64>,
    control_weight: f64,
    gain: &[f64],
    initial_state: &[f64],
    law: &str,
) -> Result<FeedbackEvaluation, DesignError> {
    let n = state_matrix.nrows();
    require_size("state weight Q (rows)", n, state_weight.nrows())?;
    require_size("state weight Q (columns)", n, state_weight.ncols())?;
    require_size("initial state", n, initial_state.len())?;
    if !control_weight.is_finite() {
        return Err(DesignError::NonFinite {
            what: "control weight r",
            value: control_weight,
        });
    }
    let a_cl = closed_loop_state_matrix(state_matrix, input_matrix, gain)?;
    let closed_loop_poles = eigenvalue_poles(&a_cl, law)?;
    if let Some(p) = closed_loop_poles.iter().find(|p| !p.is_stable()) {
        return Err(DesignError::UnstableClosedLoop {
            law: law.to_string(),
            re: p.re,
            im: p.im,
        });
    }
    let k = DMatrix::from_row_slice(1, n, gain);
    let weight = state_weight + k.transpose() * &k * control_weight;
    let weight = crate::linalg::symmetric_part(&weight);
    let cost_matrix = solve_lyapunov(&a_cl, &weight).map_err(|source| DesignError::Lyapunov {
        law: law.to_string(),
        source,
    })?;
    let x0 = nalgebra::DVector::from_column_slice(initial_state);
    let performance_index = (x0.transpose() * &cost_matrix * &x0)[(0, 0)];
    Ok(FeedbackEvaluation {
        gain: gain.to_vec(),
        closed_loop_poles,
        cost_matrix,
        performance_index,
    })
}
