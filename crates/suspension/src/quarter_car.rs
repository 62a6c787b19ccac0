//! The quarter-car model (thesis Figure 1.2, eq 2.9–2.10; docs/model.md section 1.1).
//!
//! Displacements upward from static equilibrium: x0 road, x1 axle, x2 body; x3 = x1',
//! x4 = x2'. The control force u acts between the masses, positive pushing the body up
//! and the axle down. In the LQR formulation u is the *whole* force between the masses
//! (the body spring is part of u):
//!
//! ```text
//!     x1'' = ( λ (x0 − x1) − u ) / M1
//!     x2'' =   u / M2
//! ```
//!
//! LQR coordinates (thesis eq 2.10): x̂ = [x1 − x0, x2 − x0, x3, x4].

use nalgebra::{DMatrix, DVector};

use crate::params::{require_positive, ParameterError};

/// Masses and stiffnesses of a quarter car.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct QuarterCar {
    /// M1, axle (unsprung) mass (kg).
    pub axle_mass: f64,
    /// M2, body (sprung) mass (kg).
    pub body_mass: f64,
    /// λ, tyre stiffness (N/m).
    pub tyre_stiffness: f64,
    /// ks, body spring stiffness (N/m).
    pub spring_stiffness: f64,
}

impl QuarterCar {
    /// The thesis rig (Figure 3.1 d): M1 = 11.9 kg, M2 = 72.3 kg, λ = 31 500 N/m (design
    /// chapter), ks = 17 480 N/m (chapter 4).
    pub const THESIS_RIG: Self = Self {
        axle_mass: 11.9,
        body_mass: 72.3,
        tyre_stiffness: 31_500.0,
        spring_stiffness: 17_480.0,
    };

    /// Check every value; `prefix` is the configuration section (`vehicle`).
    pub fn validate(&self, prefix: &str) -> Result<(), ParameterError> {
        require_positive(&format!("{prefix}.axle_mass"), self.axle_mass, "kg")?;
        require_positive(&format!("{prefix}.body_mass"), self.body_mass, "kg")?;
        require_positive(
            &format!("{prefix}.tyre_stiffness"),
            self.tyre_stiffness,
            "N/m",
        )?;
        require_positive(
            &format!("{prefix}.spring_stiffness"),
            self.spring_stiffness,
            "N/m",
        )?;
        Ok(())
    }

    /// Wheel-hop frequency sqrt(λ/M1) (rad/s): the frequency of the invariant point.
    pub fn wheel_hop_angular_frequency(&self) -> f64 {
        (self.tyre_stiffness / self.axle_mass).sqrt()
    }

    /// The wheel-hop frequency sqrt(λ/M1)/2π (Hz), where every law's body response passes
    /// through its invariant point.
    pub fn wheel_hop_frequency_hz(&self) -> f64 {
        self.wheel_hop_angular_frequency() / (2.0 * std::f64::consts::PI)
    }

    /// State matrix A of the LQR coordinates x̂ (thesis eq 2.10), 4 × 4.
    pub fn state_matrix(&self) -> DMatrix<f64> {
        let mut a = DMatrix::zeros(4, 4);
        a[(0, 2)] = 1.0;
        a[(1, 3)] = 1.0;
        a[(2, 0)] = -self.tyre_stiffness / self.axle_mass;
        a
    }

    /// Input vector b of the LQR coordinates (force u), 4 × 1: [0, 0, −1/M1, 1/M2].
    pub fn input_matrix(&self) -> DMatrix<f64> {
        DMatrix::from_column_slice(
            4,
            1,
            &[0.0, 0.0, -1.0 / self.axle_mass, 1.0 / self.body_mass],
        )
    }

    /// Initial state of the free response equivalent to a unit road step: x̂(0) = [−1, −1, 0, 0].
    pub fn unit_step_initial_state() -> DVector<f64> {
        DVector::from_column_slice(&[-1.0, -1.0, 0.0, 0.0])
    }
}
