//! Section 3 of the report: the thesis's figures, recomputed.

use super::{paragraph, Context, Section};
use crate::error::CliError;

/// Section 3: figures 5.1, 5.2, 5.3/5.4, 5.8/5.9, 5.10, 5.12/5.13.
pub fn figures_section(_ctx: &Context<'_>) -> Result<Section, CliError> {
    Ok(Section {
        id: "figures",
        title: "3. The thesis's figures, recomputed".into(),
        body: paragraph("(to be written)"),
        figures: 0,
    })
}
