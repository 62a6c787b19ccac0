//! Closed-loop poles with their natural frequency and damping ratio.

use nalgebra::linalg::Schur;
use nalgebra::{Complex, DMatrix};

use super::DesignError;

/// One closed-loop pole λ (an eigenvalue of the closed-loop state matrix).
///
/// With the `serde` feature it serialises as `{ "re", "im", "natural_frequency_rad_per_s",
/// "natural_frequency_hz", "damping_ratio" }`: the fields and [`Self::natural_frequency_hz`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, schemars::JsonSchema),
    serde(into = "PoleRecord")
)]
pub struct ClosedLoopPole {
    /// Re λ (rad/s).
    pub re: f64,
    /// Im λ (rad/s).
    pub im: f64,
    /// Natural frequency ωn = |λ| (rad/s).
    pub natural_frequency_rad_per_s: f64,
    /// Damping ratio ζ = −Re λ / |λ| (dimensionless; 1 for a stable real pole, 0 for a pole
    /// on the imaginary axis, taken as 0 for a pole at the origin).
    pub damping_ratio: f64,
}

impl ClosedLoopPole {
    /// The pole at `eigenvalue` (rad/s).
    pub fn from_eigenvalue(eigenvalue: Complex<f64>) -> Self {
        let natural_frequency_rad_per_s = eigenvalue.norm();
        let damping_ratio = if natural_frequency_rad_per_s > 0.0 {
            -eigenvalue.re / natural_frequency_rad_per_s
        } else {
            0.0
        };
        Self {
            re: eigenvalue.re,
            im: eigenvalue.im,
            natural_frequency_rad_per_s,
            damping_ratio,
        }
    }

    /// The pole as a complex number (rad/s).
    pub fn as_complex(&self) -> Complex<f64> {
        Complex::new(self.re, self.im)
    }

    /// Natural frequency ωn / 2π (Hz).
    pub fn natural_frequency_hz(&self) -> f64 {
        self.natural_frequency_rad_per_s / (2.0 * std::f64::consts::PI)
    }

    /// Whether the pole is in the open left half plane (Re λ < 0).
    pub fn is_stable(&self) -> bool {
        self.re < 0.0
    }
}

/// The serialised form of a [`ClosedLoopPole`]: its fields and its natural frequency in Hz.
#[cfg(feature = "serde")]
#[derive(serde::Serialize, schemars::JsonSchema)]
struct PoleRecord {
    /// Re λ (rad/s).
    re: f64,
    /// Im λ (rad/s).
    im: f64,
    /// ωn = |λ| (rad/s).
    natural_frequency_rad_per_s: f64,
    /// ωn / 2π (Hz).
    natural_frequency_hz: f64,
    /// ζ = −Re λ / |λ| (dimensionless).
    damping_ratio: f64,
}

#[cfg(feature = "serde")]
impl From<ClosedLoopPole> for PoleRecord {
    fn from(p: ClosedLoopPole) -> Self {
        Self {
            re: p.re,
            im: p.im,
            natural_frequency_rad_per_s: p.natural_frequency_rad_per_s,
            natural_frequency_hz: p.natural_frequency_hz(),
            damping_ratio: p.damping_ratio,
        }
    }
}

/// Most QR sweeps the Schur decomposition may take before the eigenvalues are declared
/// not computable (a 5 × 5 matrix needs a few dozen).
const SCHUR_MAX_ITERATIONS: usize = 10_000;

/// Eigenvalues of a square matrix (rad/s for a closed-loop state matrix), sorted by real
/// part, most negative first, and for a conjugate pair the positive imaginary part first.
/// `law` names the law in the error.
pub fn eigenvalue_poles(
    state_matrix: &DMatrix<f64>,
    law: &str,
) -> Result<Vec<ClosedLoopPole>, DesignError> {
    if state_matrix.iter().any(|v| !v.is_finite()) {
        return Err(DesignError::EigenvaluesFailed {
            law: law.to_string(),
        });
    }
    let schur = Schur::try_new(state_matrix.clone(), f64::EPSILON, SCHUR_MAX_ITERATIONS)
        .ok_or_else(|| DesignError::EigenvaluesFailed {
            law: law.to_string(),
        })?;
    let mut poles: Vec<ClosedLoopPole> = schur
        .complex_eigenvalues()
        .iter()
        .map(|&e| ClosedLoopPole::from_eigenvalue(e))
        .collect();
    poles.sort_by(|a, b| a.re.total_cmp(&b.re).then(b.im.total_cmp(&a.im)));
    Ok(poles)
}

/// Closed-loop poles of `ẋ = (A + b K) x` (thesis sign: u = +K x), sorted as
/// [`eigenvalue_poles`].
pub fn closed_loop_poles(
    state_matrix: &DMatrix<f64>,
    input_matrix: &DMatrix<f64>,
    gain: &[f64],
) -> Result<Vec<ClosedLoopPole>, DesignError> {
    let a_cl = super::performance::closed_loop_state_matrix(state_matrix, input_matrix, gain)?;
    eigenvalue_poles(&a_cl, "state feedback")
}
