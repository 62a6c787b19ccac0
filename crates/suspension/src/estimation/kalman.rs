//! The measurement model of the quarter car and the steady-state Kalman–Bucy filter.
//!
//! The plant with its disturbances and sensors (LQR coordinates x = [x1 − x0, x2 − x0,
//! x3, x4], force u, quarter_car module):
//!
//! ```text
//!     x' = A x + B u + G w,        y = C x + D u + H w + v,
//!     E[w wᵀ] = W δ,   E[v vᵀ] = Vs δ   (two-sided intensities, settings module)
//! ```
//!
//! with w = [road velocity x0', force error of the actuator] and G = [g, B], g = [−1, −1,
//! 0, 0]ᵀ. The travel sensor reads C = [1, −1, 0, 0], D = 0; the body accelerometer reads
//! x2'' = (u + w_f)/M2, so C = 0, D = 1/M2 and H = [0, 1/M2]; the axle accelerometer reads
//! x1'' = (−λ (x1 − x0) − u − w_f)/M1. The force error thus enters the accelerometers too:
//! the process and measurement noises are correlated, E[G w (H w + v)ᵀ] = N δ with
//!
//! ```text
//!     N = G W Hᵀ,    V = H W Hᵀ + Vs                                     (K.1)
//! ```
//!
//! The steady-state filter x̂' = A x̂ + B u + L (y − C x̂ − D u) with correlated noise
//! (Kwakernaak & Sivan 1972, section 4.3; Anderson & Moore 1979, section 5.5) has
//!
//! ```text
//!     Ā = A − N V⁻¹ C,   W̄ = G W Gᵀ − N V⁻¹ Nᵀ   (+ q² B Bᵀ, LTR)         (K.2)
//!     Ā P + P Āᵀ − P Cᵀ V⁻¹ C P + W̄ = 0                                 (K.3)
//!     L = (P Cᵀ + N) V⁻¹                                                 (K.4)
//! ```
//!
//! (K.3) is the dual of the LQR's CARE: [`solve_care`] with (Āᵀ, Cᵀ, W̄, V), whose
//! stabilising solution makes A − L C = Ā − P Cᵀ V⁻¹ C stable. P is the covariance of
//! the estimation error (m², m²/s, m²/s² in the state units). Loop-transfer recovery at
//! the plant input (Doyle & Stein 1979) adds the fictitious process noise q² B Bᵀ.
//!
//! A filter exists only if (A, C) is detectable. The quarter car's open loop has every
//! pole on the imaginary axis (the wheel hop ±j√(λ/M1) and the free body, a double pole
//! at 0), so each must be observable. The body accelerometer's row of C is zero (it sees
//! only the force), so accelerometers alone never observe the body's absolute motion:
//! integrating an accelerometer drifts. The travel sensor alone makes the quarter car
//! observable. [`check_detectable`] tests this by the PBH rank test (Hautus 1969) before
//! any solve, and names the mode.
//!
//! For a better-conditioned CARE the outputs are first scaled by exact powers of two to
//! about unit noise (the filter is unchanged: L = L_s S for y_s = S y).

use nalgebra::{Complex, DMatrix};

use super::settings::{two_sided_intensity, EstimationSettings, Sensor, SensorSettings};
use super::EstimationError;
use crate::lqr::poles::{eigenvalue_poles, ClosedLoopPole};
use crate::quarter_car::QuarterCar;
use crate::riccati::{solve_care, CareOptions};

/// The sensors of a plant with its disturbances (module documentation).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct MeasurementModel {
    /// The sensors, one per row of y.
    pub sensors: Vec<Sensor>,
    /// C (p × n): the outputs' dependence on the state (SI units of each sensor).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub output_matrix: DMatrix<f64>,
    /// D (p × m): the outputs' dependence on the force (1/kg for an accelerometer).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub feedthrough: DMatrix<f64>,
    /// G (n × q): how the disturbances w enter the state.
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub disturbance_input: DMatrix<f64>,
    /// H (p × q): how the disturbances enter the outputs.
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub disturbance_feedthrough: DMatrix<f64>,
    /// W (q × q): two-sided intensity of w (m²/s for the road velocity, N²·s for the
    /// force error).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub disturbance_intensity: DMatrix<f64>,
    /// Vs (p × p): two-sided intensity of the sensor noise v (each sensor's unit² · s).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub sensor_intensity: DMatrix<f64>,
}

impl MeasurementModel {
    /// The quarter car's sensors of `sensors.set`, with the road and force error of
    /// `estimation` (module documentation). Validates both settings.
    pub fn quarter_car(
        vehicle: &QuarterCar,
        sensors: &SensorSettings,
        estimation: &EstimationSettings,
    ) -> Result<Self, EstimationError> {
        vehicle.validate("vehicle")?;
        sensors.validate("sensors")?;
        estimation.validate("estimation")?;
        let list = sensors.set.sensors().to_vec();
        let p = list.len();
        let (m1, m2, lambda) = (vehicle.axle_mass, vehicle.body_mass, vehicle.tyre_stiffness);
        let mut c = DMatrix::zeros(p, 4);
        let mut d = DMatrix::zeros(p, 1);
        let mut h = DMatrix::zeros(p, 2);
        let mut vs = DMatrix::zeros(p, p);
        for (i, s) in list.iter().enumerate() {
            match s {
                Sensor::Travel => {
                    c[(i, 0)] = 1.0;
                    c[(i, 1)] = -1.0;
                }
                Sensor::BodyAcceleration => {
                    d[(i, 0)] = 1.0 / m2;
                    h[(i, 1)] = 1.0 / m2;
                }
                Sensor::AxleAcceleration => {
                    c[(i, 0)] = -lambda / m1;
                    d[(i, 0)] = -1.0 / m1;
                    h[(i, 1)] = -1.0 / m1;
                }
            }
            vs[(i, i)] = two_sided_intensity(sensors.noise_density(*s));
        }
        let b = vehicle.input_matrix();
        let mut g = DMatrix::zeros(4, 2);
        g[(0, 0)] = -1.0;
        g[(1, 0)] = -1.0;
        g.set_column(1, &b.column(0));
        let w = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&[
            estimation.road_velocity_intensity()?,
            two_sided_intensity(estimation.force_noise),
        ]));
        Ok(Self {
            sensors: list,
            output_matrix: c,
            feedthrough: d,
            disturbance_input: g,
            disturbance_feedthrough: h,
            disturbance_intensity: w,
            sensor_intensity: vs,
        })
    }

    /// Number of outputs p.
    pub fn outputs(&self) -> usize {
        self.output_matrix.nrows()
    }

    /// The correlated-noise data of (K.1): (G W Gᵀ, N, V).
    pub fn noise_intensities(&self) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let g = &self.disturbance_input;
        let h = &self.disturbance_feedthrough;
        let w = &self.disturbance_intensity;
        let process = symmetric(&(g * w * g.transpose()));
        let cross = g * w * h.transpose();
        let measurement = symmetric(&(h * w * h.transpose() + &self.sensor_intensity));
        (process, cross, measurement)
    }
}

/// A steady-state Kalman filter (module documentation).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct KalmanFilter {
    /// L (n × p), the filter gain of (K.4) (state units per sensor unit).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub gain: DMatrix<f64>,
    /// P (n × n), the stationary covariance of the estimation error (state units²).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub error_covariance: DMatrix<f64>,
    /// The eigenvalues of A − L C, the error dynamics (rad/s), sorted by real part.
    pub error_poles: Vec<ClosedLoopPole>,
    /// q² of loop-transfer recovery (N²·s); 0 without.
    pub recovery_intensity: f64,
    /// Relative residual of (K.3) as the Riccati solver reports it (scaled outputs).
    pub relative_residual: f64,
}

/// The PBH test of (A, C) at every eigenvalue with Re ≥ −1e−9 ‖A‖: the smallest singular
/// value of [A − λI; C] (C's rows scaled to ‖A‖_F, so the test does not depend on the
/// sensors' units) relative to ‖A‖_F must exceed 1e−8. Returns the first unobservable
/// mode as an error.
pub fn check_detectable(
    a: &DMatrix<f64>,
    c: &DMatrix<f64>,
    sensors: &[Sensor],
) -> Result<(), EstimationError> {
    let n = a.nrows();
    let scale = a.norm().max(f64::MIN_POSITIVE);
    let eig = crate::linalg::eigenvalues(a).ok_or(EstimationError::NonFinite {
        what: "the state matrix's eigenvalues",
    })?;
    let p = c.nrows();
    for lambda in eig {
        if lambda.re < -1e-9 * scale {
            continue;
        }
        let mut m = DMatrix::<Complex<f64>>::zeros(n + p, n);
        for i in 0..n {
            for j in 0..n {
                m[(i, j)] = Complex::new(a[(i, j)], 0.0);
            }
            m[(i, i)] -= lambda;
        }
        for i in 0..p {
            let row_norm = c.row(i).norm();
            let k = if row_norm > 0.0 {
                scale / row_norm
            } else {
                0.0
            };
            for j in 0..n {
                m[(n + i, j)] = Complex::new(k * c[(i, j)], 0.0);
            }
        }
        let sv = m.singular_values();
        let smallest = sv.iter().copied().fold(f64::INFINITY, f64::min);
        let ratio = smallest / scale;
        if !(ratio > 1e-8) {
            return Err(EstimationError::Undetectable {
                re: lambda.re,
                im: lambda.im,
                pbh_ratio: ratio,
                sensors: sensors
                    .iter()
                    .map(|s| s.key())
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
    }
    Ok(())
}

/// The steady-state Kalman filter of the plant (A, B) with `model`'s sensors; with
/// `recovery_intensity` q² > 0 (N²·s) the process noise gets q² B Bᵀ added (loop-transfer
/// recovery at the plant input, Doyle & Stein 1979).
pub fn steady_state_kalman(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    model: &MeasurementModel,
    recovery_intensity: f64,
) -> Result<KalmanFilter, EstimationError> {
    let n = a.nrows();
    if !(recovery_intensity.is_finite() && recovery_intensity >= 0.0) {
        return Err(EstimationError::NonFinite {
            what: "the recovery intensity q²",
        });
    }
    let p = model.outputs();
    if a.ncols() != n
        || b.nrows() != n
        || model.output_matrix.ncols() != n
        || model.disturbance_input.nrows() != n
        || model.feedthrough.nrows() != p
        || model.feedthrough.ncols() != b.ncols()
        || p == 0
    {
        return Err(EstimationError::Dimensions);
    }
    check_detectable(a, &model.output_matrix, &model.sensors)?;
    let (mut process, cross, measurement) = model.noise_intensities();
    process += b * b.transpose() * recovery_intensity;
    // Exact power-of-two output scaling to about unit measurement noise.
    let scales: Vec<f64> = (0..p)
        .map(|i| {
            let v = measurement[(i, i)];
            if v > 0.0 && v.is_finite() {
                (-0.5 * v.log2()).round().exp2()
            } else {
                1.0
            }
        })
        .collect();
    let s = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(scales));
    let cs = &s * &model.output_matrix;
    let ns = &cross * &s;
    let vs = symmetric(&(&s * &measurement * &s));
    let vs_inv = vs
        .clone()
        .cholesky()
        .ok_or(EstimationError::SingularMeasurementNoise)?
        .inverse();
    let a_bar = a - &ns * &vs_inv * &cs;
    let w_bar = symmetric(&(&process - &ns * &vs_inv * ns.transpose()));
    let care = solve_care(
        &a_bar.transpose(),
        &cs.transpose(),
        &w_bar,
        &vs,
        &CareOptions::default(),
    )?;
    let pcov = care.x;
    let gain = (&pcov * cs.transpose() + &ns) * &vs_inv * &s;
    if gain.iter().any(|v| !v.is_finite()) {
        return Err(EstimationError::NonFinite {
            what: "the Kalman gain",
        });
    }
    let error = a - &gain * &model.output_matrix;
    let error_poles = eigenvalue_poles(&error, "Kalman filter")?;
    if let Some(p) = error_poles.iter().find(|p| !p.is_stable()) {
        return Err(EstimationError::UnstableEstimator { re: p.re, im: p.im });
    }
    Ok(KalmanFilter {
        gain,
        error_covariance: pcov,
        error_poles,
        recovery_intensity,
        relative_residual: care.diagnostics.relative_residual,
    })
}

fn symmetric(m: &DMatrix<f64>) -> DMatrix<f64> {
    (m + m.transpose()) * 0.5
}
