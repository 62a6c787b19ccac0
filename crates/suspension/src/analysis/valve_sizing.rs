//! Sizing the servo valve of the hydraulic actuator from the force-loop analysis (docs/model.md
//! section 3.6; thesis section 5.4; Merritt 1967): the flow gain Csp·Kf the actuator
//! needs so that it does not lock the axle to the body, tracks the desired force to a
//! given bandwidth and can pass the flow of the ideal law on the design road; how far
//! the configured valve falls short; and a simulated check of the recommended valve on
//! the 1–15 Hz sine sweep.
//!
//! The drive electronics are kept (Kf, m/V, and the spool limit Xmax, m): the valve is
//! resized through its flow coefficient Csp (m³/s per m of spool per √Pa), so the flow
//! gain Csp·Kf (m³/s per V per √Pa) and the loop gain Kq·Kf·Klc scale by the same
//! factor. Three criteria, each a lower bound on that factor m (dimensionless):
//!
//! 1. **Lock-up** (thesis section 5.4, docs/model.md section 3.6). The closed force loop puts
//!    the damper c_eq = A²/(Kce + γ A Kq Kf Klc) between the masses; the axle locks to
//!    the body when c_eq is comparable to the body's critical damping c_crit =
//!    2 sqrt(ks M2). With c_eq(m) = A²/(Kce + γ A Kq Kf Klc·m), c_eq(m) = F·c_crit gives
//!
//!    ```text
//!      m_damping = (A²/(F·c_crit) − Kce) / (γ A Kq Kf Klc)
//!    ```
//!
//!    ([`ForceLoopDiagnosis::gain_factor_to_reach`]). The thesis's "about 50-fold"
//!    (Csp·Kf from 3e−9 to 150e−9) brings the rig's c_eq to ≈ 0.022 of critical; the
//!    default F = 0.02 asks ≈ 55-fold.
//! 2. **Force bandwidth** (Merritt 1967; docs/model.md section 3.6). With the load
//!    blocked the force follows the desired force through a first-order lag of corner
//!    ω_F = k_h/c_eq = k_h (Kce + γ A Kq Kf Klc)/A². ω_F(m) ≥ 2π f_bw gives
//!
//!    ```text
//!      m_bw = (2π f_bw A²/k_h − Kce) / (γ A Kq Kf Klc)
//!    ```
//!
//!    ≤ 1 (not binding) when the configured valve already meets f_bw.
//! 3. **Flow capacity** (no spool saturation on the design road; Merritt 1967). The
//!    fully open valve must pass the load flow of the ideal loop on the sine
//!    road x0 = X0 sin(2π f t), X0 = `road.amplitude`, at every frequency of the sweep.
//!    Merritt's load-flow equation at the ideal trajectory, in complex amplitudes,
//!
//!    ```text
//!      Q_L(jω) = X0 · |A·V(jω) + (Kce + jω Vt/(4β))·F(jω)/A|
//!    ```
//!
//!    (V = (x4 − x3)/x0 and F = actuator force/x0 of the linear closed loop: the piston
//!    flow A|x4 − x3|, plus the leakage and compressibility flows of the load pressure
//!    P_L = F/A), must not exceed what the critically centred spool passes at Xmax with
//!    the load pressure opposing the flow: each metering edge sees (Ps − Pe − |P_L|)/2
//!    (docs/model.md section 2.2 with Py + Pz = Ps + Pe), so
//!
//!    ```text
//!      Csp_flow = max_f Q_L(f) / (Xmax · sqrt((Ps − Pe − |P_L(f)|)/2))
//!    ```
//!
//!    Taking the peak flow and the peak load pressure together is conservative (they are
//!    not in phase). When |P_L| ≥ Ps − Pe at some frequency no valve can produce the
//!    ideal force: an error on `road.amplitude`, with the largest amplitude that can be
//!    served.
//!
//! The recommended valve has Csp_required = Csp · max(m_damping, m_bw, Csp_flow/Csp, 1);
//! the criterion that gives the maximum governs. Its rated flow at the Moog rating
//! (1000 psi ≈ 70 bar total valve drop, 35 bar per metering edge; docs/model.md section 3.6) is
//! Q_R = Csp·Xmax·sqrt(35e5 Pa): 3.37 L/min for the rig's Csp = 3e−5 at 1 mm, against the
//! catalogue's rated 3.8 L/min of the Moog 077-101 (docs/model.md section 2.3).
//!
//! [`check_valve`] runs the nonlinear hydraulic frequency response with a chosen Csp
//! beside the ideal linear loop, so that the recommendation (and the configured valve's
//! lock-up) can be seen in simulation.

use super::actuator::desired_force;
use super::frequency::{frequency_response, magnitude_db, FrequencyGrid};
use super::hydraulic_runs::{
    hydraulic_frequency_response, HydraulicPoint, IntegratorKind, RunSettings,
};
use super::periodic::PeriodicOptions;
use super::{linear_closed_loop, AnalysisError, Controller, Output};
use crate::hydraulic::{force_loop_diagnosis, ForceLoopDiagnosis};
use crate::lqr::DesignReport;
use crate::params::{ParameterError, Study};
use crate::Complex;

/// The total valve drop at which Moog rates its servo valves' flow (Pa): 1000 psi ≈
/// 70 bar (docs/model.md section 3.6).
pub const RATED_TOTAL_VALVE_DROP_PA: f64 = 70e5;

/// The drop across each of the two metering edges in series at the rating (Pa): half of
/// [`RATED_TOTAL_VALVE_DROP_PA`].
pub const RATED_EDGE_DROP_PA: f64 = 0.5 * RATED_TOTAL_VALVE_DROP_PA;

/// The rig's valve as catalogued (L/min): Moog 077-101, "rated 3.8 L/min" (docs/model.md
/// section 2.3, thesis chapter 3). A constant for display beside the computed rating.
pub const CATALOGUE_RATED_FLOW_LPM: f64 = 3.8;

/// The largest |nonlinear − ideal| (dB) over the sweep for which a valve is said to track
/// the ideal law ([`ValveCheck::tracks_ideal`]); the thesis's 150e−9 is within 0.75 dB.
pub const TRACKING_TOLERANCE_DB: f64 = 1.0;

/// Litres per minute in one m³/s.
pub const LPM_PER_M3_PER_S: f64 = 60_000.0;

/// The rated flow (m³/s) of a valve with flow coefficient `flow_coefficient` (Csp,
/// m³/s per m of spool per √Pa) fully open at `spool_limit_m` (Xmax, m), at the Moog
/// rating: Q_R = Csp·Xmax·sqrt([`RATED_EDGE_DROP_PA`]).
pub fn rated_flow_m3_per_s(flow_coefficient: f64, spool_limit_m: f64) -> f64 {
    flow_coefficient * spool_limit_m * RATED_EDGE_DROP_PA.sqrt()
}

/// What to size the valve for.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct ValveSizingRequest {
    /// F: the largest c_eq accepted, as a fraction of the body's critical damping
    /// 2 sqrt(ks M2) (dimensionless, finite, > 0). The thesis's 50-fold increase is
    /// F ≈ 0.022 on the rig.
    pub target_fraction_of_critical: f64,
    /// f_bw: the smallest force bandwidth with the load blocked, ω_F/(2π) (Hz, finite,
    /// > 0); the thesis's plotting range ends at 15 Hz.
    pub bandwidth_hz: f64,
    /// The sine sweep of the flow-capacity criterion (Hz), on which the ideal loop's load
    /// flow is evaluated exactly at every point.
    pub sweep: FrequencyGrid,
}

impl ValveSizingRequest {
    /// F = 0.02, f_bw = 15 Hz, the sweep 1–15 Hz at 0.05 Hz (281 points,
    /// [`FrequencyGrid::THESIS`]).
    pub const DEFAULT: Self = Self {
        target_fraction_of_critical: 0.02,
        bandwidth_hz: 15.0,
        sweep: FrequencyGrid::THESIS,
    };
}

impl Default for ValveSizingRequest {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The criterion that sets the recommended valve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum SizingCriterion {
    /// c_eq ≤ F·c_crit (no lock-up).
    LockUpDamping,
    /// ω_F/(2π) ≥ f_bw.
    ForceBandwidth,
    /// The fully open valve passes the ideal loop's load flow on the sweep.
    FlowCapacity,
    /// None: the configured valve already meets every criterion (factor 1).
    ConfiguredValve,
}

impl SizingCriterion {
    /// Machine name (snake case), for JSON.
    pub fn key(self) -> &'static str {
        match self {
            SizingCriterion::LockUpDamping => "lock_up_damping",
            SizingCriterion::ForceBandwidth => "force_bandwidth",
            SizingCriterion::FlowCapacity => "flow_capacity",
            SizingCriterion::ConfiguredValve => "configured_valve",
        }
    }

    /// Human description.
    pub fn description(self) -> &'static str {
        match self {
            SizingCriterion::LockUpDamping => "lock-up damping (c_eq ≤ F × critical damping)",
            SizingCriterion::ForceBandwidth => "force bandwidth (load blocked)",
            SizingCriterion::FlowCapacity => "flow capacity on the design road",
            SizingCriterion::ConfiguredValve => "none: the configured valve meets every criterion",
        }
    }
}

/// The flow-capacity criterion at the frequency of the sweep that needs the largest Csp.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct FlowCapacity {
    /// The governing frequency of the sweep (Hz).
    #[cfg_attr(feature = "serde", serde(rename = "freq_hz"))]
    pub frequency_hz: f64,
    /// X0, the road amplitude (m).
    pub road_amplitude_m: f64,
    /// X0·|V(jω)|, the amplitude of x4 − x3 of the ideal loop (m/s).
    pub relative_velocity_amplitude_m_per_s: f64,
    /// X0·|F(jω)|, the amplitude of the ideal actuator force (N).
    pub actuator_force_amplitude_n: f64,
    /// |P_L| = X0·|F(jω)|/A, the load-pressure amplitude (Pa).
    pub load_pressure_pa: f64,
    /// A·X0·|V(jω)|, the piston flow alone (m³/s).
    pub piston_flow_m3_per_s: f64,
    /// Q_L = X0·|A V + (Kce + jω Vt/(4β)) F/A|, the load flow needed (m³/s).
    pub load_flow_m3_per_s: f64,
    /// (Ps − Pe − |P_L|)/2, the drop left across each metering edge (Pa).
    pub edge_drop_pa: f64,
    /// Csp·Xmax·sqrt(edge drop) of the configured valve: what it passes fully open
    /// there (m³/s).
    pub configured_open_flow_m3_per_s: f64,
    /// Csp_flow = Q_L/(Xmax·sqrt(edge drop)), the smallest flow coefficient that passes
    /// it (m³/s per m of spool per √Pa).
    #[cfg_attr(
        feature = "serde",
        serde(rename = "required_flow_coefficient_m3_per_s_per_m_per_sqrt_pa")
    )]
    pub required_flow_coefficient: f64,
    /// The largest |P_L| over the sweep (Pa) (not necessarily at the governing
    /// frequency).
    pub max_load_pressure_pa: f64,
    /// The largest Q_L over the sweep (m³/s).
    pub max_load_flow_m3_per_s: f64,
}

/// The recommended valve and how far the configured one falls short.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct ValveSizing {
    /// The force loop of the configured valve (c_eq, k_h, γ, …).
    pub diagnosis: ForceLoopDiagnosis,
    /// F, as requested (dimensionless).
    pub target_fraction_of_critical: f64,
    /// f_bw, as requested (Hz).
    pub bandwidth_hz: f64,
    /// m_damping = (A²/(F·c_crit) − Kce)/(γ A Kq Kf Klc) (dimensionless).
    pub damping_gain_factor: f64,
    /// m_bw = (2π f_bw A²/k_h − Kce)/(γ A Kq Kf Klc) (dimensionless; ≤ 1 when not
    /// binding, ≤ 0 when the leakage alone meets the bandwidth).
    pub bandwidth_gain_factor: f64,
    /// m_bw > 1: the configured valve is slower than f_bw.
    pub bandwidth_binding: bool,
    /// The flow-capacity criterion.
    pub flow_capacity: FlowCapacity,
    /// Csp_flow/Csp (dimensionless; ≤ 1 when the configured valve passes the flow).
    pub flow_capacity_gain_factor: f64,
    /// The criterion that sets the recommendation.
    pub governing_criterion: SizingCriterion,
    /// m = max(m_damping, m_bw, Csp_flow/Csp, 1), the factor on Csp (and on Csp·Kf)
    /// (dimensionless).
    pub gain_factor: f64,
    /// Kf, kept (m/V).
    pub spool_gain_m_per_v: f64,
    /// Xmax, kept (m).
    pub spool_limit_m: f64,
    /// Csp of the configuration (m³/s per m of spool per √Pa).
    #[cfg_attr(
        feature = "serde",
        serde(rename = "current_flow_coefficient_m3_per_s_per_m_per_sqrt_pa")
    )]
    pub current_flow_coefficient: f64,
    /// Csp_required = m·Csp (m³/s per m of spool per √Pa).
    #[cfg_attr(
        feature = "serde",
        serde(rename = "required_flow_coefficient_m3_per_s_per_m_per_sqrt_pa")
    )]
    pub required_flow_coefficient: f64,
    /// Csp·Kf of the configuration (m³/s per V per √Pa).
    pub current_flow_gain: f64,
    /// Csp_required·Kf (m³/s per V per √Pa).
    pub required_flow_gain: f64,
    /// Csp·Xmax·sqrt(35e5 Pa), the configured valve's rated flow (m³/s).
    pub current_rated_flow_m3_per_s: f64,
    /// Csp_required·Xmax·sqrt(35e5 Pa), the recommended valve's rated flow (m³/s).
    pub required_rated_flow_m3_per_s: f64,
    /// c_eq of the recommended valve, A²/(Kce + γ A Kq Kf Klc·m) (N·s/m).
    pub required_equivalent_damping_n_s_per_m: f64,
    /// c_eq/c_crit of the recommended valve (dimensionless).
    pub required_damping_ratio_to_critical: f64,
    /// ω_F/(2π) = k_h/(2π c_eq) of the recommended valve (Hz).
    pub required_force_bandwidth_hz: f64,
}

impl ValveSizing {
    /// The configured valve's rated flow (L/min).
    pub fn current_rated_flow_lpm(&self) -> f64 {
        self.current_rated_flow_m3_per_s * LPM_PER_M3_PER_S
    }

    /// The recommended valve's rated flow (L/min).
    pub fn required_rated_flow_lpm(&self) -> f64 {
        self.required_rated_flow_m3_per_s * LPM_PER_M3_PER_S
    }
}

fn require_positive(
    key: &str,
    value: f64,
    unit: &'static str,
    what: &str,
) -> Result<(), ParameterError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ParameterError::new(
            key,
            value,
            unit,
            format!("a finite number > 0 ({what})"),
        ))
    }
}

fn finite(what: &str, value: f64) -> Result<f64, AnalysisError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(AnalysisError::NonFinite {
            what: what.to_string(),
        })
    }
}

/// The accepted range of [`ValveSizingRequest::target_fraction_of_critical`]: from 10⁻³
/// (a valve about 20 times the thesis's 50-fold at the preset; below it the sized valve's
/// loop is so stiff that the check sweep's runs grow without useful bound) to 1 (critical
/// damping).
pub const TARGET_FRACTION_RANGE: (f64, f64) = (1e-3, 1.0);

/// Size the servo valve for `controller` (an active law through the actuator) on the
/// study (module documentation: the three criteria and their equations).
///
/// For the thesis rig with the sub-optimal law (γ = 1.748, c_eq = 2451 N·s/m = 1.09 of
/// the critical 2248 N·s/m) the lock-up criterion governs: F = 0.02 asks ≈ 54.5-fold,
/// Csp·Kf ≈ 164e−9 (F = 0.022 gives the thesis's ≈ 50-fold, 150e−9), a rated flow of
/// ≈ 184 L/min against the configured 3.37 L/min.
///
/// Errors: a fraction or a bandwidth that is not finite and > 0
/// (`AnalysisError::Parameter`), an invalid study, a semi-active or otherwise
/// non-linear controller, a fraction the leakage alone already meets
/// (`HydraulicError::UnreachableDamping`), a road amplitude whose ideal force needs more
/// load pressure than the supply gives.
pub fn size_valve(
    study: &Study,
    report: &DesignReport,
    controller: Controller,
    request: &ValveSizingRequest,
) -> Result<ValveSizing, AnalysisError> {
    let (lo, hi) = TARGET_FRACTION_RANGE;
    let fraction = request.target_fraction_of_critical;
    if !(fraction >= lo && fraction <= hi) {
        return Err(ParameterError::new(
            "valve_sizing.target_fraction_of_critical",
            fraction,
            "",
            format!("a fraction of the body's critical damping from {lo} to {hi}"),
        )
        .into());
    }
    require_positive(
        "valve_sizing.bandwidth",
        request.bandwidth_hz,
        "Hz",
        "the force bandwidth with the load blocked",
    )?;
    // Re-validate the sweep (its fields are public).
    let sweep = FrequencyGrid::new(
        request.sweep.from_hz,
        request.sweep.to_hz,
        request.sweep.points,
        request.sweep.spacing,
    )?;
    study.road.validate("road")?;
    let law = desired_force(controller, study, report)?;
    let gamma = law.loop_factor(&study.vehicle);
    let diagnosis = force_loop_diagnosis(&study.actuator, &study.vehicle, gamma)?;
    let actuator = &study.actuator;

    // 1. Lock-up.
    let damping_gain_factor =
        diagnosis.gain_factor_to_reach(request.target_fraction_of_critical)?;

    // 2. Force bandwidth: ω_F(m) = k_h (Kce + γ A L m)/A² ≥ 2π f_bw.
    let area = diagnosis.piston_area_m2;
    let kce = diagnosis.flow_pressure_coefficient_kce;
    let loop_gain = gamma * area * diagnosis.loop_flow_gain_m3_per_s_per_n;
    let omega_bw = 2.0 * std::f64::consts::PI * request.bandwidth_hz;
    let bandwidth_gain_factor = finite(
        "the bandwidth gain factor",
        (omega_bw * area * area / diagnosis.hydraulic_stiffness_n_per_m - kce) / loop_gain,
    )?;

    // 3. Flow capacity on the sweep.
    let flow_capacity = flow_capacity(study, report, controller, &diagnosis, &sweep)?;
    let csp = actuator.flow_coefficient;
    let flow_capacity_gain_factor = finite(
        "the flow-capacity gain factor",
        flow_capacity.required_flow_coefficient / csp,
    )?;

    let candidates = [
        (damping_gain_factor, SizingCriterion::LockUpDamping),
        (bandwidth_gain_factor, SizingCriterion::ForceBandwidth),
        (flow_capacity_gain_factor, SizingCriterion::FlowCapacity),
    ];
    let (mut gain_factor, mut governing_criterion) = (1.0, SizingCriterion::ConfiguredValve);
    for (m, criterion) in candidates {
        if m > gain_factor {
            gain_factor = m;
            governing_criterion = criterion;
        }
    }
    let kf = actuator.spool_gain;
    let xmax = actuator.spool_limit;
    let required_flow_coefficient = gain_factor * csp;
    let c_eq = diagnosis.equivalent_damping_at_gain_factor(gain_factor);
    let out = ValveSizing {
        diagnosis,
        target_fraction_of_critical: request.target_fraction_of_critical,
        bandwidth_hz: request.bandwidth_hz,
        damping_gain_factor,
        bandwidth_gain_factor,
        bandwidth_binding: bandwidth_gain_factor > 1.0,
        flow_capacity,
        flow_capacity_gain_factor,
        governing_criterion,
        gain_factor,
        spool_gain_m_per_v: kf,
        spool_limit_m: xmax,
        current_flow_coefficient: csp,
        required_flow_coefficient,
        current_flow_gain: csp * kf,
        required_flow_gain: required_flow_coefficient * kf,
        current_rated_flow_m3_per_s: rated_flow_m3_per_s(csp, xmax),
        required_rated_flow_m3_per_s: rated_flow_m3_per_s(required_flow_coefficient, xmax),
        required_equivalent_damping_n_s_per_m: c_eq,
        required_damping_ratio_to_critical: c_eq / diagnosis.body_critical_damping_n_s_per_m,
        required_force_bandwidth_hz: diagnosis.hydraulic_stiffness_n_per_m
            / c_eq
            / (2.0 * std::f64::consts::PI),
    };
    for (what, v) in [
        ("the required flow gain", out.required_flow_gain),
        ("the required rated flow", out.required_rated_flow_m3_per_s),
        // In L/min too (×60 000), the unit it is printed in: 1e304 m³/s is finite, its
        // L/min overflow (bulk_modulus = 1e-300 printed "inf L/min").
        (
            "the required rated flow in L/min",
            out.required_rated_flow_lpm(),
        ),
        (
            "the required flow coefficient",
            out.required_flow_coefficient,
        ),
        (
            "the recommended valve's c_eq",
            out.required_equivalent_damping_n_s_per_m,
        ),
        (
            "the recommended valve's bandwidth",
            out.required_force_bandwidth_hz,
        ),
    ] {
        finite(what, v)?;
    }
    Ok(out)
}

/// Criterion 3 (module documentation): the largest Csp the sweep asks for.
fn flow_capacity(
    study: &Study,
    report: &DesignReport,
    controller: Controller,
    diagnosis: &ForceLoopDiagnosis,
    sweep: &FrequencyGrid,
) -> Result<FlowCapacity, AnalysisError> {
    let a = &study.actuator;
    let x0 = study.road.amplitude;
    let area = diagnosis.piston_area_m2;
    let kce = diagnosis.flow_pressure_coefficient_kce;
    let compliance = diagnosis.total_volume_m3 / (4.0 * a.bulk_modulus);
    let drop = a.supply_pressure - a.return_pressure;
    let frequencies = sweep.frequencies_hz();
    let closed_loop = linear_closed_loop(controller, study, report)?;
    let response = frequency_response(
        &closed_loop,
        &frequencies,
        &[Output::RelativeVelocity, Output::ActuatorForce],
    )?;
    let (Some(velocity), Some(force)) = (
        response.of(Output::RelativeVelocity),
        response.of(Output::ActuatorForce),
    ) else {
        return Err(AnalysisError::NonFinite {
            what: "the ideal loop's relative velocity and force".into(),
        });
    };
    let mut best: Option<FlowCapacity> = None;
    let (mut max_pressure, mut max_flow) = (0.0_f64, 0.0_f64);
    for ((&f, &v), &force) in frequencies.iter().zip(velocity).zip(force) {
        let omega = 2.0 * std::f64::consts::PI * f;
        let pressure = x0 * force.norm() / area;
        let flow = x0 * (v * area + Complex::new(kce, omega * compliance) * force / area).norm();
        max_pressure = max_pressure.max(pressure);
        max_flow = max_flow.max(flow);
        let edge_drop = 0.5 * (drop - pressure);
        if !(edge_drop > 0.0) {
            continue; // reported below, with the largest pressure of the sweep
        }
        let open = a.spool_limit * edge_drop.sqrt();
        let required = flow / open;
        if best.is_none_or(|b| required > b.required_flow_coefficient) {
            best = Some(FlowCapacity {
                frequency_hz: f,
                road_amplitude_m: x0,
                relative_velocity_amplitude_m_per_s: x0 * v.norm(),
                actuator_force_amplitude_n: x0 * force.norm(),
                load_pressure_pa: pressure,
                piston_flow_m3_per_s: x0 * v.norm() * area,
                load_flow_m3_per_s: flow,
                edge_drop_pa: edge_drop,
                configured_open_flow_m3_per_s: a.flow_coefficient * open,
                required_flow_coefficient: required,
                max_load_pressure_pa: 0.0,
                max_load_flow_m3_per_s: 0.0,
            });
        }
    }
    if !(max_pressure.is_finite() && max_flow.is_finite()) {
        return Err(AnalysisError::NonFinite {
            what: "the ideal loop's load flow or pressure on the sweep".into(),
        });
    }
    if !(max_pressure < drop) {
        // The ideal force scales with X0 (linear loop): the largest amplitude served.
        let largest = x0 * drop / max_pressure;
        return Err(ParameterError::new(
            "road.amplitude",
            x0,
            "m",
            format!(
                "less than {largest:.4e} m (the ideal force on the sweep would need a load \
                 pressure of {max_pressure:.4e} Pa, beyond Ps − Pe = {drop:.4e} Pa: no valve \
                 can produce it)"
            ),
        )
        .into());
    }
    let mut best = best.ok_or_else(|| AnalysisError::NonFinite {
        what: "the flow-capacity criterion".into(),
    })?;
    best.max_load_pressure_pa = max_pressure;
    best.max_load_flow_m3_per_s = max_flow;
    finite(
        "the flow-capacity flow coefficient",
        best.required_flow_coefficient,
    )?;
    Ok(best)
}

/// How the simulated check runs.
#[derive(Debug, Clone, PartialEq)]
pub struct ValveCheckRequest {
    /// The sine frequencies (Hz, each finite and > 0; at least one).
    pub frequencies_hz: Vec<f64>,
    /// The integrator (`Auto`: RODAS4 at a high servo gain, RK4 at the rig's).
    pub settings: RunSettings,
    /// The periodic steady-state detection.
    pub periodic: PeriodicOptions,
    /// Threads over the frequencies (≥ 1; 0 counts as 1).
    pub threads: usize,
}

impl ValveCheckRequest {
    /// The thesis's sweep, 1, 2, …, 15 Hz, with the library's run defaults.
    pub fn thesis(threads: usize) -> Self {
        Self {
            frequencies_hz: (1..=15).map(f64::from).collect(),
            settings: RunSettings::DEFAULT,
            periodic: PeriodicOptions::DEFAULT,
            threads,
        }
    }
}

/// One frequency of the simulated check.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct ValveCheckPoint {
    /// Frequency (Hz).
    #[cfg_attr(feature = "serde", serde(rename = "freq_hz"))]
    pub frequency_hz: f64,
    /// Body, through the hydraulic actuator: 20 log10(p-p x2 / p-p x0) (dB, thesis eq 5.1).
    pub body_db: f64,
    /// Axle, through the hydraulic actuator (dB).
    pub axle_db: f64,
    /// Body, ideal actuator: 20 log10 |X2/X0| (dB).
    pub ideal_body_db: f64,
    /// Axle, ideal actuator (dB).
    pub ideal_axle_db: f64,
    /// body_db − ideal_body_db (dB).
    pub body_difference_db: f64,
    /// axle_db − ideal_axle_db (dB).
    pub axle_difference_db: f64,
    /// Fraction of the last period with the spool command clamped at Xmax (1).
    pub spool_saturated_fraction: f64,
    /// max |Xsp| over the last period (m).
    pub peak_spool_m: f64,
    /// Periods integrated until periodic.
    pub periods: usize,
    /// The integrator used.
    pub integrator: IntegratorKind,
}

/// The nonlinear frequency response of one valve beside the ideal law.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct ValveCheck {
    /// Csp simulated (m³/s per m of spool per √Pa).
    #[cfg_attr(
        feature = "serde",
        serde(rename = "flow_coefficient_m3_per_s_per_m_per_sqrt_pa")
    )]
    pub flow_coefficient: f64,
    /// Csp·Kf simulated (m³/s per V per √Pa).
    pub flow_gain: f64,
    /// One row per frequency, in the request's order.
    #[cfg_attr(feature = "serde", serde(rename = "rows"))]
    pub points: Vec<ValveCheckPoint>,
    /// max |body_difference_db| (dB).
    pub max_abs_body_difference_db: f64,
    /// max |axle_difference_db| (dB).
    pub max_abs_axle_difference_db: f64,
    /// The larger of the two (dB).
    pub max_abs_difference_db: f64,
    /// The largest body response through the actuator (dB) and its frequency (Hz).
    pub peak_body_db: f64,
    /// Frequency of [`ValveCheck::peak_body_db`] (Hz).
    #[cfg_attr(feature = "serde", serde(rename = "peak_body_freq_hz"))]
    pub peak_body_frequency_hz: f64,
    /// The largest spool-saturated fraction over the sweep (1).
    pub max_spool_saturated_fraction: f64,
}

impl ValveCheck {
    /// True when max |difference| ≤ `tolerance_db` (dB) over the sweep (a NaN never
    /// tracks).
    pub fn tracks_ideal_within(&self, tolerance_db: f64) -> bool {
        self.max_abs_difference_db <= tolerance_db
    }

    /// [`ValveCheck::tracks_ideal_within`] at [`TRACKING_TOLERANCE_DB`] (1 dB).
    pub fn tracks_ideal(&self) -> bool {
        self.tracks_ideal_within(TRACKING_TOLERANCE_DB)
    }
}

/// Simulate the valve with flow coefficient `flow_coefficient` (Csp, m³/s per m
/// of spool per √Pa; Kf and Xmax as configured) on the sine road `road.amplitude` at each
/// frequency of `request`: the nonlinear response
/// ([`hydraulic_frequency_response`]) beside the ideal linear loop's exact response.
pub fn check_valve(
    study: &Study,
    report: &DesignReport,
    controller: Controller,
    flow_coefficient: f64,
    request: &ValveCheckRequest,
) -> Result<ValveCheck, AnalysisError> {
    if request.frequencies_hz.is_empty() {
        return Err(AnalysisError::Grid(
            "the check has no frequency: give at least one".into(),
        ));
    }
    let valve = with_valve(study, flow_coefficient)?;
    // The ideal response first: its checks of the loop and the grid come before any
    // integration.
    let ideal = ideal_response(&valve, report, controller, &request.frequencies_hz)?;
    let law = desired_force(controller, &valve, report)?;
    let points = hydraulic_frequency_response(
        &valve,
        law,
        &request.frequencies_hz,
        &request.settings,
        &request.periodic,
        request.threads.max(1),
        |_, _| {},
    )?;
    check_from_points(&valve, flow_coefficient, &ideal, &points)
}

/// The study with Csp = `flow_coefficient` (checked).
fn with_valve(study: &Study, flow_coefficient: f64) -> Result<Study, AnalysisError> {
    let mut valve = *study;
    valve.actuator.flow_coefficient = flow_coefficient;
    valve.actuator.validate("hydraulic")?;
    Ok(valve)
}

/// The ideal linear loop's body and axle response at `frequencies_hz`.
fn ideal_response(
    valve: &Study,
    report: &DesignReport,
    controller: Controller,
    frequencies_hz: &[f64],
) -> Result<crate::analysis::frequency::FrequencyResponse, AnalysisError> {
    let closed_loop = linear_closed_loop(controller, valve, report)?;
    frequency_response(
        &closed_loop,
        frequencies_hz,
        &[Output::BodyDisplacement, Output::AxleDisplacement],
    )
}

/// [`check_valve`] from a sweep already run: `points` must be
/// [`hydraulic_frequency_response`] of the study with Csp = `flow_coefficient`, the
/// law [`desired_force`] of `controller`, at `request`'s frequencies, settings and
/// periodic options (a caller that runs that sweep for another purpose shares it; each
/// point depends on its own frequency only). The frequencies are checked: points at other
/// frequencies, or another number of them, are an [`AnalysisError::Grid`].
pub fn check_valve_from_points(
    study: &Study,
    report: &DesignReport,
    controller: Controller,
    flow_coefficient: f64,
    request: &ValveCheckRequest,
    points: &[HydraulicPoint],
) -> Result<ValveCheck, AnalysisError> {
    let same = points.len() == request.frequencies_hz.len()
        && points
            .iter()
            .zip(&request.frequencies_hz)
            .all(|(p, f)| p.frequency_hz.to_bits() == f.to_bits());
    if !same {
        return Err(AnalysisError::Grid(format!(
            "the {} points given are not the check's {} frequencies",
            points.len(),
            request.frequencies_hz.len()
        )));
    }
    let valve = with_valve(study, flow_coefficient)?;
    let ideal = ideal_response(&valve, report, controller, &request.frequencies_hz)?;
    check_from_points(&valve, flow_coefficient, &ideal, points)
}

/// The check's rows and summary from the nonlinear points and the ideal response at the
/// same frequencies.
fn check_from_points(
    valve: &Study,
    flow_coefficient: f64,
    ideal: &crate::analysis::frequency::FrequencyResponse,
    points: &[HydraulicPoint],
) -> Result<ValveCheck, AnalysisError> {
    let ideal_db = |o: Output, i: usize| {
        ideal
            .of(o)
            .and_then(|v| v.get(i))
            .map_or(f64::NAN, |h| magnitude_db(*h))
    };
    let rows: Vec<ValveCheckPoint> = points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let (ib, ia) = (
                ideal_db(Output::BodyDisplacement, i),
                ideal_db(Output::AxleDisplacement, i),
            );
            ValveCheckPoint {
                frequency_hz: p.frequency_hz,
                body_db: p.body_db,
                axle_db: p.axle_db,
                ideal_body_db: ib,
                ideal_axle_db: ia,
                body_difference_db: p.body_db - ib,
                axle_difference_db: p.axle_db - ia,
                spool_saturated_fraction: p.spool_saturated_fraction,
                peak_spool_m: p.peak_spool_m,
                periods: p.periods,
                integrator: p.plan_kind,
            }
        })
        .collect();
    if let Some(p) = rows
        .iter()
        .find(|p| !(p.body_difference_db.is_finite() && p.axle_difference_db.is_finite()))
    {
        return Err(AnalysisError::NonFinite {
            what: format!("the check's response at {} Hz", p.frequency_hz),
        });
    }
    let max_abs =
        |g: fn(&ValveCheckPoint) -> f64| rows.iter().fold(0.0_f64, |m, p| m.max(g(p).abs()));
    let max_abs_body_difference_db = max_abs(|p| p.body_difference_db);
    let max_abs_axle_difference_db = max_abs(|p| p.axle_difference_db);
    let (peak_body_db, peak_body_frequency_hz) = rows
        .iter()
        .map(|p| (p.body_db, p.frequency_hz))
        .fold((f64::NEG_INFINITY, f64::NAN), |best, x| {
            if x.0 > best.0 {
                x
            } else {
                best
            }
        });
    Ok(ValveCheck {
        flow_coefficient,
        flow_gain: flow_coefficient * valve.actuator.spool_gain,
        max_abs_body_difference_db,
        max_abs_axle_difference_db,
        max_abs_difference_db: max_abs_body_difference_db.max(max_abs_axle_difference_db),
        peak_body_db,
        peak_body_frequency_hz,
        max_spool_saturated_fraction: rows
            .iter()
            .fold(0.0_f64, |m, p| m.max(p.spool_saturated_fraction)),
        points: rows,
    })
}
