//! The whole vehicle: the half car (pitch plane) and the full car (seven degrees of
//! freedom), with a passive spring, a passive damper and an actuator at every corner and
//! an anti-roll bar on each axle (docs/model.md chapter 4).
//!
//! Small angles; SI units; displacements upward from the static equilibrium. The body has
//! heave z at the centre of gravity (CG), pitch θ (positive when the front rises) and roll
//! φ (positive when the left side rises). The front axle is a = `front_axle_to_cg` ahead
//! of the CG, the rear axle b = `rear_axle_to_cg` behind it (wheelbase L = a + b); the
//! tracks are t_f and t_r. Corner i ∈ {fl, fr, rl, rr} sits at x_i = +a or −b and
//! y_i = +t/2 (left) or −t/2 (right); the body point above it moves by
//! z_bi = z + x_i θ + y_i φ. Its axle moves by z_ui over the road height z_ri. The tyre
//! deflection is d_ti = z_ui − z_ri and the suspension travel d_si = z_ui − z_bi (the
//! quarter car's x1 − x0 and x1 − x2).
//!
//! The corner force on the body (upward positive) is
//!
//! ```text
//!     F_i = k_si d_si + c_si (ż_ui − ż_bi) + F_arb,i + u_i
//! ```
//!
//! with the actuator force u_i in parallel with the spring and the damper, and the
//! anti-roll bar of torsional stiffness k_φ (N·m/rad) acting on the axle's relative roll:
//! F_arb,left = (k_φ/t²)(d_s,left − d_s,right) = −F_arb,right. Then
//! m_s z̈ = Σ F_i, I_θ θ̈ = Σ x_i F_i, I_φ φ̈ = Σ y_i F_i and
//! m_ui z̈_ui = k_ti (z_ri − z_ui) − F_i ([`model`]).
//!
//! The half car takes half the body mass, half the pitch inertia and one front and one
//! rear corner of the full car. With I_θ = m_s a b (a "dynamic index" of 1) its front and
//! rear decouple into two quarter cars of body mass m_s b/L and m_s a/L.
//!
//! The quarter car stays the thesis's model ([`crate::quarter_car`]), where u is the whole
//! force between the masses: setting k_s = c_s = 0 here recovers that convention.

pub mod design;
pub mod findings;
pub mod model;
pub mod modes;
pub mod response;
pub mod ride;
pub mod step;

use crate::params::{require_non_negative, require_positive, ParameterError};

/// Which vehicle a study describes: the key `vehicle.model`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum VehicleModel {
    /// The thesis's quarter car (keys `vehicle.*`).
    Quarter,
    /// The pitch-plane half car: heave and pitch, a front and a rear corner.
    Half,
    /// The full car: heave, pitch and roll, four corners.
    Full,
}

impl VehicleModel {
    /// Every model, in the order of the key's choices.
    pub const ALL: [VehicleModel; 3] = [
        VehicleModel::Quarter,
        VehicleModel::Half,
        VehicleModel::Full,
    ];

    /// The configuration name.
    pub fn name(self) -> &'static str {
        match self {
            VehicleModel::Quarter => "quarter",
            VehicleModel::Half => "half",
            VehicleModel::Full => "full",
        }
    }

    /// True for the half and the full car.
    pub fn is_whole_vehicle(self) -> bool {
        !matches!(self, VehicleModel::Quarter)
    }
}

impl std::fmt::Display for VehicleModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The sprung body of the whole vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct CarBody {
    /// m_s, sprung mass of the whole car (kg).
    pub mass: f64,
    /// I_θ, pitch moment of inertia about the CG (kg·m²).
    pub pitch_inertia: f64,
    /// I_φ, roll moment of inertia about the CG (kg·m²).
    pub roll_inertia: f64,
}

/// Where the axles, the wheels and the seat are, relative to the CG (m).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct CarGeometry {
    /// a, distance from the CG forward to the front axle (m), > 0.
    pub front_axle_to_cg: f64,
    /// b, distance from the CG back to the rear axle (m), > 0.
    pub rear_axle_to_cg: f64,
    /// t_f, front track: distance between the front wheels' centres (m).
    pub front_track: f64,
    /// t_r, rear track (m).
    pub rear_track: f64,
    /// x_s, seat position ahead of the CG (m; negative behind it), within [−b, a].
    pub seat_x: f64,
    /// y_s, seat position to the left of the CG (m; negative to the right), within the
    /// narrower half-track.
    pub seat_y: f64,
}

impl CarGeometry {
    /// L = a + b, the wheelbase (m).
    pub fn wheelbase(&self) -> f64 {
        self.front_axle_to_cg + self.rear_axle_to_cg
    }
}

/// One axle's corner: the values at each of its two wheels.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct AxleCorner {
    /// m_u, unsprung mass at each wheel of the axle (kg).
    pub axle_mass: f64,
    /// k_t, tyre stiffness of each wheel (N/m).
    pub tyre_stiffness: f64,
    /// k_s, suspension spring stiffness at each wheel (N/m; 0: no passive spring).
    pub spring_stiffness: f64,
    /// c_s, passive damping at each wheel (N·s/m; 0: no damper).
    pub damping: f64,
    /// k_φ, torsional stiffness of the axle's anti-roll bar (N·m/rad; 0: none). The full
    /// car only: the half car has no roll.
    pub anti_roll_stiffness: f64,
}

/// Optional weights of the centralised LQR cost on the body's accelerations (docs/model.md
/// section 4.3): J gains ∫ (w_z z̈² + w_θ θ̈² + w_φ φ̈²) dt. Each term is dimensionless per
/// second like the cost's other terms, so a weight is in s⁴/m² (heave) or s⁴/rad² (pitch,
/// roll). The accelerations depend on the actuator forces directly, so the weights add a
/// cross term N between state and input to the cost (and a term to its control weight).
/// 0 (the default) leaves the law as without them.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct BodyAccelerationWeights {
    /// w_z, weight on the heave acceleration z̈² (s⁴/m²), ≥ 0.
    pub heave: f64,
    /// w_θ, weight on the pitch acceleration θ̈² (s⁴/rad²), ≥ 0.
    pub pitch: f64,
    /// w_φ, weight on the roll acceleration φ̈² (s⁴/rad²), ≥ 0; the full car only (the
    /// half car has no roll).
    pub roll: f64,
}

impl BodyAccelerationWeights {
    /// No weight on the body's accelerations.
    pub const NONE: Self = Self {
        heave: 0.0,
        pitch: 0.0,
        roll: 0.0,
    };

    /// True when every weight is 0.
    pub fn is_none(&self) -> bool {
        self.heave == 0.0 && self.pitch == 0.0 && self.roll == 0.0
    }

    /// Check every weight (finite, ≥ 0), named by its configuration key.
    pub fn validate(&self) -> Result<(), ParameterError> {
        require_non_negative("weights.heave_acceleration", self.heave, "s⁴/m²")?;
        require_non_negative("weights.pitch_acceleration", self.pitch, "s⁴/rad²")?;
        require_non_negative("weights.roll_acceleration", self.roll, "s⁴/rad²")?;
        Ok(())
    }
}

/// The half or full car of a study: which model, the body, the geometry and the axles.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct CarParameters {
    /// Which vehicle the study's commands analyse.
    pub model: VehicleModel,
    /// The sprung body.
    pub body: CarBody,
    /// Axle, track and seat positions.
    pub geometry: CarGeometry,
    /// Each front wheel's corner.
    pub front: AxleCorner,
    /// Each rear wheel's corner.
    pub rear: AxleCorner,
    /// The centralised LQR's optional weights on the body's accelerations.
    pub acceleration_weights: BodyAccelerationWeights,
}

impl CarParameters {
    /// A medium passenger car (Ikenaga, Lewis, Campos & Davis 2000, "Active suspension
    /// control of ground vehicle based on a full-vehicle model", Proc. American Control
    /// Conference, Table 1), with the seat and the anti-roll bars chosen here (the source
    /// has neither): the driver's seat 0.3 m ahead of the CG and 0.38 m to its left, and
    /// no anti-roll bar. The model is the full car.
    pub const PASSENGER_CAR: Self = Self {
        model: VehicleModel::Full,
        body: CarBody {
            mass: 1460.0,
            pitch_inertia: 2460.0,
            roll_inertia: 460.0,
        },
        geometry: CarGeometry {
            front_axle_to_cg: 1.011,
            rear_axle_to_cg: 1.803,
            front_track: 1.522,
            rear_track: 1.522,
            seat_x: 0.3,
            seat_y: 0.38,
        },
        front: AxleCorner {
            axle_mass: 40.0,
            tyre_stiffness: 175_500.0,
            spring_stiffness: 19_960.0,
            damping: 1_290.0,
            anti_roll_stiffness: 0.0,
        },
        rear: AxleCorner {
            axle_mass: 35.5,
            tyre_stiffness: 175_500.0,
            spring_stiffness: 17_500.0,
            damping: 1_620.0,
            anti_roll_stiffness: 0.0,
        },
        acceleration_weights: BodyAccelerationWeights::NONE,
    };

    /// Check every value, whichever model is chosen (the preset sets them all). The CG
    /// must lie between the axles, the seat on the body.
    pub fn validate(&self) -> Result<(), ParameterError> {
        require_positive("body.mass", self.body.mass, "kg")?;
        require_positive("body.pitch_inertia", self.body.pitch_inertia, "kg·m²")?;
        require_positive("body.roll_inertia", self.body.roll_inertia, "kg·m²")?;
        let g = &self.geometry;
        for (key, v) in [
            ("geometry.front_axle_to_cg", g.front_axle_to_cg),
            ("geometry.rear_axle_to_cg", g.rear_axle_to_cg),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ParameterError::new(
                    key,
                    v,
                    "m",
                    "a finite distance > 0: the centre of gravity must lie between the \
                     front and the rear axle",
                ));
            }
        }
        require_positive("geometry.front_track", g.front_track, "m")?;
        require_positive("geometry.rear_track", g.rear_track, "m")?;
        if !(g.seat_x.is_finite()
            && g.seat_x >= -g.rear_axle_to_cg
            && g.seat_x <= g.front_axle_to_cg)
        {
            return Err(ParameterError::new(
                "geometry.seat_x",
                g.seat_x,
                "m",
                format!(
                    "a position on the body, between the rear axle (−{} m) and the front axle \
                     ({} m)",
                    crate::config::format_number(g.rear_axle_to_cg),
                    crate::config::format_number(g.front_axle_to_cg)
                ),
            ));
        }
        let half = 0.5 * g.front_track.min(g.rear_track);
        if !(g.seat_y.is_finite() && g.seat_y.abs() <= half) {
            return Err(ParameterError::new(
                "geometry.seat_y",
                g.seat_y,
                "m",
                format!(
                    "a position on the body, within ±{} m (half the narrower track)",
                    crate::config::format_number(half)
                ),
            ));
        }
        for (axle, c) in [("front", &self.front), ("rear", &self.rear)] {
            require_positive(&format!("{axle}.axle_mass"), c.axle_mass, "kg")?;
            require_positive(&format!("{axle}.tyre_stiffness"), c.tyre_stiffness, "N/m")?;
            require_non_negative(
                &format!("{axle}.spring_stiffness"),
                c.spring_stiffness,
                "N/m",
            )?;
            require_non_negative(&format!("{axle}.damping"), c.damping, "N·s/m")?;
            require_non_negative(
                &format!("{axle}.anti_roll_stiffness"),
                c.anti_roll_stiffness,
                "N·m/rad",
            )?;
        }
        self.acceleration_weights.validate()
    }
}
