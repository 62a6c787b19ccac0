//! Baseline controllers every comparison should include (docs/model.md section 3.5).
//!
//! All act between the masses, with the force u positive pushing the body up and the axle
//! down (docs/model.md section 1.1). In LQR coordinates x̂ = [x1 − x0, x2 − x0, x3, x4] the
//! linear ones are state feedbacks `u = K x̂` (thesis sign), because
//! x1 − x2 = x̂1 − x̂2 and the velocities are x̂3, x̂4:
//!
//! ```text
//!   passive     u = ks (x1 − x2) + cs (x3 − x4)
//!   skyhook     u = passive − c_sky x4                       (ideal active, damper to the sky)
//!   groundhook  u = passive + c_gnd x3                       (damper from the axle to the ground)
//!   hybrid      u = passive − α c_sky x4 + (1 − α) c_gnd x3  (α = 1 skyhook, α = 0 groundhook)
//! ```
//!
//! The semi-active (dissipative, nonlinear) skyhook laws are in [`semi_active`].
//! References: Karnopp, Crosby & Harwood, "Vibration control using semi-active force
//! generators", J. Eng. Industry 96(2), 1974; Savaresi et al., *Semi-Active Suspension
//! Control Design for Vehicles*, Elsevier 2010, ch. 5.

pub mod semi_active;

use crate::params::{require_non_negative, require_positive, ParameterError};
use crate::quarter_car::QuarterCar;

/// Gains of the baseline controllers (SI units). Defaults ([`BaselineSettings::DEFAULT`])
/// are chosen for the thesis rig, not taken from the thesis (which has no baselines).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct BaselineSettings {
    /// cs, the passive damper between the masses of every baseline (N·s/m).
    pub passive_damping: f64,
    /// c_sky, the skyhook damping to an inertial reference (N·s/m).
    pub sky_damping: f64,
    /// c_gnd, the groundhook damping from the axle to the ground (N·s/m).
    pub ground_damping: f64,
    /// α of the hybrid law, in [0, 1]: 1 is pure skyhook, 0 pure groundhook.
    pub hybrid_blend: f64,
    /// Smallest damping of the semi-active damper (N·s/m).
    pub semi_active_min_damping: f64,
    /// Largest damping of the semi-active damper (N·s/m).
    pub semi_active_max_damping: f64,
}

impl BaselineSettings {
    /// Defaults for the thesis rig (M2 = 72.3 kg, ks = 17 480 N/m, whose body critical
    /// damping 2 sqrt(ks M2) is 2.25 kN·s/m): cs = 0.3 of critical (675 N·s/m), c_sky =
    /// 0.7 of critical (1575 N·s/m), c_gnd = 300 N·s/m, α = 0.5, semi-active damper
    /// 100–3000 N·s/m. The groundhook force also acts on the body, so it takes damping
    /// from the body mode: with c_gnd = 300 N·s/m the wheel-hop mode's damping ratio rises
    /// from 0.50 (passive) to 0.70 while the body mode's falls from 0.15 to 0.10; at
    /// 1070 N·s/m (0.7 of the axle's critical damping) the body mode would be left at 0.008.
    pub const DEFAULT: Self = Self {
        passive_damping: 675.0,
        sky_damping: 1575.0,
        ground_damping: 300.0,
        hybrid_blend: 0.5,
        semi_active_min_damping: 100.0,
        semi_active_max_damping: 3000.0,
    };

    /// Check every value; `prefix` is the configuration section (`baseline`).
    pub fn validate(&self, prefix: &str) -> Result<(), ParameterError> {
        let k = |name: &str| format!("{prefix}.{name}");
        require_non_negative(&k("passive_damping"), self.passive_damping, "N·s/m")?;
        require_non_negative(&k("sky_damping"), self.sky_damping, "N·s/m")?;
        require_non_negative(&k("ground_damping"), self.ground_damping, "N·s/m")?;
        if !(self.hybrid_blend >= 0.0 && self.hybrid_blend <= 1.0) {
            return Err(ParameterError::new(
                &k("hybrid_blend"),
                self.hybrid_blend,
                "",
                "a number in [0, 1]",
            ));
        }
        require_non_negative(
            &k("semi_active_min_damping"),
            self.semi_active_min_damping,
            "N·s/m",
        )?;
        require_positive(
            &k("semi_active_max_damping"),
            self.semi_active_max_damping,
            "N·s/m",
        )?;
        if !(self.semi_active_max_damping >= self.semi_active_min_damping) {
            return Err(ParameterError::new(
                &k("semi_active_max_damping"),
                self.semi_active_max_damping,
                "N·s/m",
                format!(
                    "a number ≥ {prefix}.semi_active_min_damping = {} N·s/m",
                    self.semi_active_min_damping
                ),
            ));
        }
        Ok(())
    }
}

impl Default for BaselineSettings {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The linear baselines.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum LinearBaseline {
    /// Spring and damper only.
    Passive,
    /// Ideal active skyhook.
    Skyhook,
    /// Ideal active groundhook.
    Groundhook,
    /// α-blend of skyhook and groundhook.
    Hybrid,
}

/// A linear law `u = K x̂` split into the passive elements between the masses and the
/// active (actuator) part.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct LinearLaw {
    /// K in LQR coordinates, thesis sign u = +K x̂ (N/m, N/m, N·s/m, N·s/m).
    pub gain: [f64; 4],
    /// Stiffness of the passive spring between the masses (N/m).
    pub passive_spring_stiffness: f64,
    /// Damping of the passive damper between the masses (N·s/m).
    pub passive_damping: f64,
}

/// The state feedback of a linear baseline on `vehicle` (its spring_stiffness is ks).
pub fn linear_baseline_law(
    baseline: LinearBaseline,
    vehicle: &QuarterCar,
    settings: &BaselineSettings,
) -> LinearLaw {
    let ks = vehicle.spring_stiffness;
    let cs = settings.passive_damping;
    // passive: ks (x̂1 − x̂2) + cs (x̂3 − x̂4)
    let mut gain = [ks, -ks, cs, -cs];
    match baseline {
        LinearBaseline::Passive => {}
        LinearBaseline::Skyhook => gain[3] -= settings.sky_damping,
        LinearBaseline::Groundhook => gain[2] += settings.ground_damping,
        LinearBaseline::Hybrid => {
            let alpha = settings.hybrid_blend;
            gain[3] -= alpha * settings.sky_damping;
            gain[2] += (1.0 - alpha) * settings.ground_damping;
        }
    }
    LinearLaw {
        gain,
        passive_spring_stiffness: ks,
        passive_damping: cs,
    }
}
