//! `suspension schema`: the JSON Schema of a command's `--json` document, or the list of
//! the commands that have one.

use crate::cli::SchemaArgs;
use crate::error::CliError;
use crate::model::documents;
use crate::output::SCHEMA_VERSION;

/// Run `suspension schema` and return the text to print.
pub fn run(args: &SchemaArgs) -> Result<String, CliError> {
    let documents = documents();
    let Some(command) = &args.command else {
        let mut out = format!(
            "JSON documents of schema version {SCHEMA_VERSION} (print one with `suspension schema COMMAND`):\n"
        );
        for (name, _) in &documents {
            out.push_str(&format!("  {name}\n"));
        }
        return Ok(out);
    };
    let names: Vec<&str> = documents.iter().map(|(n, _)| *n).collect();
    let Some((_, schema)) = documents.iter().find(|(n, _)| n == command) else {
        return Err(CliError::input(format!(
            "schema: '{command}' is not a command with a JSON document"
        ))
        .with_hint(format!("give one of {}", names.join(", "))));
    };
    let mut text = serde_json::to_string_pretty(schema.as_value())
        .map_err(|e| CliError::internal(format!("cannot write the schema: {e}")))?;
    text.push('\n');
    Ok(text)
}
