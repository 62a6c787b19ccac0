//! Optimal law with five measured signals (thesis eq 2.22–2.25, 4.6, 4.7; docs/model.md section 1.4).
//!
//! Eliminating the road with the axle equation, `x1 − x0 = −(M1 x1'' + u)/λ`, gives a law
//! that is fully optimal without a road measurement:
//!
//! ```text
//!     u = ks (x1 − x2) + kd (x3 − x4) + kv x3 + ka x2'' + kb x1''
//!     x2'' = u / M2,   x1'' = ( λ (x0 − x1) − u ) / M1 = ( −λ x̂1 − u ) / M1
//!     φ = λ + k1 + k2
//!     ka = M2 (1 + ks φ / (λ k2))     kb = (k1 + k2) M1 ks / (λ k2)
//!     kd = k4 ks / k2                 kv = −(k3 + k4) ks / k2
//! ```
//!
//! The thesis prints kb = −5.325, which is `(k1 + k2) M1 ks / (k2 φ)` (φ where λ belongs);
//! the correct value is −7.145 (docs/errata.md erratum 1.4).

use super::performance::increase_percent;
use super::poles::ClosedLoopPole;
use super::standard::{evaluate_under_standard_cost, StandardLqr};
use super::sub_optimal::four_gains;
use super::{thesis, ActuatorForceLaw, DesignError};
use crate::params::require_positive;
use crate::quarter_car::QuarterCar;

/// Name of this law in errors.
const LAW: &str = "five-signal law";

/// Coefficients of the five-signal law (thesis eq 2.22).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct FiveSignalCoefficients {
    /// ks, spring stiffness on (x1 − x2) (N/m).
    #[cfg_attr(feature = "serde", serde(rename = "ks"))]
    pub spring_stiffness: f64,
    /// ka, gain on the body acceleration x2'' (N per m/s², i.e. kg).
    #[cfg_attr(feature = "serde", serde(rename = "ka"))]
    pub body_acceleration_gain: f64,
    /// kb, gain on the axle acceleration x1'' (N per m/s², i.e. kg).
    #[cfg_attr(feature = "serde", serde(rename = "kb"))]
    pub axle_acceleration_gain: f64,
    /// kd, gain on the relative velocity x3 − x4 (N·s/m).
    #[cfg_attr(feature = "serde", serde(rename = "kd"))]
    pub relative_velocity_gain: f64,
    /// kv, gain on the axle velocity x3 (N·s/m).
    #[cfg_attr(feature = "serde", serde(rename = "kv"))]
    pub axle_velocity_gain: f64,
}

impl FiveSignalCoefficients {
    /// ks, ka, kb, kd, kv with their labels ([`super::labels::FIVE_SIGNAL_COEFFICIENTS`]).
    pub fn labelled(&self) -> [(&'static super::GainLabel, f64); 5] {
        let l = &super::labels::FIVE_SIGNAL_COEFFICIENTS;
        [
            (&l[0], self.spring_stiffness),
            (&l[1], self.body_acceleration_gain),
            (&l[2], self.axle_acceleration_gain),
            (&l[3], self.relative_velocity_gain),
            (&l[4], self.axle_velocity_gain),
        ]
    }
}

/// A five-signal law with its equivalent state feedback and performance.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct FiveSignalLaw {
    /// ks, ka, kb, kd, kv.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub coefficients: FiveSignalCoefficients,
    /// Loop factor 1 − ka/M2 + kb/M1 of the acceleration feedback (dimensionless; equals
    /// −ks/k2 for the derived coefficients).
    pub loop_factor: f64,
    /// The actuator's force when the springs supply ks (x1 − x2):
    /// `u_act = (kd + kv) x3 − kd x4 + ka x2'' + kb x1''`.
    pub actuator: ActuatorForceLaw,
    /// Equivalent state feedback (thesis sign, u = +K x̂) from solving the algebraic loop
    /// (N/m, N/m, N·s/m, N·s/m); equals the LQR gain for the derived coefficients.
    pub equivalent_gain: Vec<f64>,
    /// Poles of A + b K (rad/s), sorted by real part.
    #[cfg_attr(feature = "serde", serde(rename = "poles"))]
    pub closed_loop_poles: Vec<ClosedLoopPole>,
    /// Step performance index under the standard LQR cost (no ½ factor).
    pub performance_index: f64,
    /// The optimum's index, x̂(0)ᵀ P x̂(0).
    pub optimal_performance_index: f64,
    /// 100 (J / J_opt − 1) (%).
    pub increase_percent: f64,
}

/// The five-signal law derived from the LQR, and the same law with the thesis's printed
/// kb (docs/errata.md erratum 1.4).
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct FiveSignalDesign {
    /// Coefficients derived from the LQR gain (thesis eq 2.23–2.25 with λ): optimal.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub optimal: FiveSignalLaw,
    /// The derived coefficients with kb replaced by the thesis's printed
    /// [`thesis::FIVE_SIGNAL_AXLE_ACCELERATION_GAIN`] = −5.325 kg: no longer optimal.
    /// Meaningful for the thesis rig only; an error (e.g. an unstable closed loop) where
    /// the printed value does not suit the study's vehicle.
    #[cfg_attr(feature = "serde", serde(rename = "with_thesis_kb"))]
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::ok_or_error"),
        schemars(with = "crate::linalg::serialization::OrError<FiveSignalLaw>")
    )]
    pub with_thesis_axle_acceleration_gain: Result<FiveSignalLaw, DesignError>,
}

/// The coefficients of thesis eq 2.23–2.25 from the optimal gain (thesis sign) and a
/// chosen spring stiffness ks (N/m), with φ = λ + k1 + k2:
/// `ka = M2 (1 + ks φ/(λ k2))`, `kb = (k1 + k2) M1 ks/(λ k2)`, `kd = k4 ks/k2`,
/// `kv = −(k3 + k4) ks/k2`. Errors if k2 = 0.
pub fn five_signal_coefficients(
    vehicle: &QuarterCar,
    optimal_gain: &[f64],
    spring_stiffness: f64,
) -> Result<FiveSignalCoefficients, DesignError> {
    vehicle.validate("vehicle")?;
    require_positive("sub_optimal.spring_stiffness", spring_stiffness, "N/m")?;
    let [k1, k2, k3, k4] = four_gains(optimal_gain)?;
    if k2 == 0.0 {
        return Err(DesignError::ZeroBodyGain {
            law: LAW,
            body_gain: k2,
        });
    }
    let (m1, m2, lambda, ks) = (
        vehicle.axle_mass,
        vehicle.body_mass,
        vehicle.tyre_stiffness,
        spring_stiffness,
    );
    let phi = lambda + k1 + k2;
    Ok(FiveSignalCoefficients {
        spring_stiffness: ks,
        body_acceleration_gain: m2 * (1.0 + ks * phi / (lambda * k2)),
        axle_acceleration_gain: (k1 + k2) * m1 * ks / (lambda * k2),
        relative_velocity_gain: k4 * ks / k2,
        axle_velocity_gain: -(k3 + k4) * ks / k2,
    })
}

/// The loop factor `1 − ka/M2 + kb/M1` of the five-signal law (dimensionless).
fn loop_factor(vehicle: &QuarterCar, c: &FiveSignalCoefficients) -> f64 {
    1.0 - c.body_acceleration_gain / vehicle.body_mass
        + c.axle_acceleration_gain / vehicle.axle_mass
}

/// Equivalent state feedback of the five-signal law, solving its algebraic loop exactly.
/// With `x2'' = u/M2` and `x1'' = (−λ x̂1 − u)/M1`:
///
/// ```text
///     u (1 − ka/M2 + kb/M1) = (ks − kb λ/M1) x̂1 − ks x̂2 + (kd + kv) x3 − kd x4
/// ```
///
/// so `K = [ks − kb λ/M1, −ks, kd + kv, −kd] / (1 − ka/M2 + kb/M1)` (thesis sign).
/// Errors if the loop factor is zero.
pub fn five_signal_equivalent_gain(
    vehicle: &QuarterCar,
    coefficients: &FiveSignalCoefficients,
) -> Result<Vec<f64>, DesignError> {
    vehicle.validate("vehicle")?;
    let FiveSignalCoefficients {
        spring_stiffness: ks,
        body_acceleration_gain: ka,
        axle_acceleration_gain: kb,
        relative_velocity_gain: kd,
        axle_velocity_gain: kv,
    } = *coefficients;
    for value in [ks, ka, kb, kd, kv] {
        if !value.is_finite() {
            return Err(DesignError::NonFinite {
                what: "five-signal coefficients",
                value,
            });
        }
    }
    let (m1, m2, lambda) = (vehicle.axle_mass, vehicle.body_mass, vehicle.tyre_stiffness);
    let factor = loop_factor(vehicle, coefficients);
    let scale = 1.0f64.max((ka / m2).abs()).max((kb / m1).abs());
    if factor.abs() <= 4.0 * f64::EPSILON * scale {
        return Err(DesignError::SingularAlgebraicLoop {
            law: LAW,
            loop_factor: factor,
            detail: "1 − ka/M2 + kb/M1",
        });
    }
    Ok([ks - kb * lambda / m1, -ks, kd + kv, -kd]
        .iter()
        .map(|c| c / factor)
        .collect())
}

/// Evaluate given five-signal coefficients under the standard LQR cost of `lqr`.
pub fn evaluate_five_signal(
    vehicle: &QuarterCar,
    lqr: &StandardLqr,
    coefficients: &FiveSignalCoefficients,
) -> Result<FiveSignalLaw, DesignError> {
    let equivalent_gain = five_signal_equivalent_gain(vehicle, coefficients)?;
    let evaluation = evaluate_under_standard_cost(lqr, &equivalent_gain, LAW)?;
    let c = coefficients;
    Ok(FiveSignalLaw {
        coefficients: *c,
        loop_factor: loop_factor(vehicle, c),
        actuator: ActuatorForceLaw {
            axle_velocity_gain: c.relative_velocity_gain + c.axle_velocity_gain,
            body_velocity_gain: -c.relative_velocity_gain,
            body_acceleration_gain: c.body_acceleration_gain,
            axle_acceleration_gain: c.axle_acceleration_gain,
        },
        equivalent_gain,
        closed_loop_poles: evaluation.closed_loop_poles,
        performance_index: evaluation.performance_index,
        optimal_performance_index: lqr.performance_index,
        increase_percent: increase_percent(evaluation.performance_index, lqr.performance_index),
    })
}

/// The five-signal law for spring stiffness ks (N/m) derived from the standard LQR, and the
/// same law with the thesis's printed kb (thesis eq 2.22–2.25, 4.6, 4.7).
pub fn design_five_signal(
    vehicle: &QuarterCar,
    lqr: &StandardLqr,
    spring_stiffness: f64,
) -> Result<FiveSignalDesign, DesignError> {
    let coefficients = five_signal_coefficients(vehicle, &lqr.gain, spring_stiffness)?;
    let optimal = evaluate_five_signal(vehicle, lqr, &coefficients)?;
    let printed = FiveSignalCoefficients {
        axle_acceleration_gain: thesis::FIVE_SIGNAL_AXLE_ACCELERATION_GAIN,
        ..coefficients
    };
    let with_thesis_axle_acceleration_gain = evaluate_five_signal(vehicle, lqr, &printed);
    Ok(FiveSignalDesign {
        optimal,
        with_thesis_axle_acceleration_gain,
    })
}
