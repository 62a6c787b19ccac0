//! Sections 4 and 5 of the report: the force-loop diagnosis and valve sizing, and the
//! comparison on ISO 8608 roads with ISO 2631 comfort.

use super::{paragraph, Context, Section};
use crate::error::CliError;

/// Section 4: why the rig locked up and what valve would fix it.
pub fn force_loop_section(_ctx: &Context<'_>) -> Result<Section, CliError> {
    Ok(Section {
        id: "force-loop",
        title: "4. Force loop and valve sizing".into(),
        body: paragraph("(to be written)"),
        figures: 0,
    })
}

/// Section 5: every controller on ISO 8608 roads, with ISO 2631 comfort.
pub fn comparison_section(_ctx: &Context<'_>) -> Result<Section, CliError> {
    Ok(Section {
        id: "comparison",
        title: "5. Beyond the thesis: ISO 8608 roads and ISO 2631 comfort".into(),
        body: paragraph("(to be written)"),
        figures: 0,
    })
}
