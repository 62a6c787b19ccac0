//! The linearised force loop and the lock-up diagnosis (docs/model.md section 3.6; thesis
//! section 5.4, Figures 5.14–5.15; Merritt 1967).

use super::HydraulicError;
use crate::params::HydraulicActuator;
use crate::quarter_car::QuarterCar;

/// The force loop linearised at null (docs/model.md section 3.6):
///
/// ```text
///   F(s) = [A Kq Kf Klc Fd(s) − A² s X_rel(s)] / [(Vt/(4β)) s + Kce + γ A Kq Kf Klc]
/// ```
///
/// Toward relative motion the actuator is a spring k_h in series with a damper
/// c_eq = A²/(Kce + γ A Kq Kf Klc); toward the desired force (load blocked) a first-order
/// lag with corner ω_F = k_h/c_eq. When c_eq is comparable to the body's critical damping
/// 2 sqrt(ks M2), the axle locks to the body (the thesis's "lock-up").
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct ForceLoopDiagnosis {
    /// γ, the loop factor of the acceleration feedback (dimensionless; 1 − ka/M2 for the
    /// sub-optimal law, see [`DesiredForce::loop_factor`](super::DesiredForce::loop_factor)).
    pub loop_factor_gamma: f64,
    /// A = (Ay + Az)/2, the piston area (m²).
    pub piston_area_m2: f64,
    /// Vt = Vy0 + Vz0, total chamber volume at null (m³).
    pub total_volume_m3: f64,
    /// d = sqrt((Ps − Pe)/2), root of the drop across each edge at null with equal
    /// chamber pressures (√Pa; thesis eq 5.2–5.3).
    pub valve_drop_root_sqrt_pa: f64,
    /// Kq = Csp·d, the flow gain at null (m³/s per m of spool, i.e. m²/s; thesis eq 5.6).
    #[cfg_attr(feature = "serde", serde(rename = "flow_gain_kq_m2_per_s"))]
    pub flow_gain_kq: f64,
    /// Kce = Kc + Ctp, the flow–pressure coefficient (m³/s per Pa): Kc = 0 for the
    /// critically centred valve at null, Ctp = Cp for the mass-conserving leakage
    /// (Ql = Cp·P_L). (The thesis's Figure 5.11 form cancels in P_L: Kce = 0 there.)
    #[cfg_attr(
        feature = "serde",
        serde(rename = "flow_pressure_coefficient_kce_m3_per_s_per_pa")
    )]
    pub flow_pressure_coefficient_kce: f64,
    /// Kq·Kf·Klc, the force-loop gain from force error to load flow (m³/s per N).
    pub loop_flow_gain_m3_per_s_per_n: f64,
    /// k_h = β (Ay²/Vy0 + Az²/Vz0), the hydraulic spring (N/m); = 4βA²/Vt for the
    /// symmetric actuator.
    pub hydraulic_stiffness_n_per_m: f64,
    /// sqrt(k_h/M2)/(2π), the single-mass estimate with the body (Hz).
    pub hydraulic_natural_frequency_body_hz: f64,
    /// sqrt(k_h/M1)/(2π), the single-mass estimate with the axle (Hz).
    pub hydraulic_natural_frequency_axle_hz: f64,
    /// sqrt(k_h (1/M1 + 1/M2))/(2π), the relative mode of the two masses on k_h (Hz).
    pub hydraulic_natural_frequency_relative_hz: f64,
    /// c_eq = A²/(Kce + γ A Kq Kf Klc), the damper the closed force loop puts between the
    /// masses (N·s/m).
    pub equivalent_damping_n_s_per_m: f64,
    /// 2 sqrt(ks M2), the body's critical damping on its spring (N·s/m).
    pub body_critical_damping_n_s_per_m: f64,
    /// c_eq / (2 sqrt(ks M2)) (dimensionless): ≳ 1 means lock-up.
    pub damping_ratio_to_critical: f64,
    /// ω_F/(2π) with ω_F = k_h/c_eq, the force bandwidth with the load blocked (Hz).
    pub force_bandwidth_hz: f64,
    /// 1/ω_F, the force loop's time constant with the load blocked (s).
    pub force_time_constant_s: f64,
}

/// The force-loop diagnosis of docs/model.md section 3.6 for an actuator, a vehicle and a loop
/// factor γ (dimensionless, > 0). The actuator is validated with the prefix
/// `hydraulic`, the vehicle with `vehicle`.
///
/// For the rig (A = 0.285e−3 m², d = 2217 √Pa, Klc = 0.01 V/N, γ = 1.748) this gives
/// c_eq ≈ 2.45 kN·s/m at Csp·Kf = 3e−9 (1.09 of the body's critical 2.25 kN·s/m) and
/// ≈ 49 N·s/m at 150e−9; k_h ≈ 4.9e6 N/m, 41 Hz (body), 102 Hz (axle), 110 Hz
/// (relative).
pub fn force_loop_diagnosis(
    actuator: &HydraulicActuator,
    vehicle: &QuarterCar,
    gamma: f64,
) -> Result<ForceLoopDiagnosis, HydraulicError> {
    actuator.validate("hydraulic")?;
    vehicle.validate("vehicle")?;
    if !(gamma.is_finite() && gamma > 0.0) {
        return Err(HydraulicError::LoopFactor { gamma });
    }
    let a = actuator;
    let area = 0.5 * (a.piston_area_y + a.piston_area_z);
    let total_volume = a.chamber_volume_y + a.chamber_volume_z;
    let d = (0.5 * (a.supply_pressure - a.return_pressure)).sqrt();
    let kq = a.flow_coefficient * d;
    let kce = a.leakage_coefficient;
    let loop_gain = kq * a.spool_gain * a.load_cell_gain;
    let k_h = a.bulk_modulus
        * (a.piston_area_y * a.piston_area_y / a.chamber_volume_y
            + a.piston_area_z * a.piston_area_z / a.chamber_volume_z);
    let two_pi = 2.0 * std::f64::consts::PI;
    let c_eq = area * area / (kce + gamma * area * loop_gain);
    let c_crit = 2.0 * (vehicle.spring_stiffness * vehicle.body_mass).sqrt();
    let omega_f = k_h / c_eq;
    let out = ForceLoopDiagnosis {
        loop_factor_gamma: gamma,
        piston_area_m2: area,
        total_volume_m3: total_volume,
        valve_drop_root_sqrt_pa: d,
        flow_gain_kq: kq,
        flow_pressure_coefficient_kce: kce,
        loop_flow_gain_m3_per_s_per_n: loop_gain,
        hydraulic_stiffness_n_per_m: k_h,
        hydraulic_natural_frequency_body_hz: (k_h / vehicle.body_mass).sqrt() / two_pi,
        hydraulic_natural_frequency_axle_hz: (k_h / vehicle.axle_mass).sqrt() / two_pi,
        hydraulic_natural_frequency_relative_hz: (k_h
            * (1.0 / vehicle.axle_mass + 1.0 / vehicle.body_mass))
            .sqrt()
            / two_pi,
        equivalent_damping_n_s_per_m: c_eq,
        body_critical_damping_n_s_per_m: c_crit,
        damping_ratio_to_critical: c_eq / c_crit,
        force_bandwidth_hz: omega_f / two_pi,
        force_time_constant_s: 1.0 / omega_f,
    };
    let values = [
        out.equivalent_damping_n_s_per_m,
        out.hydraulic_stiffness_n_per_m,
        out.force_bandwidth_hz,
        out.force_time_constant_s,
        out.hydraulic_natural_frequency_relative_hz,
    ];
    if let Some(&value) = values.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
        return Err(HydraulicError::NonFiniteResult {
            quantity: "force-loop quantity (parameters out of range)",
            value,
        });
    }
    Ok(out)
}

impl ForceLoopDiagnosis {
    /// c_eq (N·s/m) if the loop gain Kq·Kf·Klc is multiplied by `factor`:
    /// A²/(Kce + γ A Kq Kf Klc·factor).
    pub fn equivalent_damping_at_gain_factor(&self, factor: f64) -> f64 {
        let area = self.piston_area_m2;
        area * area
            / (self.flow_pressure_coefficient_kce
                + self.loop_factor_gamma * area * self.loop_flow_gain_m3_per_s_per_n * factor)
    }

    /// c_eq at the loop gain multiplied by `factor`, as a fraction of the body's critical
    /// damping 2 sqrt(ks M2) (dimensionless).
    pub fn damping_ratio_at_gain_factor(&self, factor: f64) -> f64 {
        self.equivalent_damping_at_gain_factor(factor) / self.body_critical_damping_n_s_per_m
    }

    /// The factor m by which the loop gain Kq·Kf·Klc must be multiplied for c_eq to equal
    /// `fraction_of_critical` × 2 sqrt(ks M2) (dimensionless, finite, > 0):
    /// m = (A²/(fraction·c_crit) − Kce)/(γ A Kq Kf Klc). The thesis's "≈ 50-fold"
    /// (section 5.4) is the factor that takes the rig's Csp·Kf = 3e−9 to 150e−9.
    /// Errors if the fraction is not finite and > 0, or if the leakage alone already
    /// damps less than asked (m ≤ 0).
    pub fn gain_factor_to_reach(&self, fraction_of_critical: f64) -> Result<f64, HydraulicError> {
        if !(fraction_of_critical.is_finite() && fraction_of_critical > 0.0) {
            return Err(HydraulicError::UnreachableDamping {
                fraction_of_critical,
                detail: "the fraction must be finite and > 0",
            });
        }
        let area = self.piston_area_m2;
        let target = fraction_of_critical * self.body_critical_damping_n_s_per_m;
        let factor = (area * area / target - self.flow_pressure_coefficient_kce)
            / (self.loop_factor_gamma * area * self.loop_flow_gain_m3_per_s_per_n);
        if factor.is_finite() && factor > 0.0 {
            Ok(factor)
        } else {
            Err(HydraulicError::UnreachableDamping {
                fraction_of_critical,
                detail: "the piston leakage alone already gives less damping than that",
            })
        }
    }
}
