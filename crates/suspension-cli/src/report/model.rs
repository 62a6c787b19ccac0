//! Sections 1, 2 and 6 of the report: the model and its parameters, the controller
//! designs beside the thesis's printed values, and the provenance of the page.

use super::{paragraph, Context, Section};
use crate::error::CliError;

/// Section 1: the model and its parameters (units, sources).
pub fn model_section(_ctx: &Context<'_>) -> Result<Section, CliError> {
    Ok(Section {
        id: "model",
        title: "1. The model and its parameters".into(),
        body: paragraph("(to be written)"),
        figures: 0,
    })
}

/// Section 2: the controller designs.
pub fn design_section(_ctx: &Context<'_>) -> Result<Section, CliError> {
    Ok(Section {
        id: "designs",
        title: "2. Controller designs".into(),
        body: paragraph("(to be written)"),
        figures: 0,
    })
}

/// Section 6: how the page was produced.
pub fn provenance_section(_ctx: &Context<'_>) -> Result<Section, CliError> {
    Ok(Section {
        id: "provenance",
        title: "6. How this page was produced".into(),
        body: paragraph("(to be written)"),
        figures: 0,
    })
}
