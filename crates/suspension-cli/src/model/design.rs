//! The JSON document of `suspension design --json`: every LQR design of
//! [`suspension::lqr::design`] with the thesis's printed values beside them.
//!
//! The sub-optimal and five-signal laws, the closed-loop poles, the weights, the
//! frequency-shaped settings, the thesis's printed law and the errata are the library's
//! own types. The standard and frequency-shaped designs are CLI records of their fields:
//! the library's [`StandardLqr`] and [`FrequencyShapedLqr`] also serialise their state,
//! input and weight matrices and the whole [`CareSolution`], which this document does not
//! show (its `riccati` is a summary with X under the key `p`).

use schemars::{JsonSchema, Schema};
use serde::{Serialize, Serializer};
use serde_json::Value;
use suspension::lqr::{
    design_lqof, ActuatorForceLaw, ClosedLoopPole, DesignError, DesignReport, Erratum,
    FiveSignalDesign, FrequencyShapedLqr, LqofDesign, LqofStructure, OutputFeedbackError,
    PhysicalSignalLaw, StandardLqr, SubOptimalCoefficients, SubOptimalLaw,
};
use suspension::params::{FrequencyShapedSettings, LqrWeights, Study};
use suspension::quarter_car::QuarterCar;
use suspension::riccati::CareSolution;
use suspension::DMatrix;

use super::riccati::matrix;
use crate::config::Config;
use crate::error::CliError;
use crate::output::{vector_json, SCHEMA_VERSION};

/// The schema of the document: the quarter car's, or the half or full car's
/// ([`super::car::CarDesignJson`], which has the key `model`).
pub fn schema() -> Schema {
    super::schema_for::<DesignDocument>()
}

/// The document of `design --json`, whichever vehicle (for the schema).
#[derive(JsonSchema)]
#[serde(untagged)]
#[allow(dead_code, clippy::large_enum_variant)] // only its schema is used, never built
enum DesignDocument<'a> {
    /// The quarter car.
    Quarter(DesignJson<'a>),
    /// The half or full car.
    Car(super::car::CarDesignJson<'a>),
}

/// A list of numbers, written by the CLI's [`vector_json`] (finite or `null`; the
/// library's results are finite by its invariant).
fn vector<S: Serializer>(values: &[f64], serializer: S) -> Result<S::Ok, S::Error> {
    vector_json(values).serialize(serializer)
}

/// Where the configuration came from.
#[derive(Serialize, JsonSchema)]
struct ConfigurationJson<'a> {
    /// `preset NAME`, `+ file PATH`, `+ N --set`.
    sources: String,
    /// The base preset.
    preset: &'static str,
    /// The configuration file applied, if any (its path as given).
    file: Option<&'a str>,
    /// The `KEY=VALUE` overrides, in order.
    set: &'a [String],
    /// Whether the effective study is the thesis rig (the thesis columns apply to it).
    is_thesis_rig: bool,
}

/// The quarter car with its wheel-hop frequency.
#[derive(Serialize, JsonSchema)]
struct VehicleJson<'a> {
    #[serde(flatten)]
    vehicle: &'a QuarterCar,
    /// sqrt(λ/M1) (rad/s).
    wheel_hop_angular_frequency: f64,
    /// The same in Hz.
    wheel_hop_frequency_hz: f64,
}

/// The summary of a Riccati solution.
#[derive(Serialize, JsonSchema)]
struct RiccatiSummaryJson<'a> {
    /// ‖residual‖_F / ‖X‖_F (dimensionless).
    relative_residual: f64,
    /// ‖X − Xᵀ‖_F / ‖X‖_F before symmetrising (dimensionless).
    symmetry_error: f64,
    /// Sign-function iterations.
    iterations: usize,
    /// Newton refinement steps.
    refinement_steps: usize,
    /// The stabilising solution X (the thesis's P), row-major.
    #[serde(serialize_with = "matrix")]
    #[schemars(with = "Vec<Vec<f64>>")]
    p: &'a DMatrix<f64>,
}

impl<'a> RiccatiSummaryJson<'a> {
    fn new(s: &'a CareSolution) -> Self {
        let d = &s.diagnostics;
        Self {
            relative_residual: d.relative_residual,
            symmetry_error: d.symmetry_error,
            iterations: d.iterations,
            refinement_steps: d.refinement_steps,
            p: &s.x,
        }
    }
}

/// The thesis's printed standard gain.
#[derive(Serialize, JsonSchema)]
struct StandardThesisJson {
    /// K of eq 4.3 (N/m, N/m, N·s/m, N·s/m).
    #[serde(serialize_with = "vector")]
    #[schemars(with = "[f64; 4]")]
    k: [f64; 4],
}

/// The standard LQR.
#[derive(Serialize, JsonSchema)]
struct StandardJson<'a> {
    weights: &'a LqrWeights,
    /// K, thesis sign u = +K x̂ (N/m, N/m, N·s/m, N·s/m).
    #[serde(serialize_with = "vector")]
    #[schemars(with = "Vec<f64>")]
    k: &'a [f64],
    poles: &'a [ClosedLoopPole],
    /// x̂(0)ᵀ P x̂(0) for the unit road step (s, no ½ factor).
    performance_index: f64,
    /// x̂(0) of the unit road step.
    #[serde(serialize_with = "vector")]
    #[schemars(with = "Vec<f64>")]
    initial_state: &'a [f64],
    riccati: RiccatiSummaryJson<'a>,
    thesis: StandardThesisJson,
}

/// The thesis's printed sub-optimal law (eq 4.4, 4.5).
#[derive(Serialize, JsonSchema)]
struct SubOptimalThesisJson {
    /// N/m.
    ks: f64,
    /// kg.
    ka: f64,
    /// N·s/m.
    kd: f64,
    /// N·s/m.
    kv: f64,
    /// kv − kd (N·s/m).
    actuator_body_velocity_gain: f64,
}

/// The sub-optimal law and the thesis's.
#[derive(Serialize, JsonSchema)]
struct SubOptimalJson<'a> {
    #[serde(flatten)]
    law: &'a SubOptimalLaw,
    thesis: SubOptimalThesisJson,
}

/// The thesis's printed five-signal law (eq 4.7).
#[derive(Serialize, JsonSchema)]
struct FiveSignalThesisJson {
    /// ka as printed (its last digit lost in the OCR).
    ka_printed: &'static str,
    /// kg (wrong, erratum five-signal-kb).
    kb: f64,
    /// N·s/m.
    kd: f64,
    /// N·s/m.
    kv: f64,
}

/// The five-signal laws and the thesis's.
#[derive(Serialize, JsonSchema)]
struct FiveSignalJson<'a> {
    #[serde(flatten)]
    design: &'a FiveSignalDesign,
    thesis: FiveSignalThesisJson,
}

/// A law, or why it could not be evaluated.
#[derive(Serialize, JsonSchema)]
#[serde(untagged)]
enum LawOrError<'a> {
    Law(&'a PhysicalSignalLaw),
    Error {
        /// The library's message.
        error: String,
    },
}

impl<'a> LawOrError<'a> {
    fn new(result: &'a Result<PhysicalSignalLaw, DesignError>) -> Self {
        match result {
            Ok(law) => LawOrError::Law(law),
            Err(e) => LawOrError::Error {
                error: e.to_string(),
            },
        }
    }
}

/// The thesis's printed frequency-shaped design (eq 4.8–4.10).
#[derive(Serialize, JsonSchema)]
struct FrequencyShapedThesisJson {
    /// K1..K5 (non-stabilising).
    #[serde(serialize_with = "vector")]
    #[schemars(with = "[f64; 5]")]
    k: [f64; 5],
    /// C1..C5 (kg, N/m, N·s/m, N·s/m, N/(m·s)).
    #[serde(serialize_with = "vector")]
    #[schemars(with = "[f64; 5]")]
    c: [f64; 5],
    /// R implied by the printed gains (1/N²).
    r: f64,
}

/// The frequency-shaped LQR, the thesis's printed law under the same cost, and the
/// thesis's values.
#[derive(Serialize, JsonSchema)]
struct FrequencyShapedJson<'a> {
    settings: &'a FrequencyShapedSettings,
    /// Ka, thesis sign u = +Ka x̂a (N/m, N/m, N·s/m, N·s/m, N/(m·s)).
    #[serde(serialize_with = "vector")]
    #[schemars(with = "Vec<f64>")]
    k: &'a [f64],
    /// C1..C5 of the physical-signal law (kg, N/m, N·s/m, N·s/m, N/(m·s)).
    #[serde(serialize_with = "vector")]
    #[schemars(with = "Vec<f64>")]
    c: &'a [f64],
    /// φ = λ + K1 + K2 (N/m).
    phi: f64,
    /// C2 + ks (N/m).
    actuator_relative_displacement_coefficient: f64,
    /// c with y2 = c x̂a: [−Kp, Kp, −Kd, Kd, Ki].
    #[serde(serialize_with = "vector")]
    #[schemars(with = "Vec<f64>")]
    filter_output_vector: &'a [f64],
    poles: &'a [ClosedLoopPole],
    /// Step performance index under the eq-2.39 cost (no ½ factor).
    performance_index: f64,
    /// x̂a(0) of the unit road step.
    #[serde(serialize_with = "vector")]
    #[schemars(with = "Vec<f64>")]
    initial_state: &'a [f64],
    riccati: RiccatiSummaryJson<'a>,
    thesis_printed: LawOrError<'a>,
    thesis: FrequencyShapedThesisJson,
}

/// The LQOF law over the sub-optimal law's signals (`suspension::lqr::output_feedback`).
#[derive(Serialize, JsonSchema)]
struct LqofLawJson<'a> {
    /// The structure optimised over (`four-signal`).
    structure: LqofStructure,
    /// The signals y of the gain F, with their units.
    signals: Vec<String>,
    /// F on the signals (N/m on the travel, N·s/m on the velocities), u = F y.
    f: &'a [f64],
    /// The equivalent state feedback K = F C (N/m, N/m, N·s/m, N·s/m).
    k: &'a [f64],
    /// The realisation ks, ka, kd, kv with the study's ks (thesis eq 2.18's form).
    coefficients: Option<&'a SubOptimalCoefficients>,
    /// The actuator's force law of that realisation (thesis eq 4.5's form).
    actuator: Option<&'a ActuatorForceLaw>,
    /// The step index J at the optimum (no ½).
    performance_index: f64,
    /// J of the start, the sub-optimal law.
    start_performance_index: f64,
    /// 100 (J / J_LQR − 1) (%).
    increase_percent: f64,
    /// Iterations of the Anderson–Moore / Moerder–Calise iteration.
    iterations: usize,
    /// The stationarity measure δ = −⟨∂J/∂F, ΔF⟩ / J at the optimum (dimensionless).
    relative_gradient: f64,
    /// Poles of the closed loop (rad/s).
    poles: &'a [ClosedLoopPole],
}

/// The LQOF law, or the library's message when it could not be computed.
#[derive(Serialize, JsonSchema)]
#[serde(untagged)]
enum LqofOrError<'a> {
    Law(LqofLawJson<'a>),
    Error {
        /// The library's message.
        error: String,
    },
}

impl<'a> LqofOrError<'a> {
    fn new(result: &'a Result<LqofDesign, OutputFeedbackError>) -> Self {
        match result {
            Ok(d) => LqofOrError::Law(LqofLawJson {
                structure: d.structure,
                signals: d
                    .structure
                    .signals()
                    .iter()
                    .map(|(name, unit)| format!("{name} ({unit})"))
                    .collect(),
                f: &d.gain,
                k: &d.equivalent_gain,
                coefficients: d.coefficients.as_ref(),
                actuator: d.actuator.as_ref(),
                performance_index: d.performance_index,
                start_performance_index: d.start_performance_index,
                increase_percent: d.increase_percent,
                iterations: d.solution.iterations,
                relative_gradient: d.solution.relative_gradient,
                poles: &d.solution.closed_loop_poles,
            }),
            Err(e) => LqofOrError::Error {
                error: e.to_string(),
            },
        }
    }
}

/// The document of `design --json`.
#[derive(Serialize, JsonSchema)]
pub struct DesignJson<'a> {
    /// The version of the document's shape ([`SCHEMA_VERSION`]).
    schema_version: u32,
    configuration: ConfigurationJson<'a>,
    vehicle: VehicleJson<'a>,
    lqr: StandardJson<'a>,
    sub_optimal: SubOptimalJson<'a>,
    five_signal: FiveSignalJson<'a>,
    frequency_shaped: FrequencyShapedJson<'a>,
    errata: &'static [Erratum],
    /// The optimal gain over the sub-optimal law's signals (LQOF).
    lqof: LqofOrError<'a>,
}

fn standard_json<'a>(s: &'a StandardLqr, r: &DesignReport) -> StandardJson<'a> {
    StandardJson {
        weights: &s.weights,
        k: &s.gain,
        poles: &s.closed_loop_poles,
        performance_index: s.performance_index,
        initial_state: &s.initial_state,
        riccati: RiccatiSummaryJson::new(&s.riccati),
        thesis: StandardThesisJson {
            k: r.thesis.standard_gain,
        },
    }
}

fn frequency_shaped_json<'a>(r: &'a DesignReport) -> FrequencyShapedJson<'a> {
    let fs: &FrequencyShapedLqr = &r.frequency_shaped.optimal;
    let t = &r.thesis;
    FrequencyShapedJson {
        settings: &fs.settings,
        k: &fs.gain,
        c: &fs.coefficients,
        phi: fs.phi,
        actuator_relative_displacement_coefficient: fs.actuator_relative_displacement_coefficient,
        filter_output_vector: &fs.filter_output_vector,
        poles: &fs.closed_loop_poles,
        performance_index: fs.performance_index,
        initial_state: &fs.initial_state,
        riccati: RiccatiSummaryJson::new(&fs.riccati),
        thesis_printed: LawOrError::new(&r.frequency_shaped.thesis_printed),
        thesis: FrequencyShapedThesisJson {
            k: t.frequency_shaped_gain,
            c: t.frequency_shaped_coefficients,
            r: t.frequency_shaped_control_weight,
        },
    }
}

/// The whole report as one JSON object (SI units, see the README for each field).
pub fn design_json(config: &Config, r: &DesignReport) -> Result<Value, CliError> {
    design_json_with(config, r, &design_lqof(config.study(), r))
}

/// The top-level keys of the document, in the order `design --json` prints them (the
/// serialised object's, sorted by name).
pub const DESIGN_KEYS: [&str; 9] = [
    "configuration",
    "errata",
    "five_signal",
    "frequency_shaped",
    "lqof",
    "lqr",
    "schema_version",
    "sub_optimal",
    "vehicle",
];

/// [`design_json`] with the LQOF law of the same study already computed (the Python
/// package computes the designs once and builds the document only when it is read).
pub fn design_json_with(
    config: &Config,
    r: &DesignReport,
    lqof: &Result<LqofDesign, OutputFeedbackError>,
) -> Result<Value, CliError> {
    serde_json::to_value(document(config, r, LqofOrError::new(lqof)))
        .map_err(|e| CliError::internal(format!("cannot serialise the design report: {e}")))
}

/// The value of one key of [`design_json`]'s document (one of [`DESIGN_KEYS`]; `None`
/// for another), serialised alone: the same value as the whole document's under that
/// key. `lqof` is called, for the LQOF law, only for the key `lqof`.
pub fn design_json_key<'a>(
    config: &Config,
    r: &DesignReport,
    key: &str,
    lqof: impl FnOnce() -> &'a Result<LqofDesign, OutputFeedbackError>,
) -> Option<Result<Value, CliError>> {
    // Every other key's value is independent of the LQOF law: a placeholder stands in
    // for it, never serialised.
    let law = if key == "lqof" {
        LqofOrError::new(lqof())
    } else {
        LqofOrError::Error {
            error: String::new(),
        }
    };
    let d = document(config, r, law);
    let value = match key {
        "schema_version" => serde_json::to_value(d.schema_version),
        "configuration" => serde_json::to_value(&d.configuration),
        "vehicle" => serde_json::to_value(&d.vehicle),
        "lqr" => serde_json::to_value(&d.lqr),
        "sub_optimal" => serde_json::to_value(&d.sub_optimal),
        "five_signal" => serde_json::to_value(&d.five_signal),
        "frequency_shaped" => serde_json::to_value(&d.frequency_shaped),
        "errata" => serde_json::to_value(d.errata),
        "lqof" => serde_json::to_value(&d.lqof),
        _ => return None,
    };
    Some(value.map_err(|e| CliError::internal(format!("cannot serialise the design's {key}: {e}"))))
}

/// The document's typed record (borrowing the report).
fn document<'a>(config: &'a Config, r: &'a DesignReport, lqof: LqofOrError<'a>) -> DesignJson<'a> {
    let v = &r.vehicle;
    let t = &r.thesis;
    DesignJson {
        schema_version: SCHEMA_VERSION,
        configuration: ConfigurationJson {
            sources: config.describe_sources(),
            preset: config.preset,
            file: config.file.as_deref(),
            set: &config.sets,
            is_thesis_rig: *config.study() == Study::THESIS_RIG,
        },
        vehicle: VehicleJson {
            vehicle: v,
            wheel_hop_angular_frequency: v.wheel_hop_angular_frequency(),
            // rad/s to Hz, as the text output shows it.
            wheel_hop_frequency_hz: v.wheel_hop_frequency_hz(),
        },
        lqr: standard_json(&r.standard, r),
        sub_optimal: SubOptimalJson {
            law: &r.sub_optimal,
            thesis: SubOptimalThesisJson {
                ks: t.spring_stiffness,
                ka: t.sub_optimal_body_acceleration_gain,
                kd: t.sub_optimal_relative_velocity_gain,
                kv: t.sub_optimal_body_velocity_gain,
                actuator_body_velocity_gain: t.sub_optimal_actuator_body_velocity_gain,
            },
        },
        five_signal: FiveSignalJson {
            design: &r.five_signal,
            thesis: FiveSignalThesisJson {
                ka_printed: t.five_signal_body_acceleration_gain_printed,
                kb: t.five_signal_axle_acceleration_gain,
                kd: t.five_signal_relative_velocity_gain,
                kv: t.five_signal_axle_velocity_gain,
            },
        },
        frequency_shaped: frequency_shaped_json(r),
        errata: t.errata,
        lqof,
    }
}
