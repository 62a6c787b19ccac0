//! Sub-optimal law with four measured signals and no road measurement
//! (thesis eq 2.13–2.21, 4.4, 4.5; docs/model.md section 1.3).
//!
//! The optimal law `u = k1 (x1 − x0) + k2 (x2 − x0) + k3 x3 + k4 x4` is rewritten (eq 2.14)
//! and the unmeasurable `(x1 − x0)` term dropped (eq 2.15), leaving
//! `u = −k2 (x1 − x2) + k3 (x3 − x4) + (k3 + k4) x4`. It is realised with a chosen spring
//! ks and body-acceleration feedback (eq 2.18):
//!
//! ```text
//!     u = ks (x1 − x2) + kd (x3 − x4) + kv x4 + ka x2'',   x2'' = u / M2
//!     ka = M2 (1 + ks/k2),   kd = (1 − ka/M2) k3,   kv = (1 − ka/M2)(k3 + k4)
//! ```
//!
//! Whatever ks is, the equivalent state feedback is `K_sub = [−k2, k2, k3, k4]`.

use super::performance::increase_percent;
use super::poles::ClosedLoopPole;
use super::standard::{evaluate_under_standard_cost, StandardLqr};
use super::{ActuatorForceLaw, DesignError};
use crate::params::require_positive;
use crate::quarter_car::QuarterCar;

/// Name of this law in errors.
const LAW: &str = "sub-optimal four-signal law";

/// Coefficients of the sub-optimal law (thesis eq 2.18).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct SubOptimalCoefficients {
    /// ks, spring stiffness on (x1 − x2) (N/m).
    #[cfg_attr(feature = "serde", serde(rename = "ks"))]
    pub spring_stiffness: f64,
    /// ka, gain on the body acceleration x2'' (N per m/s², i.e. kg).
    #[cfg_attr(feature = "serde", serde(rename = "ka"))]
    pub body_acceleration_gain: f64,
    /// kd, gain on the relative velocity x3 − x4 (N·s/m).
    #[cfg_attr(feature = "serde", serde(rename = "kd"))]
    pub relative_velocity_gain: f64,
    /// kv, gain on the body velocity x4 (N·s/m).
    #[cfg_attr(feature = "serde", serde(rename = "kv"))]
    pub body_velocity_gain: f64,
}

impl SubOptimalCoefficients {
    /// ks, ka, kd, kv with their labels ([`super::labels::SUB_OPTIMAL_COEFFICIENTS`]).
    pub fn labelled(&self) -> [(&'static super::GainLabel, f64); 4] {
        let l = &super::labels::SUB_OPTIMAL_COEFFICIENTS;
        [
            (&l[0], self.spring_stiffness),
            (&l[1], self.body_acceleration_gain),
            (&l[2], self.relative_velocity_gain),
            (&l[3], self.body_velocity_gain),
        ]
    }
}

/// The sub-optimal law with its equivalent state feedback and performance.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct SubOptimalLaw {
    /// ks, ka, kd, kv.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub coefficients: SubOptimalCoefficients,
    /// Loop factor 1 − ka/M2 of the acceleration feedback (= −ks/k2 for the derived ka;
    /// dimensionless).
    pub loop_factor: f64,
    /// The actuator's force when the springs supply ks (x1 − x2) (thesis eq 4.5):
    /// `u_act = kd x3 + (kv − kd) x4 + ka x2''`.
    pub actuator: ActuatorForceLaw,
    /// Equivalent state feedback (thesis sign, u = +K x̂), from solving the algebraic loop:
    /// [−k2, k2, k3, k4] (N/m, N/m, N·s/m, N·s/m).
    pub equivalent_gain: Vec<f64>,
    /// Poles of A + b K_sub (rad/s), sorted by real part.
    #[cfg_attr(feature = "serde", serde(rename = "poles"))]
    pub closed_loop_poles: Vec<ClosedLoopPole>,
    /// Step performance index under the standard LQR cost (no ½ factor).
    pub performance_index: f64,
    /// The optimum's index, x̂(0)ᵀ P x̂(0).
    pub optimal_performance_index: f64,
    /// 100 (J_sub / J_opt − 1) (%).
    pub increase_percent: f64,
}

/// The coefficients of thesis eq 2.18 from the optimal gain (thesis sign) and a chosen
/// spring stiffness ks (N/m): `ka = M2 (1 + ks/k2)`, `kd = (1 − ka/M2) k3`,
/// `kv = (1 − ka/M2)(k3 + k4)` (thesis eq 2.19–2.21). Errors if k2 = 0 (ks/k2 undefined).
pub fn sub_optimal_coefficients(
    body_mass_kg: f64,
    optimal_gain: &[f64],
    spring_stiffness: f64,
) -> Result<SubOptimalCoefficients, DesignError> {
    require_positive("vehicle.body_mass", body_mass_kg, "kg")?;
    require_positive("sub_optimal.spring_stiffness", spring_stiffness, "N/m")?;
    let [_, k2, k3, k4] = four_gains(optimal_gain)?;
    if k2 == 0.0 {
        return Err(DesignError::ZeroBodyGain {
            law: LAW,
            body_gain: k2,
        });
    }
    let (m2, ks) = (body_mass_kg, spring_stiffness);
    let ka = m2 * (1.0 + ks / k2);
    let loop_factor = 1.0 - ka / m2;
    Ok(SubOptimalCoefficients {
        spring_stiffness: ks,
        body_acceleration_gain: ka,
        relative_velocity_gain: loop_factor * k3,
        body_velocity_gain: loop_factor * (k3 + k4),
    })
}

/// Equivalent state feedback of the law `u = ks (x1 − x2) + kd (x3 − x4) + kv x4 + ka x2''`
/// with `x2'' = u/M2`, by solving the algebraic loop exactly:
/// `u (1 − ka/M2) = ks (x̂1 − x̂2) + kd (x3 − x4) + kv x4`, so
/// `K = [ks, −ks, kd, kv − kd] / (1 − ka/M2)` (thesis sign). Errors if 1 − ka/M2 = 0.
pub fn sub_optimal_equivalent_gain(
    body_mass_kg: f64,
    coefficients: &SubOptimalCoefficients,
) -> Result<Vec<f64>, DesignError> {
    require_positive("vehicle.body_mass", body_mass_kg, "kg")?;
    let SubOptimalCoefficients {
        spring_stiffness: ks,
        body_acceleration_gain: ka,
        relative_velocity_gain: kd,
        body_velocity_gain: kv,
    } = *coefficients;
    for value in [ks, ka, kd, kv] {
        if !value.is_finite() {
            return Err(DesignError::NonFinite {
                what: "sub-optimal coefficients",
                value,
            });
        }
    }
    let loop_factor = 1.0 - ka / body_mass_kg;
    if loop_factor.abs() <= 4.0 * f64::EPSILON * (ka / body_mass_kg).abs().max(1.0) {
        return Err(DesignError::SingularAlgebraicLoop {
            law: LAW,
            loop_factor,
            detail: "1 − ka/M2",
        });
    }
    Ok([ks, -ks, kd, kv - kd]
        .iter()
        .map(|c| c / loop_factor)
        .collect())
}

/// Evaluate given sub-optimal coefficients under the standard LQR cost of `lqr`.
pub fn evaluate_sub_optimal(
    vehicle: &QuarterCar,
    lqr: &StandardLqr,
    coefficients: &SubOptimalCoefficients,
) -> Result<SubOptimalLaw, DesignError> {
    let equivalent_gain = sub_optimal_equivalent_gain(vehicle.body_mass, coefficients)?;
    let evaluation = evaluate_under_standard_cost(lqr, &equivalent_gain, LAW)?;
    let c = coefficients;
    Ok(SubOptimalLaw {
        coefficients: *c,
        loop_factor: 1.0 - c.body_acceleration_gain / vehicle.body_mass,
        actuator: ActuatorForceLaw {
            axle_velocity_gain: c.relative_velocity_gain,
            body_velocity_gain: c.body_velocity_gain - c.relative_velocity_gain,
            body_acceleration_gain: c.body_acceleration_gain,
            axle_acceleration_gain: 0.0,
        },
        equivalent_gain,
        closed_loop_poles: evaluation.closed_loop_poles,
        performance_index: evaluation.performance_index,
        optimal_performance_index: lqr.performance_index,
        increase_percent: increase_percent(evaluation.performance_index, lqr.performance_index),
    })
}

/// The sub-optimal law for spring stiffness ks (N/m) derived from the standard LQR
/// (thesis eq 2.13–2.21, 4.4, 4.5).
pub fn design_sub_optimal(
    vehicle: &QuarterCar,
    lqr: &StandardLqr,
    spring_stiffness: f64,
) -> Result<SubOptimalLaw, DesignError> {
    vehicle.validate("vehicle")?;
    let coefficients = sub_optimal_coefficients(vehicle.body_mass, &lqr.gain, spring_stiffness)?;
    evaluate_sub_optimal(vehicle, lqr, &coefficients)
}

/// The four gains of a standard-LQR gain vector, checked.
pub(crate) fn four_gains(gain: &[f64]) -> Result<[f64; 4], DesignError> {
    let gains: [f64; 4] = gain
        .try_into()
        .map_err(|_| DesignError::DimensionMismatch {
            what: "standard LQR gain",
            expected: 4,
            found: gain.len(),
        })?;
    if let Some(&value) = gains.iter().find(|v| !v.is_finite()) {
        return Err(DesignError::NonFinite {
            what: "standard LQR gain",
            value,
        });
    }
    Ok(gains)
}
