//! The JSON document of `suspension sampled --json`: the library's [`SampledStudy`]
//! (every case's two laws, their z- and s-plane poles, spectral radius, stability and
//! continuous cost, and the DARE diagnostics) with the schema version.

use schemars::{JsonSchema, Schema};
use serde::Serialize;
use serde_json::Value;
use suspension::lqr::sampled::SampledStudy;

use crate::error::CliError;
use crate::output::SCHEMA_VERSION;

/// The schema of the document.
pub fn schema() -> Schema {
    super::schema_for::<SampledJson>()
}

/// The document of `sampled --json`.
#[derive(Serialize, JsonSchema)]
pub struct SampledJson<'a> {
    /// The version of the document's shape ([`SCHEMA_VERSION`]).
    schema_version: u32,
    #[serde(flatten)]
    study: &'a SampledStudy,
}

/// The document of one study.
pub fn sampled_json(study: &SampledStudy) -> Result<Value, CliError> {
    serde_json::to_value(SampledJson {
        schema_version: SCHEMA_VERSION,
        study,
    })
    .map_err(|e| CliError::internal(format!("cannot serialise the sampled study: {e}")))
}
