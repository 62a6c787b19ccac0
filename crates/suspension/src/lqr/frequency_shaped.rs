//! Frequency-shaped LQR (thesis eq 2.26–2.43, 4.8–4.10; docs/model.md section 1.5).
//!
//! The state is augmented with x5 = ∫ (x2 − x1) dt (thesis eq 2.32), x̂a = [x̂, x5]. A
//! conceptual PID filter on the suspension travel y1 = x2 − x1 has output
//! `y2 = Kp y1 + Ki ∫ y1 dt + Kd y1' = c x̂a` with `c = [−Kp, Kp, −Kd, Kd, Ki]`, and the cost
//!
//! ```text
//!     J = ∫0^∞ ( R u² + q1 x̂1² + q2 (x2 − x1)² + q3 y2² ) dt          (thesis eq 2.39)
//! ```
//!
//! is a standard LQR cost of (Fa, Ga). The optimal law u = Ka x̂a is written in physical
//! signals (thesis eq 2.37), with φ = λ + K1 + K2:
//!
//! ```text
//!     u = C1 x1'' + C2 (x2 − x1) + C3 x3 + C4 (x4 − x3) + C5 ∫ (x2 − x1) dt
//!     C1 = −(K1 + K2) M1/φ   C2 = λ K2/φ   C3 = λ (K3 + K4)/φ   C4 = λ K4/φ   C5 = λ K5/φ
//! ```

use nalgebra::DMatrix;

use super::performance::{evaluate_named, increase_percent};
use super::poles::ClosedLoopPole;
use super::standard::solve_lqr;
use super::{check_weight_positive_semidefinite, thesis, DesignError};
use crate::params::{FrequencyShapedSettings, PidFilter};
use crate::quarter_car::QuarterCar;

/// Name of this design in errors.
const DESIGN: &str = "frequency-shaped LQR";

/// The frequency-shaped LQR design.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct FrequencyShapedLqr {
    /// The filter and weights.
    pub settings: FrequencyShapedSettings,
    /// Augmented state matrix Fa (5 × 5) of x̂a = [x1 − x0, x2 − x0, x3, x4, ∫(x2 − x1) dt].
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub state_matrix: DMatrix<f64>,
    /// Augmented input vector Ga (5 × 1; 1/kg).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub input_matrix: DMatrix<f64>,
    /// Filter output row c with y2 = c x̂a: [−Kp, Kp, −Kd, Kd, Ki].
    pub filter_output_vector: Vec<f64>,
    /// State weight Q = q3 c cᵀ + q1 on (1,1) + q2 on the (x2 − x1) block (5 × 5; thesis eq 4.9).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub state_weight: DMatrix<f64>,
    /// Control weight R (1/N²).
    pub control_weight: f64,
    /// Riccati solution with the solver's diagnostics (its `gain` is in the solver's sign,
    /// u = −K x).
    pub riccati: crate::riccati::CareSolution,
    /// Optimal gain Ka in the thesis sign, u = +Ka x̂a (N/m, N/m, N·s/m, N·s/m, N/(m·s)).
    #[cfg_attr(feature = "serde", serde(rename = "k"))]
    pub gain: Vec<f64>,
    /// φ = λ + K1 + K2 (N/m).
    pub phi: f64,
    /// C1..C5 of the physical-signal law (thesis eq 2.37): [kg on x1'', N/m on x2 − x1,
    /// N·s/m on x3, N·s/m on x4 − x3, N/(m·s) on ∫(x2 − x1) dt].
    #[cfg_attr(feature = "serde", serde(rename = "c"))]
    pub coefficients: Vec<f64>,
    /// The actuator's (x2 − x1) coefficient when the body springs supply ks (x1 − x2):
    /// C2 + ks (N/m).
    pub actuator_relative_displacement_coefficient: f64,
    /// Poles of Fa + Ga Ka (rad/s), sorted by real part.
    #[cfg_attr(feature = "serde", serde(rename = "poles"))]
    pub closed_loop_poles: Vec<ClosedLoopPole>,
    /// Initial state of the unit road step, x̂a(0) = [−1, −1, 0, 0, 0].
    pub initial_state: Vec<f64>,
    /// Step performance index J = x̂a(0)ᵀ P x̂a(0) under the eq-2.39 cost (no ½ factor).
    pub performance_index: f64,
}

impl FrequencyShapedLqr {
    /// ‖residual‖_F / ‖P‖_F reported by the Riccati solver.
    pub fn riccati_relative_residual(&self) -> f64 {
        self.riccati.diagnostics.relative_residual
    }

    /// The gain Ka with its labels ([`super::labels::FREQUENCY_SHAPED_GAIN`]): K1..K5.
    pub fn labelled_gain(&self) -> impl Iterator<Item = (&'static super::GainLabel, f64)> + '_ {
        super::labels::pair(&super::labels::FREQUENCY_SHAPED_GAIN, &self.gain)
    }

    /// C1..C5 with their labels ([`super::labels::FREQUENCY_SHAPED_COEFFICIENTS`]).
    pub fn labelled_coefficients(
        &self,
    ) -> impl Iterator<Item = (&'static super::GainLabel, f64)> + '_ {
        super::labels::pair(
            &super::labels::FREQUENCY_SHAPED_COEFFICIENTS,
            &self.coefficients,
        )
    }
}

impl PhysicalSignalLaw {
    /// C1..C5 with their labels ([`super::labels::FREQUENCY_SHAPED_COEFFICIENTS`]).
    pub fn labelled_coefficients(
        &self,
    ) -> impl Iterator<Item = (&'static super::GainLabel, f64)> + '_ {
        super::labels::pair(
            &super::labels::FREQUENCY_SHAPED_COEFFICIENTS,
            &self.coefficients,
        )
    }
}

/// A law in the physical signals of thesis eq 2.37, evaluated under the eq-2.39 cost.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct PhysicalSignalLaw {
    /// C1..C5 (kg, N/m, N·s/m, N·s/m, N/(m·s)), as in [`FrequencyShapedLqr::coefficients`].
    #[cfg_attr(feature = "serde", serde(rename = "c"))]
    pub coefficients: Vec<f64>,
    /// Loop factor 1 + C1/M1 of the axle-acceleration feedback (dimensionless).
    pub loop_factor: f64,
    /// Equivalent state feedback (thesis sign, u = +K x̂a) from solving the algebraic loop.
    pub equivalent_gain: Vec<f64>,
    /// The actuator's (x2 − x1) coefficient when the body springs supply ks: C2 + ks (N/m).
    pub actuator_relative_displacement_coefficient: f64,
    /// Poles of Fa + Ga K (rad/s), sorted by real part.
    #[cfg_attr(feature = "serde", serde(rename = "poles"))]
    pub closed_loop_poles: Vec<ClosedLoopPole>,
    /// Step performance index under the eq-2.39 cost (no ½ factor).
    pub performance_index: f64,
    /// The optimum's index.
    pub optimal_performance_index: f64,
    /// 100 (J / J_opt − 1) (%).
    pub increase_percent: f64,
}

/// The computed frequency-shaped LQR and the thesis's printed eq-4.10 law.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct FrequencyShapedDesign {
    /// The stabilising-solution design.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub optimal: FrequencyShapedLqr,
    /// The thesis's printed law (eq 4.10, [`thesis::FREQUENCY_SHAPED_COEFFICIENTS`]),
    /// labelled as the thesis's (docs/errata.md erratum 1.5), evaluated under the same cost; an
    /// error where it does not stabilise the study's vehicle.
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::ok_or_error"),
        schemars(with = "crate::linalg::serialization::OrError<PhysicalSignalLaw>")
    )]
    pub thesis_printed: Result<PhysicalSignalLaw, DesignError>,
}

/// Augmented state matrix Fa of thesis eq 2.34 (5 × 5): A of the quarter car with the row
/// x5' = x2 − x1 = −x̂1 + x̂2.
pub fn frequency_shaped_state_matrix(vehicle: &QuarterCar) -> DMatrix<f64> {
    let mut fa = DMatrix::zeros(5, 5);
    fa.view_mut((0, 0), (4, 4))
        .copy_from(&vehicle.state_matrix());
    fa[(4, 0)] = -1.0;
    fa[(4, 1)] = 1.0;
    fa
}

/// Augmented input vector Ga (5 × 1): [0, 0, −1/M1, 1/M2, 0].
pub fn frequency_shaped_input_matrix(vehicle: &QuarterCar) -> DMatrix<f64> {
    let mut ga = DMatrix::zeros(5, 1);
    ga.view_mut((0, 0), (4, 1))
        .copy_from(&vehicle.input_matrix());
    ga
}

/// The filter output row c with `y2 = Kp y1 + Ki ∫ y1 dt + Kd y1' = c x̂a`, y1 = x2 − x1
/// (thesis eq 2.33, 2.38): `c = [−Kp, Kp, −Kd, Kd, Ki]`.
pub fn filter_output_vector(filter: &PidFilter) -> [f64; 5] {
    let (kp, ki, kd) = (filter.proportional, filter.integral, filter.derivative);
    [-kp, kp, -kd, kd, ki]
}

/// State weight of the eq-2.39 cost (thesis eq 4.9):
/// `Q = q3 c cᵀ + q1 e1 e1ᵀ + q2 h hᵀ`, h = [−1, 1, 0, 0, 0].
pub fn frequency_shaped_state_weight(settings: &FrequencyShapedSettings) -> DMatrix<f64> {
    let c = nalgebra::DVector::from_column_slice(&filter_output_vector(&settings.filter));
    let h = nalgebra::DVector::from_column_slice(&[-1.0, 1.0, 0.0, 0.0, 0.0]);
    let mut q = &c * c.transpose() * settings.filtered_travel
        + &h * h.transpose() * settings.suspension_travel;
    q[(0, 0)] += settings.road_holding;
    q
}

/// C1..C5 of thesis eq 2.37 from the gain Ka (thesis sign), with φ = λ + K1 + K2:
/// `C1 = −(K1 + K2) M1/φ`, `C2 = λ K2/φ`, `C3 = λ (K3 + K4)/φ`, `C4 = λ K4/φ`,
/// `C5 = λ K5/φ`. Errors if φ = 0.
pub fn physical_coefficients_from_gain(
    vehicle: &QuarterCar,
    gain: &[f64],
) -> Result<Vec<f64>, DesignError> {
    let [k1, k2, k3, k4, k5] = five_entries(gain, "frequency-shaped gain")?;
    let (m1, lambda) = (vehicle.axle_mass, vehicle.tyre_stiffness);
    let phi = lambda + k1 + k2;
    if phi.abs() <= 4.0 * f64::EPSILON * lambda.abs().max(k1.abs()).max(k2.abs()) {
        return Err(DesignError::SingularPhysicalForm { phi });
    }
    Ok(vec![
        -(k1 + k2) * m1 / phi,
        lambda * k2 / phi,
        lambda * (k3 + k4) / phi,
        lambda * k4 / phi,
        lambda * k5 / phi,
    ])
}

/// Equivalent state feedback of the physical-signal law of thesis eq 2.37, solving its
/// algebraic loop exactly. With x1'' = (−λ x̂1 − u)/M1 and x2 − x1 = x̂2 − x̂1:
///
/// ```text
///     u (1 + C1/M1) = (−C1 λ/M1 − C2) x̂1 + C2 x̂2 + (C3 − C4) x3 + C4 x4 + C5 x5
/// ```
///
/// so `K = [−C1 λ/M1 − C2, C2, C3 − C4, C4, C5] / (1 + C1/M1)` (thesis sign). Errors if
/// 1 + C1/M1 = 0.
pub fn gain_from_physical_coefficients(
    vehicle: &QuarterCar,
    coefficients: &[f64],
) -> Result<Vec<f64>, DesignError> {
    let [c1, c2, c3, c4, c5] = five_entries(coefficients, "physical-signal coefficients")?;
    let (m1, lambda) = (vehicle.axle_mass, vehicle.tyre_stiffness);
    let factor = 1.0 + c1 / m1;
    if factor.abs() <= 4.0 * f64::EPSILON * (c1 / m1).abs().max(1.0) {
        return Err(DesignError::SingularAlgebraicLoop {
            law: "physical-signal frequency-shaped law",
            loop_factor: factor,
            detail: "1 + C1/M1",
        });
    }
    Ok([-c1 * lambda / m1 - c2, c2, c3 - c4, c4, c5]
        .iter()
        .map(|v| v / factor)
        .collect())
}

/// Frequency-shaped LQR of `vehicle` (thesis eq 2.26–2.43, 4.8–4.10), and the thesis's
/// printed eq-4.10 law evaluated under the same cost.
pub fn design_frequency_shaped(
    vehicle: &QuarterCar,
    settings: &FrequencyShapedSettings,
) -> Result<FrequencyShapedDesign, DesignError> {
    vehicle.validate("vehicle")?;
    settings.validate("frequency_shaped")?;
    let state_matrix = frequency_shaped_state_matrix(vehicle);
    let input_matrix = frequency_shaped_input_matrix(vehicle);
    let state_weight = frequency_shaped_state_weight(settings);
    check_weight_positive_semidefinite(DESIGN, &state_weight)?;
    let control_weight = settings.control;
    let sees_every_mode = settings.suspension_travel > 0.0
        || (settings.filtered_travel > 0.0 && settings.filter.integral != 0.0);
    let hint = if sees_every_mode {
        super::OUT_OF_RANGE_HINT
    } else {
        "every undamped mode (the body's rigid-body motion, the axle and the integral \
         state ∫(x2 − x1) dt) must be seen by the cost: make frequency_shaped.q2 > 0, \
         or q3 > 0 with a filter whose ki ≠ 0"
    };
    let solution = solve_lqr(
        DESIGN,
        hint,
        &state_matrix,
        &input_matrix,
        &state_weight,
        control_weight,
    )?;
    let initial_state = vec![-1.0, -1.0, 0.0, 0.0, 0.0];
    let x0 = nalgebra::DVector::from_column_slice(&initial_state);
    let performance_index = (x0.transpose() * &solution.riccati.x * &x0)[(0, 0)];
    let coefficients = physical_coefficients_from_gain(vehicle, &solution.gain)?;
    let phi = vehicle.tyre_stiffness + solution.gain[0] + solution.gain[1];
    let optimal = FrequencyShapedLqr {
        settings: *settings,
        filter_output_vector: filter_output_vector(&settings.filter).to_vec(),
        control_weight,
        gain: solution.gain,
        phi,
        actuator_relative_displacement_coefficient: coefficients[1] + vehicle.spring_stiffness,
        coefficients,
        riccati: solution.riccati,
        closed_loop_poles: solution.closed_loop_poles,
        initial_state,
        performance_index,
        state_matrix,
        input_matrix,
        state_weight,
    };
    let thesis_printed =
        evaluate_physical_signal_law(vehicle, &optimal, &thesis::FREQUENCY_SHAPED_COEFFICIENTS);
    Ok(FrequencyShapedDesign {
        optimal,
        thesis_printed,
    })
}

/// Evaluate a physical-signal law C1..C5 (thesis eq 2.37) under the cost of `optimal`
/// (thesis eq 2.39): its equivalent state feedback, poles and step index.
pub fn evaluate_physical_signal_law(
    vehicle: &QuarterCar,
    optimal: &FrequencyShapedLqr,
    coefficients: &[f64],
) -> Result<PhysicalSignalLaw, DesignError> {
    let equivalent_gain = gain_from_physical_coefficients(vehicle, coefficients)?;
    let evaluation = evaluate_named(
        &optimal.state_matrix,
        &optimal.input_matrix,
        &optimal.state_weight,
        optimal.control_weight,
        &equivalent_gain,
        &optimal.initial_state,
        "physical-signal frequency-shaped law",
    )?;
    Ok(PhysicalSignalLaw {
        coefficients: coefficients.to_vec(),
        loop_factor: 1.0 + coefficients[0] / vehicle.axle_mass,
        equivalent_gain,
        actuator_relative_displacement_coefficient: coefficients[1] + vehicle.spring_stiffness,
        closed_loop_poles: evaluation.closed_loop_poles,
        performance_index: evaluation.performance_index,
        optimal_performance_index: optimal.performance_index,
        increase_percent: increase_percent(evaluation.performance_index, optimal.performance_index),
    })
}

/// The five entries of a frequency-shaped vector, checked.
fn five_entries(values: &[f64], what: &'static str) -> Result<[f64; 5], DesignError> {
    let entries: [f64; 5] = values
        .try_into()
        .map_err(|_| DesignError::DimensionMismatch {
            what,
            expected: 5,
            found: values.len(),
        })?;
    if let Some(&value) = entries.iter().find(|v| !v.is_finite()) {
        return Err(DesignError::NonFinite { what, value });
    }
    Ok(entries)
}
