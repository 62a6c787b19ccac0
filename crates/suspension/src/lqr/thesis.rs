//! Values the thesis prints for the LQR designs (thesis eq 4.2–4.10, 4.16), for display
//! beside the computed ones, and the errata of docs/model.md sections 1.3–1.5.
//!
//! These are the thesis's numbers as printed (after correcting the OCR where docs/model.md chapter 1 says
//! how), not results of this toolkit: the computed designs are in the sibling modules.

use nalgebra::DMatrix;

/// The thesis's increase of the servo gain (section 5.4): Csp·Kf from 3e−9 to 150e−9
/// m³/s per V per √Pa, a factor of 50 (dimensionless).
pub const SERVO_GAIN_INCREASE_FACTOR: f64 = 50.0;

/// The band of the thesis's frequency responses and of its road test, 1–15 Hz (Figures
/// 4.1 b, 5.8): (lowest, highest) frequency in Hz.
pub const FREQUENCY_BAND_HZ: (f64, f64) = (1.0, 15.0);

/// Standard LQR gain K of thesis eq 4.3 (thesis sign, u = +K x̂):
/// [N/m, N/m, N·s/m, N·s/m].
pub const STANDARD_GAIN: [f64; 4] = [20_825.0, -10_000.0, 502.1, -1_396.0];

/// Thesis eq 4.2, rounded entry A(3, 1) = −λ/M1 (1/s²).
pub const ROUNDED_TYRE_TERM: f64 = -2.64e3;
/// Thesis eq 4.2, rounded entry b(3) = −1/M1 (1/kg).
pub const ROUNDED_AXLE_INPUT: f64 = -0.084;
/// Thesis eq 4.2, rounded entry b(4) = 1/M2 (1/kg).
pub const ROUNDED_BODY_INPUT: f64 = 0.0138;

/// State matrix A with the thesis's rounded entry of eq 4.2 (4 × 4).
pub fn rounded_state_matrix() -> DMatrix<f64> {
    let mut a = DMatrix::zeros(4, 4);
    a[(0, 2)] = 1.0;
    a[(1, 3)] = 1.0;
    a[(2, 0)] = ROUNDED_TYRE_TERM;
    a
}

/// Input vector b with the thesis's rounded entries of eq 4.2 (4 × 1).
pub fn rounded_input_matrix() -> DMatrix<f64> {
    DMatrix::from_column_slice(4, 1, &[0.0, 0.0, ROUNDED_AXLE_INPUT, ROUNDED_BODY_INPUT])
}

/// Spring stiffness ks of the thesis's sub-optimal and five-signal realisations (N/m).
pub const SPRING_STIFFNESS: f64 = 17_480.0;

/// Sub-optimal ka of thesis eq 4.4 (kg).
pub const SUB_OPTIMAL_BODY_ACCELERATION_GAIN: f64 = -54.08;
/// Sub-optimal kd of thesis eq 4.4 (N·s/m).
pub const SUB_OPTIMAL_RELATIVE_VELOCITY_GAIN: f64 = 877.7;
/// Sub-optimal kv of thesis eq 4.4 (N·s/m).
pub const SUB_OPTIMAL_BODY_VELOCITY_GAIN: f64 = -1_562.5;
/// Actuator body-velocity gain kv − kd of thesis eq 4.5 (N·s/m).
pub const SUB_OPTIMAL_ACTUATOR_BODY_VELOCITY_GAIN: f64 = -2_440.0;

/// Scaled sub-optimal constants of the simulation code (thesis Figure 4.1 b; eq 4.16 prints
/// kd and kv with swapped labels): force gains × the load-cell gain 0.01 V/N.
/// kd (V·s/m).
pub const SCALED_SUB_OPTIMAL_RELATIVE_VELOCITY_GAIN: f64 = 8.79;
/// Scaled kv (V·s/m), thesis Figure 4.1 b.
pub const SCALED_SUB_OPTIMAL_BODY_VELOCITY_GAIN: f64 = -15.625;
/// Scaled ka (V·s²/m), thesis Figure 4.1 b.
pub const SCALED_SUB_OPTIMAL_BODY_ACCELERATION_GAIN: f64 = -0.5408;

/// Five-signal kd of thesis eq 4.7 (N·s/m).
pub const FIVE_SIGNAL_RELATIVE_VELOCITY_GAIN: f64 = 2_440.0;
/// Five-signal kv of thesis eq 4.7 (N·s/m).
pub const FIVE_SIGNAL_AXLE_VELOCITY_GAIN: f64 = -1_563.0;
/// Five-signal ka of thesis eq 4.7 as printed: the OCR lost the last digit (the derivation
/// gives −97.49 kg with the exact matrices, −97.51 kg with the thesis's K).
pub const FIVE_SIGNAL_BODY_ACCELERATION_GAIN_PRINTED: &str = "−97.?";
/// Five-signal kb of thesis eq 4.7 as printed (kg) — wrong, see [`ERRATA`]; the correct
/// value is −7.145 kg.
pub const FIVE_SIGNAL_AXLE_ACCELERATION_GAIN: f64 = -5.325;

/// Frequency-shaped control weight R implied by the printed gains (1/N²); the OCR lost the
/// exponent.
pub const FREQUENCY_SHAPED_CONTROL_WEIGHT: f64 = 1e-7;
/// Frequency-shaped K1..K5 printed in thesis eq 4.10 (thesis sign): a *non-stabilising*
/// solution of the Riccati equation (N/m, N/m, N·s/m, N·s/m, N/(m·s)).
pub const FREQUENCY_SHAPED_GAIN: [f64; 5] = [-2.387e4, -2.939e4, 3.195e3, -2.585e3, -1.265e5];
/// Frequency-shaped C1..C5 printed in thesis eq 4.10 (kg, N/m, N·s/m, N·s/m, N/(m·s)),
/// computed with φ* = −(K1 + K2) in place of λ + K1 + K2.
pub const FREQUENCY_SHAPED_COEFFICIENTS: [f64; 5] = [11.90, -17_350.0, 360.2, -1_526.0, -74_700.0];

/// One inconsistency of the printed thesis, with its explanation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct Erratum {
    /// Short identifier, e.g. `five-signal-kb`.
    pub id: &'static str,
    /// The thesis equation(s) concerned.
    pub equations: &'static str,
    /// One-line summary.
    pub summary: &'static str,
    /// Explanation, a few sentences.
    pub explanation: &'static str,
}

/// The errata of the LQR designs (docs/model.md sections 1.3–1.5).
pub const ERRATA: &[Erratum] = &[
    Erratum {
        id: "sub-optimal-scaled-labels",
        equations: "eq 4.16, Figure 4.1 b",
        summary: "eq 4.16 swaps the labels kd and kv of the scaled sub-optimal constants",
        explanation: "The simulation code of Figure 4.1 b is right: kd = 8.79, kv = −15.625, \
                      ka = −0.5408 (force gains times the load-cell gain 0.01 V/N).",
    },
    Erratum {
        id: "five-signal-kb",
        equations: "eq 2.25, 4.7",
        summary: "printed kb = −5.325 uses φ where λ belongs; the correct kb is −7.145",
        explanation: "kb = (k1 + k2) M1 ks / (λ k2) = −7.145 kg (exact matrices; −7.148 with \
                      the thesis K). The printed −5.325 is (k1 + k2) M1 ks / (k2 φ) with \
                      φ = λ + k1 + k2. With the printed kb the five-signal law is no longer \
                      optimal: its step index is 0.34238 instead of 0.34106. With the derived \
                      coefficients the loop factor 1 − ka/M2 + kb/M1 equals −ks/k2 = 1.748 \
                      and the closed-loop poles equal the LQR poles.",
    },
    Erratum {
        id: "frequency-shaped-gain",
        equations: "eq 4.10",
        summary: "the printed K1..K5 are a non-stabilising solution of the Riccati equation",
        explanation: "K = (−2.387e4, −2.939e4, 3.195e3, −2.585e3, −1.265e5) solves the same \
                      Riccati equation (to 0.02 % with the rounded matrices of eq 4.8) but \
                      keeps the lightly damped axle pair in the right half plane. The \
                      stabilising solution at R = 1e−7 is Ka = (32709.7, −34552.2, 3164.71, \
                      −3889.04, −126491.1). R's exponent is lost in the OCR; the printed \
                      gains imply R = 1e−7.",
    },
    Erratum {
        id: "frequency-shaped-coefficients",
        equations: "eq 2.37, 4.10",
        summary: "the printed C1..C5 use φ* = −(K1 + K2) instead of φ = λ + K1 + K2",
        explanation: "C1 = 11.90 = M1 exactly gives it away. The printed law (C = 11.90, \
                      −17350, 360.2, −1526, −74700) happens to be stable (poles −61.60, \
                      −13.04, −9.316, −2.925 ± 13.20j rad/s) and is equivalent to the state \
                      feedback K = (−7075, −8675, 943.1, −763, −37350); under the cost of \
                      eq 2.39 it is 71 % worse than the optimum, whose coefficients are \
                      C = (0.7393, −36698.8, −769.33, −4130.6, −134349).",
    },
    Erratum {
        id: "frequency-shaped-whole-force",
        equations: "eq 4.10",
        summary: "eq 4.10 is the whole force u; the actuator must produce u − ks (x1 − x2)",
        explanation: "On the rig the body springs supply ks (x1 − x2), so the actuator's \
                      (x2 − x1) coefficient is C2 + ks (−19218.8 N/m for the correct design); \
                      eq 4.10 does not subtract the spring force.",
    },
];

/// The thesis's printed values in one place, for display beside computed ones.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct ThesisValues {
    /// Standard LQR gain, eq 4.3.
    pub standard_gain: [f64; 4],
    /// Spring stiffness of the realisations (N/m).
    pub spring_stiffness: f64,
    /// Sub-optimal ka, kd, kv of eq 4.4 (kg, N·s/m, N·s/m).
    pub sub_optimal_body_acceleration_gain: f64,
    /// Sub-optimal kd (N·s/m).
    pub sub_optimal_relative_velocity_gain: f64,
    /// Sub-optimal kv (N·s/m).
    pub sub_optimal_body_velocity_gain: f64,
    /// Actuator kv − kd of eq 4.5 (N·s/m).
    pub sub_optimal_actuator_body_velocity_gain: f64,
    /// Five-signal ka as printed (last digit lost).
    pub five_signal_body_acceleration_gain_printed: &'static str,
    /// Five-signal kb as printed (kg; wrong).
    pub five_signal_axle_acceleration_gain: f64,
    /// Five-signal kd (N·s/m).
    pub five_signal_relative_velocity_gain: f64,
    /// Five-signal kv (N·s/m).
    pub five_signal_axle_velocity_gain: f64,
    /// Frequency-shaped K1..K5 as printed (non-stabilising).
    pub frequency_shaped_gain: [f64; 5],
    /// Frequency-shaped C1..C5 as printed.
    pub frequency_shaped_coefficients: [f64; 5],
    /// Frequency-shaped R implied by the printed gains (1/N²).
    pub frequency_shaped_control_weight: f64,
    /// The errata.
    pub errata: &'static [Erratum],
}

impl ThesisValues {
    /// The printed values.
    pub const PRINTED: Self = Self {
        standard_gain: STANDARD_GAIN,
        spring_stiffness: SPRING_STIFFNESS,
        sub_optimal_body_acceleration_gain: SUB_OPTIMAL_BODY_ACCELERATION_GAIN,
        sub_optimal_relative_velocity_gain: SUB_OPTIMAL_RELATIVE_VELOCITY_GAIN,
        sub_optimal_body_velocity_gain: SUB_OPTIMAL_BODY_VELOCITY_GAIN,
        sub_optimal_actuator_body_velocity_gain: SUB_OPTIMAL_ACTUATOR_BODY_VELOCITY_GAIN,
        five_signal_body_acceleration_gain_printed: FIVE_SIGNAL_BODY_ACCELERATION_GAIN_PRINTED,
        five_signal_axle_acceleration_gain: FIVE_SIGNAL_AXLE_ACCELERATION_GAIN,
        five_signal_relative_velocity_gain: FIVE_SIGNAL_RELATIVE_VELOCITY_GAIN,
        five_signal_axle_velocity_gain: FIVE_SIGNAL_AXLE_VELOCITY_GAIN,
        frequency_shaped_gain: FREQUENCY_SHAPED_GAIN,
        frequency_shaped_coefficients: FREQUENCY_SHAPED_COEFFICIENTS,
        frequency_shaped_control_weight: FREQUENCY_SHAPED_CONTROL_WEIGHT,
        errata: ERRATA,
    };
}
