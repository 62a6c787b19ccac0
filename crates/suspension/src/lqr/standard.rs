//! Standard-form LQR of the quarter car (thesis eq 2.5–2.12, 4.1–4.3; docs/model.md section 1.2).
//!
//! ```text
//!     J = ∫0^∞ ( r u² + q1 (x1 − x0)² + q2 (x1 − x2)² ) dt           (thesis eq 2.12)
//!     P A + Aᵀ P − P b r⁻¹ bᵀ P + Q = 0,   K = −r⁻¹ bᵀ P,   u = K x̂   (thesis eq 2.7–2.8)
//! ```

use nalgebra::DMatrix;

use super::performance::evaluate_named;
use super::poles::{eigenvalue_poles, ClosedLoopPole};
use super::{check_weight_positive_semidefinite, DesignError, OUT_OF_RANGE_HINT};
use crate::params::LqrWeights;
use crate::quarter_car::QuarterCar;
use crate::riccati::{solve_care, CareOptions, CareSolution};

/// Name of this design in errors.
const DESIGN: &str = "standard LQR";

/// The standard-form LQR design.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct StandardLqr {
    /// The weights q1 (1/m²), q2 (1/m²), r (1/N²).
    pub weights: LqrWeights,
    /// State matrix A of the LQR coordinates x̂ = [x1 − x0, x2 − x0, x3, x4] (4 × 4).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub state_matrix: DMatrix<f64>,
    /// Input vector b (4 × 1; 1/kg).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub input_matrix: DMatrix<f64>,
    /// State weight Q (4 × 4; 1/m² on displacements), from [`standard_state_weight`].
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub state_weight: DMatrix<f64>,
    /// Control weight r (1/N²).
    pub control_weight: f64,
    /// Optimal gain K = −r⁻¹ bᵀ P in the thesis sign, u = +K x̂ (thesis eq 2.8, 4.3):
    /// [N/m on x1 − x0, N/m on x2 − x0, N·s/m on x3, N·s/m on x4].
    #[cfg_attr(feature = "serde", serde(rename = "k"))]
    pub gain: Vec<f64>,
    /// The Riccati solution P (`riccati.x`) with the solver's diagnostics. Note its `gain`
    /// field uses the solver's sign (u = −K x); [`StandardLqr::gain`] is the thesis's.
    pub riccati: CareSolution,
    /// Poles of A + b K (rad/s), sorted by real part.
    #[cfg_attr(feature = "serde", serde(rename = "poles"))]
    pub closed_loop_poles: Vec<ClosedLoopPole>,
    /// Initial state of the unit road step, x̂(0) = [−1, −1, 0, 0] (m, m, m/s, m/s).
    pub initial_state: Vec<f64>,
    /// Step performance index J = x̂(0)ᵀ P x̂(0) (no ½ factor; docs/model.md section 1.2).
    pub performance_index: f64,
}

impl StandardLqr {
    /// ‖Aᵀ P + P A − P b r⁻¹ bᵀ P + Q‖_F / ‖P‖_F reported by the Riccati solver.
    pub fn riccati_relative_residual(&self) -> f64 {
        self.riccati.diagnostics.relative_residual
    }

    /// The Riccati solution P (4 × 4, symmetric; units of the cost per m²).
    pub fn riccati_solution(&self) -> &DMatrix<f64> {
        &self.riccati.x
    }

    /// The gain K with its labels ([`super::labels::STANDARD_GAIN`]): k1..k4.
    pub fn labelled_gain(&self) -> impl Iterator<Item = (&'static super::GainLabel, f64)> + '_ {
        super::labels::pair(&super::labels::STANDARD_GAIN, &self.gain)
    }
}

/// The state weight of thesis eq 2.12 in the coordinates x̂:
///
/// ```text
///     Q = [ q1+q2  −q2  0  0 ]
///         [ −q2     q2  0  0 ]
///         [ 0       0   0  0 ]
///         [ 0       0   0  0 ]
/// ```
pub fn standard_state_weight(weights: &LqrWeights) -> DMatrix<f64> {
    let q1 = weights.road_holding;
    let q2 = weights.suspension_travel;
    let mut q = DMatrix::zeros(4, 4);
    q[(0, 0)] = q1 + q2;
    q[(0, 1)] = -q2;
    q[(1, 0)] = -q2;
    q[(1, 1)] = q2;
    q
}

/// Standard LQR of `vehicle` (thesis eq 2.5–2.12, 4.1–4.3) with the exact matrices of
/// [`QuarterCar::state_matrix`] and [`QuarterCar::input_matrix`].
pub fn design_standard(
    vehicle: &QuarterCar,
    weights: &LqrWeights,
) -> Result<StandardLqr, DesignError> {
    vehicle.validate("vehicle")?;
    design_standard_with_matrices(&vehicle.state_matrix(), &vehicle.input_matrix(), weights)
}

/// Standard LQR for given A (4 × 4) and b (4 × 1) in the coordinates x̂, e.g. the thesis's
/// rounded matrices of eq 4.2 ([`super::thesis::rounded_state_matrix`]).
///
/// Solves `P A + Aᵀ P − P b r⁻¹ bᵀ P + Q = 0` for the stabilising P and returns
/// K = −r⁻¹ bᵀ P (u = +K x̂), the closed-loop poles and J = x̂(0)ᵀ P x̂(0) with
/// x̂(0) = [−1, −1, 0, 0].
pub fn design_standard_with_matrices(
    state_matrix: &DMatrix<f64>,
    input_matrix: &DMatrix<f64>,
    weights: &LqrWeights,
) -> Result<StandardLqr, DesignError> {
    weights.validate("weights")?;
    if state_matrix.nrows() != 4 || state_matrix.ncols() != 4 {
        return Err(DesignError::DimensionMismatch {
            what: "state matrix A",
            expected: 4,
            found: state_matrix.nrows(),
        });
    }
    if input_matrix.nrows() != 4 || input_matrix.ncols() != 1 {
        return Err(DesignError::DimensionMismatch {
            what: "input matrix b",
            expected: 4,
            found: input_matrix.nrows(),
        });
    }
    let state_weight = standard_state_weight(weights);
    check_weight_positive_semidefinite(DESIGN, &state_weight)?;
    let control_weight = weights.control;
    let hint = if weights.suspension_travel == 0.0 {
        "every undamped mode of the quarter car must be seen by the cost: the body's \
         rigid-body motion is weighted only through the suspension-travel weight, so make \
         weights.q2 > 0"
    } else {
        // q2 > 0: the cost sees every mode, so a failure comes from the numbers.
        OUT_OF_RANGE_HINT
    };
    let solution = solve_lqr(
        DESIGN,
        hint,
        state_matrix,
        input_matrix,
        &state_weight,
        control_weight,
    )?;
    let initial_state = QuarterCar::unit_step_initial_state();
    let p = &solution.riccati.x;
    let performance_index = (initial_state.transpose() * p * &initial_state)[(0, 0)];
    Ok(StandardLqr {
        weights: *weights,
        state_matrix: state_matrix.clone(),
        input_matrix: input_matrix.clone(),
        state_weight,
        control_weight,
        gain: solution.gain,
        riccati: solution.riccati,
        closed_loop_poles: solution.closed_loop_poles,
        initial_state: initial_state.iter().copied().collect(),
        performance_index,
    })
}

/// A solved single-input LQR in the thesis sign.
pub(crate) struct LqrSolution {
    pub gain: Vec<f64>,
    pub riccati: CareSolution,
    pub closed_loop_poles: Vec<ClosedLoopPole>,
}

/// Solve the CARE for a single-input LQR, convert the gain to the thesis sign
/// (K = −r⁻¹ bᵀ P, u = +K x̂) and check that the closed loop is stable.
pub(crate) fn solve_lqr(
    design: &'static str,
    hint: &str,
    state_matrix: &DMatrix<f64>,
    input_matrix: &DMatrix<f64>,
    state_weight: &DMatrix<f64>,
    control_weight: f64,
) -> Result<LqrSolution, DesignError> {
    let r = DMatrix::from_element(1, 1, control_weight);
    let riccati = solve_care(
        state_matrix,
        input_matrix,
        state_weight,
        &r,
        &CareOptions::default(),
    )
    .map_err(|source| DesignError::Riccati {
        design,
        hint: hint.to_string(),
        source,
    })?;
    // Thesis sign: K = −r⁻¹ bᵀ P, computed from P rather than taken from the solver's
    // gain so that the convention does not depend on it.
    let gain_row = -(input_matrix.transpose() * &riccati.x) / control_weight;
    let gain: Vec<f64> = gain_row.iter().copied().collect();
    let a_cl = super::performance::closed_loop_state_matrix(state_matrix, input_matrix, &gain)?;
    let closed_loop_poles = eigenvalue_poles(&a_cl, design)?;
    if let Some(p) = closed_loop_poles.iter().find(|p| !p.is_stable()) {
        return Err(DesignError::NotStabilising {
            design,
            re: p.re,
            im: p.im,
            hint: hint.to_string(),
        });
    }
    Ok(LqrSolution {
        gain,
        riccati,
        closed_loop_poles,
    })
}

/// Evaluate any state feedback of the quarter car under this design's cost
/// (used by the sub-optimal and five-signal laws).
pub(crate) fn evaluate_under_standard_cost(
    lqr: &StandardLqr,
    gain: &[f64],
    law: &str,
) -> Result<super::performance::FeedbackEvaluation, DesignError> {
    evaluate_named(
        &lqr.state_matrix,
        &lqr.input_matrix,
        &lqr.state_weight,
        lqr.control_weight,
        gain,
        &lqr.initial_state,
        law,
    )
}
