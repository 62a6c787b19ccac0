//! The JSON line of one run of `suspension batch`: its index, the varied keys' values,
//! the job's outputs (or `null`) and its error (or `null`).

use std::collections::BTreeMap;

use schemars::{JsonSchema, Schema};
use serde::Serialize;
use suspension::analysis::Controller;
use suspension::batch::{BatchRow, Plan, RunOutputs};

use crate::output::SCHEMA_VERSION;
use crate::responses::{db_column, finite, HydraulicPointJson};

/// The schema of one line.
pub fn schema() -> Schema {
    super::schema_for::<BatchRowJson>()
}

/// The outputs of a `freq` run: the magnitudes of every output of `freq --json`'s
/// points, one list per output, keyed `<output>_db` (dB).
#[derive(Serialize, JsonSchema)]
pub struct FreqOutputsJson {
    controller: Controller,
    /// Frequencies (Hz).
    freq_hz: Vec<Option<f64>>,
    /// `<output>_db`: the output's magnitude (dB) at each frequency (`null`: −∞ dB).
    #[serde(flatten)]
    magnitudes: BTreeMap<String, Vec<Option<f64>>>,
}

/// The outputs of a `freq:hydraulic` run: the points of `freq --actuator hydraulic
/// --json` (without the ideal actuator's values).
#[derive(Serialize, JsonSchema)]
pub struct HydraulicOutputsJson {
    controller: Controller,
    points: Vec<HydraulicPointJson>,
}

/// One output's step characteristics: the library's `StepMetrics` with the unit of its
/// values, as in `step --json` (less the description).
#[derive(Serialize, JsonSchema)]
pub struct StepMetricsJson {
    #[serde(flatten)]
    metrics: suspension::analysis::time::StepMetrics,
    /// The unit of the values (the times are in s).
    unit: &'static str,
}

/// The outputs of a `step` run: the metrics of `step --json`.
#[derive(Serialize, JsonSchema)]
pub struct StepOutputsJson {
    controller: Controller,
    metrics: Vec<StepMetricsJson>,
}

/// One linear law's exact ride metrics (SI units: m/s², m, N, W; the tyre load ratio is
/// dimensionless), as an exact row of `compare --json`.
#[derive(Serialize, JsonSchema)]
pub struct CompareRowJson {
    controller: Controller,
    #[serde(flatten)]
    metrics: suspension::analysis::stochastic::RideMetrics,
}

/// The outputs of a `compare` run: one row per controller.
#[derive(Serialize, JsonSchema)]
pub struct CompareOutputsJson {
    rows: Vec<CompareRowJson>,
}

/// A run's outputs.
#[derive(Serialize, JsonSchema)]
#[serde(untagged)]
pub enum OutputsJson {
    /// Job `freq`.
    Freq(FreqOutputsJson),
    /// Job `freq:hydraulic`.
    Hydraulic(HydraulicOutputsJson),
    /// Job `step`.
    Step(StepOutputsJson),
    /// Job `compare`.
    Compare(CompareOutputsJson),
}

/// One line of `batch`.
#[derive(Serialize, JsonSchema)]
pub struct BatchRowJson {
    /// The version of the document's shape ([`SCHEMA_VERSION`]).
    schema_version: u32,
    /// The run's index in the whole study (0-based).
    index: u64,
    /// The varied keys and the run's values (in each key's unit).
    inputs: BTreeMap<String, Option<f64>>,
    /// The job's outputs; `null` when the run failed.
    outputs: Option<OutputsJson>,
    /// Why the run failed (one line); `null` when it did not.
    error: Option<String>,
}

impl BatchRowJson {
    /// The line of `row` of `plan`.
    pub fn new(plan: &Plan, row: &BatchRow) -> Self {
        let inputs = plan
            .varies
            .iter()
            .zip(&row.inputs)
            .map(|(v, &x)| (v.key.key.to_string(), finite(x)))
            .collect();
        let (outputs, error) = match &row.result {
            Ok(RunOutputs::Freq {
                controller,
                frequency_hz,
                magnitudes_db,
            }) => (
                Some(OutputsJson::Freq(FreqOutputsJson {
                    controller: *controller,
                    freq_hz: frequency_hz.iter().map(|&f| finite(f)).collect(),
                    magnitudes: magnitudes_db
                        .iter()
                        .map(|(o, v)| (db_column(*o), v.iter().map(|&x| finite(x)).collect()))
                        .collect(),
                })),
                None,
            ),
            Ok(RunOutputs::FreqHydraulic { controller, points }) => (
                Some(OutputsJson::Hydraulic(HydraulicOutputsJson {
                    controller: *controller,
                    points: points.iter().map(HydraulicPointJson::new).collect(),
                })),
                None,
            ),
            Ok(RunOutputs::Step {
                controller,
                metrics,
            }) => (
                Some(OutputsJson::Step(StepOutputsJson {
                    controller: *controller,
                    metrics: metrics
                        .iter()
                        .map(|m| StepMetricsJson {
                            metrics: m.clone(),
                            unit: m.output.unit(),
                        })
                        .collect(),
                })),
                None,
            ),
            Ok(RunOutputs::Compare { rows }) => (
                Some(OutputsJson::Compare(CompareOutputsJson {
                    rows: rows
                        .iter()
                        .map(|r| CompareRowJson {
                            controller: r.controller,
                            metrics: r.metrics.clone(),
                        })
                        .collect(),
                })),
                None,
            ),
            Err(e) => (None, Some(crate::output::readable_numbers(&e.to_string()))),
        };
        Self {
            schema_version: SCHEMA_VERSION,
            index: row.index,
            inputs,
            outputs,
            error,
        }
    }
}
