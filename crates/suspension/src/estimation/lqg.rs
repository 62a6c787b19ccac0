//! The LQG law: the standard LQR's state feedback on the Kalman filter's estimate.
//!
//! With the thesis sign u = K x̂ (lqr module) and the filter x̂' = A x̂ + B u +
//! L (y − C x̂ − D u) (kalman module), the compensator from the measurements y to the
//! force u is
//!
//! ```text
//!     x̂' = (A + B K − L C − L D K) x̂ + L y,     u = K x̂                   (G.1)
//! ```
//!
//! (with the solver's sign K_s = −K this is the familiar A − B K_s − L C + L D K_s). The
//! closed loop of the plant and the compensator, of order 2n, in the states [x, x̂]:
//!
//! ```text
//!     [x ]'   [ A      B K         ] [x ]   [g]
//!     [x̂ ]  = [ L C    A + B K − L C ] [x̂ ] + [0] x0'                       (G.2)
//! ```
//!
//! whose eigenvalues are those of A + B K and of A − L C (the separation principle). It is
//! built as a [`LinearClosedLoop`] on the open loop F = [[A, 0], [L C, A − L C]],
//! G = [B; B] with the gain [0, K], so every linear analysis takes it. The estimator does
//! not see the road: its states are not driven by x0'.
//!
//! Doyle (1978) showed that such a loop has no guaranteed stability margins, unlike the
//! LQR's (Safonov & Athans 1977); loop-transfer recovery (Doyle & Stein 1979) designs the
//! filter for W + q² B Bᵀ, and as q → ∞ the loop transfer at the plant input tends to the
//! LQR's (analysis::margins shows both on this plant).

use nalgebra::DMatrix;

use super::kalman::{steady_state_kalman, KalmanFilter, MeasurementModel};
use super::settings::two_sided_intensity;
use super::EstimationError;
use crate::analysis::LinearClosedLoop;
use crate::lqr::poles::{eigenvalue_poles, ClosedLoopPole};
use crate::lqr::DesignReport;
use crate::params::Study;

/// The LQG law of a study: its measurement model, Kalman filter and compensator (G.1).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct LqgDesign {
    /// The sensors and disturbances.
    pub measurement: MeasurementModel,
    /// The Kalman filter.
    pub filter: KalmanFilter,
    /// K, the LQR gain on the estimate in the thesis sign, u = K x̂ (N/m, N/m, N·s/m,
    /// N·s/m).
    pub state_feedback_gain: Vec<f64>,
    /// The compensator's state matrix A + B K − L C − L D K of (G.1) (1/s, 1/s²).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub compensator_state_matrix: DMatrix<f64>,
    /// The eigenvalues of the closed loop (G.2) (rad/s): those of A + B K and A − L C.
    pub closed_loop_poles: Vec<ClosedLoopPole>,
    /// The fastest estimator pole |λ| / 2π (Hz), against the sensors' bandwidths: the
    /// continuous-time design assumes it well below them and below the sample rate.
    pub fastest_estimator_pole_hz: f64,
    /// The smallest bandwidth of the sensors used (Hz).
    pub smallest_sensor_bandwidth_hz: f64,
}

impl LqgDesign {
    /// The plant's state matrix A (4 × 4) and input matrix B (4 × 1) of `study`.
    fn plant(study: &Study) -> (DMatrix<f64>, DMatrix<f64>) {
        (study.vehicle.state_matrix(), study.vehicle.input_matrix())
    }

    /// The closed loop (G.2) as a [`LinearClosedLoop`] (module documentation), with the
    /// vehicle's body spring counted in u as for the other LQR laws.
    pub fn closed_loop(&self, study: &Study) -> Result<LinearClosedLoop, EstimationError> {
        let (f, g) = self.augmented_open_loop(study);
        let mut gain = vec![0.0; 8];
        gain[4..].copy_from_slice(&self.state_feedback_gain);
        Ok(LinearClosedLoop::from_augmented_feedback(
            &study.vehicle,
            &f,
            &g,
            &gain,
            study.vehicle.spring_stiffness,
            0.0,
        )?)
    }

    /// F = [[A, 0], [L C, A − L C]] and G = [B; B] of the module documentation.
    pub fn augmented_open_loop(&self, study: &Study) -> (DMatrix<f64>, DMatrix<f64>) {
        let (a, b) = Self::plant(study);
        let lc = &self.filter.gain * &self.measurement.output_matrix;
        let mut f = DMatrix::zeros(8, 8);
        f.view_mut((0, 0), (4, 4)).copy_from(&a);
        f.view_mut((4, 0), (4, 4)).copy_from(&lc);
        f.view_mut((4, 4), (4, 4)).copy_from(&(&a - &lc));
        let mut g = DMatrix::zeros(8, 1);
        g.view_mut((0, 0), (4, 1)).copy_from(&b);
        g.view_mut((4, 0), (4, 1)).copy_from(&b);
        (f, g)
    }

    /// The loop broken at the plant input u (the estimator keeps its own copy of the
    /// command, so the break is between the compensator's output and the plant): the
    /// realisation (A_L, B_L, C_L) of the return ratio L(s) = −K_c(s) P(s) with
    /// P(s) = C (sI − A)⁻¹ B + D and K_c(s) = K (sI − A_c)⁻¹ L of (G.1):
    /// A_L = [[A, 0], [L C, A_c]], B_L = [B; L D], C_L = −[0, K].
    pub fn loop_at_input(&self, study: &Study) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let (a, b) = Self::plant(study);
        let l = &self.filter.gain;
        let mut al = DMatrix::zeros(8, 8);
        al.view_mut((0, 0), (4, 4)).copy_from(&a);
        al.view_mut((4, 0), (4, 4))
            .copy_from(&(l * &self.measurement.output_matrix));
        al.view_mut((4, 4), (4, 4))
            .copy_from(&self.compensator_state_matrix);
        let mut bl = DMatrix::zeros(8, 1);
        bl.view_mut((0, 0), (4, 1)).copy_from(&b);
        bl.view_mut((4, 0), (4, 1))
            .copy_from(&(l * &self.measurement.feedthrough));
        let mut cl = DMatrix::zeros(1, 8);
        for (i, k) in self.state_feedback_gain.iter().enumerate() {
            cl[(0, 4 + i)] = -k;
        }
        (al, bl, cl)
    }
}

/// The LQG law of `study` on the standard LQR of `report` (its gain on the estimate), with
/// the sensors `study.sensors`, the disturbances `study.estimation`, and loop-transfer
/// recovery when `estimation.ltr_force_noise` > 0.
pub fn design_lqg(study: &Study, report: &DesignReport) -> Result<LqgDesign, EstimationError> {
    let q2 = two_sided_intensity(study.estimation.ltr_force_noise);
    design_lqg_with(study, &report.standard.gain, q2)
}

/// [`design_lqg`] with the state-feedback gain `gain` (thesis sign, 4 entries) and the
/// recovery intensity q² (N²·s) given.
pub fn design_lqg_with(
    study: &Study,
    gain: &[f64],
    recovery_intensity: f64,
) -> Result<LqgDesign, EstimationError> {
    if gain.len() != 4 || gain.iter().any(|v| !v.is_finite()) {
        return Err(EstimationError::NonFinite {
            what: "the state-feedback gain (4 finite entries)",
        });
    }
    let measurement =
        MeasurementModel::quarter_car(&study.vehicle, &study.sensors, &study.estimation)?;
    let (a, b) = LqgDesign::plant(study);
    let filter = steady_state_kalman(&a, &b, &measurement, recovery_intensity)?;
    let k = DMatrix::from_row_slice(1, 4, gain);
    let l = &filter.gain;
    let compensator_state_matrix =
        &a + &b * &k - l * &measurement.output_matrix - l * &measurement.feedthrough * &k;
    let fastest_estimator_pole_hz = filter
        .error_poles
        .iter()
        .map(|p| p.natural_frequency_hz())
        .fold(0.0, f64::max);
    let smallest_sensor_bandwidth_hz = measurement
        .sensors
        .iter()
        .map(|s| study.sensors.bandwidth_hz(*s))
        .fold(f64::INFINITY, f64::min);
    let mut design = LqgDesign {
        measurement,
        filter,
        state_feedback_gain: gain.to_vec(),
        compensator_state_matrix,
        closed_loop_poles: Vec::new(),
        fastest_estimator_pole_hz,
        smallest_sensor_bandwidth_hz,
    };
    let cl = design.closed_loop(study)?;
    design.closed_loop_poles = eigenvalue_poles(&cl.state_matrix, "LQG")?;
    Ok(design)
}
