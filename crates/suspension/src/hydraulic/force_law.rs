//! The force the actuator is asked for (thesis eq 4.15; docs/model.md section 2.2).

use crate::lqr::ActuatorForceLaw;
use crate::params::{require_finite, ParameterError};
use crate::quarter_car::QuarterCar;

/// The actuator's desired force Fd (N), i.e. the law's force *beyond* the body springs'
/// ks·dy (the springs supply that part themselves), as a linear combination of measured
/// signals (docs/model.md section 2.2):
///
/// ```text
///   Fd = g_dy·(x1 − x2) + g_tyre·(x1 − x0) + g_road·(x2 − x0)
///      + g_x3·x3 + g_x4·x4 + g_a2·x2'' + g_a1·x1'' + g_int·∫(x2 − x1) dt
///      + [position_feedback] · Klpfilter·Vlpout / Klc
/// ```
///
/// The valve sees Vdesire = Klc·Fd (thesis eq 4.15). The accelerations are computed from
/// the current state as accelerometers measure them: x2'' = (Fa + ks dy)/M2 depends only
/// on the pressures and dy, x1'' = (λ (x0 − x1) − Fa − ks dy)/M1 also on the road, so
/// there is no algebraic loop (the Pascal code's one-step lag of x4dot is not
/// reproduced). Through them Fd contains (g_a2/M2 − g_a1/M1)·Fa, which multiplies the
/// force loop's gain by γ = 1 − g_a2/M2 + g_a1/M1 ([`DesiredForce::loop_factor`]; docs/model.md
/// section 3.6).
///
/// The last term is the thesis's body-position feedback as coded (docs/model.md section 2.2): the filter
/// Vlpout = Klp·x2/(s² + a1 s + a2) with positive sign (about +4 N/m at DC for the rig's
/// constants). It is a low-pass, not the drift-correcting integrator the text describes.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct DesiredForce {
    /// g_dy, gain on dy = x1 − x2 (N/m).
    pub relative_displacement_gain: f64,
    /// g_tyre, gain on the tyre deflection x1 − x0 (N/m); needs a road measurement.
    pub tyre_deflection_gain: f64,
    /// g_road, gain on the body-to-road displacement x2 − x0 (N/m); needs a road
    /// measurement.
    pub body_to_road_gain: f64,
    /// g_x3, gain on the axle velocity x3 (N·s/m).
    pub axle_velocity_gain: f64,
    /// g_x4, gain on the body velocity x4 (N·s/m).
    pub body_velocity_gain: f64,
    /// g_a2, gain on the body acceleration x2'' (N per m/s², i.e. kg).
    pub body_acceleration_gain: f64,
    /// g_a1, gain on the axle acceleration x1'' (N per m/s², i.e. kg).
    pub axle_acceleration_gain: f64,
    /// g_int, gain on ∫(x2 − x1) dt (N/(m·s)); when non-zero the integral is a state.
    pub relative_displacement_integral_gain: f64,
    /// Whether the thesis's body-position feedback Klpfilter·Vlpout/Klc is added (with
    /// the actuator's Klp, Klpfilter, a1, a2). The filter states are always integrated.
    pub position_feedback: bool,
}

impl DesiredForce {
    /// No force asked for (every gain zero, no position feedback).
    pub const ZERO: Self = Self {
        relative_displacement_gain: 0.0,
        tyre_deflection_gain: 0.0,
        body_to_road_gain: 0.0,
        axle_velocity_gain: 0.0,
        body_velocity_gain: 0.0,
        body_acceleration_gain: 0.0,
        axle_acceleration_gain: 0.0,
        relative_displacement_integral_gain: 0.0,
        position_feedback: false,
    };

    /// The sub-optimal or five-signal law as the thesis's rig realises it (thesis eq 4.5,
    /// 4.7, 4.15): `Fd = kd x3 + (kv − kd) x4 + ka x2'' [+ kb x1'']` plus the position
    /// feedback, i.e. `Vdesire = Klc·(kd x3 + (kv − kd) x4 + ka x4' [+ kb x3'])
    /// + Klpfilter·Vlpout`.
    pub fn from_actuator_law(law: &ActuatorForceLaw) -> Self {
        Self {
            axle_velocity_gain: law.axle_velocity_gain,
            body_velocity_gain: law.body_velocity_gain,
            body_acceleration_gain: law.body_acceleration_gain,
            axle_acceleration_gain: law.axle_acceleration_gain,
            position_feedback: true,
            ..Self::ZERO
        }
    }

    /// The force-loop factor γ = 1 − g_a2/M2 + g_a1/M1 (dimensionless; docs/model.md section
    /// 3.6): the desired force contains (g_a2/M2 − g_a1/M1)·Fa through the measured
    /// accelerations, so the loop Fd − Fa has the gain γ on Fa. 1.748 for the rig's
    /// sub-optimal law (ka = −54.08 kg, M2 = 72.3 kg).
    pub fn loop_factor(&self, vehicle: &QuarterCar) -> f64 {
        1.0 - self.body_acceleration_gain / vehicle.body_mass
            + self.axle_acceleration_gain / vehicle.axle_mass
    }

    /// Check that every gain is finite; `prefix` is the configuration section (e.g.
    /// `hydraulic.law`).
    pub fn validate(&self, prefix: &str) -> Result<(), ParameterError> {
        let k = |name: &str| format!("{prefix}.{name}");
        require_finite(
            &k("relative_displacement_gain"),
            self.relative_displacement_gain,
            "N/m",
        )?;
        require_finite(&k("tyre_deflection_gain"), self.tyre_deflection_gain, "N/m")?;
        require_finite(&k("body_to_road_gain"), self.body_to_road_gain, "N/m")?;
        require_finite(&k("axle_velocity_gain"), self.axle_velocity_gain, "N·s/m")?;
        require_finite(&k("body_velocity_gain"), self.body_velocity_gain, "N·s/m")?;
        require_finite(
            &k("body_acceleration_gain"),
            self.body_acceleration_gain,
            "kg",
        )?;
        require_finite(
            &k("axle_acceleration_gain"),
            self.axle_acceleration_gain,
            "kg",
        )?;
        require_finite(
            &k("relative_displacement_integral_gain"),
            self.relative_displacement_integral_gain,
            "N/(m·s)",
        )?;
        Ok(())
    }
}

impl Default for DesiredForce {
    fn default() -> Self {
        Self::ZERO
    }
}
