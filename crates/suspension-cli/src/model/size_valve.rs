//! The JSON document of `suspension size-valve --json`: the recommendation of
//! [`ValveSizing`] (with the configured valve's force loop, [`ForceLoopDiagnosis`],
//! under `current_*` keys), the flow-capacity criterion, and the simulated check of both
//! valves ([`ValveCheck`], each row a [`ValveCheckPoint`]) unless `--no-check`.
//!
//! [`ForceLoopDiagnosis`]: suspension::hydraulic::ForceLoopDiagnosis
//! [`ValveCheckPoint`]: suspension::analysis::valve_sizing::ValveCheckPoint

use schemars::{JsonSchema, Schema};
use serde::Serialize;
use serde_json::Value;
use suspension::analysis::valve_sizing::{
    FlowCapacity, SizingCriterion, ValveCheck, ValveSizing, CATALOGUE_RATED_FLOW_LPM,
    LPM_PER_M3_PER_S, RATED_TOTAL_VALVE_DROP_PA, TRACKING_TOLERANCE_DB,
};
use suspension::analysis::Controller;

use crate::error::CliError;
use crate::output::SCHEMA_VERSION;

/// The schema of the document: the quarter car's, or the half or full car's
/// ([`super::car::CarSizeValveJson`], which has the key `model`).
pub fn schema() -> Schema {
    super::schema_for::<SizeValveDocument>()
}

/// The document of `size-valve --json`, whichever vehicle (for the schema).
#[derive(JsonSchema)]
#[serde(untagged)]
#[allow(dead_code, clippy::large_enum_variant)] // only its schema is used, never built
enum SizeValveDocument<'a> {
    /// The quarter car.
    Quarter(SizeValveJson<'a>),
    /// The half or full car.
    Car(super::car::CarSizeValveJson<'a>),
}

/// The simulated check of both valves.
pub struct Checks {
    /// The recommended valve.
    pub recommended: ValveCheck,
    /// The configured valve.
    pub configured: ValveCheck,
    /// Threads the check ran on.
    pub threads: usize,
}

/// The unit of the flow gains Csp·Kf, as the document states it.
const FLOW_GAIN_UNIT: &str = "m³/s per V per √Pa";

/// The flow-capacity criterion at the governing frequency. (Not the library's
/// [`FlowCapacity`] itself: its required Csp is a top-level key of the document,
/// `flow_capacity_flow_coefficient_…`, and the load flow is also shown in L/min.)
#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
struct FlowCapacityJson {
    /// The governing frequency of the sweep (Hz).
    freq_hz: f64,
    /// X0, the road amplitude (m).
    road_amplitude_m: f64,
    /// The amplitude of x4 − x3 of the ideal loop (m/s).
    relative_velocity_amplitude_m_per_s: f64,
    /// The amplitude of the ideal actuator force (N).
    actuator_force_amplitude_n: f64,
    /// |P_L|, the load-pressure amplitude (Pa).
    load_pressure_pa: f64,
    /// The piston flow alone (m³/s).
    piston_flow_m3_per_s: f64,
    /// Q_L, the load flow needed (m³/s).
    load_flow_m3_per_s: f64,
    /// Q_L in L/min.
    load_flow_lpm: f64,
    /// The drop left across each metering edge (Pa).
    edge_drop_pa: f64,
    /// What the configured valve passes fully open there (m³/s).
    configured_open_flow_m3_per_s: f64,
    /// The largest |P_L| over the sweep (Pa).
    max_load_pressure_pa: f64,
    /// The largest Q_L over the sweep (m³/s).
    max_load_flow_m3_per_s: f64,
}

impl FlowCapacityJson {
    fn new(f: &FlowCapacity) -> Self {
        Self {
            freq_hz: f.frequency_hz,
            road_amplitude_m: f.road_amplitude_m,
            relative_velocity_amplitude_m_per_s: f.relative_velocity_amplitude_m_per_s,
            actuator_force_amplitude_n: f.actuator_force_amplitude_n,
            load_pressure_pa: f.load_pressure_pa,
            piston_flow_m3_per_s: f.piston_flow_m3_per_s,
            load_flow_m3_per_s: f.load_flow_m3_per_s,
            load_flow_lpm: f.load_flow_m3_per_s * LPM_PER_M3_PER_S,
            edge_drop_pa: f.edge_drop_pa,
            configured_open_flow_m3_per_s: f.configured_open_flow_m3_per_s,
            max_load_pressure_pa: f.max_load_pressure_pa,
            max_load_flow_m3_per_s: f.max_load_flow_m3_per_s,
        }
    }
}

/// One valve's simulated check: the library's [`ValveCheck`] and its verdict.
#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
struct ValveCheckJson<'a> {
    #[serde(flatten)]
    check: &'a ValveCheck,
    /// [`ValveCheck::tracks_ideal`]: max |Δ| within `tolerance_db` of the check.
    within_tolerance: bool,
}

impl<'a> ValveCheckJson<'a> {
    fn new(check: &'a ValveCheck) -> Self {
        Self {
            check,
            within_tolerance: check.tracks_ideal(),
        }
    }
}

/// The simulated check of both valves.
#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
struct CheckJson<'a> {
    /// The tolerance of `within_tolerance` (dB).
    tolerance_db: f64,
    /// Threads the check ran on.
    threads: usize,
    recommended: ValveCheckJson<'a>,
    configured: ValveCheckJson<'a>,
}

/// The document of `size-valve --json`.
#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct SizeValveJson<'a> {
    /// The version of the document's shape ([`SCHEMA_VERSION`]).
    schema_version: u32,
    /// The controller's CLI name.
    controller: &'static str,
    /// γ, the loop factor of the acceleration feedback (dimensionless).
    loop_factor_gamma: f64,
    /// F, as requested (dimensionless).
    target_fraction_of_critical: f64,
    /// f_bw, as requested (Hz).
    bandwidth_hz: f64,
    /// Kf, kept (m/V).
    spool_gain_m_per_v: f64,
    /// Xmax, kept (m).
    spool_limit_m: f64,
    /// Csp of the configuration (m³/s per m of spool per √Pa).
    current_flow_coefficient_m3_per_s_per_m_per_sqrt_pa: f64,
    /// Csp recommended (m³/s per m of spool per √Pa).
    required_flow_coefficient_m3_per_s_per_m_per_sqrt_pa: f64,
    /// Csp·Kf of the configuration (`flow_gain_unit`).
    current_flow_gain: f64,
    /// Csp·Kf recommended (`flow_gain_unit`).
    required_flow_gain: f64,
    /// The unit of the flow gains.
    flow_gain_unit: &'static str,
    /// The factor on Csp (dimensionless).
    gain_factor: f64,
    /// The criterion that sets the recommendation.
    governing_criterion: SizingCriterion,
    /// The factor the lock-up criterion asks (dimensionless).
    damping_gain_factor: f64,
    /// The factor the bandwidth criterion asks (dimensionless).
    bandwidth_gain_factor: f64,
    /// The configured valve is slower than `bandwidth_hz`.
    bandwidth_binding: bool,
    /// The factor the flow-capacity criterion asks (dimensionless).
    flow_capacity_gain_factor: f64,
    /// The smallest Csp that passes the flow on the design road (m³/s per m of spool per
    /// √Pa).
    flow_capacity_flow_coefficient_m3_per_s_per_m_per_sqrt_pa: f64,
    /// The total valve drop at which the rated flows are given (Pa).
    rated_total_valve_drop_pa: f64,
    /// The configured valve's rated flow (L/min).
    current_rated_flow_lpm: f64,
    /// The recommended valve's rated flow (L/min).
    required_rated_flow_lpm: f64,
    /// The catalogue valve's rated flow (L/min).
    catalogue_rated_flow_lpm: f64,
    /// The body's critical damping (N·s/m).
    body_critical_damping_n_s_per_m: f64,
    /// c_eq of the configured valve (N·s/m).
    current_equivalent_damping_n_s_per_m: f64,
    /// c_eq/c_crit of the configured valve (dimensionless).
    current_damping_ratio_to_critical: f64,
    /// The force bandwidth (load blocked) of the configured valve (Hz).
    current_force_bandwidth_hz: f64,
    /// c_eq of the recommended valve (N·s/m).
    required_equivalent_damping_n_s_per_m: f64,
    /// c_eq/c_crit of the recommended valve (dimensionless).
    required_damping_ratio_to_critical: f64,
    /// The force bandwidth (load blocked) of the recommended valve (Hz).
    required_force_bandwidth_hz: f64,
    /// k_h, the hydraulic spring (N/m).
    hydraulic_stiffness_n_per_m: f64,
    flow_capacity: FlowCapacityJson,
    /// The simulated check; absent with `--no-check`.
    #[serde(skip_serializing_if = "Option::is_none")]
    check: Option<CheckJson<'a>>,
}

/// The document of `size-valve --json`, as a JSON value.
pub fn size_valve_json(
    controller: Controller,
    s: &ValveSizing,
    checks: Option<&Checks>,
) -> Result<Value, CliError> {
    let d = &s.diagnosis;
    let doc = SizeValveJson {
        schema_version: SCHEMA_VERSION,
        controller: controller.name(),
        loop_factor_gamma: d.loop_factor_gamma,
        target_fraction_of_critical: s.target_fraction_of_critical,
        bandwidth_hz: s.bandwidth_hz,
        spool_gain_m_per_v: s.spool_gain_m_per_v,
        spool_limit_m: s.spool_limit_m,
        current_flow_coefficient_m3_per_s_per_m_per_sqrt_pa: s.current_flow_coefficient,
        required_flow_coefficient_m3_per_s_per_m_per_sqrt_pa: s.required_flow_coefficient,
        current_flow_gain: s.current_flow_gain,
        required_flow_gain: s.required_flow_gain,
        flow_gain_unit: FLOW_GAIN_UNIT,
        gain_factor: s.gain_factor,
        governing_criterion: s.governing_criterion,
        damping_gain_factor: s.damping_gain_factor,
        bandwidth_gain_factor: s.bandwidth_gain_factor,
        bandwidth_binding: s.bandwidth_binding,
        flow_capacity_gain_factor: s.flow_capacity_gain_factor,
        flow_capacity_flow_coefficient_m3_per_s_per_m_per_sqrt_pa: s
            .flow_capacity
            .required_flow_coefficient,
        rated_total_valve_drop_pa: RATED_TOTAL_VALVE_DROP_PA,
        current_rated_flow_lpm: s.current_rated_flow_lpm(),
        required_rated_flow_lpm: s.required_rated_flow_lpm(),
        catalogue_rated_flow_lpm: CATALOGUE_RATED_FLOW_LPM,
        body_critical_damping_n_s_per_m: d.body_critical_damping_n_s_per_m,
        current_equivalent_damping_n_s_per_m: d.equivalent_damping_n_s_per_m,
        current_damping_ratio_to_critical: d.damping_ratio_to_critical,
        current_force_bandwidth_hz: d.force_bandwidth_hz,
        required_equivalent_damping_n_s_per_m: s.required_equivalent_damping_n_s_per_m,
        required_damping_ratio_to_critical: s.required_damping_ratio_to_critical,
        required_force_bandwidth_hz: s.required_force_bandwidth_hz,
        hydraulic_stiffness_n_per_m: d.hydraulic_stiffness_n_per_m,
        flow_capacity: FlowCapacityJson::new(&s.flow_capacity),
        check: checks.map(|c| CheckJson {
            tolerance_db: TRACKING_TOLERANCE_DB,
            threads: c.threads,
            recommended: ValveCheckJson::new(&c.recommended),
            configured: ValveCheckJson::new(&c.configured),
        }),
    };
    serde_json::to_value(doc)
        .map_err(|e| CliError::internal(format!("cannot serialise the valve sizing: {e}")))
}
