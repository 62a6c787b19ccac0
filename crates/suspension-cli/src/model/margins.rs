//! The JSON document of `suspension margins --json`: the library's margins of each law
//! (`analysis::margins::StabilityMargins`, which serialise themselves), and for the LQG
//! law its sensors and estimator poles.

use schemars::{JsonSchema, Schema};
use serde::Serialize;
use serde_json::Value;
use suspension::analysis::margins::StabilityMargins;
use suspension::analysis::Controller;
use suspension::estimation::SensorSet;

use crate::error::CliError;
use crate::output::SCHEMA_VERSION;

/// The schema of the document.
pub fn schema() -> Schema {
    super::schema_for::<MarginsJson>()
}

/// The LQG law's estimator, as designed.
#[derive(Serialize, JsonSchema, Clone)]
pub struct EstimatorJson {
    /// The measured signals (`sensors.set`).
    pub sensors: SensorSet,
    /// |λ|/2π of the fastest error pole of A − L C (Hz).
    pub fastest_estimator_pole_hz: f64,
    /// |λ|/2π of the slowest error pole (Hz).
    pub slowest_estimator_pole_hz: f64,
    /// The smallest bandwidth of the sensors used (Hz).
    pub smallest_sensor_bandwidth_hz: f64,
    /// q² of loop-transfer recovery (N²·s; 0 without).
    pub recovery_intensity_n2_s: f64,
}

/// One law's margins.
#[derive(Serialize, JsonSchema)]
pub struct LawMarginsJson {
    /// The controller.
    pub controller: Controller,
    /// Its margins.
    #[serde(flatten)]
    pub margins: StabilityMargins,
}

/// The document.
#[derive(Serialize, JsonSchema)]
pub struct MarginsJson {
    /// Version of the JSON layout.
    pub schema_version: u32,
    /// Where the loop is broken: `force_input` (the whole force u between the masses).
    pub loop_broken_at: &'static str,
    /// The laws, in the order asked.
    pub laws: Vec<LawMarginsJson>,
    /// The LQG law's estimator, when the LQG law is among the laws.
    pub estimator: Option<EstimatorJson>,
}

/// The document as a JSON value.
pub fn margins_json(
    laws: Vec<LawMarginsJson>,
    estimator: Option<EstimatorJson>,
) -> Result<Value, CliError> {
    serde_json::to_value(MarginsJson {
        schema_version: SCHEMA_VERSION,
        loop_broken_at: "force_input",
        laws,
        estimator,
    })
    .map_err(|e| CliError::internal(format!("cannot write the JSON document: {e}")))
}
