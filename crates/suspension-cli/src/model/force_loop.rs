//! The JSON document of `suspension force-loop --json`: the library's force-loop
//! diagnosis (flattened), the gain increase to a fraction of critical damping, the
//! thesis's increase beside it, and the whole closed loop at rest mode by mode.

use schemars::{JsonSchema, Schema};
use serde::Serialize;
use serde_json::Value;
use suspension::analysis::Controller;
use suspension::hydraulic::{ForceLoopDiagnosis, Mode, RestStability, StabilityVerdict};
use suspension::lqr::thesis::SERVO_GAIN_INCREASE_FACTOR as THESIS_GAIN_FACTOR;

use crate::error::CliError;
use crate::output::SCHEMA_VERSION;
use crate::runs::finite;

/// The schema of the document.
pub fn schema() -> Schema {
    super::schema_for::<ForceLoopJson>()
}

/// What `force-loop` computes (every number from the library, or a product of the
/// configuration's gains with a library factor, as the text output shows it).
pub struct Diagnosis {
    pub controller: Controller,
    pub loop_: ForceLoopDiagnosis,
    /// Csp·Kf of the configuration (m³/(s·V·√Pa)).
    pub servo_gain: f64,
    /// Csp of the configuration (m³/(s·m·√Pa)).
    pub flow_coefficient: f64,
    /// The asked c_eq as a fraction of the body's critical damping (1).
    pub fraction: f64,
    /// [`ForceLoopDiagnosis::gain_factor_to_reach`] of `fraction` (1).
    pub gain_factor: f64,
    /// [`ForceLoopDiagnosis::equivalent_damping_at_gain_factor`] of the thesis's factor
    /// (N·s/m).
    pub damping_at_thesis_factor: f64,
    /// The whole closed loop linearised at rest, mode by mode; the error (one line) if
    /// the linearisation could not be formed, which leaves the diagnosis above valid.
    pub rest: Result<RestStability, String>,
}

/// One mode of the closed loop at rest: the library's [`Mode`] with its eigenvalue as
/// two numbers and its doubling time ([`Mode::doubling_time_s`]).
#[derive(Serialize, JsonSchema)]
pub struct ModeJson {
    /// Re λ (1/s).
    eigenvalue_re_per_s: f64,
    /// Im λ (1/s), ≥ 0.
    eigenvalue_im_per_s: f64,
    /// |λ|/(2π) (Hz).
    natural_frequency_hz: f64,
    /// Im λ/(2π) (Hz).
    damped_frequency_hz: f64,
    /// ζ = −Re λ/|λ| (1).
    damping_ratio: f64,
    /// Re λ (1/s).
    growth_rate_per_s: f64,
    /// Within the rounding allowance of Re λ = 0.
    neutral: bool,
    /// ln 2 / Re λ for a growing mode (s); `null` otherwise.
    doubling_time_s: Option<f64>,
}

/// The closed loop at rest.
#[derive(Serialize, JsonSchema)]
pub struct RestJson {
    verdict: StabilityVerdict,
    /// max Re λ (1/s).
    max_growth_rate_per_s: Option<f64>,
    /// |Re λ| below which a mode is neutral (1/s).
    neutral_allowance_per_s: f64,
    /// Least damped first.
    modes: Vec<ModeJson>,
}

/// The document of `force-loop --json`.
#[derive(Serialize, JsonSchema)]
pub struct ForceLoopJson {
    /// The version of the document's shape ([`SCHEMA_VERSION`]).
    schema_version: u32,
    controller: &'static str,
    #[serde(flatten)]
    diagnosis: ForceLoopDiagnosis,
    /// Csp·Kf of the configuration (m³/(s·V·√Pa)).
    servo_gain_csp_kf_m3_per_s_per_v_per_sqrt_pa: f64,
    /// c_eq asked, as a fraction of the body's critical damping (1).
    fraction_of_critical: f64,
    /// The loop-gain factor that gives it (1).
    gain_factor: f64,
    /// `gain_factor` × Csp·Kf (m³/(s·V·√Pa)).
    required_servo_gain_csp_kf_m3_per_s_per_v_per_sqrt_pa: f64,
    /// `gain_factor` × Csp at the configured Kf (m³/(s·m·√Pa)).
    required_flow_coefficient_m3_per_s_per_m_per_sqrt_pa: f64,
    /// The thesis's servo-gain increase (1).
    thesis_gain_factor: f64,
    /// c_eq at the thesis's factor (N·s/m).
    equivalent_damping_at_thesis_gain_factor_n_s_per_m: f64,
    /// That c_eq over the body's critical damping (1).
    damping_ratio_at_thesis_gain_factor: f64,
    /// `null` when the linearisation at rest could not be formed.
    rest_stability: Option<RestJson>,
    /// Why it could not (`null` when it could).
    rest_stability_error: Option<String>,
}

fn mode_json(m: &Mode) -> ModeJson {
    ModeJson {
        eigenvalue_re_per_s: m.eigenvalue.re,
        eigenvalue_im_per_s: m.eigenvalue.im,
        natural_frequency_hz: m.natural_frequency_hz,
        damped_frequency_hz: m.damped_frequency_hz,
        damping_ratio: m.damping_ratio,
        growth_rate_per_s: m.growth_rate_per_s,
        neutral: m.neutral,
        doubling_time_s: m.doubling_time_s().and_then(finite),
    }
}

fn rest_json(rest: &RestStability) -> RestJson {
    RestJson {
        verdict: rest.verdict,
        max_growth_rate_per_s: finite(rest.linearisation.max_real_part),
        neutral_allowance_per_s: rest.rounding_per_s,
        modes: rest.modes.iter().map(mode_json).collect(),
    }
}

/// The document of a diagnosis.
pub fn force_loop_json(d: &Diagnosis) -> Result<Value, CliError> {
    let l = &d.loop_;
    serde_json::to_value(ForceLoopJson {
        schema_version: SCHEMA_VERSION,
        controller: d.controller.name(),
        diagnosis: *l,
        servo_gain_csp_kf_m3_per_s_per_v_per_sqrt_pa: d.servo_gain,
        fraction_of_critical: d.fraction,
        gain_factor: d.gain_factor,
        required_servo_gain_csp_kf_m3_per_s_per_v_per_sqrt_pa: d.gain_factor * d.servo_gain,
        required_flow_coefficient_m3_per_s_per_m_per_sqrt_pa: d.gain_factor * d.flow_coefficient,
        thesis_gain_factor: THESIS_GAIN_FACTOR,
        equivalent_damping_at_thesis_gain_factor_n_s_per_m: d.damping_at_thesis_factor,
        damping_ratio_at_thesis_gain_factor: l.damping_ratio_at_gain_factor(THESIS_GAIN_FACTOR),
        rest_stability: d.rest.as_ref().ok().map(rest_json),
        rest_stability_error: d.rest.as_ref().err().cloned(),
    })
    .map_err(|e| CliError::internal(format!("cannot serialise the force-loop diagnosis: {e}")))
}
