//! The JSON documents of the half and full car (`vehicle.model = half | full`): the body of
//! `design --json`, `freq --json`, `step --json` and `size-valve --json` for the whole
//! vehicle. Each command's
//! schema is the union of its quarter-car document and this one (an untagged `anyOf`); the
//! whole vehicle's documents are told apart by their `model` key.

use std::collections::BTreeMap;

use schemars::JsonSchema;
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};
use serde_json::Value;
use suspension::analysis::car_valve_sizing::{CarActuatorCheck, CarCheckRequest, CarValveSizing};
use suspension::analysis::frequency::{magnitude_db, phase_deg};
use suspension::road::RoadClass;
use suspension::vehicle::design::{CarController, CarDesign};
use suspension::vehicle::model::CarModel;
use suspension::vehicle::response::{CarInput, CarOutput};
use suspension::vehicle::VehicleModel;
use suspension::DMatrix;

use super::riccati::matrix;
use crate::config::Config;
use crate::error::CliError;
use crate::output::SCHEMA_VERSION;
use crate::responses::finite;
use crate::vehicle::freq::CarResponse;
use crate::vehicle::step::CarStepResult;

fn to_value<T: Serialize>(document: &T, what: &str) -> Result<Value, CliError> {
    serde_json::to_value(document)
        .map_err(|e| CliError::internal(format!("cannot serialise the {what}: {e}")))
}

// ------------------------------------------------------------------------------ design

/// One law of the whole vehicle, scored.
#[derive(Serialize, JsonSchema)]
pub struct CarLawJson {
    controller: CarController,
    /// What the law measures.
    signals: &'static str,
    /// The closed-loop poles as [re, im] pairs (rad/s), sorted by real part.
    closed_loop_poles: Vec<[f64; 2]>,
    /// J for a 1 m road step under every wheel (the cost's units, s); null when the loop
    /// is not asymptotically stable (see `note`).
    performance_index: Option<f64>,
    /// (J − J_centralised)/J_centralised (%).
    increase_percent: Option<f64>,
    /// Why a law has no index, if it has none.
    note: Option<String>,
}

/// The centralised LQR of the whole vehicle.
#[derive(Serialize, JsonSchema)]
pub struct CentralisedJson<'a> {
    /// Names of the states x = [q, q̇] (the columns of `state_gain`).
    states: &'a [String],
    /// Names of the actuator forces (the rows of the gains).
    inputs: &'a [String],
    /// F (inputs × states, row-major): u = F x, N per m, per rad, per m/s, per rad/s.
    #[serde(serialize_with = "matrix")]
    #[schemars(with = "Vec<Vec<f64>>")]
    state_gain: &'a DMatrix<f64>,
    /// Names of the measured signals (the columns of `measured_gain`): tyre deflections,
    /// travels, then velocities.
    measured: &'a [String],
    /// The gain on the measured signals (inputs × measured, row-major; N per m, per m/s,
    /// per rad/s).
    #[serde(serialize_with = "matrix")]
    #[schemars(with = "Vec<Vec<f64>>")]
    measured_gain: &'a DMatrix<f64>,
    /// The CARE's relative residual (dimensionless).
    riccati_relative_residual: f64,
    /// |G ŵ| / |G| (dimensionless; 0 on the half car): how little the law sees road warp.
    warp_sensitivity: f64,
}

/// The document of `design --json` for a half or full car.
#[derive(Serialize, JsonSchema)]
pub struct CarDesignJson<'a> {
    /// The version of the document's shape ([`SCHEMA_VERSION`]).
    schema_version: u32,
    /// `half` or `full`.
    model: VehicleModel,
    /// `preset NAME`, `+ file PATH`, `+ N --set`.
    sources: String,
    /// The corners, in the order of the gains' rows.
    corners: &'a [&'static str],
    /// Every law, centralised first.
    laws: Vec<CarLawJson>,
    centralised: CentralisedJson<'a>,
}

/// The document of the whole vehicle's design.
pub fn car_design_json(config: &Config, d: &CarDesign) -> Result<Value, CliError> {
    let c = &d.centralised;
    to_value(
        &CarDesignJson {
            schema_version: SCHEMA_VERSION,
            model: d.model,
            sources: config.describe_sources(),
            corners: &d.corners,
            laws: d
                .laws
                .iter()
                .map(|l| CarLawJson {
                    controller: l.controller,
                    signals: l.signals,
                    closed_loop_poles: l.closed_loop_poles.iter().map(|p| [p.re, p.im]).collect(),
                    performance_index: l.performance_index.and_then(finite),
                    increase_percent: l.increase_percent.and_then(finite),
                    note: l.note.clone(),
                })
                .collect(),
            centralised: CentralisedJson {
                states: &c.states,
                inputs: &c.inputs,
                state_gain: &c.state_gain,
                measured: &c.measured,
                measured_gain: &c.measured_gain,
                riccati_relative_residual: c.riccati_relative_residual,
                warp_sensitivity: c.warp_sensitivity,
            },
        },
        "design",
    )
}

// -------------------------------------------------------------------------------- freq

/// One output of the whole vehicle's documents.
#[derive(Serialize, JsonSchema)]
pub struct CarOutputJson {
    /// The key (`heave`, `travel_fl`, ..): the stem of the response's keys.
    key: String,
    /// The output's SI unit.
    unit: &'static str,
    /// The unit per metre of road of the frequency responses (the dB are re 1 of it).
    per_road_unit: &'static str,
    /// What it is.
    description: &'static str,
}

fn outputs_json(model: &CarModel, outputs: &[CarOutput]) -> Vec<CarOutputJson> {
    outputs
        .iter()
        .map(|o| CarOutputJson {
            key: o.key(model),
            unit: o.kind.unit(),
            per_road_unit: o.kind.per_road_unit(),
            description: o.kind.description(),
        })
        .collect()
}

/// One frequency: `freq_hz`, then `<output>_db` and `<output>_phase_deg` of every output
/// in the document's order (null for a zero response).
pub struct CarPointJson {
    freq_hz: f64,
    values: Vec<(String, Option<f64>)>,
}

impl Serialize for CarPointJson {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(1 + self.values.len()))?;
        map.serialize_entry("freq_hz", &self.freq_hz)?;
        for (k, v) in &self.values {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

/// The schema of [`CarPointJson`].
#[derive(JsonSchema)]
#[allow(dead_code)] // only its schema is used
struct CarPointSchema {
    /// Frequency (Hz).
    freq_hz: f64,
    /// `<output>_db` (dB re 1 `per_road_unit`) and `<output>_phase_deg` (degrees).
    #[serde(flatten)]
    values: BTreeMap<String, Option<f64>>,
}

/// One law's frequency response.
#[derive(Serialize, JsonSchema)]
pub struct CarFreqResponseJson {
    controller: CarController,
    #[schemars(with = "Vec<CarPointSchema>")]
    points: Vec<CarPointJson>,
}

/// The body of `freq --json` for a half or full car.
#[derive(Serialize, JsonSchema)]
pub struct CarFreqJson {
    /// `half` or `full`.
    model: VehicleModel,
    /// The road input (`in-phase`, `anti-phase`, or a wheel).
    input: String,
    /// V (m/s); null: every wheel at once (a rig).
    speed_m_per_s: Option<f64>,
    /// The responses are per metre of road at the front wheels (the rear ones get it
    /// L/V later at a speed).
    outputs: Vec<CarOutputJson>,
    responses: Vec<CarFreqResponseJson>,
}

impl CarFreqJson {
    /// The document of `responses` of `model` to `input` at `speed`.
    pub fn new(
        model: &CarModel,
        input: CarInput,
        speed: Option<f64>,
        outputs: &[CarOutput],
        responses: &[CarResponse],
    ) -> Self {
        let keys: Vec<String> = outputs.iter().map(|o| o.key(model)).collect();
        Self {
            model: model.kind,
            input: input.name(model),
            speed_m_per_s: speed,
            outputs: outputs_json(model, outputs),
            responses: responses
                .iter()
                .map(|r| CarFreqResponseJson {
                    controller: r.controller,
                    points: r
                        .response
                        .frequencies_hz
                        .iter()
                        .enumerate()
                        .map(|(i, &f)| CarPointJson {
                            freq_hz: f,
                            values: keys
                                .iter()
                                .zip(&r.response.values)
                                .flat_map(|(k, v)| {
                                    [
                                        (format!("{k}_db"), finite(magnitude_db(v[i]))),
                                        (format!("{k}_phase_deg"), finite(phase_deg(v[i]))),
                                    ]
                                })
                                .collect(),
                        })
                        .collect(),
                })
                .collect(),
        }
    }
}

// -------------------------------------------------------------------------------- step

/// The step characteristics of one output.
#[derive(Serialize, JsonSchema)]
pub struct CarStepMetricsJson {
    /// The output's key.
    output: String,
    /// Its SI unit (the times are in s).
    unit: &'static str,
    /// What it is.
    description: &'static str,
    /// The exact final value (the loop's static gain times the step); null for a law
    /// whose loop is not asymptotically stable.
    final_value: Option<f64>,
    /// The sample of largest magnitude.
    peak_value: Option<f64>,
    /// When it occurs (s).
    peak_time_s: f64,
    /// The time after the last sample outside ±2 % (of |final|, or of |peak| when the
    /// final value is 0) around the final value (s); null when the response ends outside.
    settling_time_s: Option<f64>,
}

/// One law's step response.
#[derive(Serialize, JsonSchema)]
pub struct CarStepResultJson {
    controller: CarController,
    /// The number of samples, the one at t = 0 included.
    samples: usize,
    /// The last sample's time (s).
    duration_s: f64,
    metrics: Vec<CarStepMetricsJson>,
}

/// The body of `step --json` for a half or full car.
#[derive(Serialize, JsonSchema)]
pub struct CarStepJson {
    /// `half` or `full`.
    model: VehicleModel,
    /// The road input (`in-phase`, `anti-phase`, or a wheel).
    input: String,
    /// V (m/s); null: every wheel steps at t = 0.
    speed_m_per_s: Option<f64>,
    /// The step height (m).
    amplitude_m: f64,
    /// The sample interval (s).
    time_step_s: f64,
    responses: Vec<CarStepResultJson>,
}

impl CarStepJson {
    /// The document of the step responses `results`.
    pub fn new(
        model: &CarModel,
        input: CarInput,
        speed: Option<f64>,
        amplitude_m: f64,
        time_step_s: f64,
        results: &[CarStepResult],
    ) -> Self {
        Self {
            model: model.kind,
            input: input.name(model),
            speed_m_per_s: speed,
            amplitude_m,
            time_step_s,
            responses: results
                .iter()
                .map(|r| CarStepResultJson {
                    controller: r.controller,
                    samples: r.samples,
                    duration_s: r.duration_s,
                    metrics: r
                        .metrics
                        .iter()
                        .map(|m| CarStepMetricsJson {
                            output: m.output.key(model),
                            unit: m.output.kind.unit(),
                            description: m.output.kind.description(),
                            final_value: m.final_value.and_then(finite),
                            peak_value: finite(m.peak_value),
                            peak_time_s: m.peak_time_s,
                            settling_time_s: m.settling_time_s,
                        })
                        .collect(),
                })
                .collect(),
        }
    }
}

// ----------------------------------------------------------------------------- compare

/// One law's ride metrics on the two-track road.
#[derive(Serialize, JsonSchema)]
pub struct CarCompareRowJson<'a> {
    controller: CarController,
    #[serde(flatten)]
    metrics: &'a suspension::vehicle::ride::CarRideMetrics,
}

/// The document of `compare --json` for a half or full car.
#[derive(Serialize, JsonSchema)]
pub struct CarCompareJson<'a> {
    /// The version of the document's shape ([`SCHEMA_VERSION`]).
    schema_version: u32,
    /// `half` or `full`.
    model: VehicleModel,
    /// `preset NAME`, `+ file PATH`, `+ N --set`.
    sources: String,
    /// The surface and the speed (each wheel track has this ISO 8608 spectrum).
    road: super::compare::RoadJson<'a>,
    /// B, the distance between the left and right wheel tracks of the coherence (m); null
    /// on the half car (one track).
    track_width_m: Option<f64>,
    /// L, the wheelbase (m): the rear wheels meet the road L/V after the front ones.
    wheelbase_m: f64,
    /// The corners, in the order of each row's `corners`.
    corners: Vec<&'static str>,
    /// One row per law, exact (spectral integrals over the two-track road).
    rows: Vec<CarCompareRowJson<'a>>,
}

/// The document of the whole vehicle's comparison `rows` on the road `info`.
pub fn car_compare_json(
    config: &Config,
    model: &CarModel,
    info: &crate::commands::compare::RoadInfo,
    track_width_m: Option<f64>,
    rows: &[crate::vehicle::compare::CarRideRow],
) -> Result<Value, CliError> {
    to_value(
        &CarCompareJson {
            schema_version: SCHEMA_VERSION,
            model: model.kind,
            sources: config.describe_sources(),
            road: super::compare::RoadJson::new(info),
            track_width_m,
            wheelbase_m: model.wheelbase_m,
            corners: model.corners.iter().map(|c| c.name).collect(),
            rows: rows
                .iter()
                .map(|r| CarCompareRowJson {
                    controller: r.controller,
                    metrics: &r.metrics,
                })
                .collect(),
        },
        "comparison",
    )
}

// -------------------------------------------------------------------------- size-valve

/// The simulated check of both actuators, and how it ran.
#[derive(Serialize, JsonSchema)]
struct CarSizeValveChecksJson<'a> {
    /// Seed of the synthesised road track.
    seed: u64,
    /// Duration of each run (s).
    duration_s: f64,
    /// Output and road-sample step (s).
    output_step_s: f64,
    /// The actuator sized here, at every corner.
    sized: &'a CarActuatorCheck,
    /// The configured actuator, at every corner.
    configured: &'a CarActuatorCheck,
}

/// The document of `size-valve --json` on the half and full car.
#[derive(Serialize, JsonSchema)]
pub struct CarSizeValveJson<'a> {
    /// The version of the document's shape ([`SCHEMA_VERSION`]).
    schema_version: u32,
    /// `half` or `full`.
    model: VehicleModel,
    /// `preset NAME`, `+ file PATH`, `+ N --set`.
    sources: String,
    /// The law whose demand the actuator is sized for.
    controller: CarController,
    /// The design road's ISO 8608 class.
    road_class: RoadClass,
    /// The sizing: the request, every corner's demand, the sized and the configured
    /// actuator.
    sizing: &'a CarValveSizing,
    /// The nonlinear check of both actuators; null with `--no-check`.
    checks: Option<CarSizeValveChecksJson<'a>>,
}

/// The document of the whole vehicle's actuator sizing `sizing` for `controller` on a
/// class `road_class` road, with the checks `checks` (sized, configured) run as `request`.
pub fn car_size_valve_json(
    config: &Config,
    kind: VehicleModel,
    controller: CarController,
    road_class: RoadClass,
    sizing: &CarValveSizing,
    checks: Option<(&CarCheckRequest, &CarActuatorCheck, &CarActuatorCheck)>,
) -> Result<Value, CliError> {
    to_value(
        &CarSizeValveJson {
            schema_version: SCHEMA_VERSION,
            model: kind,
            sources: config.describe_sources(),
            controller,
            road_class,
            sizing,
            checks: checks.map(|(request, sized, configured)| CarSizeValveChecksJson {
                seed: request.seed,
                duration_s: request.duration_s,
                output_step_s: request.output_step_s,
                sized,
                configured,
            }),
        },
        "actuator sizing",
    )
}
