//! Sensors and state estimation: the measurement model of the quarter car, the
//! steady-state Kalman filter and the LQG law.
//!
//! * [`settings`]: the sensors (`sensors.*`) and the noise the filter is designed for
//!   (`estimation.*`).
//! * [`kalman`]: the measurement model y = C x + D u + H w + v and the steady-state
//!   Kalman filter (the dual CARE, correlated noise, PBH detectability).
//! * [`lqg`]: the LQG compensator, its closed loop of order 2n and its loop at the plant
//!   input; loop-transfer recovery (Doyle & Stein 1979).

pub mod settings;

pub use settings::{two_sided_intensity, EstimationSettings, Sensor, SensorSet, SensorSettings};
pub mod kalman;
pub mod lqg;

pub use kalman::{check_detectable, steady_state_kalman, KalmanFilter, MeasurementModel};
pub use lqg::{design_lqg, design_lqg_with, LqgDesign};

use crate::lqr::DesignError;
use crate::params::ParameterError;
use crate::riccati::CareError;

/// Why no estimator or LQG law could be designed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EstimationError {
    /// A parameter is out of range.
    #[error("invalid parameter: {0}")]
    Parameter(#[from] ParameterError),
    /// A mode on or right of the imaginary axis is not seen by the sensors.
    #[error(
        "the sensors ({sensors}) do not observe the mode at {re:e} {im:+e}j rad/s \
         (PBH test: σ_min[A − λI; C] / ‖A‖_F = {pbh_ratio:e} ≤ 1e-8), so no estimator \
         converges; add the travel sensor (sensors.set = \"travel-body\")"
    )]
    Undetectable {
        /// Re λ of the mode (1/s).
        re: f64,
        /// Im λ (rad/s).
        im: f64,
        /// The PBH ratio (dimensionless).
        pbh_ratio: f64,
        /// The sensors, comma separated.
        sensors: String,
    },
    /// The measurement noise intensity V is not positive definite.
    #[error(
        "the measurement noise intensity V is not positive definite: every sensor needs noise > 0"
    )]
    SingularMeasurementNoise,
    /// The filter's Riccati equation failed.
    #[error("the Kalman filter's Riccati equation: {0}")]
    Care(#[from] CareError),
    /// A design step failed.
    #[error("{0}")]
    Design(#[from] DesignError),
    /// The error dynamics A − L C are not stable (never expected of a stabilising
    /// solution; kept as a check).
    #[error("the estimator's error dynamics have the pole {re:e} {im:+e}j with Re ≥ 0")]
    UnstableEstimator {
        /// Re (1/s).
        re: f64,
        /// Im (rad/s).
        im: f64,
    },
    /// Inconsistent matrix sizes.
    #[error("the plant and measurement matrices have inconsistent sizes")]
    Dimensions,
    /// A value is not finite.
    #[error("{what} is not finite")]
    NonFinite {
        /// What.
        what: &'static str,
    },
}
