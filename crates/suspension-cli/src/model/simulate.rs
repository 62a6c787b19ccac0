//! The JSON document of `suspension simulate --json`: the run's actuator, controller,
//! input and sampling, its integrator, its summary and every time series.

use std::collections::BTreeMap;

use schemars::{JsonSchema, Schema};
use serde::Serialize;
use serde_json::Value;
use suspension::analysis::hydraulic_runs::RunSettings;

use crate::config::Config;
use crate::error::CliError;
use crate::output::SCHEMA_VERSION;
use crate::runs::{plan_json, summary_json, InputJson, PlanJson, RunSpec, SimRun, SummaryJson};

/// The schema of the document.
pub fn schema() -> Schema {
    super::schema_for::<SimulateJson>()
}

/// The document of `simulate --json`.
#[derive(Serialize, JsonSchema)]
pub struct SimulateJson {
    /// The version of the document's shape ([`SCHEMA_VERSION`]).
    schema_version: u32,
    /// `hydraulic` or `ideal`.
    actuator: &'static str,
    controller: &'static str,
    input: InputJson,
    /// The last sample time (s).
    duration_s: f64,
    /// Sample interval (s).
    output_step_s: f64,
    samples: usize,
    integrator: PlanJson,
    summary: SummaryJson,
    /// `time_s` and every column of the CSV (the name carries the unit), one value per
    /// sample; `null` for a value that is not finite.
    series: BTreeMap<&'static str, Vec<Option<f64>>>,
}

/// The document of one run.
pub fn simulate_json(
    config: &Config,
    sim: &SimRun,
    spec: &RunSpec,
    settings: Option<&RunSettings>,
) -> Result<Value, CliError> {
    let column = |values: &[f64]| values.iter().map(|v| v.is_finite().then_some(*v)).collect();
    let mut series = BTreeMap::new();
    series.insert("time_s", column(&sim.time_s));
    for (name, values) in &sim.columns {
        series.insert(*name, column(values));
    }
    serde_json::to_value(SimulateJson {
        schema_version: SCHEMA_VERSION,
        actuator: sim.actuator.name(),
        controller: sim.controller.name(),
        input: spec.input_json(config),
        duration_s: sim.time_s.last().copied().unwrap_or(0.0),
        output_step_s: spec.output_step_s,
        samples: sim.time_s.len(),
        integrator: plan_json(sim, settings),
        summary: summary_json(&sim.summary),
        series,
    })
    .map_err(|e| CliError::internal(format!("cannot serialise the run: {e}")))
}
